#include "ssg_planner/conversions.h"

#include <shape_msgs/SolidPrimitive.h>
#include <ssg_msgs/ResultCode.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace ssg
{
geometry_msgs::Pose toMsg(const Eigen::Isometry3d& pose)
{
  geometry_msgs::Pose m;
  m.position = toMsg(Eigen::Vector3d(pose.translation()));
  const Eigen::Quaterniond q(pose.linear());
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  m.orientation.w = q.w();
  return m;
}

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& pose)
{
  const geometry_msgs::Pose p = toMsg(pose);
  geometry_msgs::Transform t;
  t.translation.x = p.position.x;
  t.translation.y = p.position.y;
  t.translation.z = p.position.z;
  t.rotation = p.orientation;
  return t;
}

Eigen::Isometry3d fromMsg(const geometry_msgs::Transform& t)
{
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  p.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return p;
}

geometry_msgs::Point toMsg(const Eigen::Vector3d& p)
{
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

Eigen::Vector3d fromMsg(const geometry_msgs::Point& p)
{
  return {p.x, p.y, p.z};
}

bool fromMsg(const geometry_msgs::Pose& msg, Eigen::Isometry3d& pose, std::string& error)
{
  const auto& p = msg.position;
  const auto& o = msg.orientation;
  for (double v : {p.x, p.y, p.z})
    if (!std::isfinite(v))
    {
      error = "position has a non-finite value";
      return false;
    }
  for (double v : {o.x, o.y, o.z, o.w})
    if (!std::isfinite(v))
    {
      error = "orientation has a non-finite value";
      return false;
    }
  Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
  if (std::abs(q.norm() - 1.0) > 1e-3)
  {
    error = "orientation is not a unit quaternion (norm " + std::to_string(q.norm()) + ")";
    return false;
  }
  pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = fromMsg(p);
  return true;
}

ssg_msgs::SharedSpaceEdge toMsg(const GraphEdge& e)
{
  ssg_msgs::SharedSpaceEdge m;
  m.a = e.a;
  m.b = e.b;
  m.weight = e.weight;
  m.distance = e.distance;
  m.shared_center = toMsg(e.shared_center);
  m.shared_radius = e.shared_radius;
  m.shared_volume = e.shared_volume;
  return m;
}

ssg_msgs::SharedSpaceGraph toMsg(const SharedSpaceGraph& g, const GraphChanges& changes,
                                 const std::vector<GraphEdge>& removed, const std::string& frame,
                                 const ros::Time& stamp)
{
  ssg_msgs::SharedSpaceGraph m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.version = g.version();
  switch (g.options().weight)
  {
    case WeightMode::HOPS: m.weight_mode = ssg_msgs::SharedSpaceGraph::WEIGHT_HOPS; break;
    case WeightMode::OBSTACLE_COUNT: m.weight_mode = ssg_msgs::SharedSpaceGraph::WEIGHT_OBSTACLE_COUNT; break;
    case WeightMode::OBSTACLE_VOLUME: m.weight_mode = ssg_msgs::SharedSpaceGraph::WEIGHT_OBSTACLE_VOLUME; break;
  }
  const ReachModel model = g.options().reach_model;
  for (const auto& n : g.nodes())
  {
    ssg_msgs::ArmNode a;
    a.id = n.arm.id;
    a.robot = n.arm.robot;
    a.arm = n.arm.arm;
    a.mobile = n.arm.mobile;
    a.base_pose = toMsg(n.arm.base_pose);
    a.reach_model = model == ReachModel::SPHERE ? ssg_msgs::ArmNode::REACH_SPHERE : ssg_msgs::ArmNode::REACH_VOLUME;
    a.reach_center = toMsg(n.center);
    a.reach_radius = n.arm.sphere.radius;
    a.reach_volume = n.workspaceVolume(model);
    a.voxel_size = model == ReachModel::VOLUME && n.arm.volume ? n.arm.volume->voxel_size : 0.0;
    a.obstacle_count = static_cast<std::uint32_t>(n.obstacle_count);
    a.obstacle_volume = n.obstacle_volume;
    m.nodes.push_back(a);
  }
  const auto edges = g.edges();
  std::map<std::pair<int, int>, std::uint32_t> index;
  for (const auto& e : edges)
  {
    index[{e.a, e.b}] = static_cast<std::uint32_t>(m.edges.size());
    m.edges.push_back(toMsg(e));
  }
  for (const auto& p : changes.added)
    if (auto it = index.find(p); it != index.end())
      m.edges_added.push_back(it->second);
  for (const auto& p : changes.reweighted)
    if (auto it = index.find(p); it != index.end())
      m.edges_reweighted.push_back(it->second);
  for (const auto& e : removed)
    m.edges_removed.push_back(toMsg(e));
  return m;
}

ssg_msgs::ArmSequence toMsg(const SharedSpaceGraph& g, const ArmSequence& s)
{
  ssg_msgs::ArmSequence m;
  for (int i : s.arms)
    m.arms.push_back(g.nodes()[i].arm.id);
  m.cost = s.cost;
  m.hops = static_cast<std::uint32_t>(s.hops());
  return m;
}

ssg_msgs::MeetPoint toMsg(const SharedSpaceGraph& g, const MeetPoint& mp)
{
  ssg_msgs::MeetPoint m;
  m.giver = g.nodes()[mp.giver].arm.id;
  m.receiver = g.nodes()[mp.receiver].arm.id;
  m.position = toMsg(mp.position);
  m.clearance = mp.clearance;
  return m;
}

bool fromMsg(const ssg_msgs::ObstacleArray& msg, std::vector<Obstacle>& out, std::string& error)
{
  using SP = shape_msgs::SolidPrimitive;
  std::vector<Obstacle> result;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < msg.obstacles.size(); ++i)
  {
    const auto& o = msg.obstacles[i];
    const std::string where = "obstacles[" + std::to_string(i) + "] ('" + o.id + "')";
    if (o.id.empty())
    {
      error = "obstacles[" + std::to_string(i) + "].id is empty";
      return false;
    }
    if (!ids.insert(o.id).second)
    {
      error = where + ".id is a duplicate";
      return false;
    }
    Obstacle ob;
    ob.id = o.id;
    std::string why;
    if (!fromMsg(o.pose, ob.pose, why))
    {
      error = where + ".pose: " + why;
      return false;
    }
    const auto& d = o.shape.dimensions;
    std::size_t need = 0;
    switch (o.shape.type)
    {
      case SP::BOX: ob.shape.type = Shape::BOX; need = 3; break;
      case SP::CYLINDER: ob.shape.type = Shape::CYLINDER; need = 2; break;
      case SP::SPHERE: ob.shape.type = Shape::SPHERE; need = 1; break;
      default:
        error = where + ".shape.type " + std::to_string(o.shape.type) + " is not BOX, CYLINDER or SPHERE";
        return false;
    }
    if (d.size() != need)
    {
      error = where + ".shape.dimensions: expected " + std::to_string(need) + " values, got " +
              std::to_string(d.size());
      return false;
    }
    for (double v : d)
      if (!std::isfinite(v) || v <= 0.0)
      {
        error = where + ".shape.dimensions: every value must be finite and positive";
        return false;
      }
    if (ob.shape.type == Shape::CYLINDER)
      ob.shape.dimensions = {d[SP::CYLINDER_RADIUS], d[SP::CYLINDER_HEIGHT]};
    else
      ob.shape.dimensions.assign(d.begin(), d.end());
    result.push_back(ob);
  }
  out = std::move(result);
  return true;
}

ssg_msgs::Obstacle toMsg(const Obstacle& o)
{
  using SP = shape_msgs::SolidPrimitive;
  ssg_msgs::Obstacle m;
  m.id = o.id;
  m.pose = toMsg(o.pose);
  const auto& d = o.shape.dimensions;
  switch (o.shape.type)
  {
    case Shape::BOX: m.shape.type = SP::BOX; m.shape.dimensions = {d[0], d[1], d[2]}; break;
    case Shape::CYLINDER:
      m.shape.type = SP::CYLINDER;
      m.shape.dimensions.resize(2);
      m.shape.dimensions[SP::CYLINDER_HEIGHT] = d[1];
      m.shape.dimensions[SP::CYLINDER_RADIUS] = d[0];
      break;
    case Shape::SPHERE: m.shape.type = SP::SPHERE; m.shape.dimensions = {d[0]}; break;
  }
  return m;
}
trajectory_msgs::JointTrajectory toMsg(const Trajectory& tr, const std::string& name_prefix)
{
  trajectory_msgs::JointTrajectory m;
  for (const auto& n : tr.joint_names)
    m.joint_names.push_back(name_prefix + n);
  for (std::size_t k = 0; k < tr.q.size(); ++k)
  {
    trajectory_msgs::JointTrajectoryPoint p;
    p.positions = tr.q[k];
    if (!tr.v.empty())
      p.velocities = tr.v[k];
    p.time_from_start = ros::Duration(tr.t[k]);
    m.points.push_back(p);
  }
  return m;
}

Trajectory fromMsg(const trajectory_msgs::JointTrajectory& msg)
{
  Trajectory tr;
  tr.joint_names = msg.joint_names;
  bool velocities = false;
  for (const auto& p : msg.points)
  {
    tr.t.push_back(p.time_from_start.toSec());
    tr.q.push_back(p.positions);
    velocities = velocities || !p.velocities.empty();
  }
  if (velocities)
    for (const auto& p : msg.points)
      tr.v.push_back(p.velocities);
  return tr;
}

ssg_msgs::ManipulationPlan toMsg(const World& world, const TaskPlan& tp)
{
  ssg_msgs::ManipulationPlan m;
  m.object = tp.object;
  m.object_start = toMsg(tp.object_start);
  for (int a : tp.sequence)
    m.arm_sequence.push_back(world.arms()[a].id);
  for (const auto& p : tp.meet_points)
    m.meet_points.push_back(toMsg(p));
  for (const auto& leg : tp.legs)
  {
    ssg_msgs::ManipulationLeg l;
    l.arm = world.arms()[leg.arm].id;
    l.kind = leg.kind == Leg::TRANSIT ? ssg_msgs::ManipulationLeg::TRANSIT : ssg_msgs::ManipulationLeg::TRANSFER;
    l.purpose = leg.purpose;
    l.grasp = toMsg(leg.grasp);
    l.start_time = leg.start_time;
    // Joint names "<robot>/<joint>", unique among all the arms (two FANUCs both have a
    // joint_1), as PlanArmMotion's.
    l.trajectory = toMsg(leg.trajectory, world.scene().robots[world.arms()[leg.arm].robot].name + "/");
    m.legs.push_back(l);
  }
  for (const auto& e : tp.events)
  {
    ssg_msgs::GraspEvent ev;
    ev.arm = world.arms()[e.arm].id;
    ev.kind = e.kind == GraspEvent::GRASP ? ssg_msgs::GraspEvent::GRASP : ssg_msgs::GraspEvent::RELEASE;
    ev.time = e.time;
    m.events.push_back(ev);
  }
  std::stable_sort(m.events.begin(), m.events.end(),
                   [](const ssg_msgs::GraspEvent& a, const ssg_msgs::GraspEvent& b) {
                     return a.time < b.time || (a.time == b.time && a.kind == ssg_msgs::GraspEvent::GRASP &&
                                                b.kind == ssg_msgs::GraspEvent::RELEASE);
                   });
  m.planning_time = tp.t_total / 1000.0;
  return m;
}

bool startFromMsg(const World& world, const sensor_msgs::JointState& joints, const std::string& holder,
                  const geometry_msgs::Pose& grasp, ManipulationOptions::Start& start, std::string& error)
{
  start = ManipulationOptions::Start();
  if (joints.name.size() != joints.position.size())
  {
    error = "start: " + std::to_string(joints.name.size()) + " names but " + std::to_string(joints.position.size()) +
            " positions";
    return false;
  }
  std::map<std::string, double> given;
  for (std::size_t i = 0; i < joints.name.size(); ++i)
  {
    if (!std::isfinite(joints.position[i]))
    {
      error = "start: joint " + joints.name[i] + " is not finite";
      return false;
    }
    if (!given.emplace(joints.name[i], joints.position[i]).second)
    {
      error = "start: joint " + joints.name[i] + " is named twice";
      return false;
    }
  }
  for (std::size_t a = 0; a < world.arms().size(); ++a)
  {
    const auto& arm = world.arms()[a];
    const std::string prefix = world.scene().robots[arm.robot].name + "/";
    std::vector<double> q;
    std::string missing;
    for (const auto& j : arm.chain->jointNames())
    {
      const auto it = given.find(prefix + j);
      if (it == given.end())
        missing = prefix + j;
      else
        q.push_back(it->second);
    }
    if (q.empty())
      continue;
    if (!missing.empty())
    {
      error = "start: arm " + arm.id + " is given some of its joints but not " + missing;
      return false;
    }
    start.joints[a] = std::move(q);
  }
  if (holder.empty())
    return true;
  for (std::size_t a = 0; a < world.arms().size(); ++a)
    if (world.arms()[a].id == holder)
      start.holder = static_cast<int>(a);
  if (start.holder < 0)
  {
    error = "holder: no arm " + holder + " in the scene";
    return false;
  }
  std::string why;
  if (!fromMsg(grasp, start.grasp, why))
  {
    error = "grasp: " + why;
    return false;
  }
  return true;
}

int resultCode(TaskCode c)
{
  using R = ssg_msgs::ResultCode;
  switch (c)
  {
    case TaskCode::SUCCESS: return R::SUCCESS;
    case TaskCode::INVALID_INPUT: return R::INVALID_INPUT;
    case TaskCode::NO_INIT_ARM: return R::NO_INIT_ARM;
    case TaskCode::NO_GOAL_ARM: return R::NO_GOAL_ARM;
    case TaskCode::DISCONNECTED: return R::DISCONNECTED;
    case TaskCode::UNKNOWN_OBJECT: return R::UNKNOWN_OBJECT;
    case TaskCode::START_IN_COLLISION: return R::START_IN_COLLISION;
    case TaskCode::GOAL_IN_COLLISION: return R::GOAL_IN_COLLISION;
    case TaskCode::NO_IK_SOLUTION: return R::NO_IK_SOLUTION;
    case TaskCode::TIMED_OUT: return R::TIMED_OUT;
    case TaskCode::NO_MEET_POINT: return R::NO_MEET_POINT;
    case TaskCode::CANCELED: return R::CANCELED;
  }
  return R::FAILURE;
}
std::vector<std::pair<int, Eigen::Isometry3d>> basePoses(const ssg_msgs::SharedSpaceGraph& msg,
                                                         const std::function<int(const std::string&)>& find,
                                                         std::string& warnings)
{
  std::vector<std::pair<int, Eigen::Isometry3d>> moves;
  for (const auto& n : msg.nodes)
  {
    const int i = find(n.id);
    Eigen::Isometry3d pose;
    std::string why;
    if (i < 0)
      warnings += "graph node '" + n.id + "' is no arm of the scene; ";
    else if (!fromMsg(n.base_pose, pose, why))
      warnings += "graph node '" + n.id + "': " + why + "; ";
    else
      moves.emplace_back(i, pose);
  }
  return moves;
}

bool applyGraph(World& world, const ssg_msgs::SharedSpaceGraph& msg, std::string& warnings)
{
  auto& graph = world.graph();
  const auto find = [&graph](const std::string& id) { return graph.find(id); };
  return !graph.setBasePoses(basePoses(msg, find, warnings)).empty();
}

bool obstaclesIn(const std::string& frame, const ssg_msgs::ObstacleArray& msg, std::vector<Obstacle>& out,
                 std::string& error)
{
  if (!msg.header.frame_id.empty() && msg.header.frame_id != frame)
  {
    error = "obstacles in frame '" + msg.header.frame_id + "', expected '" + frame + "'";
    return false;
  }
  return fromMsg(msg, out, error);
}

bool applyObstacles(World& world, const ssg_msgs::ObstacleArray& msg, std::string& error)
{
  std::vector<Obstacle> obstacles;
  if (!obstaclesIn(world.scene().frame, msg, obstacles, error))
    return false;
  world.graph().setObstacles(std::move(obstacles));
  return true;
}

int resultCode(PlanCode c)
{
  return resultCode(taskCode(c));
}

ssg_msgs::PlanArmMotion::Request toPlanArmMotion(const World& world, const ManipulationPlanner& planner,
                                                 const std::vector<double>& start, const std::vector<double>& goal,
                                                 const PlanOptions& o)
{
  const CollisionWorld& cw = planner.collisionWorld();
  ssg_msgs::PlanArmMotion::Request req;
  req.start = start;
  req.goal = goal;
  req.planner = o.planner == PlanOptions::RRT_STAR ? "rrtstar" : "rrtconnect";
  req.time_limit = o.time_limit;
  req.seed = o.seed;
  for (std::size_t a = 0; a < world.arms().size(); ++a)
  {
    const WorldArm& wa = world.arms()[a];
    const std::string robot = world.scene().robots[wa.robot].name;
    const auto& q = cw.configuration(planner.collisionArm(a));
    for (std::size_t j = 0; j < q.size(); ++j)
    {
      req.others.name.push_back(robot + "/" + wa.chain->jointNames()[j]);
      req.others.position.push_back(q[j]);
    }
    Obstacle held;
    if (cw.heldObject(planner.collisionArm(a), held))
    {
      ssg_msgs::HeldObject h;
      h.arm = wa.id;
      h.object = toMsg(held);
      req.held.push_back(h);
    }
  }
  for (const auto& ob : cw.objects())
    req.objects.push_back(toMsg(ob));
  for (const auto& [x, y] : cw.allowedBeyond(planner.builtAllowed()))
  {
    req.allowed_a.push_back(x);
    req.allowed_b.push_back(y);
  }
  return req;
}

PlanResult fromPlanArmMotion(const ssg_msgs::PlanArmMotion::Response& res)
{
  using R = ssg_msgs::ResultCode;
  PlanResult r;
  switch (res.result.val)
  {
    case R::SUCCESS: r.code = PlanCode::SUCCESS; break;
    case R::START_IN_COLLISION: r.code = PlanCode::START_IN_COLLISION; break;
    case R::GOAL_IN_COLLISION: r.code = PlanCode::GOAL_IN_COLLISION; break;
    case R::NO_IK_SOLUTION: r.code = PlanCode::NO_IK_SOLUTION; break;
    case R::TIMED_OUT: r.code = PlanCode::TIMED_OUT; break;
    case R::CANCELED: r.code = PlanCode::CANCELED; break;
    default: r.code = PlanCode::INVALID_INPUT; break;
  }
  r.message = res.message;
  r.trajectory = fromMsg(res.trajectory);
  for (auto& n : r.trajectory.joint_names)
    n = n.substr(n.find('/') + 1);  // "<robot>/<joint>"
  r.path = r.trajectory.q;
  if (r.ok() && r.path.empty())
  {
    r.code = PlanCode::INVALID_INPUT;
    r.message = "the arm planner answered SUCCESS with an empty trajectory";
  }
  return r;
}

bool applyPlanningScene(const World& world, ManipulationPlanner& planner, const ssg_msgs::PlanArmMotion::Request& req,
                        std::string& error)
{
  CollisionWorld& cw = planner.collisionWorld();
  auto fail = [&](const std::string& why) {
    error = why;
    planner.restore();
    return false;
  };
  if (req.allowed_a.size() != req.allowed_b.size())
    return fail("allowed_a and allowed_b differ in length");
  ssg_msgs::ObstacleArray objects;
  objects.obstacles = req.objects;
  std::vector<Obstacle> free;
  if (!fromMsg(objects, free, error))
    return fail("objects: " + error);
  for (const auto& ob : free)
  {
    if (!world.scene().object(ob.id))
      return fail("objects: '" + ob.id + "' is not an object of the scene");
    cw.removeObject(ob.id);
    cw.addObject(ob);
  }
  for (std::size_t i = 0; i < req.held.size(); ++i)
  {
    const auto& h = req.held[i];
    const std::string where = "held[" + std::to_string(i) + "]";
    int arm = -1;
    for (std::size_t a = 0; a < world.arms().size(); ++a)
      if (world.arms()[a].id == h.arm)
        arm = planner.collisionArm(a);
    if (arm < 0)
      return fail(where + ".arm: no arm '" + h.arm + "' in the scene");
    if (cw.holding(arm))
      return fail(where + ".arm: '" + h.arm + "' holds two objects");
    ssg_msgs::ObstacleArray one;
    one.obstacles = {h.object};
    std::vector<Obstacle> parsed;
    if (!fromMsg(one, parsed, error))
      return fail(where + ".object: " + error);
    if (!world.scene().object(parsed[0].id))
      return fail(where + ".object: '" + parsed[0].id + "' is not an object of the scene");
    cw.attach(arm, parsed[0].id, parsed[0].shape, parsed[0].pose);
  }
  for (std::size_t i = 0; i < req.allowed_a.size(); ++i)
  {
    if (req.allowed_a[i].empty() || req.allowed_b[i].empty())
      return fail("allowed[" + std::to_string(i) + "]: an empty owner name");
    cw.allow(req.allowed_a[i], req.allowed_b[i]);
  }
  return true;
}
}  // namespace ssg
