<?xml version="1.0"?>
<!-- Kinova MOVO: mobile base, linear torso, pan-tilt head with a depth camera and two
     7-DOF Jaco2 arms with simplified KG-3 grippers, written from
     shared/reference/robot_facts.md section 1 (MV). Joint origins, axes, limits and
     velocities are the MV values; collision shapes are primitives sized from the
     derived mesh extents (sections 1a, 1c, 1d).
     Two deliberate reductions: the fixed column and the moving upper body are boxes
     narrower than the meshes' bounding boxes (which enclose the arm mounts), so that
     the arms' first links are not inside the body at every configuration.
     Arm chains for the planners: <side>_base_link -> <side>_ee_link (the tool point,
     0.16 m beyond the wrist_3 origin). -->
<robot name="movo" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="common.xacro"/>

  <!-- A capsule covering the extent [lo_ext, hi_ext] of a link along one axis. -->
  <xacro:macro name="capsule_extent" params="axis lo_ext hi_ext r">
    <xacro:property name="c_lo" value="${min(lo_ext + r, (lo_ext + hi_ext) / 2.0 - 0.0005)}"/>
    <xacro:property name="c_hi" value="${max(hi_ext - r, (lo_ext + hi_ext) / 2.0 + 0.0005)}"/>
    <xacro:capsule axis="${axis}" lo="${c_lo}" hi="${c_hi}" r="${r}"/>
  </xacro:macro>

  <xacro:macro name="box_link" params="name x0 x1 y0 y1 z0 z1 m">
    <link name="${name}">
      <collision>
        <origin xyz="${(x0+x1)/2} ${(y0+y1)/2} ${(z0+z1)/2}" rpy="0 0 0"/>
        <geometry><box size="${x1-x0} ${y1-y0} ${z1-z0}"/></geometry>
      </collision>
      <visual>
        <origin xyz="${(x0+x1)/2} ${(y0+y1)/2} ${(z0+z1)/2}" rpy="0 0 0"/>
        <geometry><box size="${x1-x0} ${y1-y0} ${z1-z0}"/></geometry>
      </visual>
      <xacro:box_inertia m="${m}" x="${x1-x0}" y="${y1-y0}" z="${z1-z0}"/>
    </link>
  </xacro:macro>

  <!-- Base, column, torso (1a). -->
  <link name="base_link"/>
  <joint name="base_chassis_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_chassis_link"/>
    <origin xyz="0 0 0.0762" rpy="0 0 0"/>
  </joint>
  <xacro:box_link name="base_chassis_link" x0="-0.327" x1="0.327" y0="-0.238" y1="0.238"
                  z0="-0.076" z1="0.2045" m="40"/>
  <joint name="column_joint" type="fixed">
    <parent link="base_chassis_link"/>
    <child link="column_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <xacro:box_link name="column_link" x0="-0.25" x1="0.10" y0="-0.20" y1="0.20"
                  z0="0.2045" z1="0.782" m="20"/>
  <joint name="linear_actuator_fixed_joint" type="fixed">
    <parent link="base_chassis_link"/>
    <child link="linear_actuator_fixed_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="linear_actuator_fixed_link"/>
  <joint name="linear_joint" type="prismatic">
    <parent link="linear_actuator_fixed_link"/>
    <child link="linear_actuator_link"/>
    <origin xyz="0.0771402 0 0.3938763" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.472" velocity="0.20" effort="1000"/>
  </joint>
  <xacro:box_link name="linear_actuator_link" x0="-0.306" x1="0.02" y0="-0.10" y1="0.10"
                  z0="-0.101" z1="0.633" m="15"/>

  <!-- Pan-tilt head with the depth camera (1a). -->
  <joint name="pan_joint" type="revolute">
    <parent link="linear_actuator_link"/>
    <child link="pan_link"/>
    <origin xyz="0.19735 0 0.3449888" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${-pi/2}" upper="${pi/2}" velocity="0.907571211" effort="10"/>
  </joint>
  <link name="pan_link">
    <xacro:box_inertia m="0.3" x="0.05" y="0.05" z="0.05"/>
  </link>
  <joint name="tilt_joint" type="revolute">
    <parent link="pan_link"/>
    <child link="tilt_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="${-pi/2}" upper="${pi/2}" velocity="0.907571211" effort="10"/>
  </joint>
  <link name="tilt_link">
    <collision>
      <origin xyz="0.03 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.07 0.28 0.07"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.07 0.28 0.07"/></geometry>
    </visual>
    <xacro:box_inertia m="0.5" x="0.07" y="0.28" z="0.07"/>
  </link>
  <joint name="kinect_joint" type="fixed">
    <parent link="tilt_link"/>
    <child link="kinect_link"/>
    <origin xyz="0.07 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="kinect_link"/>
  <!-- REP 103 optical frame: z forward, x right, y down. -->
  <joint name="kinect_optical_joint" type="fixed">
    <parent link="kinect_link"/>
    <child link="kinect_optical_frame"/>
    <origin xyz="0 0 0" rpy="${-pi/2} 0 ${-pi/2}"/>
  </joint>
  <link name="kinect_optical_frame"/>

  <!-- One 7-DOF Jaco2 arm with a KG-3 gripper (1b, 1c, 1d). side: left or right;
       y: the mount's lateral offset [m]. -->
  <xacro:macro name="jaco_arm" params="side y">
    <joint name="${side}_kinova_joint" type="fixed">
      <parent link="linear_actuator_link"/>
      <child link="${side}_base_link"/>
      <origin xyz="0.0261046 ${y} 0.2799937" rpy="${-pi/2} 0 ${-pi/2}"/>
    </joint>

    <xacro:macro name="jaco_joint" params="name parent child xyz rpy limit vel">
      <joint name="${side}_${name}_joint" type="revolute">
        <parent link="${side}_${parent}"/>
        <child link="${side}_${child}"/>
        <origin xyz="${xyz}" rpy="${rpy}"/>
        <axis xyz="0 0 1"/>
        <limit lower="${-limit}" upper="${limit}" velocity="${vel}" effort="30"/>
      </joint>
    </xacro:macro>
    <xacro:macro name="jaco_link" params="name axis lo_ext hi_ext r m">
      <link name="${side}_${name}">
        <xacro:capsule_extent axis="${axis}" lo_ext="${lo_ext}" hi_ext="${hi_ext}" r="${r}"/>
        <inertial>
          <mass value="${m}"/>
          <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/>
        </inertial>
      </link>
    </xacro:macro>

    <xacro:jaco_link name="base_link" axis="z" lo_ext="-0.020" hi_ext="0.0625" r="0.041" m="0.46"/>
    <xacro:jaco_link name="shoulder_link" axis="z" lo_ext="-0.160" hi_ext="0.0" r="0.041" m="0.75"/>
    <xacro:jaco_link name="arm_half_1_link" axis="y" lo_ext="-0.205" hi_ext="0.041" r="0.041" m="0.84"/>
    <xacro:jaco_link name="arm_half_2_link" axis="z" lo_ext="-0.246" hi_ext="0.0" r="0.041" m="0.84"/>
    <xacro:jaco_link name="forearm_link" axis="y" lo_ext="-0.041" hi_ext="0.207" r="0.041" m="0.68"/>
    <xacro:jaco_link name="wrist_spherical_1_link" axis="z" lo_ext="-0.135" hi_ext="0.0" r="0.0315" m="0.43"/>
    <xacro:jaco_link name="wrist_spherical_2_link" axis="y" lo_ext="-0.032" hi_ext="0.104" r="0.0315" m="0.43"/>
    <xacro:jaco_link name="wrist_3_link" axis="z" lo_ext="-0.076" hi_ext="-0.043" r="0.029" m="0.3"/>

    <xacro:jaco_joint name="shoulder_pan" parent="base_link" child="shoulder_link"
                      xyz="0 0 0.0625" rpy="0 ${pi} 0" limit="${pi}" vel="0.691150384"/>
    <xacro:jaco_joint name="shoulder_lift" parent="shoulder_link" child="arm_half_1_link"
                      xyz="0 0 -0.11875" rpy="${pi/2} 0 0" limit="2.238" vel="0.691150384"/>
    <xacro:jaco_joint name="arm_half" parent="arm_half_1_link" child="arm_half_2_link"
                      xyz="0 -0.205 0" rpy="${-pi/2} 0 0" limit="${pi}" vel="0.691150384"/>
    <xacro:jaco_joint name="elbow" parent="arm_half_2_link" child="forearm_link"
                      xyz="0 0 -0.205" rpy="${-pi/2} 0 0" limit="2.809" vel="0.691150384"/>
    <xacro:jaco_joint name="wrist_spherical_1" parent="forearm_link" child="wrist_spherical_1_link"
                      xyz="0 0.2073 -0.0114" rpy="${pi/2} ${pi} 0" limit="${pi}" vel="0.921533845"/>
    <xacro:jaco_joint name="wrist_spherical_2" parent="wrist_spherical_1_link" child="wrist_spherical_2_link"
                      xyz="0 0 -0.10375" rpy="${-pi/2} 0 0" limit="2.78" vel="0.921533845"/>
    <xacro:jaco_joint name="wrist_3" parent="wrist_spherical_2_link" child="wrist_3_link"
                      xyz="0 0.10375 0" rpy="${pi/2} ${pi} 0" limit="${pi}" vel="0.921533845"/>

    <joint name="${side}_ee_fixed_joint" type="fixed">
      <parent link="${side}_wrist_3_link"/>
      <child link="${side}_ee_link"/>
      <origin xyz="0 0 -0.16" rpy="${pi} ${pi/2} 0"/>
    </joint>
    <link name="${side}_ee_link"/>

    <!-- Simplified KG-3: mounted so that gripper_base_link coincides with wrist_3_link;
         the hand body is a cylinder along -z (1c), the fingers small boxes. -->
    <joint name="${side}_gripper_base_joint" type="fixed">
      <parent link="${side}_ee_link"/>
      <child link="${side}_gripper_base_link"/>
      <origin xyz="-0.16 0 0" rpy="${-pi} ${pi/2} 0"/>
    </joint>
    <link name="${side}_gripper_base_link">
      <collision>
        <origin xyz="0 0 -0.0605" rpy="0 0 0"/>
        <geometry><cylinder radius="0.05" length="0.121"/></geometry>
      </collision>
      <visual>
        <origin xyz="0 0 -0.0605" rpy="0 0 0"/>
        <geometry><cylinder radius="0.05" length="0.121"/></geometry>
      </visual>
      <inertial>
        <mass value="0.5"/>
        <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0006"/>
      </inertial>
    </link>
    <xacro:macro name="kg3_finger" params="n xyz rpy mimic">
      <joint name="${side}_gripper_finger${n}_joint" type="revolute">
        <parent link="${side}_gripper_base_link"/>
        <child link="${side}_gripper_finger${n}_knuckle_link"/>
        <origin xyz="${xyz}" rpy="${rpy}"/>
        <axis xyz="0 0 1"/>
        <limit lower="0" upper="0.986111027" velocity="1.0" effort="3.0"/>
        <xacro:if value="${mimic}">
          <mimic joint="${side}_gripper_finger1_joint" multiplier="1" offset="0"/>
        </xacro:if>
      </joint>
      <link name="${side}_gripper_finger${n}_knuckle_link">
        <collision>
          <origin xyz="-0.012 -0.018 0" rpy="0 0 0"/>
          <geometry><box size="0.041 0.052 0.023"/></geometry>
        </collision>
        <inertial>
          <mass value="0.02"/>
          <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>
        </inertial>
      </link>
      <joint name="${side}_gripper_finger${n}_tip_joint" type="fixed">
        <parent link="${side}_gripper_finger${n}_knuckle_link"/>
        <child link="${side}_gripper_finger${n}_finger_tip_link"/>
        <origin xyz="-0.0245981 -0.036051 0" rpy="0 0 0"/>
      </joint>
      <link name="${side}_gripper_finger${n}_finger_tip_link">
        <collision>
          <origin xyz="-0.010 -0.018 0" rpy="0 0 0"/>
          <geometry><box size="0.038 0.048 0.023"/></geometry>
        </collision>
        <inertial>
          <mass value="0.02"/>
          <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>
        </inertial>
      </link>
    </xacro:macro>
    <xacro:kg3_finger n="1" xyz="-0.0027954 0.031318 -0.11464" rpy="1.4676 -0.0092813 -1.7501" mimic="false"/>
    <xacro:kg3_finger n="2" xyz="0.022289 -0.027253 -0.11471" rpy="${pi/2} 0 1.7555" mimic="true"/>
    <xacro:kg3_finger n="3" xyz="-0.022284 -0.027223 -0.11473" rpy="${pi/2} 0 1.3861" mimic="true"/>
  </xacro:macro>

  <xacro:jaco_arm side="right" y="-0.13335"/>
  <xacro:jaco_arm side="left" y="0.13335"/>
</robot>
