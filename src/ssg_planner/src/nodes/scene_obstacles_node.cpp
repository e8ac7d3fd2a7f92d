// Publishes a scene's static bodies as obstacles (latched), standing in for perception.
// Parameters: ~scene (required). Topic: obstacles (ssg_msgs/ObstacleArray).
#include <ros/ros.h>
#include <ssg_msgs/ObstacleArray.h>

#include "ssg_core/scene.h"
#include "ssg_planner/conversions.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "scene_obstacles");
  ros::NodeHandle nh, pnh("~");
  std::string file, robots_dir;
  if (!pnh.getParam("scene", file) || file.empty())
  {
    ROS_FATAL("scene_obstacles: required parameter ~scene (path of the scene file) is not set");
    return 1;
  }
  pnh.param<std::string>("robots_dir", robots_dir, "");
  ssg::Scene scene;
  try
  {
    scene = ssg::loadScene(file, robots_dir);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("scene_obstacles: %s", e.what());
    return 1;
  }
  ros::Publisher pub = nh.advertise<ssg_msgs::ObstacleArray>("obstacles", 1, true);
  ssg_msgs::ObstacleArray msg;
  msg.header.frame_id = scene.frame;
  msg.header.stamp = ros::Time::now();
  for (const auto& o : scene.obstacles())
    msg.obstacles.push_back(ssg::toMsg(o));
  pub.publish(msg);
  ROS_INFO("scene_obstacles: %zu obstacles of scene '%s' on %s", msg.obstacles.size(), scene.name.c_str(),
           pub.getTopic().c_str());
  ros::spin();
  return 0;
}
