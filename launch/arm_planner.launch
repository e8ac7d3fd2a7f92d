<launch>
  <!-- One arm's motion planner in the arm's namespace (service <arm>/plan_arm_motion).
       Put it on another machine with a <machine> tag and machine:=NAME.
       roslaunch launch/arm_planner.launch scene:=$(pwd)/config/scenes/planar_6arm.yaml arm:=r1/arm -->
  <arg name="scene" doc="absolute path of the scene file"/>
  <arg name="arm" doc="the arm's id, &lt;robot&gt;/&lt;arm&gt;; also its namespace"/>
  <arg name="robots_dir" default="" doc="robot models; empty: config/robots next to the scene"/>
  <group ns="$(arg arm)">
    <node pkg="ssg_planner" type="arm_planner_node" name="arm_planner" output="screen">
      <param name="scene" value="$(arg scene)"/>
      <param name="arm" value="$(arg arm)"/>
      <param name="robots_dir" value="$(arg robots_dir)"/>
    </node>
  </group>
</launch>
