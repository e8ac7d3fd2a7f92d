cmake_minimum_required(VERSION 3.10)
project(ssg_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs shape_msgs)

add_message_files(FILES
  ArmNode.msg
  SharedSpaceEdge.msg
  SharedSpaceGraph.msg
  MeetPoint.msg
  ArmSequence.msg
  ResultCode.msg
  Obstacle.msg
  ObstacleArray.msg
)
add_service_files(FILES
  GetArmSequence.srv
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs shape_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs shape_msgs)
