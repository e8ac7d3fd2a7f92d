cmake_minimum_required(VERSION 3.10)
project(ssg_msgs)

find_package(catkin REQUIRED COMPONENTS actionlib_msgs geometry_msgs message_generation sensor_msgs shape_msgs
  std_msgs trajectory_msgs)

add_message_files(FILES
  ArmNode.msg
  ArmSequence.msg
  BodyStates.msg
  Contacts.msg
  DetectedObjects.msg
  GraspEvent.msg
  HeldObject.msg
  KnowledgeChange.msg
  ManipulationLeg.msg
  ManipulationPlan.msg
  MeetPoint.msg
  Obstacle.msg
  ObstacleArray.msg
  OctomapBinary.msg
  ResultCode.msg
  SharedSpaceEdge.msg
  SharedSpaceGraph.msg
  TransferTask.msg
)
add_service_files(FILES
  Disturb.srv
  GetArmSequence.srv
  PlanArmMotion.srv
  QueryKnowledge.srv
  UpdateKnowledge.srv
)
add_action_files(FILES
  ExecuteTransfer.action
  FollowJointTrajectory.action
  Gripper.action
  PlanTransfer.action
  PlanTransfers.action
)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs sensor_msgs shape_msgs std_msgs trajectory_msgs)

catkin_package(CATKIN_DEPENDS actionlib_msgs geometry_msgs message_runtime sensor_msgs shape_msgs std_msgs
  trajectory_msgs)
