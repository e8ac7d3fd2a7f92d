#include "ssg_core/manipulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace ssg
{
namespace
{
using Clock = std::chrono::steady_clock;

double ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

/// Length of a shape along its z axis [m].
double axialLength(const Shape& s)
{
  switch (s.type)
  {
    case Shape::BOX: return s.dimensions[2];
    case Shape::CYLINDER: return s.dimensions[1];
    case Shape::SPHERE: return 2 * s.dimensions[0];
  }
  return 0.0;
}
}  // namespace

TaskCode taskCode(PlanCode c)
{
  switch (c)
  {
    case PlanCode::SUCCESS: return TaskCode::SUCCESS;
    case PlanCode::INVALID_INPUT: return TaskCode::INVALID_INPUT;
    case PlanCode::START_IN_COLLISION: return TaskCode::START_IN_COLLISION;
    case PlanCode::GOAL_IN_COLLISION: return TaskCode::GOAL_IN_COLLISION;
    case PlanCode::NO_IK_SOLUTION: return TaskCode::NO_IK_SOLUTION;
    case PlanCode::TIMED_OUT: return TaskCode::TIMED_OUT;
    case PlanCode::CANCELED: return TaskCode::CANCELED;
  }
  return TaskCode::INVALID_INPUT;
}

const char* taskCodeName(TaskCode c)
{
  switch (c)
  {
    case TaskCode::SUCCESS: return "SUCCESS";
    case TaskCode::INVALID_INPUT: return "INVALID_INPUT";
    case TaskCode::NO_INIT_ARM: return "NO_INIT_ARM";
    case TaskCode::NO_GOAL_ARM: return "NO_GOAL_ARM";
    case TaskCode::DISCONNECTED: return "DISCONNECTED";
    case TaskCode::UNKNOWN_OBJECT: return "UNKNOWN_OBJECT";
    case TaskCode::START_IN_COLLISION: return "START_IN_COLLISION";
    case TaskCode::GOAL_IN_COLLISION: return "GOAL_IN_COLLISION";
    case TaskCode::NO_IK_SOLUTION: return "NO_IK_SOLUTION";
    case TaskCode::TIMED_OUT: return "TIMED_OUT";
    case TaskCode::NO_MEET_POINT: return "NO_MEET_POINT";
    case TaskCode::CANCELED: return "CANCELED";
  }
  return "?";
}

ManipulationPlanner::ManipulationPlanner(const World& world, double link_padding)
  : world_(world), padding_(link_padding)
{
  build();
}

ManipulationPlanner::~ManipulationPlanner() = default;

void ManipulationPlanner::reset()
{
  CollisionWorld& cw = *collision_;
  for (std::size_t a = 0; a < collision_arm_.size(); ++a)
  {
    if (cw.holding(collision_arm_[a]))
      cw.detach(collision_arm_[a], false);
    cw.setConfiguration(collision_arm_[a], home_[a]);
  }
  for (const auto& o : world_.scene().objects)
  {
    cw.removeObject(o.name);
    cw.addObject(Obstacle{o.name, o.shape, world_.objectPose(o.name)});
  }
  cw.restoreAllowed(allowed_);
}

void ManipulationPlanner::build()
{
  const Scene& s = world_.scene();
  CollisionWorld::Options co;
  co.link_padding = padding_;
  collision_ = std::make_unique<CollisionWorld>(co);
  collision_arm_.assign(world_.arms().size(), -1);
  collision_robot_.assign(s.robots.size(), -1);
  home_.assign(world_.arms().size(), {});
  approach_.assign(world_.arms().size(), Eigen::Vector3d::UnitZ());
  for (std::size_t r = 0; r < s.robots.size(); ++r)
  {
    const auto arms = world_.armsOf(r);
    if (arms.empty())
      continue;
    std::vector<std::pair<std::string, std::shared_ptr<const ArmModel>>> chains;
    for (std::size_t a : arms)
      chains.emplace_back(world_.arms()[a].id, world_.arms()[a].chain);
    collision_robot_[r] =
        collision_->addRobot(s.robots[r].name, world_.arms()[arms[0]].model, basePose(r), s.robots[r].joints, chains);
    for (std::size_t a : arms)
    {
      const WorldArm& wa = world_.arms()[a];
      collision_arm_[a] = collision_->arm(wa.id);
      const ArmSpec& spec = s.robots[r].arms[wa.arm];
      home_[a] = spec.home.empty() ? std::vector<double>(wa.chain->dof(), 0.0) : spec.home;
      approach_[a] = spec.approach;
      collision_->setConfiguration(collision_arm_[a], home_[a]);
    }
  }
  // Each gripper's palm: how far back from the tool point along the approach axis its
  // own shapes begin (to 1 mm; 0.3 m when nothing is there). The walk back steps by the
  // point's clearance from everything (the robots only, as yet), at least 1 mm: it
  // cannot step over a palm however thin.
  palm_gap_.assign(world_.arms().size(), 0.3);
  for (std::size_t a = 0; a < world_.arms().size(); ++a)
  {
    const int c = collision_arm_[a];
    const auto grippers = collision_->gripperOwners(c);
    const Eigen::Isometry3d tool = collision_->toolPose(c, home_[a]);
    const Eigen::Vector3d back = -(tool.linear() * approach_[a]);
    const Shape dot{Shape::SPHERE, {5e-4}};
    const auto palmAt = [&](double d) {
      const Eigen::Isometry3d at(Eigen::Translation3d(tool.translation() + d * back));
      for (const auto& hit : collision_->shapeContacts(dot, at))
        if (std::find(grippers.begin(), grippers.end(), hit) != grippers.end())
          return true;
      return false;
    };
    double d = 0.0, last = 0.0;
    while (d < 0.3 && !palmAt(d))
    {
      last = d;
      d += std::max(1e-3, collision_->pointClearance(tool.translation() + d * back, 0.01));
    }
    if (d < 0.3)
      for (double lo = last; d - lo > 1e-3;)
      {
        const double mid = 0.5 * (lo + d);
        (palmAt(mid) ? d : lo) = mid;
      }
    palm_gap_[a] = std::min(d, 0.3);
  }
  placeObstacles();
  for (const auto& o : s.objects)
    collision_->addObject(Obstacle{o.name, o.shape, world_.objectPose(o.name)});
  allowed_ = collision_->allowedSnapshot();
}

Eigen::Isometry3d ManipulationPlanner::basePose(std::size_t r) const
{
  const std::size_t a = world_.armsOf(r).at(0);
  const int node = world_.graph().find(world_.arms()[a].id);
  return world_.graph().nodes()[node].arm.base_pose * world_.arms()[a].root_in_base.inverse();
}

void ManipulationPlanner::update()
{
  for (std::size_t r = 0; r < collision_robot_.size(); ++r)
    if (collision_robot_[r] >= 0)
      collision_->setBasePose(collision_robot_[r], basePose(r));
  placeObstacles();
  reset();  // (the objects, too)
}

void ManipulationPlanner::placeObstacles()
{
  collision_->clearObstacles();
  for (const auto& o : world_.graph().obstacles())
    collision_->addObstacle(o);
}

TaskPlan ManipulationPlanner::plan(const std::string& object, const Eigen::Isometry3d& goal,
                                   const ManipulationOptions& opt)
{
  // The graph's sequence first; when an arm of it cannot pick, place or carry the
  // object to the goal, or two of its arms cannot hand it over, the shortest sequence
  // without that arm (in that role) or that handoff next, up to three more. (The
  // graph's reach model is an outer bound: an arm it says reaches the goal may find no
  // place there that another arm, handed the object, finds.)
  const auto t0 = Clock::now();
  SequenceExclusions without;
  TaskPlan first;
  double t_sequence = 0.0, t_meet = 0.0, t_motion = 0.0, t_ik = 0.0;
  std::vector<std::string> failed;  // "along <arms>: <why>", one per sequence tried
  for (int attempt = 0;; ++attempt)
  {
    SequenceExclusions blocked;
    TaskPlan tp = planAlong(object, goal, opt, without, blocked);
    if (attempt == 0 && (tp.ok() || blocked.empty()))
      return tp;  // (as planned along the graph's sequence)
    t_sequence += tp.t_sequence;
    t_meet += tp.t_meet_points;
    t_motion += tp.t_motion;
    t_ik += tp.t_ik;
    if (attempt == 0)
      first = tp;  // a failure: its legs are few
    if (!tp.ok())
    {
      std::string arms;
      for (int a : tp.sequence)
        arms += (arms.empty() ? "" : " -> ") + world_.arms()[a].id;
      failed.push_back(arms.empty() ? "no other sequence" : "along " + arms + ": " + tp.message);
    }
    const bool again = !tp.ok() && !blocked.empty() && attempt < 3 && !opt.motion.isCanceled();
    if (tp.ok() || !again)
    {
      // A success names the sequences that failed before it; a failure is the graph's
      // sequence's, naming the others tried.
      TaskPlan& out = tp.ok() ? tp : first;
      std::string others;
      for (std::size_t k = tp.ok() ? 0 : 1; k < failed.size(); ++k)
        others += (others.empty() ? "" : "; ") + failed[k];
      if (!others.empty())
        out.message += (tp.ok() ? " (failed first " : " (then ") + others + ")";
      out.t_sequence = t_sequence;
      out.t_meet_points = t_meet;
      out.t_motion = t_motion;
      out.t_ik = t_ik;
      out.t_total = ms(t0, Clock::now());
      return out;
    }
    without.init.insert(without.init.end(), blocked.init.begin(), blocked.init.end());
    without.goal.insert(without.goal.end(), blocked.goal.begin(), blocked.goal.end());
    without.handoffs.insert(without.handoffs.end(), blocked.handoffs.begin(), blocked.handoffs.end());
  }
}

namespace
{
const char* const kNoPlace = "no collision-free configuration within its limits holds it there with its grasp";
}  // namespace

TaskPlan ManipulationPlanner::planAlong(const std::string& object, const Eigen::Isometry3d& goal,
                                        const ManipulationOptions& opt, const SequenceExclusions& without,
                                        SequenceExclusions& blocked)
{
  const auto t0 = Clock::now();
  TaskPlan tp;
  tp.object = object;
  tp.t_graph = world_.graphBuildMs();  // the D-SSG the plan uses, built at load and kept up to date
  double t_meet = 0.0, t_motion = 0.0, t_ik = 0.0;
  auto finish = [&](TaskCode code, std::string message) {
    // A plan stopped by a cancel fails where it was (a leg, or the handoffs it then
    // tried): that is the cancel's doing.
    if (code != TaskCode::SUCCESS && opt.motion.isCanceled())
    {
      code = TaskCode::CANCELED;
      if (message.find("canceled") == std::string::npos)
        message = "canceled: " + message;
    }
    tp.t_meet_points = t_meet;
    tp.t_motion = t_motion;
    tp.t_ik = t_ik;
    tp.code = code;
    tp.message = std::move(message);
    tp.t_total = ms(t0, Clock::now());
    reset();
    return tp;
  };
  const BodySpec* body = world_.scene().object(object);
  if (!body)
    return finish(TaskCode::UNKNOWN_OBJECT, "no object '" + object + "' in the scene");
  if (!goal.matrix().allFinite())
    return finish(TaskCode::INVALID_INPUT, "the goal pose is not finite");
  const Eigen::Isometry3d start_pose = world_.objectPose(object);
  tp.object_start = tp.object_end = start_pose;
  {
    // The object at its goal, a little smaller (it may rest on a table), must be clear of
    // everything that stays where it is (the arms move).
    Shape inner = body->shape;
    for (double& d : inner.dimensions)
      d = std::max(1e-4, d - 0.01);
    for (const auto& hit : collision_->shapeContacts(inner, goal, false))
      if (hit != "object/" + object)
        return finish(TaskCode::GOAL_IN_COLLISION, "the object at its goal would be inside " + hit);
  }

  const auto stage = [&](const std::string& name) {
    if (opt.progress)
      opt.progress(name);
  };
  // Stage 1: arm sets and arm sequence on the graph (Algorithm 2, lines 1-5).
  stage("arm sequence");
  const auto t_seq = Clock::now();
  const ArmSequence seq = shortestSequence(world_.graph(), start_pose.translation(), goal.translation(),
                                           world_.searchMethod(), &without);
  tp.t_sequence = ms(t_seq, Clock::now());
  switch (seq.status)
  {
    case ArmSequence::NO_INIT_ARM: return finish(TaskCode::NO_INIT_ARM, "no arm reaches the object");
    case ArmSequence::NO_GOAL_ARM: return finish(TaskCode::NO_GOAL_ARM, "no arm reaches the goal");
    case ArmSequence::DISCONNECTED:
      return finish(TaskCode::DISCONNECTED, "no chain of shared workspaces joins the object to the goal");
    case ArmSequence::OK: break;
  }
  // Graph node index -> World arm index (same order: the World adds arms in order).
  for (int n : seq.arms)
    tp.sequence.push_back(n);

  CollisionWorld& cw = *collision_;
  const std::string owner = "object/" + object;
  const double length = axialLength(body->shape);
  double time = 0.0;

  // Grasps are side grasps: the approach axis across the object's axis (its z), the
  // tool's lateral axis along it, the tool point a quarter of the object's length from
  // its centre, so that two grippers can hold the two ends at a handoff; on the axis, or
  // as near it as the palm lets (a deep object stays in front of the palm). A planar arm
  // holds the object at its tool point.
  const double offset = 0.25 * length;
  // How deep the object reaches towards the palm from its axis, approached along `dir`
  // (object frame, across the axis).
  auto halfDepth = [&](const Eigen::Vector3d& dir) {
    const auto& d = body->shape.dimensions;
    if (body->shape.type == Shape::BOX)
      return 0.5 * (std::abs(dir.x()) * d[0] + std::abs(dir.y()) * d[1]);
    return d.empty() ? 0.0 : d[0];  // a cylinder's or a sphere's radius
  };
  auto planar = [&](std::size_t a) { return world_.arms()[a].chain->dof() < 6; };
  auto lateralOf = [&](std::size_t a) {
    const Eigen::Vector3d& ap = approach_[a];
    Eigen::Vector3d e = Eigen::Vector3d::UnitZ();
    if (std::abs(ap.z()) > 0.9)
      e = Eigen::Vector3d::UnitX();
    return Eigen::Vector3d((e - e.dot(ap) * ap).normalized());
  };
  // The tool of arm a in the object frame: at height s, approaching along `dir` (object
  // frame, across the axis), its lateral axis along sigma * z; on the axis, or as far
  // back from it along `dir` as keeps the object's near side in front of the palm.
  auto toolInObject = [&](std::size_t a, double s, double sigma, const Eigen::Vector3d& dir) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    if (planar(a))
      return t;
    const Eigen::Vector3d ap = approach_[a], lat = lateralOf(a);
    Eigen::Matrix3d tool_axes, object_axes;
    tool_axes << ap, lat, ap.cross(lat);
    const Eigen::Vector3d z = sigma * Eigen::Vector3d::UnitZ();
    object_axes << dir, z, dir.cross(z);
    t.linear() = object_axes * tool_axes.inverse();
    t.translation() = Eigen::Vector3d(0, 0, s) - std::max(0.0, halfDepth(dir) - palm_gap_[a]) * dir;
    return t;
  };
  auto ikOptions = [&](std::size_t a) {
    IkOptions ik;
    ik.orientation = world_.arms()[a].chain->dof() >= 6;
    ik.free_roll = true;
    ik.roll_axis = lateralOf(a);  // spins the approach about the object's axis
    ik.seed = opt.motion.seed;
    ik.restarts = 60;  // only a failing search uses them all
    if (planar(a))
      ik.position_tolerance = 5e-3;  // a single-link arm reaches a circle only
    return ik;
  };
  auto allowGripper = [&](std::size_t a, bool on) {
    for (const auto& g : cw.gripperOwners(collision_arm_[a]))
      cw.allow(g, owner, on);
  };
  // Two arms' grippers touch each other only where both may touch the object: from the
  // start of the receiver's last move onto it (its approach, or its whole way when there
  // is none) to the end of the giver's first move off it (its back off, or its whole way
  // home), as checkPlan has it.
  auto allowHands = [&](std::size_t a, std::size_t b, bool on) {
    for (const auto& ga : cw.gripperOwners(collision_arm_[a]))
      for (const auto& gb : cw.gripperOwners(collision_arm_[b]))
        cw.allow(ga, gb, on);
  };
  // The same with a handoff's partner arm, or nothing when there is none (-1).
  auto allowPartner = [&](std::size_t a, int partner, bool on) {
    if (partner >= 0)
      allowHands(a, static_cast<std::size_t>(partner), on);
  };
  auto addLeg = [&](std::size_t a, Leg::Kind kind, const std::string& purpose, const PlanResult& r,
                    const Eigen::Isometry3d& grasp, bool advance = true) {
    Leg leg;
    leg.arm = static_cast<int>(a);
    leg.kind = kind;
    leg.purpose = purpose;
    leg.grasp = grasp;
    leg.start_time = time;
    leg.trajectory = r.trajectory;
    leg.planning_ms = 1e3 * r.planning_time;
    if (advance)
      time += r.trajectory.duration();
    tp.legs.push_back(std::move(leg));
    cw.setConfiguration(collision_arm_[a], r.path.back());
  };
  // Plans arms from where they are to goal configurations. SSG moves one arm at a time,
  // alone. The centralised baseline plans the sequence's arms in their composite joint
  // space (those without a goal end where they start) and hands each moving arm its
  // part of the composite path and trajectory (one clock for all).
  struct Motion
  {
    std::size_t arm;
    std::vector<double> goal;
    PlanResult result;
  };
  // With @p straight_known, the one arm's straight move is already known to be free in
  // the world as it is (checked as ArmPlanner::plan checks it): it is only timed.
  auto moveAll = [&](std::vector<Motion>& motions, PlanResult& r, bool straight_known = false) {
    if (opt.motion.isCanceled())
    {
      r = PlanResult();
      r.code = PlanCode::CANCELED;
      r.message = "canceled";
      return false;
    }
    const auto tm = Clock::now();
    PlanOptions o = opt.motion;
    // (A seed per leg; the baseline's "make way" legs do not count, so that its plans
    // are the ones it planned before it recorded them.)
    const auto planned = std::count_if(tp.legs.begin(), tp.legs.end(),
                                       [](const Leg& l) { return l.purpose != "make way"; });
    o.seed = opt.motion.seed * 31 + static_cast<std::uint64_t>(planned);
    if (!opt.centralized || tp.sequence.size() < 2)
    {
      const std::size_t a = motions.at(0).arm;
      const std::vector<double> from = cw.configuration(collision_arm_[a]);
      const ArmPlanner local(cw, collision_arm_[a]);
      if (straight_known && !motion_)
      {
        r = PlanResult();
        r.code = PlanCode::SUCCESS;
        r.path = {from, motions[0].goal};
        r.trajectory = local.timeParameterize(r.path, o);
        r.planning_time = 1e-3 * ms(tm, Clock::now());
      }
      else
        r = motion_ ? motion_(a, from, motions[0].goal, o) : local.plan(from, motions[0].goal, o);
      motions[0].result = r;
    }
    else
    {
      std::vector<int> arms;
      std::vector<double> start, goal;
      std::vector<std::size_t> offsets(motions.size(), 0);
      std::size_t offset = 0;
      for (int n : tp.sequence)
      {
        const int c = collision_arm_[n];
        const auto& q_now = cw.configuration(c);
        const std::vector<double>* q_goal = &q_now;
        for (std::size_t k = 0; k < motions.size(); ++k)
          if (motions[k].arm == static_cast<std::size_t>(n))
          {
            offsets[k] = offset;
            q_goal = &motions[k].goal;
          }
        arms.push_back(c);
        start.insert(start.end(), q_now.begin(), q_now.end());
        goal.insert(goal.end(), q_goal->begin(), q_goal->end());
        offset += q_now.size();
      }
      r = CompositePlanner(cw, arms).plan(start, goal, o);
      // Arm n's part of the composite path and trajectory (its values from `from` on).
      const auto partOf = [&](std::size_t n, std::size_t from) {
        PlanResult part = r;
        part.trajectory.joint_names = world_.arms()[n].chain->jointNames();
        const auto b = static_cast<long>(from), e = static_cast<long>(from + part.trajectory.joint_names.size());
        for (auto& x : part.path)
          x = std::vector<double>(x.begin() + b, x.begin() + e);
        for (auto& x : part.trajectory.q)
          x = std::vector<double>(x.begin() + b, x.begin() + e);
        return part;
      };
      for (std::size_t k = 0; k < motions.size() && r.ok(); ++k)
        motions[k].result = partOf(motions[k].arm, offsets[k]);
      // An arm without a goal may still move on the way (out of another's way, and back):
      // its part is a leg too ("make way", holding the object if it does), at the same
      // time, so that the plan runs as it was planned.
      offset = 0;
      for (std::size_t i = 0; i < tp.sequence.size() && r.ok(); ++i)
      {
        const auto n = static_cast<std::size_t>(tp.sequence[i]);
        const std::size_t from = offset;
        offset += cw.configuration(arms[i]).size();
        if (std::any_of(motions.begin(), motions.end(), [&](const Motion& m) { return m.arm == n; }))
          continue;
        PlanResult part = partOf(n, from);
        part.planning_time = 0.0;  // (counted with the leg whose motion it shares)
        bool moves = false;
        for (const auto& x : part.trajectory.q)
          for (std::size_t j = 0; j < x.size() && !moves; ++j)
            moves = std::abs(x[j] - part.trajectory.q.front()[j]) > 1e-12;
        if (!moves)
          continue;
        Obstacle held;
        const bool holds = cw.heldObject(arms[i], held);
        addLeg(n, holds ? Leg::TRANSFER : Leg::TRANSIT, "make way", part,
               holds ? held.pose : Eigen::Isometry3d::Identity(), false);
      }
    }
    t_motion += ms(tm, Clock::now());
    return r.ok();
  };
  auto move = [&](std::size_t a, const std::vector<double>& goal_q, PlanResult& r, bool straight_known = false) {
    std::vector<Motion> one{{a, goal_q, {}}};
    const bool ok = moveAll(one, r, straight_known);
    if (ok)
      r = one[0].result;
    return ok;
  };
  // The tool poses that hold the object at object_pose with the tool at tool_in_object,
  // the object upright or upside down.
  auto bothWays = [](const Eigen::Isometry3d& object_pose, const Eigen::Isometry3d& tool_in_object) {
    Eigen::Isometry3d flipped = object_pose;
    flipped.linear() = flipped.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    return std::vector<Eigen::Isometry3d>{object_pose * tool_in_object, flipped * tool_in_object};
  };
  // IK for arm a holding the object at object_pose with its tool at tool_in_object
  // (or with the object upside down).
  auto solveTool = [&](std::size_t a, const Eigen::Isometry3d& object_pose, const Eigen::Isometry3d& tool_in_object,
                       std::vector<double>& q, const std::function<bool(const std::vector<double>&)>& accept = {}) {
    const auto tm = Clock::now();
    const ArmPlanner p(cw, collision_arm_[a]);
    const bool found =
        p.ik(bothWays(object_pose, tool_in_object), cw.configuration(collision_arm_[a]), ikOptions(a), q, accept);
    t_motion += ms(tm, Clock::now());
    t_ik += ms(tm, Clock::now());
    return found;
  };

  // What the object at `pose` touches, or nearly (5 mm), the arms aside: the table it
  // stands on.
  auto supports = [&](const Eigen::Isometry3d& pose) {
    Shape grown = body->shape;
    for (double& d : grown.dimensions)
      d += 0.005;
    std::vector<std::string> out;
    for (const auto& hit : cw.shapeContacts(grown, pose, false))
      if (hit != owner)
        out.push_back(hit);
    return out;
  };
  auto allowSupports = [&](const std::vector<std::string>& sup, bool on) {
    for (const auto& o : sup)
      if (o.rfind("obstacle/", 0) == 0 || o.rfind("object/", 0) == 0 || o == "octree")
        cw.allow(owner, o, on);
  };
  // The arm's configuration with its tool 10 cm further along `dir` (world frame, unit),
  // or 5 cm when that is out of reach or in collision (or the first of `distances` [m]
  // that is not), near `from`, such that the straight joint move between the two moves
  // the tool straight: at its quarters, within 2 cm of the line and turned by at most
  // 0.2 rad (an IK solution across a wrist flip would sweep the gripper around). The IK
  // starts from `from` only: a solution from a random seed is hardly ever on the line
  // (on the cereal task, random seeds were 2.7 of the 3.9 ms its IK took).
  auto shifted = [&](std::size_t a, const std::vector<double>& from, const Eigen::Vector3d& dir,
                     std::vector<double>& q_to, const std::vector<double>& distances = {0.10, 0.05}) {
    const int c = collision_arm_[a];
    IkOptions ik = ikOptions(a);
    ik.free_roll = false;
    ik.restarts = 0;
    ik.collision_free = false;  // checked in `along`
    const Eigen::Isometry3d t0 = cw.toolPose(c, from);
    for (const double d : distances)
    {
      Eigen::Isometry3d t = t0;
      t.translation() += d * dir;
      const auto along = [&](const std::vector<double>& q) {
        std::vector<double> x(q.size());
        for (const double f : {0.25, 0.5, 0.75})
        {
          for (std::size_t j = 0; j < q.size(); ++j)
            x[j] = from[j] + f * (q[j] - from[j]);
          const Eigen::Isometry3d tx = cw.toolPose(c, x);
          const Eigen::Vector3d off = tx.translation() - t0.translation();
          if ((off - off.dot(dir) * dir).norm() > 0.02 ||
              Eigen::AngleAxisd(t0.linear().transpose() * tx.linear()).angle() > 0.2)
            return false;
        }
        return !cw.inCollision(c, q);
      };
      if (ArmPlanner(cw, c).ik({t}, from, ik, q_to, along))
        return true;
    }
    return false;
  };
  auto above = [&](std::size_t a, const std::vector<double>& from, std::vector<double>& q_up) {
    return shifted(a, from, Eigen::Vector3d::UnitZ(), q_up);
  };
  // Grippers touch the object only on straight moves along their approach: arm a's
  // configuration `q_off` with its tool 10 (or 5) cm (or `distances`) from where it is at
  // `q` along `away` (world frame, unit), clear of the object, and a straight move
  // between the two that is free with the gripper touching the object. In the world as
  // it is; leaves the gripper allowed to touch the object. False when there is none.
  // With a `partner` arm at a handoff, its gripper is the object's too: clear of a at
  // q_off, free to touch it on the way (and left so).
  auto offObject = [&](std::size_t a, const std::vector<double>& q, const Eigen::Vector3d& away,
                       std::vector<double>& q_off, const std::vector<double>& distances = {0.10, 0.05},
                       int partner = -1) {
    allowGripper(a, true);
    if (planar(a))
      return false;  // a planar arm's IK is position only: no straight approach to offer
    const int c = collision_arm_[a];
    allowGripper(a, false);
    allowPartner(a, partner, false);
    bool ok = shifted(a, q, away, q_off, distances);
    allowGripper(a, true);
    allowPartner(a, partner, true);
    const auto tm = Clock::now();
    ok = ok && ArmPlanner(cw, c).straightFree(q_off, q, opt.motion);
    t_motion += ms(tm, Clock::now());
    return ok;
  };
  // Against the tool's approach at q.
  auto back = [&](std::size_t a, const std::vector<double>& q) {
    return Eigen::Vector3d(-(cw.toolPose(collision_arm_[a], q).linear() * approach_[a]));
  };
  // Arm a, which has just let go of the object, goes home: straight off the object along
  // `away` first (20 cm, else 10 or 5: the further, the freer the way home), then home
  // with its gripper clear of it (or, when it cannot back off, home directly, its gripper
  // free to leave the object it touches). After a handoff, the same holds for the
  // receiver's gripper, `partner` (7 cm as well: see the receiver's approach).
  auto goHome = [&](std::size_t a, const Eigen::Vector3d& away, PlanResult& r, int partner = -1) {
    std::vector<double> q_off;
    const std::vector<double> distances =
        partner >= 0 ? std::vector<double>{0.20, 0.10, 0.07, 0.05} : std::vector<double>{0.20, 0.10, 0.05};
    if (offObject(a, cw.configuration(collision_arm_[a]), away, q_off, distances, partner) &&
        move(a, q_off, r, true))
    {
      addLeg(a, Leg::TRANSIT, "back off", r, Eigen::Isometry3d::Identity());
      allowGripper(a, false);
      allowPartner(a, partner, false);
    }
    const bool ok = move(a, home_[a], r);
    if (ok)
      addLeg(a, Leg::TRANSIT, "retreat", r, Eigen::Isometry3d::Identity());
    allowGripper(a, false);
    allowPartner(a, partner, false);
    return ok;
  };

  // Every arm of the sequence starts clear of everything but the object (its gripper
  // may touch that): one that starts in collision (with an obstacle that has appeared,
  // say) can move nowhere, and no handoff needs to be looked for.
  for (const int n : tp.sequence)
  {
    const std::size_t a = static_cast<std::size_t>(n);
    const int c = collision_arm_[a];
    const std::vector<double>& q_now = cw.configuration(c);
    allowGripper(a, true);
    const bool hit = cw.inCollision(c, q_now);
    const std::string note = hit ? cw.contactNote(c, q_now) : std::string();
    allowGripper(a, false);
    if (hit)
      return finish(TaskCode::START_IN_COLLISION, world_.arms()[a].id + " starts in collision" + note);
  }

  // Stage 2: the primitive tasks (Algorithm 2, lines 6-7).
  const std::size_t first = static_cast<std::size_t>(tp.sequence.front());
  stage("pick by " + world_.arms()[first].id);
  std::vector<double> q;
  PlanResult r;
  const int c_first = collision_arm_[first];
  allowGripper(first, true);
  // A grasp from which the arm can lift the object off its support (checked with the
  // object in the gripper, then put back).
  const auto sup = supports(start_pose);
  const bool lifts = !sup.empty() && !planar(first);
  std::vector<double> q_up, lift_from;  // the lift found, and the grasp it lifts from
  const auto liftable = [&](const std::vector<double>& q_grasp) {
    const std::vector<double> q_now = cw.configuration(c_first);
    cw.setConfiguration(c_first, q_grasp);
    cw.attach(c_first, object, body->shape, cw.toolPose(c_first, q_grasp).inverse() * start_pose);
    allowSupports(sup, true);
    const bool up = above(first, q_grasp, q_up);
    if (up)
      lift_from = q_grasp;
    allowSupports(sup, false);
    cw.detach(c_first, true);  // back where it stands
    allowGripper(first, true);  // the detach took the gripper's pairs back
    cw.setConfiguration(c_first, q_now);
    return up;
  };
  // The grasp's tool poses, in groups tried in turn: from any side (the roll about the
  // object's axis free), or, a box, across a side face (the fingers close on the two
  // faces beside it): first across the faces that leave it on the tool's axis, in front
  // of the palm, then across the others.
  const bool box = body->shape.type == Shape::BOX && !planar(first);
  const Eigen::Isometry3d side = toolInObject(first, -offset, 1.0, Eigen::Vector3d::UnitX());  // any side, rolled
  std::vector<std::vector<Eigen::Isometry3d>> grasp_groups;
  if (box)
  {
    std::vector<Eigen::Isometry3d> centred, off_axis;
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
    for (const Eigen::Vector3d& dir : {x, Eigen::Vector3d(-x), y, Eigen::Vector3d(-y)})
      for (const auto& t : bothWays(start_pose, toolInObject(first, -offset, 1.0, dir)))
        (halfDepth(dir) <= palm_gap_[first] ? centred : off_axis).push_back(t);
    for (auto* goals : {&centred, &off_axis})
      if (!goals->empty())
        grasp_groups.push_back(std::move(*goals));
  }
  else
    grasp_groups.push_back(bothWays(start_pose, side));
  // With @p fresh, from random seeds of its own (a search after one that found nothing
  // it took would otherwise go through the same seeds again).
  auto solvePick = [&](std::vector<double>& q, const std::function<bool(const std::vector<double>&)>& accept,
                       bool fresh = false) {
    const auto tm = Clock::now();
    const ArmPlanner p(cw, c_first);
    IkOptions ik = ikOptions(first);
    if (fresh)
      ik.seed += 0x9E3779B97F4A7C15ULL;
    ik.free_roll = !box;
    ik.roll_center = side.inverse().translation();  // about the object's axis: its origin, in the tool frame
    // In all, as for the two goals of any side; four times as many for the last search
    // (with the pringles of the MOVO scene moved by up to 10 cm, 1 grasp in 200 plans was
    // found after the 120th seed).
    const int attempts = (fresh ? 8 : 2) * ik.restarts;
    bool found = false;
    for (const auto& goals : grasp_groups)
    {
      ik.restarts = std::max(1, attempts / static_cast<int>(goals.size()));
      if ((found = p.ik(goals, cw.configuration(c_first), ik, q, accept)))
        break;
    }
    t_motion += ms(tm, Clock::now());
    t_ik += ms(tm, Clock::now());
    return found;
  };
  // The grasp: one with a clear straight approach of 10 cm when there is one (the arm
  // comes to it with its gripper clear of the object), else any.
  std::vector<double> q_pre, pre_for;  // the approach found, and the grasp it approaches
  const auto approachable = [&](const std::vector<double>& g) {
    const bool ok = (!lifts || liftable(g)) && offObject(first, g, back(first, g), q_pre, {0.10});
    if (ok)
      pre_for = g;
    return ok;
  };
  // (When both searches went through the same seeds, fanuc_a found no grasp of the tea
  // box on 13 of 5000 seeds, of the soup can on 1; since, on none.)
  bool pick_approach = !planar(first) && solvePick(q, approachable);
  if (pick_approach && pre_for != q)
    pick_approach = offObject(first, q, back(first, q), q_pre, {0.10});
  if (!pick_approach)
  {
    int grasps = 0;  // collision-free configurations that grasp the object
    const auto counted = [&](const std::vector<double>& g) {
      ++grasps;
      return !lifts || liftable(g);
    };
    if (!solvePick(q, counted, !planar(first)))
    {
      blocked.init.push_back(static_cast<int>(first));
      const std::string why =
          grasps == 0   ? "no collision-free configuration within its limits grasps it"
          : grasps == 1 ? "the one configuration that grasps it cannot lift it straight up"
                        : "of the " + std::to_string(grasps) +
                              " configurations that grasp it, none can lift it straight up";
      return finish(TaskCode::NO_IK_SOLUTION, "arm " + world_.arms()[first].id + " cannot grasp " + object +
                                                  (lifts ? " and lift it" : "") + ": " + why);
    }
    pick_approach = offObject(first, q, back(first, q), q_pre);
  }
  // To the grasp, the last of the way the straight approach (when there is one).
  allowGripper(first, !pick_approach);
  if (!move(first, pick_approach ? q_pre : q, r))
    return finish(taskCode(r.code), world_.arms()[first].id + " pick: " + r.message);
  addLeg(first, Leg::TRANSIT, "pick", r, Eigen::Isometry3d::Identity());
  allowGripper(first, true);
  if (pick_approach)
  {
    if (!move(first, q, r, true))
      return finish(taskCode(r.code), world_.arms()[first].id + " approach: " + r.message);
    addLeg(first, Leg::TRANSIT, "approach", r, Eigen::Isometry3d::Identity());
  }
  const Eigen::Isometry3d grasp_first = cw.toolPose(c_first, q).inverse() * start_pose;
  cw.attach(c_first, object, body->shape, grasp_first);
  tp.events.push_back({GraspEvent::GRASP, static_cast<int>(first), time});
  // Lift it off its support first (to where the grasp's check found, or 20 cm up when
  // the arm can go straight there: the handoffs that the giver then reaches in a
  // straight line are ones the receiver reaches straight too; over 50 MOVO plans the
  // receiver's straight moves failed on 0 of 50 handoffs checked, against 36 of 86 from
  // 10 cm up, and the meet-point stage took 1.64 ms instead of 2.01).
  if (lifts)
  {
    allowSupports(sup, true);
    if (lift_from != q && !above(first, q, q_up))
    {
      blocked.init.push_back(static_cast<int>(first));
      return finish(TaskCode::NO_IK_SOLUTION, world_.arms()[first].id + " cannot lift " + object);
    }
    std::vector<double> q_high;
    if (shifted(first, q, Eigen::Vector3d::UnitZ(), q_high, {0.20}))
      q_up = q_high;
    if (!move(first, q_up, r))
      return finish(taskCode(r.code), world_.arms()[first].id + " lift: " + r.message);
    addLeg(first, Leg::TRANSFER, "lift", r, grasp_first);
    allowSupports(sup, false);
  }

  Eigen::Isometry3d holding = grasp_first;
  for (std::size_t k = 0; k + 1 < tp.sequence.size(); ++k)
  {
    const std::size_t a = static_cast<std::size_t>(tp.sequence[k]);
    const std::size_t b = static_cast<std::size_t>(tp.sequence[k + 1]);
    stage("handoff " + world_.arms()[a].id + " -> " + world_.arms()[b].id);
    const int ca = collision_arm_[a], cb = collision_arm_[b];
    const auto tm = Clock::now();
    const auto& na = world_.graph().nodes()[tp.sequence[k]];
    const auto& nb = world_.graph().nodes()[tp.sequence[k + 1]];
    HandoffOptions ho = opt.handoff;
    ho.orientation = !planar(a) && !planar(b);
    ho.giver_approach = approach_[a];
    ho.giver_lateral = lateralOf(a);
    ho.seed = opt.motion.seed;
    // The giver goes home after the handoff: its IK also starts from there (not for
    // planar arms: on the planar scenes it found the same handoffs, 0.1 ms later each).
    if (!planar(a))
      ho.giver_home = home_[a];
    ho.giver_reach = {na.center, na.arm.sphere.radius, na.arm.sphere.inner};
    ho.receiver_reach = {nb.center, nb.arm.sphere.radius, nb.arm.sphere.inner};
    if (ho.orientation)
    {
      // The receiver takes the other end, from the other side.
      const Eigen::Isometry3d giver_in_object = holding.inverse();
      const double s = giver_in_object.translation().z();
      const double sigma = (giver_in_object.linear() * lateralOf(a)).z() > 0 ? 1.0 : -1.0;
      Eigen::Vector3d dir = giver_in_object.linear() * approach_[a];
      dir.z() = 0.0;
      dir = dir.norm() > 1e-9 ? dir.normalized() : Eigen::Vector3d::UnitX();
      ho.receiver_in_giver = giver_in_object.inverse() * toolInObject(b, -s, -sigma, -dir);
    }
    allowGripper(b, true);
    // Of the candidates as clear as each other, those nearer the disc's centre and the
    // receiver's gripper first: over 50 seeds, the cereal planned in 7.8 ms instead of
    // 10.1 and ran 47.7 s instead of 53.0, pack_soup 6.3 ms instead of 7.2 (45.1 s instead
    // of 48.9), the planar six-arm case ran 26.5 s instead of 31.2; the MOVO handoff as
    // before. Planar arms, nearest the receiver's gripper alone: the rows of planar arms
    // planned 3.8 times faster (8 arms: 1.21 ms instead of 4.58, 20 seeds), the planar
    // scenes as fast or faster; spatial arms did worse so (the fenced rows of 5 to 8 arms
    // took twice as long at the 95th percentile).
    const Eigen::Vector3d receiver_tool = cw.toolPose(cb, cw.configuration(cb)).translation();
    const bool in_plane = planar(a) && planar(b);
    const bool sampled = opt.centralized && opt.sampled_handoffs > 0;  // (the baseline's own draws instead)
    const auto candidates =
        sampled ? std::vector<Eigen::Vector3d>()
                : meetPointCandidates(cw, na.center, na.arm.sphere.radius, nb.center, nb.arm.sphere.radius,
                                      ho.candidates, in_plane, &receiver_tool, in_plane ? 0.0 : 1.0);
    if (planar(a) || planar(b))
      ho.position_tolerance = 5e-3;
    // The receiver's gripper may touch the object and the giver's gripper, or not.
    const auto receiverTouches = [&](bool on) {
      allowGripper(b, on);
      allowHands(a, b, on);
    };
    // The receiver takes the object with a straight approach, from `pre` (its gripper
    // clear of the object there and on the way to it), when it can; else it goes
    // straight to the handoff, its gripper free to touch the object. With the giver at
    // the handoff. (Found once per handoff.)
    std::map<std::vector<double>, std::vector<double>> pre_of;  // receiver_q -> pre, or empty
    const auto receiverPre = [&](const HandoffSolution& sol) -> const std::vector<double>& {
      auto it = pre_of.find(sol.receiver_q);
      if (it == pre_of.end())
      {
        const std::vector<double> qa_now = cw.configuration(ca);
        cw.setConfiguration(ca, sol.giver_q);
        std::vector<double> pre;
        // (7 cm as well: the MOVO's fingertips still touch the giver's 6 cm back, and
        // its wrist folds onto its forearm 8 cm back.)
        if (!offObject(b, sol.receiver_q, back(b, sol.receiver_q), pre, {0.10, 0.07, 0.05}, static_cast<int>(a)))
          pre.clear();
        cw.setConfiguration(ca, qa_now);
        it = pre_of.emplace(sol.receiver_q, pre).first;
      }
      return it->second;
    };
    // Of the feasible handoffs, one that both arms reach in a straight line is taken
    // first when there is one (the giver with the receiver where it is, the receiver
    // with the giver at the handoff, to where it approaches from): no search, and
    // shorter motions. Until the receiver approaches, its gripper stays clear of the
    // object. (Where the two arms are before the handoff; solveHandoff puts them back there.)
    const std::vector<double> qa_before = cw.configuration(ca), qb_before = cw.configuration(cb);
    // (The solver lets the grippers touch; each move here keeps them as the plan will.)
    const auto straight = [&](const HandoffSolution& sol) {
      receiverTouches(false);
      bool ok = ArmPlanner(cw, ca).straightFree(qa_before, sol.giver_q, opt.motion);
      receiverTouches(true);
      if (!ok)
        return false;
      const std::vector<double>& pre = receiverPre(sol);
      receiverTouches(pre.empty());
      cw.setConfiguration(ca, sol.giver_q);
      ok = ArmPlanner(cw, cb).straightFree(qb_before, pre.empty() ? sol.receiver_q : pre, opt.motion);
      cw.setConfiguration(ca, qa_before);
      receiverTouches(true);
      return ok;
    };
    const Handoff h = sampled ? sampleHandoff(cw, ca, cb, ho, opt.sampled_handoffs, 10000)
                              : solveHandoff(cw, ca, cb, candidates, ho, straight);
    t_meet += ms(tm, Clock::now());
    const std::pair<int, int> handoff(static_cast<int>(a), static_cast<int>(b));
    if (!h.ok)
    {
      blocked.handoffs.push_back(handoff);
      return finish(TaskCode::NO_MEET_POINT, "no feasible handoff between " + world_.arms()[a].id + " and " +
                                                 world_.arms()[b].id + " (" + h.why() + ")");
    }
    // The giver brings the object and the receiver comes to take it, grippers facing;
    // when the receiver stands in the giver's way, it goes first (prioritised planning).
    // When the arms cannot get to a handoff, the next one is tried. The grippers may
    // touch each other on the moves where the receiver's may touch the object (each
    // move sets it; the giver's way home leaves it forbidden).
    const HandoffSolution* chosen = nullptr;
    std::string failure;
    const std::size_t legs_before = tp.legs.size();
    const double time_before = time;
    TaskCode code = TaskCode::NO_MEET_POINT;
    for (const auto& sol : h.solutions)
    {
      const std::vector<double>& pre = receiverPre(sol);
      receiverTouches(false);  // (as the giver comes)
      const bool receiver_first = cw.inCollision(ca, sol.giver_q);
      const bool approach = !pre.empty();
      const std::vector<double>& receive_q = approach ? pre : sol.receiver_q;
      bool moved = true;
      if (opt.centralized)
      {
        // Both arms to the handoff at once, in the composite space.
        receiverTouches(!approach);
        std::vector<Motion> both{{a, sol.giver_q, {}}, {b, receive_q, {}}};
        if ((moved = moveAll(both, r)))
        {
          addLeg(a, Leg::TRANSFER, "to meet point", both[0].result, holding, false);
          addLeg(b, Leg::TRANSIT, "receive", both[1].result, Eigen::Isometry3d::Identity());
        }
        else
        {
          failure = world_.arms()[a].id + " and " + world_.arms()[b].id + " to the handoff: " + r.message;
          code = taskCode(r.code);
        }
      }
      // A preferred handoff's two straight moves were checked in this order, the giver
      // first (it was free of the receiver where that is), in the world as it is now.
      const bool straight_known = sol.preferred && !receiver_first;
      for (int step = 0; step < 2 && moved && !opt.centralized; ++step)
      {
        const bool giver_now = (step == 0) != receiver_first;
        // The receiver's gripper keeps clear of the object but for its last straight move
        // onto it (without an approach: all of its way, and then while it waits there).
        receiverTouches(!approach && (!giver_now || receiver_first));
        if (giver_now && (moved = move(a, sol.giver_q, r, straight_known)))
          addLeg(a, Leg::TRANSFER, "to meet point", r, holding);
        else if (!giver_now && (moved = move(b, receive_q, r, straight_known)))
          addLeg(b, Leg::TRANSIT, "receive", r, Eigen::Isometry3d::Identity());
        if (!moved)
        {
          failure = world_.arms()[giver_now ? a : b].id + (giver_now ? " to the meet point: " : " to receive: ") +
                    r.message;
          code = taskCode(r.code);
        }
      }
      receiverTouches(true);
      // The approach (checked with the giver at the handoff, where it is now).
      if (moved && approach)
      {
        if ((moved = move(b, sol.receiver_q, r, true)))
          addLeg(b, Leg::TRANSIT, "approach", r, Eigen::Isometry3d::Identity());
        else
        {
          failure = world_.arms()[b].id + " approach: " + r.message;
          code = taskCode(r.code);
        }
      }
      if (moved)
      {
        chosen = &sol;
        break;
      }
      // Back to where the arms were, for the next handoff.
      tp.legs.resize(legs_before);
      time = time_before;
      cw.setConfiguration(ca, qa_before);
      cw.setConfiguration(cb, qb_before);
    }
    if (!chosen)
    {
      blocked.handoffs.push_back(handoff);
      return finish(code, failure + " (" + std::to_string(h.solutions.size()) + " handoffs tried)");
    }
    const HandoffSolution& hs = *chosen;
    const Eigen::Isometry3d object_pose = cw.toolPose(ca, hs.giver_q) * holding;
    tp.meet_points.push_back(object_pose.translation());
    cw.detach(ca, false);
    holding = cw.toolPose(cb, hs.receiver_q).inverse() * object_pose;
    cw.attach(cb, object, body->shape, holding);
    tp.events.push_back({GraspEvent::GRASP, static_cast<int>(b), time});
    tp.events.push_back({GraspEvent::RELEASE, static_cast<int>(a), time});
    // The giver goes home, backing off against its approach first.
    if (!goHome(a, back(a, hs.giver_q), r, static_cast<int>(b)))
      return finish(taskCode(r.code), world_.arms()[a].id + " retreat: " + r.message);
  }

  const std::size_t last = static_cast<std::size_t>(tp.sequence.back());
  stage("place by " + world_.arms()[last].id);
  const int cl = collision_arm_[last];
  // When the last arm cannot carry the object to the goal, another arm may carry it part
  // of the way: one that picks and hands it over (the arm alone), or the last arm
  // handed it elsewhere (a sequence without this handoff).
  const auto carryBlocked = [&] {
    if (tp.sequence.size() == 1)
      blocked.init.push_back(tp.sequence[0]);
    else
      blocked.handoffs.emplace_back(tp.sequence[tp.sequence.size() - 2], tp.sequence.back());
  };
  // Place: the tool where the held object sits at the goal (any turn about the
  // vertical), reached from just above it; a planar arm puts it down where it is.
  if (planar(last))
  {
    if (!solveTool(last, goal, holding.inverse(), q))
    {
      blocked.goal.push_back(static_cast<int>(last));
      return finish(TaskCode::NO_IK_SOLUTION, "arm " + world_.arms()[last].id + " cannot place " + object +
                                                  " at the goal: " + kNoPlace);
    }
    if (!move(last, q, r))
    {
      carryBlocked();
      return finish(taskCode(r.code), world_.arms()[last].id + " place: " + r.message);
    }
    addLeg(last, Leg::TRANSFER, "place", r, holding);
  }
  else
  {
    // The arm at the goal with the object resting on its support, and just above it,
    // clear of the support, from where it lowers the object straight down onto it (a
    // place whose way down is blocked, by a box beside the goal, is passed over).
    const std::vector<double> here = cw.configuration(cl);
    const std::vector<std::string> sup = supports(goal);
    const ArmPlanner p(cw, cl);
    std::vector<double> q_up;
    IkOptions ik = ikOptions(last);
    ik.then = home_[last];                   // where it goes after the place
    ik.roll_center = holding.translation();  // turning the object about its own axis
    // Four times the other searches' random restarts: the places that only random seeds
    // find are often found late, and a place missed ends the sequence (with the objects
    // and goals of the MOVO and grocery scenes moved by up to 10 cm, 5 seeds each, 2
    // places in 650 plans were found after the 120th seed; goals that 480 seeds do not
    // reach, 8000 did not either).
    ik.restarts *= 4;
    allowSupports(sup, true);
    const auto tm = Clock::now();
    int holds = 0;  // collision-free configurations that hold the object at the goal
    const bool found = p.ik(bothWays(goal, holding.inverse()), here, ik, q, [&](const std::vector<double>& q_place) {
      ++holds;
      allowSupports(sup, false);  // above the goal, clear of the support too
      const bool up = above(last, q_place, q_up);
      allowSupports(sup, true);
      return up && p.straightFree(q_up, q_place, opt.motion);
    });
    allowSupports(sup, false);
    t_motion += ms(tm, Clock::now());
    t_ik += ms(tm, Clock::now());
    if (!found)
    {
      blocked.goal.push_back(static_cast<int>(last));
      const std::string why =
          holds == 0   ? kNoPlace
          : holds == 1 ? "the one configuration that holds it there cannot lower it straight onto the goal"
                       : "of the " + std::to_string(holds) +
                             " configurations that hold it there, none can lower it straight onto the goal";
      return finish(TaskCode::NO_IK_SOLUTION,
                    "arm " + world_.arms()[last].id + " cannot place " + object + " at the goal: " + why);
    }
    if (!move(last, q_up, r))
    {
      carryBlocked();
      return finish(taskCode(r.code), world_.arms()[last].id + " to the goal: " + r.message);
    }
    addLeg(last, Leg::TRANSFER, "to goal", r, holding);
    allowSupports(sup, true);
    if (!move(last, q, r, true))
      return finish(taskCode(r.code), world_.arms()[last].id + " place: " + r.message);
    addLeg(last, Leg::TRANSFER, "place", r, holding);
    allowSupports(sup, false);
  }
  const Eigen::Isometry3d put_down = cw.detach(cl, true);
  tp.events.push_back({GraspEvent::RELEASE, static_cast<int>(last), time});
  // Home, backing off against its approach first (the grasp is from the side).
  if (!goHome(last, back(last, cw.configuration(cl)), r))
    return finish(taskCode(r.code), world_.arms()[last].id + " retreat: " + r.message);

  tp.object_end = put_down;
  if (opt.overlap && !opt.centralized)
  {
    const auto tm = Clock::now();
    overlapLegs(tp);
    t_motion += ms(tm, Clock::now());
  }
  return finish(TaskCode::SUCCESS, std::to_string(tp.sequence.size()) + " arms, " +
                                       std::to_string(tp.meet_points.size()) + " handoffs, " +
                                       std::to_string(tp.legs.size()) + " legs");
}

namespace
{
/// One arm's legs on a plan's clock, in time order.
struct ArmTimeline
{
  int collision_arm = -1;
  std::vector<double> start_q;  ///< before its first leg
  std::vector<const Leg*> legs;
  std::vector<double> starts;   ///< [s], one per leg

  std::vector<double> at(double t) const
  {
    const auto k = static_cast<std::size_t>(std::upper_bound(starts.begin(), starts.end(), t) - starts.begin());
    return k == 0 ? start_q : legs[k - 1]->trajectory.at(t - starts[k - 1]);
  }
  bool movesIn(double t0, double t1) const
  {
    for (std::size_t k = 0; k < legs.size(); ++k)
      if (starts[k] < t1 - 1e-9 && starts[k] + legs[k]->trajectory.duration() > t0 + 1e-9)
        return true;
    return false;
  }
  /// How far each joint gets from @p q over [t0, t1]: the most of |q_j(s) - q_j|
  /// (the trajectories are linear between their points).
  std::vector<double> excursion(double t0, double t1, const std::vector<double>& q) const
  {
    std::vector<double> most(q.size(), 0.0);
    const auto widen = [&](const std::vector<double>& x) {
      for (std::size_t j = 0; j < q.size(); ++j)
        most[j] = std::max(most[j], std::abs(x[j] - q[j]));
    };
    widen(at(t0));
    widen(at(t1));
    for (std::size_t k = 0; k < legs.size(); ++k)
    {
      const Trajectory& tr = legs[k]->trajectory;
      if (starts[k] >= t1 || starts[k] + tr.duration() <= t0)
        continue;
      auto p = std::upper_bound(tr.t.begin(), tr.t.end(), t0 - starts[k]);
      for (; p != tr.t.end() && *p + starts[k] < t1; ++p)
        widen(tr.q[static_cast<std::size_t>(p - tr.t.begin())]);
    }
    return most;
  }
};

/// An arm in a certified space-time check: where its timeline has it, and how far its
/// parts may get from there (its world channels, with what it holds then).
struct Mover
{
  const ArmTimeline* tl = nullptr;
  int arm = -1;  ///< collision world
  std::vector<SweepChannel> channels;

  /// Per channel: how far its parts may get over [t0, t1] from where they are at @p q.
  std::vector<double> reach(double t0, double t1, const std::vector<double>& q) const
  {
    const std::vector<double> dq = tl->excursion(t0, t1, q);
    std::vector<double> out(channels.size(), 1e-6);  // (a touch is found at once)
    for (std::size_t c = 0; c < channels.size(); ++c)
      if (channels[c].world)  // (the parts' own)
        for (std::size_t j = 0; j < dq.size(); ++j)
          out[c] += channels[c].radii[j] * dq[j];
    return out;
  }
};

/// The certified space-time check over [t0, t1], with the world's objects and what the
/// arms hold as they are throughout: that no part of an arm of @p mine meets one of an
/// arm of @p theirs, nor the arm of each pair of @p loose its free object. Over a span,
/// every part of an arm stays within its channel's radii times the joints' excursions
/// from where they are at the middle (CollisionWorld::sweepChannels); two parts whose
/// distance there is more than that of both cannot meet in the span. Spans of at most
/// @p piece [s] are checked so; the pairs that are not cleared, again on each half of
/// the span, and so on; a pair not cleared on a span of 1 ms, or that touches, is a
/// clash. (On the MOVO handoff, spans of 0.1 s took a third of the work of spans from
/// event to event, whose first halvings clear almost no pair.) Leaves the movers where
/// they are at some time of the span.
bool clearOver(CollisionWorld& cw, const std::vector<Mover>& mine, const std::vector<Mover>& theirs,
               const std::vector<std::pair<const Mover*, std::string>>& loose, double t0, double t1, double piece)
{
  constexpr double MIN_SPAN = 1e-3;  // [s]
  std::vector<const Mover*> all;
  for (const auto* group : {&mine, &theirs})
    for (const Mover& m : *group)
      all.push_back(&m);
  const auto index = [&](const Mover* m) {
    return static_cast<std::size_t>(std::find(all.begin(), all.end(), m) - all.begin());
  };
  struct Pair
  {
    std::size_t a, b;           // movers; b == all.size(): a's loose object
    const std::string* object;  // (then)
    CollisionWorld::PartGap gap;
  };
  std::function<bool(double, double, const std::vector<Pair>*)> clear = [&](double s0, double s1,
                                                                            const std::vector<Pair>* pairs) {
    const double sm = 0.5 * (s0 + s1);
    std::vector<std::vector<double>> reach;
    for (const Mover* m : all)
    {
      const std::vector<double> q = m->tl->at(sm);
      cw.setConfiguration(m->arm, q);
      reach.push_back(m->reach(s0, s1, q));
    }
    std::vector<Pair> near;
    if (!pairs)
    {
      for (std::size_t a = 0; a < mine.size(); ++a)
        for (std::size_t b = mine.size(); b < all.size(); ++b)
          for (const auto& g : cw.nearParts(all[a]->arm, all[b]->arm, reach[a], reach[b]))
            near.push_back({a, b, nullptr, g});
      for (const auto& [m, object] : loose)
        for (const auto& g : cw.nearObject(m->arm, object, reach[index(m)]))
          near.push_back({index(m), all.size(), &object, g});
    }
    else
      for (Pair p : *pairs)
      {
        const auto ra = static_cast<std::size_t>(p.gap.channel_a);
        const bool object = p.b == all.size();
        const double cap = reach[p.a][ra] + (object ? 0.0 : reach[p.b][static_cast<std::size_t>(p.gap.channel_b)]);
        p.gap.distance = cw.partDistance(all[p.a]->arm, p.gap.part_a, object ? -1 : all[p.b]->arm, p.gap.part_b,
                                         object ? *p.object : std::string(), cap);
        if (p.gap.distance < cap)
          near.push_back(p);
      }
    for (const Pair& p : near)
      if (p.gap.distance <= 0.0)
        return false;
    if (near.empty())
      return true;
    if (s1 - s0 < MIN_SPAN)
      return false;
    return clear(s0, sm, &near) && clear(sm, s1, &near);
  };
  for (double s = t0; s < t1 - 1e-9; s += piece)
    if (!clear(s, std::min(s + piece, t1), nullptr))
      return false;
  return true;
}
}  // namespace

void ManipulationPlanner::overlapLegs(TaskPlan& tp)
{
  std::vector<Leg>& legs = tp.legs;
  const std::size_t n = legs.size();
  // The legs that only move an arm: the receiver's to where it approaches from, and an
  // arm's way home after it backed off the object (their grippers kept clear of it).
  std::vector<bool> free(n, false);
  for (std::size_t k = 0; k < n; ++k)
  {
    std::ptrdiff_t prev = -1, next = -1;
    for (std::size_t j = 0; j < n; ++j)
      if (legs[j].arm == legs[k].arm)
      {
        if (j < k)
          prev = static_cast<std::ptrdiff_t>(j);
        else if (j > k && next < 0)
          next = static_cast<std::ptrdiff_t>(j);
      }
    free[k] = (legs[k].purpose == "receive" && next >= 0 && legs[next].purpose == "approach") ||
              (legs[k].purpose == "retreat" && prev >= 0 && legs[prev].purpose == "back off");
  }
  // Each event comes at the end of a leg (the last that ends then); a grasp holds the
  // object as the arm's next transfer leg does.
  struct Event
  {
    GraspEvent::Kind kind;
    int arm;
    std::size_t after;  // leg
    Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  };
  std::vector<Event> events;
  for (const auto& ev : tp.events)
  {
    std::ptrdiff_t after = -1;
    for (std::size_t k = 0; k < n; ++k)
      if (std::abs(legs[k].end() - ev.time) < 1e-9)
        after = static_cast<std::ptrdiff_t>(k);
    if (after < 0)
      return;  // (not a plan of one arm at a time: left as it is)
    Event e{ev.kind, ev.arm, static_cast<std::size_t>(after)};
    for (std::size_t k = e.after + 1; k < n && ev.kind == GraspEvent::GRASP; ++k)
      if (legs[k].arm == ev.arm && legs[k].kind == Leg::TRANSFER)
      {
        e.grasp = legs[k].grasp;
        break;
      }
    events.push_back(e);
  }
  CollisionWorld& cw = *collision_;
  reset();
  const BodySpec* body = world_.scene().object(tp.object);
  const Eigen::Isometry3d& start_pose = tp.object_start;
  const Eigen::Isometry3d& put_down = tp.object_end;  // where the object rests after the last release

  std::map<int, ArmTimeline> arms;  // World arm -> its legs placed so far
  for (const auto& leg : legs)
    if (!arms.count(leg.arm))
    {
      ArmTimeline& a = arms[leg.arm];
      a.collision_arm = collision_arm_[static_cast<std::size_t>(leg.arm)];
      a.start_q = leg.trajectory.q.front();
    }
  std::vector<double> start(n, 0.0);
  std::vector<bool> placed(n, false);
  const auto placedEnd = [&](std::size_t k) { return start[k] + legs[k].trajectory.duration(); };
  // The object at time t, with the events of the legs placed: its holder (-1: none) and
  // grasp, or where it rests.
  const auto objectAt = [&](double t, Eigen::Isometry3d& pose) {
    int holder = -1;
    bool grasped = false;
    pose = start_pose;
    for (const auto& e : events)
    {
      if (!placed[e.after] || placedEnd(e.after) > t + 1e-9)
        break;  // (events keep their order)
      if (e.kind == GraspEvent::GRASP)
      {
        holder = e.arm;
        pose = e.grasp;
        grasped = true;
      }
      else if (e.arm == holder)
        holder = -1;
    }
    if (holder < 0 && grasped)
      pose = put_down;
    return holder;
  };
  // Leg k placed at start[k], before `until` (when the legs placed before it end): the
  // certified space-time check (clearOver) of its arm over [start[k], until] against the
  // arms that move then and, for a leg that only moves an arm, the object where it is
  // (held: its holder too), span by span between the events.
  const auto clash = [&](std::size_t k, double until) {
    const int mine = legs[k].arm;
    std::set<int> others;
    for (const auto& [a, tl] : arms)
      if (a != mine && tl.movesIn(start[k], until))
        others.insert(a);
    // The spans between the events, and whoever holds the object in each.
    std::vector<double> cuts{start[k]};
    for (const auto& e : events)
      if (placed[e.after] && placedEnd(e.after) > start[k] + 1e-9 && placedEnd(e.after) < until - 1e-9)
        cuts.push_back(placedEnd(e.after));
    cuts.push_back(until);
    Eigen::Isometry3d pose;
    if (free[k])
      for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
      {
        const int h = objectAt(cuts[s] + 1e-9, pose);
        if (h >= 0 && h != mine)
          others.insert(h);
      }
    if (others.empty() && !free[k])
      return false;
    std::vector<Mover> me{{&arms.at(mine), arms.at(mine).collision_arm, {}}}, them;
    for (int a : others)
      them.push_back({&arms.at(a), arms.at(a).collision_arm, {}});
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
    {
      // The object as it is in this span.
      const int holder = objectAt(cuts[s] + 1e-9, pose);
      for (const auto& [a, tl] : arms)
        if (cw.holding(tl.collision_arm))
          cw.detach(tl.collision_arm, false);
      cw.removeObject(tp.object);
      if (holder >= 0)
        cw.attach(arms.at(holder).collision_arm, tp.object, body->shape, pose);
      else
        cw.addObject({tp.object, body->shape, pose});
      for (auto* group : {&me, &them})
        for (Mover& m : *group)
          m.channels = cw.sweepChannels(m.arm);
      std::vector<std::pair<const Mover*, std::string>> loose;
      if (free[k] && holder < 0)
        loose.emplace_back(&me[0], tp.object);
      if (!clearOver(cw, me, them, loose, cuts[s], cuts[s + 1], 0.1))
        return true;
    }
    return false;
  };

  for (std::size_t k = 0; k < n; ++k)
  {
    ArmTimeline& tl = arms.at(legs[k].arm);
    double ready = tl.legs.empty() ? 0.0 : tl.starts.back() + tl.legs.back()->trajectory.duration();
    double after_all = 0.0, others_done = 0.0;  // the legs before, those that are not free
    for (std::size_t j = 0; j < k; ++j)
    {
      after_all = std::max(after_all, placedEnd(j));
      if (!free[j])
        others_done = std::max(others_done, placedEnd(j));
    }
    if (!free[k])
      ready = std::max(ready, others_done);
    else if (legs[k].purpose == "receive")
      // Just in time for its approach, which waits for those: no sooner, so that the
      // receiver is not in the way longer than it needs (and the check spans no more).
      ready = std::max(ready, others_done - legs[k].trajectory.duration());
    start[k] = ready;
    placed[k] = true;
    tl.legs.push_back(&legs[k]);
    tl.starts.push_back(ready);
    if (ready < after_all - 1e-9 && clash(k, after_all))
      start[k] = tl.starts.back() = after_all;
  }
  reset();
  for (std::size_t k = 0; k < n; ++k)
    legs[k].start_time = start[k];
  for (std::size_t e = 0; e < events.size(); ++e)
    tp.events[e].time = placedEnd(events[e].after);
}

namespace
{
/// The arm holding plan @p tp's object at time @p t and its grasp, or -1.
int holderAt(const TaskPlan& tp, double t, Eigen::Isometry3d& grasp)
{
  int holder = -1;
  for (const auto& ev : tp.events)
    if (ev.time <= t)
      holder = ev.kind == GraspEvent::GRASP ? ev.arm : (ev.arm == holder ? -1 : holder);
  for (const auto& leg : tp.legs)
    if (leg.arm == holder && leg.kind == Leg::TRANSFER && leg.start_time <= t + 1e-9)
      grasp = leg.grasp;
  return holder;
}
}  // namespace

std::vector<TaskPlan> planTasks(World& world, ManipulationPlanner& planner, const std::vector<TaskSpec>& tasks,
                                const ManipulationOptions& options)
{
  if (&planner.world() != &world)
    throw std::invalid_argument("planTasks: the planner plans another World");
  std::map<std::string, Eigen::Isometry3d> found;  // where the World had the objects moved
  const auto put = [&](const std::string& object, const Eigen::Isometry3d& pose) {
    DisturbanceSpec move;
    move.action = DisturbanceSpec::MOVE_OBJECT;
    move.target = object;
    move.pose = pose;
    world.apply(move);
  };
  // The World as it was, also when planning throws (a node goes on serving).
  const auto restore = [&] {
    for (const auto& [object, pose] : found)
      put(object, pose);
    if (!found.empty())
      planner.update();
  };
  std::vector<TaskPlan> plans;
  try
  {
    for (const TaskSpec& t : tasks)
    {
      if (options.progress)
        options.progress("task " + t.name);
      TaskPlan tp = planner.plan(t.object, t.goal, options);
      tp.task = t.name;
      if (tp.ok())
      {
        found.emplace(t.object, world.objectPose(t.object));  // (the first time only)
        put(t.object, tp.object_end);
        planner.update();
      }
      plans.push_back(std::move(tp));
    }
  }
  catch (...)
  {
    restore();
    throw;
  }
  restore();
  return plans;
}

Schedule scheduleTasks(ManipulationPlanner& planner, const std::vector<TaskPlan>& plans, double dt)
{
  Schedule sc;
  sc.offsets.assign(plans.size(), 0.0);
  sc.concurrent.assign(plans.size(), false);
  CollisionWorld& cw = planner.collisionWorld();
  const World& world = planner.world();
  std::vector<std::size_t> placed;
  auto arms_of = [&](const TaskPlan& tp) { return std::set<int>(tp.sequence.begin(), tp.sequence.end()); };
  // When each plan's object comes to rest at object_end: its last release (plan time;
  // infinity for a plan that never puts it down).
  std::vector<double> placed_at(plans.size(), std::numeric_limits<double>::infinity());
  for (std::size_t p = 0; p < plans.size(); ++p)
    for (const auto& ev : plans[p].events)
    {
      // A release after which nobody holds it (at a handoff, the receiver does).
      Eigen::Isometry3d after;
      if (ev.kind == GraspEvent::RELEASE && holderAt(plans[p], ev.time, after) < 0)
        placed_at[p] = ev.time;
    }
  // A certified space-time check (clearOver) of plan i against the plans `others`:
  // every arm where its plan has it (the others at home), each held object in its
  // gripper, each other object where it is then (where its plan found it, until taken;
  // where it was put down, after), span by span between the plans' grasps and
  // releases, in spans of at most dt first. Contacts within a plan were checked by its
  // planning.
  auto clash = [&](std::size_t i, const std::vector<std::size_t>& others) {
    std::vector<std::size_t> all(others);
    all.push_back(i);
    std::map<std::pair<std::size_t, int>, ArmTimeline> timelines;  // (plan, World arm), on one clock
    std::vector<double> cuts{0.0};
    double end = 0.0;
    for (std::size_t p : all)
    {
      end = std::max(end, sc.offsets[p] + plans[p].end());
      for (int a : plans[p].sequence)
      {
        ArmTimeline& tl = timelines[{p, a}];
        tl.collision_arm = planner.collisionArm(static_cast<std::size_t>(a));
        tl.start_q = planner.home(static_cast<std::size_t>(a));
        for (const auto& leg : plans[p].legs)
          if (leg.arm == a)
          {
            tl.legs.push_back(&leg);
            tl.starts.push_back(sc.offsets[p] + leg.start_time);
          }
      }
      for (const auto& ev : plans[p].events)
        cuts.push_back(sc.offsets[p] + ev.time);
    }
    cuts.push_back(end);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t a = 0; a < world.arms().size(); ++a)
    {
      const int c = planner.collisionArm(a);
      if (cw.holding(c))
        cw.detach(c, false);
      cw.setConfiguration(c, planner.home(a));
    }
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
    {
      const double t = cuts[s];
      if (cuts[s + 1] - t < 1e-9 || t >= end)
        continue;
      // The objects as they are in this span (events within 1e-9 s count as come).
      for (const auto& [key, tl] : timelines)
        if (cw.holding(tl.collision_arm))
          cw.detach(tl.collision_arm, false);
      std::vector<Mover> mine, theirs;
      const auto placed = [&](std::size_t p) { return t - sc.offsets[p] + 1e-9 >= placed_at[p]; };
      std::vector<bool> held(plans.size(), false);
      for (std::size_t p : all)
      {
        const double local = t - sc.offsets[p];
        const BodySpec* body = world.scene().object(plans[p].object);
        cw.removeObject(plans[p].object);
        Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
        const int h = local >= 0.0 ? holderAt(plans[p], local + 1e-9, grasp) : -1;
        held[p] = h >= 0;
        if (held[p])
          cw.attach(planner.collisionArm(static_cast<std::size_t>(h)), plans[p].object, body->shape, grasp);
        else
          cw.addObject({plans[p].object, body->shape, placed(p) ? plans[p].object_end : plans[p].object_start});
      }
      for (std::size_t p : all)
        for (int a : plans[p].sequence)
        {
          const ArmTimeline& tl = timelines.at({p, a});
          (p == i ? mine : theirs).push_back({&tl, tl.collision_arm, cw.sweepChannels(tl.collision_arm)});
        }
      std::vector<std::pair<const Mover*, std::string>> loose;
      for (std::size_t p : others)
        if (!held[p])
          for (const Mover& m : mine)
            loose.emplace_back(&m, plans[p].object);
      if (!held[i])
        for (const Mover& m : theirs)
          loose.emplace_back(&m, plans[i].object);
      if (!clearOver(cw, mine, theirs, loose, t, cuts[s + 1], dt))
        return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < plans.size(); ++i)
  {
    if (!plans[i].ok())
      continue;
    // Disjoint robots (two arms of one robot share its body and torso: not run together).
    auto robots_of = [&](const TaskPlan& tp) {
      std::set<std::size_t> r;
      for (int a : arms_of(tp))
        r.insert(world.arms()[a].robot);
      return r;
    };
    // (and another object: a task that moves an object another moves waits for it)
    bool disjoint = true;
    for (std::size_t p : placed)
    {
      for (std::size_t r : robots_of(plans[i]))
        disjoint &= !robots_of(plans[p]).count(r);
      disjoint &= plans[p].object != plans[i].object;
    }
    sc.offsets[i] = 0.0;
    if (placed.empty() || (disjoint && !clash(i, placed)))
      sc.concurrent[i] = !placed.empty();
    else
    {
      double end = 0.0;
      for (std::size_t p : placed)
        end = std::max(end, sc.offsets[p] + plans[p].end());
      sc.offsets[i] = end;
    }
    placed.push_back(i);
  }
  planner.restore();
  return sc;
}

namespace
{
std::string num(double v)
{
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

std::string arr(const std::vector<double>& v)
{
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

std::string vec3(const Eigen::Vector3d& v)
{
  return arr({v.x(), v.y(), v.z()});
}

std::string str(const std::string& s)
{
  std::string out = "\"";
  for (char c : s)
    out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

std::string pose(const Eigen::Isometry3d& p)
{
  return "{\"xyz\": " + vec3(p.translation()) + ", \"rpy\": " + vec3(rpyFromRotation(p.linear())) + "}";
}
}  // namespace

std::string planJson(const World& world, const ManipulationPlanner& planner, const std::vector<TaskPlan>& plans,
                     const std::vector<Eigen::Isometry3d>& goals, const Schedule& schedule)
{
  const Scene& s = world.scene();
  std::ostringstream j;
  j << "{\n  \"scene\": " << str(s.name) << ",\n  \"arms\": [";
  for (std::size_t a = 0; a < world.arms().size(); ++a)
  {
    const WorldArm& wa = world.arms()[a];
    const RobotSpec& rs = s.robots[wa.robot];
    const auto& node = world.graph().nodes()[world.graph().find(wa.id)];
    j << (a ? "," : "") << "\n    {\"name\": " << str(wa.id) << ", \"urdf\": "
      << str(robotsDirFor(s.file) + "/" + rs.model + ".urdf.xacro") << ", \"xacro_args\": {";
    bool first = true;
    for (const auto& [k, v] : rs.args)
    {
      j << (first ? "" : ", ") << str(k) << ": " << str(v);
      first = false;
    }
    j << "}, \"base_pose\": " << pose(node.arm.base_pose) << ", \"root_link\": " << str(wa.chain->root())
      << ", \"joint_names\": [";
    for (std::size_t k = 0; k < wa.chain->jointNames().size(); ++k)
      j << (k ? ", " : "") << str(wa.chain->jointNames()[k]);
    j << "], \"gripper_link\": " << str(wa.chain->tip()) << ", \"start_q\": " << arr(planner.home(a)) << "}";
  }
  j << "\n  ],\n  \"bodies\": [";
  bool first = true;
  auto body = [&](const std::string& name, const Shape& sh, const Eigen::Isometry3d& p, bool movable) {
    j << (first ? "" : ",") << "\n    {\"name\": " << str(name) << ", \"shape\": " << str(Shape::typeName(sh.type))
      << ", \"dimensions\": " << arr(sh.dimensions) << ", \"pose\": " << pose(p)
      << ", \"movable\": " << (movable ? "true" : "false") << "}";
    first = false;
  };
  for (const auto& o : world.graph().obstacles())
    body(o.id, o.shape, o.pose, false);
  for (const auto& o : s.objects)
    body(o.name, o.shape, world.objectPose(o.name), true);
  j << "\n  ],\n  \"tasks\": [";
  double t_graph = 0, t_seq = 0, t_mp = 0, t_motion = 0, t_total = 0;
  for (std::size_t i = 0; i < plans.size(); ++i)
  {
    const TaskPlan& tp = plans[i];
    j << (i ? "," : "") << "\n    {\"name\": " << str(tp.task) << ", \"object\": " << str(tp.object)
      << ", \"goal\": " << pose(goals[i]) << ", \"result\": " << str(taskCodeName(tp.code))
      << ", \"message\": " << str(tp.message) << ", \"start_time\": " << num(schedule.offsets.at(i))
      << ", \"concurrent\": " << (schedule.concurrent.at(i) ? "true" : "false") << ", \"arm_sequence\": [";
    for (std::size_t k = 0; k < tp.sequence.size(); ++k)
      j << (k ? ", " : "") << str(world.arms()[tp.sequence[k]].id);
    j << "], \"meet_points\": [";
    for (std::size_t k = 0; k < tp.meet_points.size(); ++k)
      j << (k ? ", " : "") << vec3(tp.meet_points[k]);
    j << "], \"legs\": [";
    for (std::size_t k = 0; k < tp.legs.size(); ++k)
    {
      const Leg& leg = tp.legs[k];
      j << (k ? "," : "") << "\n      {\"arm\": " << str(world.arms()[leg.arm].id)
        << ", \"kind\": " << str(leg.kind == Leg::TRANSIT ? "transit" : "transfer")
        << ", \"purpose\": " << str(leg.purpose);
      if (leg.kind == Leg::TRANSFER)
        j << ", \"grasp\": " << pose(leg.grasp);
      j << ", \"points\": [";
      for (std::size_t p = 0; p < leg.trajectory.q.size(); ++p)
        j << (p ? ", " : "") << "{\"t\": " << num(leg.start_time + leg.trajectory.t[p])
          << ", \"q\": " << arr(leg.trajectory.q[p]) << "}";
      j << "]}";
    }
    j << "]}";
    t_graph = tp.t_graph;  // one graph serves every task
    t_seq += tp.t_sequence;
    t_mp += tp.t_meet_points;
    t_motion += tp.t_motion;
    t_total += tp.t_total;
  }
  j << "\n  ],\n  \"timing_ms\": {\"graph\": " << num(t_graph) << ", \"sequence\": " << num(t_seq)
    << ", \"meet_points\": " << num(t_mp) << ", \"motion\": " << num(t_motion) << ", \"total\": " << num(t_total)
    << "}\n}\n";
  return j.str();
}
}  // namespace ssg
