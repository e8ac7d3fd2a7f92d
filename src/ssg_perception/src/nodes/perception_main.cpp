#include <ros/ros.h>

#include <exception>

#include "ssg_perception/perception_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "perception");
  try
  {
    ssg_perception::PerceptionNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("perception: %s", e.what());
    return 1;
  }
  return 0;
}
