<?xml version="1.0"?>
<!-- Shared macros for SSG's robot models: primitive collision shapes only. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- A capsule as a cylinder between two spheres. axis: x, y or z; lo/hi: the
       signed extent along that axis in the link frame [m]; r: radius [m]. -->
  <xacro:macro name="capsule" params="axis lo hi r">
    <xacro:property name="len" value="${hi - lo}"/>
    <xacro:property name="mid" value="${(hi + lo) / 2.0}"/>
    <xacro:if value="${axis == 'x'}">
      <xacro:property name="cxyz" value="${mid} 0 0"/>
      <xacro:property name="crpy" value="0 ${pi/2} 0"/>
      <xacro:property name="axyz" value="${lo} 0 0"/>
      <xacro:property name="bxyz" value="${hi} 0 0"/>
    </xacro:if>
    <xacro:if value="${axis == 'y'}">
      <xacro:property name="cxyz" value="0 ${mid} 0"/>
      <xacro:property name="crpy" value="${pi/2} 0 0"/>
      <xacro:property name="axyz" value="0 ${lo} 0"/>
      <xacro:property name="bxyz" value="0 ${hi} 0"/>
    </xacro:if>
    <xacro:if value="${axis == 'z'}">
      <xacro:property name="cxyz" value="0 0 ${mid}"/>
      <xacro:property name="crpy" value="0 0 0"/>
      <xacro:property name="axyz" value="0 0 ${lo}"/>
      <xacro:property name="bxyz" value="0 0 ${hi}"/>
    </xacro:if>
    <collision>
      <origin xyz="${cxyz}" rpy="${crpy}"/>
      <geometry><cylinder radius="${r}" length="${len}"/></geometry>
    </collision>
    <collision>
      <origin xyz="${axyz}" rpy="0 0 0"/>
      <geometry><sphere radius="${r}"/></geometry>
    </collision>
    <collision>
      <origin xyz="${bxyz}" rpy="0 0 0"/>
      <geometry><sphere radius="${r}"/></geometry>
    </collision>
    <visual>
      <origin xyz="${cxyz}" rpy="${crpy}"/>
      <geometry><cylinder radius="${r}" length="${len}"/></geometry>
    </visual>
  </xacro:macro>

  <!-- Inertia of a solid box of mass m and full sizes x, y, z. -->
  <xacro:macro name="box_inertia" params="m x y z">
    <inertial>
      <mass value="${m}"/>
      <inertia ixx="${m*(y*y+z*z)/12.0}" ixy="0" ixz="0"
               iyy="${m*(x*x+z*z)/12.0}" iyz="0" izz="${m*(x*x+y*y)/12.0}"/>
    </inertial>
  </xacro:macro>
</robot>
