<?xml version="1.0"?>
<package format="3">
  <name>ssg_sim</name>
  <version>0.1.0</version>
  <description>
    Bullet simulator for SSG in place of Gazebo (not yet built: see the simulator issue): articulated arms driven by joint motors, tables and objects under gravity, simulated depth cameras, trajectory, gripper and base actions, and the scene's scripted disturbances.
  </description>
  <maintainer email="dev@ssg.invalid">SSG developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ssg_msgs</depend>
</package>
