<launch>
  <!-- The demo: a thesis scene in the simulator (launch/<scene>.launch), MOVO two tables
       by default. scripts/demo.sh runs it headless, sends the scene's task to
       execute_transfer, and records the run.
       roslaunch launch/demo.launch scene:=planar_6arm gui:=true -->
  <arg name="scene" default="movo_two_tables" doc="a scene of config/scenes, by name"/>
  <arg name="gui" default="false"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="disturbances" default="true"/>
  <arg name="remote_arm_planners" default="false"/>
  <include file="$(dirname)/$(arg scene).launch">
    <arg name="gui" value="$(arg gui)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="disturbances" value="$(arg disturbances)"/>
    <arg name="remote_arm_planners" value="$(arg remote_arm_planners)"/>
  </include>
</launch>
