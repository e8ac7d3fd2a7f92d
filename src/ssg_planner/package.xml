<?xml version="1.0"?>
<package format="3">
  <name>ssg_planner</name>
  <version>0.1.0</version>
  <description>
    SSG planning: the core library ssg_core (no ROS: robot models from URDF through KDL,
    reach spheres and sampled reach volumes, the dynamic shared space graph, arm
    sequences and meet points), the dssg_node that publishes the graph as it changes,
    and command-line tools that run without a master.
  </description>
  <maintainer email="dev@ssg.invalid">SSG developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>actionlib</depend>
  <depend>roscpp</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <depend>trajectory_msgs</depend>
  <depend>ssg_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>shape_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>kdl_parser</depend>
  <depend>orocos_kdl</depend>
  <depend>urdfdom</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
</package>
