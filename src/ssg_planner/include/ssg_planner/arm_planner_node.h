#pragma once
/// @file arm_planner_node.h
/// One arm's motion planner as a node, in the arm's namespace, so that a launch file can
/// place planners on other machines.
///
/// Parameters (private): scene (required), arm (required: "<robot>/<arm>"), robots_dir.
/// Service: plan_arm_motion (ssg_msgs/PlanArmMotion).
/// Subscribes: graph (base poses), obstacles, joint_states (where the arms are).
/// Joint names, in joint_states, the request's `others` and the trajectory, are
/// "<robot>/<joint>" (the URDF's joint names repeat across robots of one model).

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <ssg_msgs/ObstacleArray.h>
#include <ssg_msgs/PlanArmMotion.h>
#include <ssg_msgs/SharedSpaceGraph.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "ssg_core/manipulation.h"

namespace ssg
{
class ArmPlannerNode
{
public:
  /// @throws std::runtime_error on a missing parameter, a bad scene or an unknown arm.
  ArmPlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  void readParameters();
  bool onPlan(ssg_msgs::PlanArmMotion::Request& req, ssg_msgs::PlanArmMotion::Response& res);
  void onGraph(const ssg_msgs::SharedSpaceGraph::ConstPtr& msg);
  void onObstacles(const ssg_msgs::ObstacleArray::ConstPtr& msg);
  void onJointStates(const sensor_msgs::JointState::ConstPtr& msg);

  ros::NodeHandle nh_, pnh_;
  std::string arm_id_;
  std::optional<World> world_;
  std::unique_ptr<ManipulationPlanner> planner_;  // its collision world; updated as the world changes
  std::size_t arm_ = 0;                           // index into World::arms()
  std::map<std::string, double> joints_;          // last known joint positions [rad]
  std::mutex mutex_;
  ros::Subscriber graph_sub_, obstacle_sub_, joint_sub_;
  ros::ServiceServer service_;
};
}  // namespace ssg
