<?xml version="1.0"?>
<package format="3">
  <name>ssg_perception</name>
  <version>0.1.0</version>
  <description>
    Perception for SSG (not yet built: see the perception issue): PCL segmentation of the simulated depth clouds into object poses (support planes, Euclidean clusters, box and cylinder fits), an OctoMap of the obstacles with the robots' own points filtered out, and their publication for the D-SSG node and the planners.
  </description>
  <maintainer email="dev@ssg.invalid">SSG developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ssg_msgs</depend>
</package>
