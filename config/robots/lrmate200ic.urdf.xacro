<?xml version="1.0"?>
<!-- FANUC LR Mate 200iC, written from shared/reference/robot_facts.md section 2 (FN):
     joint origins, axes, limits and velocities as in the FN URDF; collision shapes are
     boxes and capsules sized from the derived collision-mesh extents.
     Our addition: a simple parallel gripper on tool0 (flange with rpy (pi, -pi/2, 0)),
     whose tool point tool_link lies `tool_length` along tool0's z (the approach axis). -->
<robot name="lrmate200ic" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="tool_length" default="0.12"/>
  <xacro:include filename="common.xacro"/>
  <xacro:property name="tool_length" value="${float('$(arg tool_length)')}"/>

  <!-- A box collision/visual from link-frame extents [m]. -->
  <xacro:macro name="extent_box" params="x0 x1 y0 y1 z0 z1">
    <collision>
      <origin xyz="${(x0+x1)/2} ${(y0+y1)/2} ${(z0+z1)/2}" rpy="0 0 0"/>
      <geometry><box size="${x1-x0} ${y1-y0} ${z1-z0}"/></geometry>
    </collision>
    <visual>
      <origin xyz="${(x0+x1)/2} ${(y0+y1)/2} ${(z0+z1)/2}" rpy="0 0 0"/>
      <geometry><box size="${x1-x0} ${y1-y0} ${z1-z0}"/></geometry>
    </visual>
  </xacro:macro>

  <xacro:macro name="rev" params="name parent child xyz axis lower upper vel">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <axis xyz="${axis}"/>
      <limit lower="${lower}" upper="${upper}" velocity="${vel}" effort="0"/>
    </joint>
  </xacro:macro>

  <link name="base_link">
    <!-- No inertial: KDL takes no inertia on the root link (the base is fixed anyway). -->
    <xacro:extent_box x0="-0.145" x1="0.095" y0="-0.095" y1="0.095" z0="0" z1="0.156"/>
  </link>
  <link name="link_1">
    <xacro:extent_box x0="-0.090" x1="0.139" y0="-0.123" y1="0.127" z0="-0.173" z1="0.067"/>
    <xacro:box_inertia m="5" x="0.23" y="0.25" z="0.24"/>
  </link>
  <link name="link_2">
    <xacro:capsule axis="z" lo="0.0" hi="0.30" r="0.063"/>
    <xacro:box_inertia m="4" x="0.126" y="0.126" z="0.41"/>
  </link>
  <link name="link_3">
    <xacro:extent_box x0="-0.090" x1="0.084" y0="-0.064" y1="0.074" z0="-0.050" z1="0.125"/>
    <xacro:box_inertia m="3" x="0.17" y="0.14" z="0.17"/>
  </link>
  <link name="link_4">
    <xacro:capsule axis="x" lo="0.13" hi="0.30" r="0.06"/>
    <xacro:box_inertia m="2" x="0.28" y="0.11" z="0.11"/>
  </link>
  <link name="link_5">
    <xacro:capsule axis="x" lo="-0.010" hi="0.040" r="0.045"/>
    <xacro:box_inertia m="1" x="0.12" y="0.07" z="0.09"/>
  </link>
  <link name="link_6">
    <xacro:extent_box x0="-0.010" x1="0.002" y0="-0.020" y1="0.020" z0="-0.020" z1="0.020"/>
    <xacro:box_inertia m="0.2" x="0.012" y="0.04" z="0.04"/>
  </link>

  <xacro:rev name="joint_1" parent="base_link" child="link_1" xyz="0 0 0.330" axis="0 0 1"
             lower="-2.9671" upper="2.9671" vel="6.1087"/>
  <xacro:rev name="joint_2" parent="link_1" child="link_2" xyz="0.075 0 0" axis="0 1 0"
             lower="-1.0472" upper="2.4435" vel="6.1087"/>
  <xacro:rev name="joint_3" parent="link_2" child="link_3" xyz="0 0 0.300" axis="0 -1 0"
             lower="-2.4784" upper="4.0143" vel="6.9813"/>
  <xacro:rev name="joint_4" parent="link_3" child="link_4" xyz="0 0 0.075" axis="-1 0 0"
             lower="-3.3161" upper="3.3161" vel="7.8540"/>
  <xacro:rev name="joint_5" parent="link_4" child="link_5" xyz="0.320 0 0" axis="0 -1 0"
             lower="-2.0944" upper="2.0944" vel="7.8540"/>
  <xacro:rev name="joint_6" parent="link_5" child="link_6" xyz="0.080 0 0" axis="-1 0 0"
             lower="-6.2832" upper="6.2832" vel="12.5664"/>

  <joint name="flange_joint" type="fixed">
    <parent link="link_6"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
  <joint name="tool0_joint" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="${pi} ${-pi/2} 0"/>
  </joint>
  <link name="tool0"/>

  <!-- Simple parallel gripper along tool0 z: a palm and two fixed fingers. -->
  <joint name="gripper_joint" type="fixed">
    <parent link="tool0"/>
    <child link="gripper_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_link">
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.04 0.09 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.035 ${0.05 + (tool_length + 0.02 - 0.05)/2}" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 ${tool_length + 0.02 - 0.05}"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.035 ${0.05 + (tool_length + 0.02 - 0.05)/2}" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 ${tool_length + 0.02 - 0.05}"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.04 0.09 0.05"/></geometry>
    </visual>
    <xacro:box_inertia m="0.3" x="0.04" y="0.09" z="0.05"/>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="gripper_link"/>
    <child link="tool_link"/>
    <origin xyz="0 0 ${tool_length}" rpy="0 0 0"/>
  </joint>
  <link name="tool_link"/>
</robot>
