#include "ssg_planner/arm_planner_node.h"

#include <ssg_msgs/ResultCode.h>

#include <cmath>
#include <stdexcept>

#include "ssg_planner/conversions.h"
#include "ssg_planner/node_util.h"

namespace ssg
{
ArmPlannerNode::ArmPlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh)
{
  readParameters();
  world_.emplace(loadWorld(pnh_));
  bool found = false;
  for (std::size_t i = 0; i < world_->arms().size() && !found; ++i)
    if (world_->arms()[i].id == arm_id_)
    {
      arm_ = i;
      found = true;
    }
  if (!found)
    throw std::runtime_error("parameter ~arm: the scene has no arm '" + arm_id_ + "'");
  graph_sub_ = nh_.subscribe("/graph", WORLD_QUEUE, &ArmPlannerNode::onGraph, this);
  obstacle_sub_ = nh_.subscribe("/obstacles", WORLD_QUEUE, &ArmPlannerNode::onObstacles, this);
  joint_sub_ = nh_.subscribe("/joint_states", 10, &ArmPlannerNode::onJointStates, this);
  service_ = nh_.advertiseService("plan_arm_motion", &ArmPlannerNode::onPlan, this);
  ROS_INFO("arm_planner: arm %s of scene '%s' on %s", arm_id_.c_str(), world_->scene().name.c_str(),
           service_.getService().c_str());
}

void ArmPlannerNode::readParameters()
{
  if (!pnh_.getParam("arm", arm_id_) || arm_id_.empty())
    throw std::runtime_error("required parameter ~arm (<robot>/<arm>) is not set");
}

void ArmPlannerNode::onGraph(const ssg_msgs::SharedSpaceGraph::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  std::string warnings;
  if (applyGraph(*world_, *msg, warnings) && planner_)
    planner_->update();
  if (!warnings.empty())
    ROS_WARN_THROTTLE(10.0, "arm_planner: %s", warnings.c_str());
}

void ArmPlannerNode::onObstacles(const ssg_msgs::ObstacleArray::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  if (!applyObstacles(*world_, *msg, error))
  {
    ROS_WARN("arm_planner: ignoring an obstacle message: %s", error.c_str());
    return;
  }
  if (planner_)
    planner_->update();
}

void ArmPlannerNode::onJointStates(const sensor_msgs::JointState::ConstPtr& msg)
{
  if (msg->name.size() != msg->position.size())
  {
    ROS_WARN_THROTTLE(10.0, "arm_planner: joint_states with %zu names and %zu positions ignored", msg->name.size(),
                      msg->position.size());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < msg->name.size(); ++i)
    if (std::isfinite(msg->position[i]))
      joints_[msg->name[i]] = msg->position[i];
}

bool ArmPlannerNode::onPlan(ssg_msgs::PlanArmMotion::Request& req, ssg_msgs::PlanArmMotion::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  auto fail = [&](int code, const std::string& message) {
    res.result.val = code;
    res.message = message;
    return true;
  };
  if (req.others.name.size() != req.others.position.size())
    return fail(ssg_msgs::ResultCode::INVALID_INPUT, "others: names and positions differ in number");
  PlanOptions o;
  if (req.planner == "rrtstar")
    o.planner = PlanOptions::RRT_STAR;
  else if (!req.planner.empty() && req.planner != "rrtconnect")
    return fail(ssg_msgs::ResultCode::INVALID_INPUT, "planner '" + req.planner + "' is not rrtconnect or rrtstar");
  if (!std::isfinite(req.time_limit) || req.time_limit < 0.0)
    return fail(ssg_msgs::ResultCode::INVALID_INPUT, "time_limit must be finite and not negative");
  o.time_limit = req.time_limit > 0.0 ? req.time_limit : 1.0;
  o.seed = req.seed ? req.seed : 1;

  if (!planner_)
    planner_ = std::make_unique<ManipulationPlanner>(*world_);
  CollisionWorld& cw = planner_->collisionWorld();
  // Every arm where the request, else joint_states, else home puts it.
  std::map<std::string, double> at = joints_;
  for (std::size_t i = 0; i < req.others.name.size(); ++i)
    at[req.others.name[i]] = req.others.position[i];
  for (std::size_t a = 0; a < world_->arms().size(); ++a)
  {
    std::vector<double> q = planner_->home(a);
    const std::string robot = world_->scene().robots[world_->arms()[a].robot].name;
    const auto& names = world_->arms()[a].chain->jointNames();
    for (std::size_t j = 0; j < names.size(); ++j)
      if (auto it = at.find(robot + "/" + names[j]); it != at.end())
        q[j] = it->second;
    cw.setConfiguration(planner_->collisionArm(a), q);
  }
  std::string error;
  if (!applyPlanningScene(*world_, *planner_, req, error))
    return fail(ssg_msgs::ResultCode::INVALID_INPUT, error);
  const int arm = planner_->collisionArm(arm_);
  const std::vector<double> start = req.start.empty() ? cw.configuration(arm) : req.start;
  const PlanResult r = ArmPlanner(cw, arm).plan(start, req.goal, o);
  planner_->restore();
  res.result.val = resultCode(r.code);
  res.message = r.message;
  res.trajectory = toMsg(r.trajectory, world_->scene().robots[world_->arms()[arm_].robot].name + "/");
  return true;
}
}  // namespace ssg
