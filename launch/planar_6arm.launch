<launch>
  <!-- The planar_6arm scene in the simulator (launch/scene.launch), with its arms' planner
       nodes when remote_arm_planners:=true.
       roslaunch launch/planar_6arm.launch gui:=true -->
  <arg name="gui" default="false"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="disturbances" default="true"/>
  <arg name="remote_arm_planners" default="false"/>
  <arg name="contact_depth" default="0.001"/>
  <arg name="scene" default="$(dirname)/../config/scenes/planar_6arm.yaml"/>
  <include file="$(dirname)/scene.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="disturbances" value="$(arg disturbances)"/>
    <arg name="remote_arm_planners" value="$(arg remote_arm_planners)"/>
    <arg name="contact_depth" value="$(arg contact_depth)"/>
    <arg name="gravity" value="0.0"/>  <!-- its objects rest on nothing -->
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="r1/arm"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="r2/arm"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="r3/arm"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="r4/arm"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="r5/arm"/>
  </include>
  <include if="$(arg remote_arm_planners)" file="$(dirname)/arm_planner.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="arm" value="r6/arm"/>
  </include>
</launch>
