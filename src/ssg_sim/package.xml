<?xml version="1.0"?>
<package format="3">
  <name>ssg_sim</name>
  <version>0.1.0</version>
  <description>
    Bullet simulator for SSG in place of Gazebo: articulated arms driven by joint motors, tables and objects under gravity, grippers that hold what they touch, and the scene's scripted disturbances (ssg_sim_core, no ROS include).
  </description>
  <maintainer email="dev@ssg.invalid">SSG developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>actionlib</depend>
  <depend>geometry_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>ssg_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>trajectory_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>ssg_planner</depend>
  <depend>eigen</depend>
  <depend>bullet</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>
