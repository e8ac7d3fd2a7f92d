#include <ros/ros.h>

#include "ssg_sim/sim_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "ssg_sim");
  ros::NodeHandle nh, pnh("~");
  try
  {
    ssg_sim::SimNode node(nh, pnh);
    ros::AsyncSpinner spinner(1);
    spinner.start();
    node.run();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("ssg_sim: %s", e.what());
    return 1;
  }
  return 0;
}
