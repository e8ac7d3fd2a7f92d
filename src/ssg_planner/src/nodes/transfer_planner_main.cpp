#include <ros/ros.h>

#include "ssg_planner/transfer_planner_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "transfer_planner");
  ros::NodeHandle nh, pnh("~");
  try
  {
    ssg::TransferPlannerNode node(nh, pnh);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("transfer_planner: %s", e.what());
    return 1;
  }
  return 0;
}
