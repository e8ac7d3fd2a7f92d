<?xml version="1.0"?>
<package format="3">
  <name>ssg_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages and services of SSG that have no standard ROS type: the dynamic shared
    space graph (arms as nodes, shared workspaces as edges), meet points, arm sequences,
    obstacles, result codes, manipulation plans and the PlanTransfer action.
  </description>
  <maintainer email="dev@ssg.invalid">SSG developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>actionlib_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>shape_msgs</depend>
</package>
