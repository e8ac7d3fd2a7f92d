#include "ssg_sim/sim_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <ssg_msgs/BodyStates.h>
#include <ssg_msgs/Contacts.h>
#include <ssg_msgs/ObstacleArray.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include "ssg_planner/conversions.h"
#include "ssg_planner/markers.h"
#include "ssg_planner/node_util.h"

namespace ssg_sim
{
namespace
{
SimOptions simOptions(const ros::NodeHandle& pnh)
{
  SimOptions o;
  pnh.param("step", o.step, o.step);
  pnh.param("gravity", o.gravity, o.gravity);
  if (!(o.step > 0.0 && o.step <= 0.01))
    throw std::runtime_error("parameter ~step must be in (0, 0.01] s, got " + std::to_string(o.step));
  if (!std::isfinite(o.gravity))
    throw std::runtime_error("parameter ~gravity must be finite");
  pnh.param("base_speed", o.base_speed, o.base_speed);
  pnh.param("base_turn_rate", o.base_turn_rate, o.base_turn_rate);
  if (!(o.base_speed > 0.0 && std::isfinite(o.base_speed)) || !(o.base_turn_rate > 0.0 && std::isfinite(o.base_turn_rate)))
    throw std::runtime_error("parameters ~base_speed and ~base_turn_rate must be finite and > 0");
  return o;
}

ExecOptions execOptions(const ssg_msgs::FollowJointTrajectoryGoal& g)
{
  ExecOptions o;
  if (g.path_tolerance > 0.0 && std::isfinite(g.path_tolerance))
    o.path_tolerance = g.path_tolerance;
  if (g.goal_tolerance > 0.0 && std::isfinite(g.goal_tolerance))
    o.goal_tolerance = g.goal_tolerance;
  if (g.goal_time_tolerance > 0.0 && std::isfinite(g.goal_time_tolerance))
    o.goal_time = g.goal_time_tolerance;
  return o;
}

/// How long a gripper may take to close on something [s].
constexpr double GRIP_TIMEOUT = 2.0;
}  // namespace

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh), pnh_(pnh), world_(ssg::loadWorld(pnh))
{
  sim_ = std::make_unique<SimWorld>(world_, simOptions(pnh));
  pnh.param("real_time_factor", real_time_factor_, 1.0);
  double rate = 50.0;
  pnh.param("publish_rate", rate, rate);
  if (!(real_time_factor_ >= 0.0) || !std::isfinite(real_time_factor_))
    throw std::runtime_error("parameter ~real_time_factor must be >= 0 (0: as fast as it can)");
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw std::runtime_error("parameter ~publish_rate must be > 0");
  publish_period_ = 1.0 / rate;
  bool disturbances = true;
  pnh.param("disturbances", disturbances, true);
  if (disturbances)
  {
    const auto& ds = world_.scene().disturbances;
    for (std::size_t i = 0; i < ds.size(); ++i)
      pending_disturbances_.push_back(i);
    std::stable_sort(pending_disturbances_.begin(), pending_disturbances_.end(),
                     [&](std::size_t a, std::size_t b) { return ds[a].t < ds[b].t; });
  }

  clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  truth_pub_ = pnh_.advertise<ssg_msgs::BodyStates>("ground_truth", 10);
  contacts_pub_ = pnh_.advertise<ssg_msgs::Contacts>("arm_contacts", 10);
  world_markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("world_markers", 1);
  bool cameras = true;
  pnh_.param("cameras", cameras, true);
  if (cameras)
    for (std::size_t k = 0; k < world_.scene().cameras.size(); ++k)
    {
      const ssg::CameraSpec& spec = world_.scene().cameras[k];
      Camera cam;
      cam.camera = std::make_unique<DepthCamera>(*sim_, spec, 1 + k);  // (a bad spec fails here, naming it)
      if (!(spec.rate > 0.0))
        throw std::runtime_error("camera '" + spec.name + "': rate must be > 0");
      cam.pub = nh_.advertise<sensor_msgs::PointCloud2>(spec.name + "/depth/points", 2);
      cameras_.push_back(std::move(cam));
    }
  for (const auto& b : world_.scene().bodies)
    bodies_[b.name] = b;
  pnh_.param("contact_depth", contact_depth_, contact_depth_);
  if (!(contact_depth_ >= 0.0 && std::isfinite(contact_depth_)))
    throw std::runtime_error("parameter ~contact_depth must be finite and >= 0");
  disturb_srv_ = pnh_.advertiseService("disturb", &SimNode::onDisturb, this);

  arms_.resize(world_.arms().size());
  for (std::size_t a = 0; a < arms_.size(); ++a)
  {
    const std::string& id = world_.arms()[a].id;
    Arm& arm = arms_[a];
    arm.trajectory = std::make_unique<TrajectoryServer>(nh_, id + "/follow_joint_trajectory", false);
    arm.trajectory->registerGoalCallback([this, a] { post(a, TRAJECTORY_GOAL); });
    arm.trajectory->registerPreemptCallback([this, a] { post(a, TRAJECTORY_CANCEL); });
    arm.trajectory->start();
    arm.gripper = std::make_unique<GripperServer>(nh_, id + "/gripper", false);
    arm.gripper->registerGoalCallback([this, a] { post(a, GRIPPER_GOAL); });
    arm.gripper->registerPreemptCallback([this, a] { post(a, GRIPPER_CANCEL); });
    arm.gripper->start();
  }
  ROS_INFO("ssg_sim: scene '%s': %zu robots, %zu joints, %zu arms, %zu objects; step %.4f s, real-time factor %.2f",
           world_.scene().name.c_str(), world_.scene().robots.size(), sim_->jointNames().size(), arms_.size(),
           world_.scene().objects.size(), sim_->options().step, real_time_factor_);
}

void SimNode::post(std::size_t arm, Event e)
{
  std::lock_guard<std::mutex> lock(events_mutex_);
  events_.emplace_back(arm, e);
}

void SimNode::handleEvents()
{
  std::vector<std::pair<std::size_t, Event>> events;
  {
    std::lock_guard<std::mutex> lock(events_mutex_);
    events.swap(events_);
  }
  for (const auto& [arm, e] : events)
    switch (e)
    {
      case TRAJECTORY_GOAL:
        onTrajectoryGoal(arm);
        break;
      case TRAJECTORY_CANCEL:
        onTrajectoryCancel(arm);
        break;
      case GRIPPER_GOAL:
        onGripperGoal(arm);
        break;
      case GRIPPER_CANCEL:
        onGripperCancel(arm);
        break;
    }
}

void SimNode::run()
{
  const double dt = sim_->options().step;
  const ros::WallTime wall0 = ros::WallTime::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    publish();
  }
  while (ros::ok())
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      handleEvents();
      // steps up to the next publication
      while (sim_->time() - last_publish_ < publish_period_ - 0.5 * dt)
      {
        sim_->step();
        afterStep();
      }
      publish();
    }
    if (real_time_factor_ > 0.0)
    {
      const ros::WallTime due = wall0 + ros::WallDuration(sim_->time() / real_time_factor_);
      const ros::WallTime now = ros::WallTime::now();
      if (due > now)
        (due - now).sleep();
    }
    else
      std::this_thread::yield();
  }
}

void SimNode::afterStep()
{
  for (std::size_t a = 0; a < arms_.size(); ++a)
  {
    if (arms_[a].follower && arms_[a].follower->update())
      finishTrajectory(a);
    if (arms_[a].gripper->isActive())
      gripperStep(a);
  }
  for (const auto& c : sim_->armContacts(contact_depth_))
  {
    double& deepest = contacts_[{c.a, c.b}];
    deepest = std::max(deepest, c.depth);
  }
  const auto& ds = world_.scene().disturbances;
  while (!pending_disturbances_.empty() && ds[pending_disturbances_.front()].t <= sim_->time())
  {
    const auto& d = ds[pending_disturbances_.front()];
    pending_disturbances_.erase(pending_disturbances_.begin());
    try
    {
      applyDisturbance(d);
      ROS_INFO("ssg_sim: t = %.3f s: %s %s", sim_->time(), ssg::DisturbanceSpec::actionName(d.action),
               d.body ? d.body->name.c_str() : d.target.c_str());
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("ssg_sim: scripted disturbance at t = %.3f s: %s", d.t, e.what());
    }
  }
}

sensor_msgs::PointCloud2 SimNode::cloudMsg(const DepthCloud& c, const std::string& frame, const ros::Time& stamp)
{
  sensor_msgs::PointCloud2 m;
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.height = static_cast<std::uint32_t>(c.height);
  m.width = static_cast<std::uint32_t>(c.width);
  for (const char* name : {"x", "y", "z"})
  {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = static_cast<std::uint32_t>(4 * m.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.is_bigendian = false;
  m.point_step = 12;
  m.row_step = m.point_step * m.width;
  m.is_dense = false;  // NaN where nothing is in range
  m.data.resize(c.xyz.size() * sizeof(float));
  std::memcpy(m.data.data(), c.xyz.data(), m.data.size());
  return m;
}

void SimNode::applyDisturbance(const ssg::DisturbanceSpec& d)
{
  sim_->apply(d);
  if (d.action == ssg::DisturbanceSpec::ADD_OBSTACLE)
    bodies_[d.body->name] = *d.body;
  else if (d.action == ssg::DisturbanceSpec::REMOVE_OBSTACLE)
    bodies_.erase(d.target);
}

void SimNode::publishWorldMarkers(const ros::Time& stamp)
{
  std::vector<ssg::Obstacle> statics, objects;
  for (const auto& [name, b] : bodies_)
    statics.push_back(ssg::Obstacle{name, b.shape, b.pose});
  for (const auto& [name, pose] : sim_->objectPoses())
    objects.push_back(ssg::Obstacle{name, world_.scene().object(name)->shape, pose});
  std_msgs::ColorRGBA grey, brown;
  grey.r = grey.g = grey.b = 0.55f, grey.a = 0.7f;
  brown.r = 0.65f, brown.g = 0.4f, brown.b = 0.2f, brown.a = 1.0f;
  visualization_msgs::MarkerArray m;
  m.markers.push_back(ssg::deleteAll(world_.scene().frame, stamp));  // the bodies removed go
  for (const auto& part : {ssg::bodyMarkers(statics, "bodies", grey, world_.scene().frame, stamp),
                           ssg::bodyMarkers(objects, "objects", brown, world_.scene().frame, stamp)})
    m.markers.insert(m.markers.end(), part.markers.begin(), part.markers.end());
  world_markers_pub_.publish(m);
}

void SimNode::publish()
{
  const ros::Time stamp(sim_->time());
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_pub_.publish(clock);

  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  js.name = sim_->jointNames();
  js.position = sim_->jointPositions();
  js.velocity = sim_->jointVelocities();
  joint_pub_.publish(js);

  std::vector<geometry_msgs::TransformStamped> tfs;
  for (const auto& [name, pose] : sim_->linkPoses())
  {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = world_.scene().frame;
    t.child_frame_id = name;
    t.transform = ssg::toTransform(pose);
    tfs.push_back(t);
  }
  for (const auto& cam : cameras_)
  {
    geometry_msgs::TransformStamped t;
    t.header.stamp = stamp;
    t.header.frame_id = world_.scene().frame;
    t.child_frame_id = cam.camera->frame();
    t.transform = ssg::toTransform(cam.camera->pose());
    tfs.push_back(t);
  }
  tf_.sendTransform(tfs);

  ssg_msgs::BodyStates truth;
  truth.header.stamp = stamp;
  truth.header.frame_id = world_.scene().frame;
  for (const auto& [name, pose] : sim_->objectPoses())
  {
    truth.names.push_back(name);
    truth.poses.push_back(ssg::toMsg(pose));
    std::string holder;
    for (std::size_t a = 0; a < arms_.size(); ++a)
      if (sim_->gripper(a).held == name)
        holder = world_.arms()[a].id;
    truth.held_by.push_back(holder);
  }
  truth_pub_.publish(truth);
  if (!contacts_.empty())
  {
    ssg_msgs::Contacts cm;
    cm.header = truth.header;
    for (const auto& [pair, depth] : contacts_)
    {
      cm.a.push_back(pair.first);
      cm.b.push_back(pair.second);
      cm.depth.push_back(depth);
    }
    contacts_pub_.publish(cm);
    contacts_.clear();
  }
  for (auto& cam : cameras_)
    if (sim_->time() >= cam.next - 1e-9)
    {
      cam.next += 1.0 / cam.camera->spec().rate;
      if (cam.pub.getNumSubscribers() > 0)
        cam.pub.publish(cloudMsg(cam.camera->capture(), cam.camera->frame(), stamp));
    }
  if (sim_->time() - last_markers_ >= 0.1 - 1e-9)  // 10 Hz of simulated time
  {
    publishWorldMarkers(stamp);
    last_markers_ = sim_->time();
  }
  last_publish_ = sim_->time();
}

void SimNode::onTrajectoryGoal(std::size_t a)
{
  Arm& arm = arms_[a];
  if (!arm.trajectory->isNewGoalAvailable())
    return;
  if (arm.trajectory->isActive() && arm.follower)
  {
    // the running goal ends here, with its own result
    arm.follower->cancel("replaced by a new trajectory");
    finishTrajectory(a);
  }
  const auto goal = arm.trajectory->acceptNewGoal();
  if (!goal)
    return;
  const Trajectory tr = ssg::fromMsg(goal->trajectory);
  const ExecOptions o = execOptions(*goal);
  const ExecStatus checked = checkTrajectory(*sim_, a, tr, o);
  if (checked.code != ExecCode::SUCCESSFUL)
  {
    ssg_msgs::FollowJointTrajectoryResult r;
    r.error_code = static_cast<int>(checked.code);
    r.error_string = checked.message;
    ROS_WARN("ssg_sim: %s: trajectory refused (%s): %s", world_.arms()[a].id.c_str(), execCodeName(checked.code),
             checked.message.c_str());
    arm.trajectory->setAborted(r, checked.message);
    return;
  }
  arm.follower = std::make_unique<TrajectoryFollower>(*sim_, a, tr, o);
}

void SimNode::onTrajectoryCancel(std::size_t a)
{
  Arm& arm = arms_[a];
  // a new goal that preempts this one ends it itself (TRAJECTORY_GOAL)
  if (arm.follower && arm.trajectory->isPreemptRequested() && !arm.trajectory->isNewGoalAvailable())
  {
    arm.follower->cancel("cancelled");
    finishTrajectory(a);
  }
}

void SimNode::finishTrajectory(std::size_t a)
{
  Arm& arm = arms_[a];
  const ExecStatus st = arm.follower->status();
  ssg_msgs::FollowJointTrajectoryResult r;
  r.error_code = static_cast<int>(st.code);
  r.error_string = st.message;
  arm.follower.reset();
  if (!arm.trajectory->isActive())
    return;
  if (st.code == ExecCode::SUCCESSFUL)
    arm.trajectory->setSucceeded(r, st.message);
  else if (st.code == ExecCode::PREEMPTED)
    arm.trajectory->setPreempted(r, st.message);
  else
  {
    ROS_WARN("ssg_sim: %s: trajectory aborted (%s): %s", world_.arms()[a].id.c_str(), execCodeName(st.code),
             st.message.c_str());
    arm.trajectory->setAborted(r, st.message);
  }
}

void SimNode::onGripperGoal(std::size_t a)
{
  Arm& arm = arms_[a];
  if (!arm.gripper->isNewGoalAvailable())
    return;
  if (arm.gripper->isActive())
  {
    ssg_msgs::GripperResult r;
    r.error_code = ssg_msgs::GripperResult::PREEMPTED;
    r.error_string = "replaced by a new gripper goal";
    r.held = sim_->gripper(a).held;
    arm.gripper->setPreempted(r, r.error_string);
  }
  const auto goal = arm.gripper->acceptNewGoal();
  if (!goal)
    return;
  ssg_msgs::GripperResult r;
  r.held = sim_->gripper(a).held;
  if (goal->command == ssg_msgs::GripperGoal::RELEASE)
  {
    sim_->release(a);
    sim_->setFingers(a, 0.0);
    r.error_code = ssg_msgs::GripperResult::SUCCESSFUL;
    r.error_string = r.held.empty() ? "held nothing" : "released '" + r.held + "'";
    r.held.clear();
    arm.gripper->setSucceeded(r, r.error_string);
    return;
  }
  if (goal->command != ssg_msgs::GripperGoal::GRASP || !r.held.empty())
  {
    r.error_code = ssg_msgs::GripperResult::INVALID_GOAL;
    r.error_string = goal->command != ssg_msgs::GripperGoal::GRASP
                         ? "unknown command " + std::to_string(goal->command) + " (GRASP 0, RELEASE 1)"
                         : "already holds '" + r.held + "'";
    arm.gripper->setAborted(r, r.error_string);
    return;
  }
  arm.grip = *goal;
  arm.grip_started = sim_->time();
  sim_->setFingers(a, 1.0);
}

void SimNode::gripperStep(std::size_t a)
{
  Arm& arm = arms_[a];
  const std::string touched = sim_->touchedObject(a);
  ssg_msgs::GripperResult r;
  const bool rigid = sim_->gripper(a).finger_joints.empty();
  if (!touched.empty() && (arm.grip.object.empty() || touched == arm.grip.object))
  {
    sim_->attach(a, touched);
    r.error_code = ssg_msgs::GripperResult::SUCCESSFUL;
    r.held = touched;
    r.error_string = "holds '" + touched + "'";
    arm.gripper->setSucceeded(r, r.error_string);
    return;
  }
  if (rigid || sim_->time() - arm.grip_started > GRIP_TIMEOUT)
  {
    sim_->setFingers(a, 0.0);
    r.error_code = ssg_msgs::GripperResult::NOTHING_TOUCHED;
    r.error_string = touched.empty() ? "the gripper touches no object"
                                     : "the gripper touches '" + touched + "', not '" + arm.grip.object + "'";
    arm.gripper->setAborted(r, r.error_string);
  }
}

void SimNode::onGripperCancel(std::size_t a)
{
  Arm& arm = arms_[a];
  if (!arm.gripper->isActive() || !arm.gripper->isPreemptRequested() || arm.gripper->isNewGoalAvailable())
    return;
  sim_->setFingers(a, 0.0);
  ssg_msgs::GripperResult r;
  r.error_code = ssg_msgs::GripperResult::PREEMPTED;
  r.error_string = "cancelled";
  arm.gripper->setPreempted(r, r.error_string);
}

bool SimNode::onDisturb(ssg_msgs::Disturb::Request& req, ssg_msgs::Disturb::Response& res)
{
  ssg::DisturbanceSpec d;
  d.t = 0.0;
  d.target = req.target;
  std::string why;
  switch (req.action)
  {
    case ssg_msgs::Disturb::Request::MOVE_BASE:
    case ssg_msgs::Disturb::Request::MOVE_OBJECT:
      d.action = req.action == ssg_msgs::Disturb::Request::MOVE_BASE ? ssg::DisturbanceSpec::MOVE_BASE
                                                                     : ssg::DisturbanceSpec::MOVE_OBJECT;
      if (!ssg::fromMsg(req.pose, d.pose, why))
      {
        res.ok = false;
        res.message = "pose: " + why;
        return true;
      }
      break;
    case ssg_msgs::Disturb::Request::ADD_OBSTACLE:
    {
      d.action = ssg::DisturbanceSpec::ADD_OBSTACLE;
      ssg_msgs::ObstacleArray one;
      one.obstacles.push_back(req.body);
      std::vector<ssg::Obstacle> obs;
      if (!ssg::fromMsg(one, obs, why))
      {
        res.ok = false;
        res.message = "body: " + why;
        return true;
      }
      ssg::BodySpec b;
      b.name = obs[0].id;
      b.shape = obs[0].shape;
      b.pose = obs[0].pose;
      d.body = b;
      break;
    }
    case ssg_msgs::Disturb::Request::REMOVE_OBSTACLE:
      d.action = ssg::DisturbanceSpec::REMOVE_OBSTACLE;
      break;
    default:
      res.ok = false;
      res.message = "unknown action " + std::to_string(req.action) +
                    " (MOVE_BASE 0, MOVE_OBJECT 1, ADD_OBSTACLE 2, REMOVE_OBSTACLE 3)";
      return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  try
  {
    applyDisturbance(d);
    res.ok = true;
    res.message = std::string(ssg::DisturbanceSpec::actionName(d.action)) + " " +
                  (d.body ? d.body->name : d.target) + " at t = " + std::to_string(sim_->time()) + " s";
    ROS_INFO("ssg_sim: %s", res.message.c_str());
  }
  catch (const std::exception& e)
  {
    res.ok = false;
    res.message = e.what();
  }
  return true;
}
}  // namespace ssg_sim
