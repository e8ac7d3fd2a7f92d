<?xml version="1.0"?>
<!-- Planar serial arm of the thesis (chapter 3): revolute joints about z, links along x.
     Args:
       links   link lengths [m], space separated; "0.3" is the single-link arm,
               "0.3 0.3 0.15" the 3-DOF arm.
       radius  capsule radius of every link [m]
       limit   joint limit, |q| <= limit [rad]
     Frames: base_link at the base, joint_i at the start of link_i, tool_link at the
     tip of the last link (x along the last link). -->
<robot name="planar_arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="links" default="0.3"/>
  <xacro:arg name="radius" default="0.02"/>
  <xacro:arg name="limit" default="3.141592653589793"/>
  <xacro:include filename="common.xacro"/>

  <xacro:property name="lengths" value="${[float(v) for v in '$(arg links)'.split()]}"/>
  <xacro:property name="r" value="${float('$(arg radius)')}"/>
  <xacro:property name="n_links" value="${[1 for v in lengths].count(1)}"/>
  <xacro:property name="lim" value="${float('$(arg limit)')}"/>

  <link name="base_link">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="${2*r}" length="${2*r}"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="${2*r}" length="${2*r}"/></geometry>
    </visual>
  </link>

  <!-- link_i and joint_i, then the next one; i counts from 1. -->
  <xacro:macro name="planar_link" params="i parent offset">
    <joint name="joint_${i}" type="revolute">
      <parent link="${parent}"/>
      <child link="link_${i}"/>
      <origin xyz="${offset} 0 0" rpy="0 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="${-lim}" upper="${lim}" velocity="1.0" effort="10"/>
    </joint>
    <link name="link_${i}">
      <xacro:capsule axis="x" lo="0" hi="${lengths[i-1]}" r="${r}"/>
      <inertial>
        <origin xyz="${lengths[i-1]/2.0} 0 0" rpy="0 0 0"/>
        <mass value="0.5"/>
        <inertia ixx="0.0001" ixy="0" ixz="0" iyy="${0.5*lengths[i-1]**2/12.0}" iyz="0"
                 izz="${0.5*lengths[i-1]**2/12.0}"/>
      </inertial>
    </link>
    <xacro:if value="${i &lt; n_links}">
      <xacro:planar_link i="${i+1}" parent="link_${i}" offset="${lengths[i-1]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:planar_link i="1" parent="base_link" offset="0"/>

  <joint name="tool_joint" type="fixed">
    <parent link="link_${n_links}"/>
    <child link="tool_link"/>
    <origin xyz="${lengths[-1]} 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool_link"/>
</robot>
