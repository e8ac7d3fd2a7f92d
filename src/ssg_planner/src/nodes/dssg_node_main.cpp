#include <ros/ros.h>

#include "ssg_planner/dssg_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "dssg_node");
  ros::NodeHandle nh, pnh("~");
  try
  {
    ssg::DssgNode node(nh, pnh);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("dssg_node: %s", e.what());
    return 1;
  }
  return 0;
}
