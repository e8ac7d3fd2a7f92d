#include "ssg_planner/dssg_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <ssg_msgs/ResultCode.h>
#include <ssg_msgs/SharedSpaceGraph.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <stdexcept>

#include "ssg_planner/conversions.h"
#include "ssg_planner/node_util.h"

namespace ssg
{
namespace
{
bool finite(const geometry_msgs::Point& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace

DssgNode::DssgNode(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_)
{
  readParameters();
  world_.emplace(loadWorld(pnh_));
  if (world_frame_.empty())
    world_frame_ = world_->scene().frame;

  graph_pub_ = nh_.advertise<ssg_msgs::SharedSpaceGraph>("graph", 1, true);
  marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("graph_markers", 1, true);
  obstacle_sub_ = nh_.subscribe("obstacles", WORLD_QUEUE, &DssgNode::onObstacles, this);
  sequence_srv_ = nh_.advertiseService("get_arm_sequence", &DssgNode::onGetArmSequence, this);

  GraphChanges initial;
  for (const auto& e : world_->graph().edges())
    initial.added.emplace_back(e.a, e.b);
  publish(initial, {}, true);
  timer_ = nh_.createTimer(ros::Duration(1.0 / update_rate_), &DssgNode::onTimer, this);
  ROS_INFO("dssg_node: scene '%s', %zu arms, %zu edges, version %lu", world_->scene().name.c_str(),
           world_->graph().nodes().size(), world_->graph().edgeCount(),
           static_cast<unsigned long>(world_->graph().version()));
}

void DssgNode::readParameters()
{
  pnh_.param<std::string>("world_frame", world_frame_, "");
  pnh_.param("update_rate", update_rate_, 10.0);
  if (!(update_rate_ > 0.0))
    throw std::runtime_error("parameter ~update_rate must be positive");
  pnh_.param("graph/position_tolerance", position_tolerance_, 1e-3);
  pnh_.param("graph/angle_tolerance", angle_tolerance_, 1e-3);
}

void DssgNode::onTimer(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const Scene& scene = world_->scene();
  auto& graph = world_->graph();
  std::vector<std::pair<int, Eigen::Isometry3d>> moves;
  for (std::size_t r = 0; r < scene.robots.size(); ++r)
  {
    const RobotSpec& robot = scene.robots[r];
    if (!robot.mobile)
      continue;
    geometry_msgs::TransformStamped t;
    try
    {
      t = tf_buffer_.lookupTransform(world_frame_, robot.base_frame, ros::Time(0));
    }
    catch (const tf2::TransformException& e)
    {
      ROS_WARN_THROTTLE(10.0, "dssg_node: no tf from %s to %s yet (%s); keeping its last pose",
                        world_frame_.c_str(), robot.base_frame.c_str(), e.what());
      continue;
    }
    const Eigen::Isometry3d base = fromMsg(t.transform);
    if (!base.matrix().allFinite())
    {
      ROS_WARN_THROTTLE(10.0, "dssg_node: tf of %s is not finite; ignored", robot.base_frame.c_str());
      continue;
    }
    for (std::size_t a : world_->armsOf(r))
      moves.emplace_back(graph.find(world_->arms()[a].id), world_->armPose(a, base));
  }
  if (moves.empty())
    return;
  // The edges as they were, for the message's edges_removed.
  std::vector<GraphEdge> old_edges;
  for (const auto& m : moves)
    for (int j : graph.neighbors(m.first))
      old_edges.push_back(*graph.edge(m.first, j));
  const GraphChanges changes = graph.setBasePoses(moves);
  std::vector<GraphEdge> removed;
  for (const auto& [x, y] : changes.removed)
    for (const auto& e : old_edges)
      if (e.a == x && e.b == y)
      {
        removed.push_back(e);
        break;
      }
  publish(changes, removed);
}

void DssgNode::onObstacles(const ssg_msgs::ObstacleArray::ConstPtr& msg)
{
  std::vector<Obstacle> obstacles;
  std::string error;
  if (!fromMsg(*msg, obstacles, error))
  {
    ROS_WARN("dssg_node: ignoring an obstacle message: %s", error.c_str());
    return;
  }
  const std::string frame = msg->header.frame_id.empty() ? world_frame_ : msg->header.frame_id;
  if (frame != world_frame_)
  {
    try
    {
      const auto t = tf_buffer_.lookupTransform(world_frame_, frame, msg->header.stamp, ros::Duration(0.1));
      const Eigen::Isometry3d w = fromMsg(t.transform);
      for (auto& o : obstacles)
        o.pose = w * o.pose;
    }
    catch (const tf2::TransformException& e)
    {
      ROS_WARN("dssg_node: ignoring obstacles in frame '%s': %s", frame.c_str(), e.what());
      return;
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  publish(world_->graph().setObstacles(std::move(obstacles)), {});
}

bool DssgNode::onGetArmSequence(ssg_msgs::GetArmSequence::Request& req, ssg_msgs::GetArmSequence::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& graph = world_->graph();
  res.graph_version = graph.version();
  if (!finite(req.o_init) || !finite(req.o_goal))
  {
    res.result.val = ssg_msgs::ResultCode::INVALID_INPUT;
    res.message = std::string(finite(req.o_init) ? "o_goal" : "o_init") + " has a non-finite coordinate";
    return true;
  }
  const Eigen::Vector3d a = fromMsg(req.o_init), b = fromMsg(req.o_goal);
  const ArmSequence seq = shortestSequence(graph, a, b, world_->searchMethod());
  switch (seq.status)
  {
    case ArmSequence::OK:
    {
      res.result.val = ssg_msgs::ResultCode::SUCCESS;
      res.sequence = toMsg(graph, seq);
      const auto mps = meetPoints(graph, seq);
      for (const auto& mp : mps)
        res.meet_points.push_back(toMsg(graph, mp));
      res.message = std::to_string(seq.arms.size()) + " arms, " + std::to_string(seq.hops()) + " handoffs";
      last_query_ = DrawnSequence{seq, mps, a, b};
      publishMarkers();
      break;
    }
    case ArmSequence::NO_INIT_ARM:
      res.result.val = ssg_msgs::ResultCode::NO_INIT_ARM;
      res.message = "no arm reaches o_init";
      break;
    case ArmSequence::NO_GOAL_ARM:
      res.result.val = ssg_msgs::ResultCode::NO_GOAL_ARM;
      res.message = "no arm reaches o_goal";
      break;
    case ArmSequence::DISCONNECTED:
      res.result.val = ssg_msgs::ResultCode::DISCONNECTED;
      res.message = "no chain of shared workspaces joins an arm reaching o_init to one reaching o_goal";
      break;
  }
  return true;
}

std::vector<DrawnSequence> DssgNode::taskSequences() const
{
  std::vector<DrawnSequence> out;
  const auto& graph = world_->graph();
  for (const auto& t : world_->scene().tasks)
  {
    DrawnSequence d;
    d.o_init = world_->scene().object(t.object)->pose.translation();
    d.o_goal = t.goal.translation();
    d.sequence = shortestSequence(graph, d.o_init, d.o_goal, world_->searchMethod());
    d.meet_points = meetPoints(graph, d.sequence);
    out.push_back(d);
  }
  if (last_query_)
    out.push_back(*last_query_);
  return out;
}

void DssgNode::publish(const GraphChanges& changes, const std::vector<GraphEdge>& removed, bool force)
{
  if (changes.empty() && !force)
    return;
  const ros::Time now = ros::Time::now();
  graph_pub_.publish(toMsg(world_->graph(), changes, removed, world_frame_, now));
  publishMarkers();
}

void DssgNode::publishMarkers()
{
  marker_pub_.publish(graphMarkers(world_->graph(), taskSequences(), world_frame_, ros::Time::now()));
}
}  // namespace ssg
