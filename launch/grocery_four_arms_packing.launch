<launch>
  <!-- The grocery_four_arms_packing scene (task-layer case study ii) in the simulator (launch/scene.launch), with its arms' planner
       nodes when remote_arm_planners:=true.
       roslaunch launch/grocery_four_arms_packing.launch gui:=true -->
  <arg name="gui" default="false"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="disturbances" default="true"/>
  <arg name="remote_arm_planners" default="false"/>
  <arg name="contact_depth" default="0.001"/>
  <arg name="perception" default="true" doc="the objects to move and the obstacles from the Kinects' clouds"/>
  <arg name="scene" default="$(dirname)/../config/scenes/grocery_four_arms_packing.yaml"/>
  <include file="$(dirname)/scene.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="disturbances" value="$(arg disturbances)"/>
    <arg name="remote_arm_planners" value="$(arg remote_arm_planners)"/>
    <arg name="contact_depth" value="$(arg contact_depth)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="clouds" value="[/head_kinect/depth/points, /overhead_kinect/depth/points]"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="fanuc_a/arm"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="fanuc_b/arm"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="movo/right"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="movo/left"/>
  </include>
</launch>
