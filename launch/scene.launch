<launch>
  <!-- A scene run in the simulator: ssg_sim (simulated time on /clock), with
       perception:=true the perception node on the camera's cloud (the objects to move,
       the obstacles seen, the octree; else the scene's bodies as obstacles), the D-SSG,
       the transfer planner,
       the execution monitor (action execute_transfer), RViz with gui:=true (scene_rviz). The scene
       launch files (launch/<scene>.launch) and demo.launch include this one.
       roslaunch launch/scene.launch scene:=$(pwd)/config/scenes/movo_two_tables.yaml gui:=true -->
  <arg name="scene" doc="absolute path of the scene file"/>
  <arg name="robots_dir" default="" doc="robot models; empty: config/robots next to the scene"/>
  <arg name="gui" default="false" doc="start RViz"/>
  <arg name="real_time_factor" default="1.0" doc="simulated seconds per wall second (0: as fast as it can)"/>
  <arg name="gravity" default="9.81" doc="[m/s^2]; the planar scenes take 0 (their objects rest on nothing)"/>
  <arg name="disturbances" default="true" doc="the scene's scripted disturbances, at their times"/>
  <arg name="remote_arm_planners" default="false" doc="legs planned by the arms' planner nodes"/>
  <arg name="max_replans" default="3"/>
  <arg name="contact_depth" default="0.001" doc="arm contacts deeper than this go on /ssg_sim/arm_contacts [m]"/>
  <arg name="perception" default="false"
       doc="perception on the camera's cloud: the objects to move where it finds them, the obstacles it sees
            in the D-SSG's weights, its octree in the planner's collision world"/>
  <arg name="clouds" default="[/head_kinect/depth/points]" doc="the cameras' clouds perception takes (a YAML list)"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="ssg_sim" type="ssg_sim_node" name="ssg_sim" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="robots_dir" value="$(arg robots_dir)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="gravity" value="$(arg gravity)"/>
    <param name="disturbances" value="$(arg disturbances)"/>
    <param name="contact_depth" value="$(arg contact_depth)"/>
  </node>

  <node if="$(arg perception)" pkg="ssg_perception" type="perception_node" name="perception" output="screen">
    <param name="scene" value="$(arg scene)"/>
    <param name="robots_dir" value="$(arg robots_dir)"/>
    <rosparam param="clouds" subst_value="true">$(arg clouds)</rosparam>
  </node>

  <include file="$(dirname)/dssg.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="robots_dir" value="$(arg robots_dir)"/>
    <arg name="gui" value="false"/>
    <arg name="remote_arm_planners" value="$(arg remote_arm_planners)"/>
    <arg name="obstacles_from_scene" value="$(eval not arg('perception'))"/>
    <arg name="perception" value="$(arg perception)"/>
  </include>

  <!-- RViz: the robots (their tool links' trails: the executed paths), the simulated
       world, the D-SSG, the plan (scripts/scene_rviz writes the config for the scene). -->
  <node if="$(arg gui)" pkg="ssg_planner" type="scene_rviz" name="rviz" args="--scene $(arg scene) --robots-dir=$(arg robots_dir)"/>

  <node pkg="ssg_planner" type="execution_monitor_node" name="execution_monitor" output="screen">
    <param name="max_replans" value="$(arg max_replans)"/>
  </node>
</launch>
