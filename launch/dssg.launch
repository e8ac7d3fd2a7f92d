<launch>
  <!-- The D-SSG of a scene: the scene's static bodies published as obstacles (unless
       perception publishes them with what it sees), the dssg_node, the transfer planner,
       and RViz with gui:=true.
       roslaunch launch/dssg.launch scene:=$(pwd)/config/scenes/planar_6arm.yaml gui:=true -->
  <arg name="scene" doc="absolute path of the scene file"/>
  <arg name="robots_dir" default="" doc="robot models; empty: config/robots next to the scene"/>
  <arg name="gui" default="false" doc="start RViz"/>
  <arg name="rviz_config" default="$(dirname)/../config/ssg.rviz"/>
  <arg name="update_rate" default="10.0" doc="how often mobile bases are looked up in tf [Hz]"/>
  <arg name="obstacles_from_scene" default="true" doc="publish the scene's bodies on obstacles"/>
  <arg name="planner" default="true" doc="start the transfer planner (action plan_transfer)"/>
  <arg name="remote_arm_planners" default="false"
       doc="the transfer planner has each leg planned by the arm's planner node (launch/arm_planner.launch)"/>
  <arg name="perception" default="false"
       doc="the transfer planner takes the objects (detected_objects) and the octree (octomap) from perception"/>

  <node if="$(arg obstacles_from_scene)" pkg="ssg_planner" type="scene_obstacles_node" name="scene_obstacles"
        output="screen">
    <param name="scene" value="$(arg scene)"/>
    <param name="robots_dir" value="$(arg robots_dir)"/>
  </node>

  <node pkg="ssg_planner" type="dssg_node" name="dssg" output="screen">
    <param name="scene" value="$(arg scene)"/>
    <param name="robots_dir" value="$(arg robots_dir)"/>
    <param name="update_rate" value="$(arg update_rate)"/>
  </node>

  <node if="$(arg planner)" pkg="ssg_planner" type="transfer_planner_node" name="transfer_planner" output="screen">
    <param name="scene" value="$(arg scene)"/>
    <param name="robots_dir" value="$(arg robots_dir)"/>
    <param name="remote_arm_planners" value="$(arg remote_arm_planners)"/>
    <param name="use_octomap" value="$(arg perception)"/>
    <param name="objects_from_perception" value="$(arg perception)"/>
  </node>

  <node if="$(arg gui)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
