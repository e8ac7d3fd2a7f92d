cmake_minimum_required(VERSION 3.10)
project(ssg_msgs)

find_package(catkin REQUIRED COMPONENTS geometry_msgs message_generation shape_msgs std_msgs)

add_message_files(FILES
  ArmNode.msg
  ArmSequence.msg
  MeetPoint.msg
  Obstacle.msg
  ObstacleArray.msg
  ResultCode.msg
  SharedSpaceEdge.msg
  SharedSpaceGraph.msg
)
add_service_files(FILES
  GetArmSequence.srv
)
generate_messages(DEPENDENCIES geometry_msgs shape_msgs std_msgs)

catkin_package(CATKIN_DEPENDS geometry_msgs message_runtime shape_msgs std_msgs)
