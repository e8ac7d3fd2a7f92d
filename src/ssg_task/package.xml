<?xml version="1.0"?>
<package format="3">
  <name>ssg_task</name>
  <version>0.1.0</version>
  <description>The SSG task layer (thesis chapter 5): a PDDL knowledge base fed by the scene, the D-SSG, perception and execution; problem generation and temporal or classical task planning through unified-planning; plan validation; the filter; dispatch of pick, place, handover and move_base with recovery through the D-SSG first and full replanning second.</description>
  <maintainer email="dev@ssg.invalid">SSG developers</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>actionlib</depend>
  <depend>ssg_msgs</depend>
  <depend>ssg_planner</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <test_depend>rostest</test_depend>
</package>
