#include <ros/ros.h>

#include "ssg_planner/arm_planner_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "arm_planner");
  ros::NodeHandle nh, pnh("~");
  try
  {
    ssg::ArmPlannerNode node(nh, pnh);
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("arm_planner: %s", e.what());
    return 1;
  }
  return 0;
}
