#include "ssg_planner/transfer_planner_node.h"

#include <octomap/OcTree.h>
#include <ssg_msgs/ResultCode.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "ssg_planner/conversions.h"
#include "ssg_planner/markers.h"
#include "ssg_planner/node_util.h"

namespace ssg
{
namespace
{
/// @p s as "<s> s", to a tenth.
std::string seconds(double s)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

template <typename Feedback, typename Handle>
void publishStage(Handle& gh, const std::string& stage)
{
  Feedback fb;
  fb.stage = stage;
  gh.publishFeedback(fb);
}

/// Ends goal @p gh aborted, with @p code and @p message in its result @p r.
template <typename Result, typename Handle>
void abortGoal(Handle& gh, Result& r, int code, const std::string& message)
{
  r.result.val = code;
  r.message = message;
  gh.setAborted(r, message);
}

/// The planner options of a PlanTransfer or PlanTransfers goal; false and why when one
/// is bad.
template <typename Goal>
bool optionsFrom(const Goal& goal, ManipulationOptions& o, std::string& why)
{
  if (goal.planner == "rrtstar")
    o.motion.planner = PlanOptions::RRT_STAR;
  else if (!goal.planner.empty() && goal.planner != "rrtconnect")
  {
    why = "planner '" + goal.planner + "' is not rrtconnect or rrtstar";
    return false;
  }
  if (!std::isfinite(goal.time_limit) || goal.time_limit < 0.0)
  {
    why = "time_limit must be finite and not negative";
    return false;
  }
  o.motion.time_limit = goal.time_limit > 0.0 ? goal.time_limit : 5.0;
  o.motion.seed = goal.seed ? goal.seed : 1;
  o.overlap = goal.overlap;
  return true;
}
}  // namespace

TransferPlannerNode::TransferPlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh)
{
  world_.emplace(loadWorld(pnh_));
  frame_ = world_->scene().frame;
  for (std::size_t i = 0; i < world_->graph().nodes().size(); ++i)
    node_index_[world_->graph().nodes()[i].arm.id] = static_cast<int>(i);
  graph_version_ = world_->graph().version();
  pnh_.param("remote_arm_planners", remote_, false);
  pnh_.param("arm_planners_ns", arm_planners_ns_, std::string("/"));
  if (arm_planners_ns_.empty() || arm_planners_ns_.back() != '/')
    arm_planners_ns_ += "/";
  graph_sub_ = nh_.subscribe("graph", WORLD_QUEUE, &TransferPlannerNode::onGraph, this);
  plan_markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("plan_markers", 1, true);
  obstacle_sub_ = nh_.subscribe("obstacles", WORLD_QUEUE, &TransferPlannerNode::onObstacles, this);
  bool use_octomap = false;
  pnh_.param("use_octomap", use_octomap, false);
  if (use_octomap)
    octomap_sub_ = nh_.subscribe("octomap", WORLD_QUEUE, &TransferPlannerNode::onOctomap, this);
  pnh_.param("objects_from_perception", objects_from_perception_, false);
  pnh_.param("object_wait", object_wait_, 3.0);
  if (!(object_wait_ >= 0.0) || !std::isfinite(object_wait_))
    throw std::runtime_error("parameter ~object_wait must be finite and >= 0");
  if (objects_from_perception_)
    objects_sub_ = nh_.subscribe("detected_objects", WORLD_QUEUE, &TransferPlannerNode::onDetectedObjects, this);
  worker_ = std::thread([this] { work(); });
  server_ = std::make_unique<Server>(
      nh_, "plan_transfer", [this](GoalHandle gh) { onGoal<ssg_msgs::PlanTransferFeedback>(gh); },
      [this](GoalHandle gh) { onCancel<ssg_msgs::PlanTransferResult>(gh); }, false);
  tasks_server_ = std::make_unique<TasksServer>(
      nh_, "plan_transfers", [this](TasksHandle gh) { onGoal<ssg_msgs::PlanTransfersFeedback>(gh); },
      [this](TasksHandle gh) { onCancel<ssg_msgs::PlanTransfersResult>(gh); }, false);
  server_->start();
  tasks_server_->start();
  ROS_INFO("transfer_planner: scene '%s', %zu arms, actions %s and %s, motions planned %s",
           world_->scene().name.c_str(), world_->arms().size(), nh_.resolveName("plan_transfer").c_str(),
           nh_.resolveName("plan_transfers").c_str(),
           remote_ ? ("by the arm planners under " + arm_planners_ns_).c_str() : "here");
}

TransferPlannerNode::~TransferPlannerNode()
{
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  if (worker_.joinable())
    worker_.join();
}

template <typename Feedback, typename Handle>
void TransferPlannerNode::onGoal(Handle gh)
{
  gh.setAccepted("queued");
  publishStage<Feedback>(gh, "queued");
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queue_.push_back(gh);
  }
  queue_cv_.notify_one();
}

template <typename Result, typename Handle>
void TransferPlannerNode::onCancel(Handle gh)
{
  std::lock_guard<std::mutex> lock(queue_mutex_);
  const auto is = [&](const AnyGoal& g) { return std::holds_alternative<Handle>(g) && std::get<Handle>(g) == gh; };
  // The goal being planned stops at the planner's next check (its search, or its next
  // leg) and ends canceled, code CANCELED.
  if (active_ && is(*active_))
  {
    cancel_active_ = true;
    return;
  }
  for (auto it = queue_.begin(); it != queue_.end(); ++it)
    if (is(*it))
    {
      Result r;
      r.result.val = ssg_msgs::ResultCode::CANCELED;
      r.message = "canceled before planning";
      std::get<Handle>(*it).setCanceled(r, r.message);
      queue_.erase(it);
      return;
    }
}

// What graphs and obstacles bring is kept (each arm's latest base pose, the latest
// obstacles) for the worker, which applies it between plans: a callback never waits for
// a plan, so goals and cancels are answered while one runs.
void TransferPlannerNode::onGraph(const ssg_msgs::SharedSpaceGraph::ConstPtr& msg)
{
  // Each node's latest good pose is kept: a malformed node never undoes a good one.
  std::string warnings;
  const auto find = [this](const std::string& id) {
    const auto it = node_index_.find(id);
    return it == node_index_.end() ? -1 : it->second;
  };
  const auto moves = basePoses(*msg, find, warnings);
  if (!warnings.empty())
    ROS_WARN_THROTTLE(10.0, "transfer_planner: %s", warnings.c_str());
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    for (const auto& [i, pose] : moves)
      pending_bases_[i] = pose;
    pending_graph_version_ = msg->version;
  }
  queue_cv_.notify_one();
}

void TransferPlannerNode::onObstacles(const ssg_msgs::ObstacleArray::ConstPtr& msg)
{
  // Checked here, so that a malformed message never takes the place of a good one.
  std::vector<Obstacle> obstacles;
  std::string error;
  if (!obstaclesIn(frame_, *msg, obstacles, error))
  {
    ROS_WARN("transfer_planner: ignoring an obstacle message: %s", error.c_str());
    return;
  }
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    pending_obstacles_ = std::move(obstacles);
  }
  queue_cv_.notify_one();
}

void TransferPlannerNode::onOctomap(const ssg_msgs::OctomapBinary::ConstPtr& msg)
{
  if (!msg->header.frame_id.empty() && msg->header.frame_id != frame_)
  {
    ROS_WARN("transfer_planner: ignoring an octomap in frame '%s' (the graph frame is '%s')",
             msg->header.frame_id.c_str(), frame_.c_str());
    return;
  }
  if (!(msg->resolution > 0.0) || !std::isfinite(msg->resolution) || msg->data.empty())
  {
    ROS_WARN("transfer_planner: ignoring an octomap with resolution %g and %zu bytes", msg->resolution,
             msg->data.size());
    return;
  }
  auto tree = std::make_shared<octomap::OcTree>(msg->resolution);
  std::istringstream in(std::string(msg->data.begin(), msg->data.end()));
  if (!tree->readBinaryData(in))
  {
    ROS_WARN("transfer_planner: ignoring an octomap that does not read as OctoMap's binary format");
    return;
  }
  tree->updateInnerOccupancy();
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    pending_octree_ = std::move(tree);
  }
  queue_cv_.notify_one();
}

void TransferPlannerNode::onDetectedObjects(const ssg_msgs::DetectedObjects::ConstPtr& msg)
{
  if (msg->stale)
    return;  // (the objects stay where they were last found)
  if (!msg->header.frame_id.empty() && msg->header.frame_id != frame_)
  {
    ROS_WARN_THROTTLE(10.0, "transfer_planner: ignoring detected objects in frame '%s' (the graph frame is '%s')",
                      msg->header.frame_id.c_str(), frame_.c_str());
    return;
  }
  if (msg->models.size() != msg->objects.size())
  {
    ROS_WARN_THROTTLE(10.0, "transfer_planner: ignoring detected objects: %zu models for %zu objects",
                      msg->models.size(), msg->objects.size());
    return;
  }
  std::map<std::string, std::vector<Eigen::Isometry3d>> sightings;
  for (std::size_t k = 0; k < msg->objects.size(); ++k)
  {
    Eigen::Isometry3d pose;
    std::string why;
    if (msg->models[k].empty() || !world_->scene().object(msg->models[k]))
      continue;
    if (!fromMsg(msg->objects[k].pose, pose, why))
    {
      ROS_WARN_THROTTLE(10.0, "transfer_planner: ignoring detected object '%s': pose: %s",
                        msg->objects[k].id.c_str(), why.c_str());
      continue;
    }
    sightings[msg->models[k]].push_back(pose);
  }
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    pending_sightings_ = std::move(sightings);
  }
  queue_cv_.notify_one();
}

void TransferPlannerNode::applySightings()
{
  std::optional<std::map<std::string, std::vector<Eigen::Isometry3d>>> sightings;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    sightings.swap(pending_sightings_);
  }
  if (!sightings)
    return;
  bool moved = false;
  for (const auto& [name, poses] : *sightings)
  {
    const Eigen::Isometry3d& was = world_->objectPose(name);
    const auto nearest = std::min_element(poses.begin(), poses.end(), [&](const auto& a, const auto& b) {
      return (a.translation() - was.translation()).norm() < (b.translation() - was.translation()).norm();
    });
    if (!seen_.insert(name).second && nearest->isApprox(was, 1e-9))
      continue;
    world_->setObjectPose(name, *nearest);
    moved = true;
  }
  if (moved && planner_)
    planner_->restore();  // (the objects where they are now)
}

bool TransferPlannerNode::waitToSee(const std::string& object)
{
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(object_wait_);
  for (;;)
  {
    applySightings();
    if (seen_.count(object))
      return true;
    if (ros::WallTime::now() > deadline || cancel_active_ || !ros::ok())
      return false;
    ros::WallDuration(0.05).sleep();
  }
}

void TransferPlannerNode::applyPending(const std::map<int, Eigen::Isometry3d>& bases,
                                       std::optional<std::uint64_t> graph_version,
                                       std::optional<std::vector<Obstacle>> obstacles)
{
  bool changed =
      !world_->graph().setBasePoses(std::vector<std::pair<int, Eigen::Isometry3d>>(bases.begin(), bases.end())).empty();
  if (graph_version)
    graph_version_ = *graph_version;
  if (obstacles)
  {
    world_->graph().setObstacles(std::move(*obstacles));
    changed = true;
  }
  if (changed && planner_)
    planner_->update();  // (far cheaper than building it anew)
  if (planner_ && octree_ != applied_octree_)
  {
    planner_->collisionWorld().setOctree(octree_);
    applied_octree_ = octree_;
  }
}

void TransferPlannerNode::work()
{
  for (;;)
  {
    std::optional<AnyGoal> gh;
    std::map<int, Eigen::Isometry3d> bases;
    std::optional<std::uint64_t> graph_version;
    std::optional<std::vector<Obstacle>> obstacles;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait(lock, [this] {
        return stopping_ || !queue_.empty() || pending_graph_version_ || pending_obstacles_ || pending_octree_ ||
               pending_sightings_;
      });
      if (stopping_)
        return;
      bases.swap(pending_bases_);
      graph_version.swap(pending_graph_version_);
      obstacles.swap(pending_obstacles_);
      if (pending_octree_)
        octree_ = std::move(pending_octree_);
      pending_octree_.reset();
      if (!queue_.empty())
      {
        gh = queue_.front();
        queue_.pop_front();
        active_ = gh;
        cancel_active_ = false;
      }
    }
    try
    {
      applyPending(bases, graph_version, std::move(obstacles));
      applySightings();
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("transfer_planner: a graph or obstacle message could not be applied: %s", e.what());
    }
    if (!gh)
      continue;
    try
    {
      if (auto* one = std::get_if<GoalHandle>(&*gh))
        plan(*one);
      else
        planSeveral(std::get<TasksHandle>(*gh));
    }
    catch (const std::exception& e)
    {
      const std::string why = std::string("unexpected failure: ") + e.what();
      if (auto* one = std::get_if<GoalHandle>(&*gh))
      {
        ssg_msgs::PlanTransferResult r;
        abortGoal(*one, r, ssg_msgs::ResultCode::FAILURE, why);
      }
      else
      {
        ssg_msgs::PlanTransfersResult r;
        abortGoal(std::get<TasksHandle>(*gh), r, ssg_msgs::ResultCode::FAILURE, why);
      }
    }
    std::lock_guard<std::mutex> lock(queue_mutex_);
    active_.reset();
  }
}

ManipulationPlanner& TransferPlannerNode::planner()
{
  if (!planner_)
  {
    planner_ = std::make_unique<ManipulationPlanner>(*world_);
    if (octree_)
      planner_->collisionWorld().setOctree(octree_);
    applied_octree_ = octree_;
    if (remote_)
      planner_->setMotionPlanner([this](std::size_t arm, const std::vector<double>& start,
                                        const std::vector<double>& to, const PlanOptions& options) {
        return planRemotely(arm, start, to, options);
      });
  }
  return *planner_;
}

void TransferPlannerNode::plan(GoalHandle gh)
{
  const auto goal = gh.getGoal();
  publishStage<ssg_msgs::PlanTransferFeedback>(gh, "planning");
  ssg_msgs::PlanTransferResult r;
  auto reject = [&](int code, const std::string& message) { abortGoal(gh, r, code, message); };
  Eigen::Isometry3d target;
  std::string why;
  if (!fromMsg(goal->goal, target, why))
    return reject(ssg_msgs::ResultCode::INVALID_INPUT, "goal: " + why);
  ManipulationOptions o;
  if (!optionsFrom(*goal, o, why))
    return reject(ssg_msgs::ResultCode::INVALID_INPUT, why);
  if (!startFromMsg(*world_, goal->start, goal->holder, goal->grasp, o.start, why))
    return reject(ssg_msgs::ResultCode::INVALID_INPUT, why);
  if (objects_from_perception_ && goal->holder.empty() && world_->scene().object(goal->object) &&
      !waitToSee(goal->object))
    return reject(ssg_msgs::ResultCode::OBJECT_NOT_SEEN,
                  "perception has not found '" + goal->object + "' within " + seconds(object_wait_) +
                      " (the planner takes the objects from detected_objects)");
  o.motion.canceled = [this] { return cancel_active_.load(); };
  o.progress = [&gh](const std::string& stage) { publishStage<ssg_msgs::PlanTransferFeedback>(gh, stage); };
  TaskPlan tp = planner().plan(goal->object, target, o);
  r.graph_version = graph_version_;
  r.result.val = resultCode(tp.code);
  r.message = tp.message;
  if (tp.ok())
  {
    r.plan = toMsg(*world_, tp);
    plan_markers_pub_.publish(planMarkers(*planner_, tp, frame_, ros::Time::now()));
    gh.setSucceeded(r, r.message);
  }
  else if (tp.code == TaskCode::CANCELED)
    gh.setCanceled(r, r.message);
  else
    gh.setAborted(r, r.message);
}

void TransferPlannerNode::planSeveral(TasksHandle gh)
{
  const auto goal = gh.getGoal();
  publishStage<ssg_msgs::PlanTransfersFeedback>(gh, "planning");
  ssg_msgs::PlanTransfersResult r;
  auto reject = [&](int code, const std::string& message) { abortGoal(gh, r, code, message); };
  if (goal->tasks.empty())
    return reject(ssg_msgs::ResultCode::INVALID_INPUT, "tasks: no task to plan");
  std::vector<TaskSpec> tasks(goal->tasks.size());
  std::string why;
  for (std::size_t i = 0; i < tasks.size(); ++i)
  {
    const auto& t = goal->tasks[i];
    tasks[i].name = t.name.empty() ? std::to_string(i) : t.name;
    tasks[i].object = t.object;
    if (!fromMsg(t.goal, tasks[i].goal, why))
      return reject(ssg_msgs::ResultCode::INVALID_INPUT, "tasks[" + std::to_string(i) + "].goal: " + why);
    if (objects_from_perception_ && world_->scene().object(t.object) && !waitToSee(t.object))
      return reject(ssg_msgs::ResultCode::OBJECT_NOT_SEEN, "tasks[" + std::to_string(i) + "]: perception has not found '" +
                                                               t.object + "' within " + seconds(object_wait_));
  }
  ManipulationOptions o;
  if (!optionsFrom(*goal, o, why))
    return reject(ssg_msgs::ResultCode::INVALID_INPUT, why);
  o.motion.canceled = [this] { return cancel_active_.load(); };
  o.progress = [&gh](const std::string& stage) { publishStage<ssg_msgs::PlanTransfersFeedback>(gh, stage); };
  const std::vector<TaskPlan> plans = ssg::planTasks(*world_, planner(), tasks, o);
  const Schedule schedule = scheduleTasks(planner(), plans);
  r.graph_version = graph_version_;
  r.result.val = ssg_msgs::ResultCode::SUCCESS;
  std::size_t together = 0;
  bool canceled = false;
  for (std::size_t i = 0; i < plans.size(); ++i)
  {
    const TaskPlan& tp = plans[i];
    ssg_msgs::ResultCode code;
    code.val = resultCode(tp.code);
    r.results.push_back(code);
    r.messages.push_back(tp.message);
    ssg_msgs::ManipulationPlan none;
    none.object = tp.object;
    r.plans.push_back(tp.ok() ? toMsg(*world_, tp) : none);
    r.start_times.push_back(schedule.offsets[i]);
    r.concurrent.push_back(schedule.concurrent[i]);
    together += schedule.concurrent[i];
    if (tp.ok())
      continue;
    if (r.result.val == ssg_msgs::ResultCode::SUCCESS)
      r.result.val = code.val;
    r.message += (r.message.empty() ? "" : "; ") + ("task " + tp.task + ": " + taskCodeName(tp.code) + ": " + tp.message);
    canceled |= tp.code == TaskCode::CANCELED;
  }
  if (r.result.val == ssg_msgs::ResultCode::SUCCESS)
  {
    r.message = std::to_string(plans.size()) + " tasks planned, " + std::to_string(together) +
                " of them at the same time as an earlier one";
    gh.setSucceeded(r, r.message);
  }
  else if (canceled)
    gh.setCanceled(r, r.message);
  else
    gh.setAborted(r, r.message);
}

PlanResult TransferPlannerNode::planRemotely(std::size_t arm, const std::vector<double>& start,
                                             const std::vector<double>& goal, const PlanOptions& options)
{
  const auto t0 = ros::WallTime::now();
  const std::string service = arm_planners_ns_ + world_->arms().at(arm).id + "/plan_arm_motion";
  ssg_msgs::PlanArmMotion srv;
  srv.request = toPlanArmMotion(*world_, *planner_, start, goal, options);
  PlanResult r;
  // A persistent connection, made again (waiting up to 5 s) when there is none or it broke.
  auto& client = arm_clients_[arm];
  bool called = client.isValid() && client.call(srv);
  if (!called)
  {
    client = nh_.serviceClient<ssg_msgs::PlanArmMotion>(service, true);
    called = client.waitForExistence(ros::Duration(5.0)) && client.call(srv);
  }
  if (!called)
  {
    r.code = PlanCode::TIMED_OUT;
    r.message = "the arm planner " + service + " did not answer";
  }
  else
    r = fromPlanArmMotion(srv.response);
  r.planning_time = (ros::WallTime::now() - t0).toSec();
  return r;
}
}  // namespace ssg
