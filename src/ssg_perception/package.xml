<?xml version="1.0"?>
<package format="3">
  <name>ssg_perception</name>
  <version>0.1.0</version>
  <description>
    Perception for SSG: PCL segmentation of the simulated depth clouds into object poses (support planes, Euclidean clusters, box and cylinder fits), an OctoMap of the obstacles with the robots' own points filtered out, and their publication for the D-SSG node and the planners.
  </description>
  <maintainer email="dev@ssg.invalid">SSG developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ssg_msgs</depend>
  <depend>ssg_planner</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <depend>octomap</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <build_depend>ssg_sim</build_depend>  <!-- the benchmark and the tests take the simulator's clouds -->
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
