// One plan along one arm sequence (ManipulationPlanner::planAlong; thesis Algorithm 2,
// lines 1-7): the arm sequence on the graph, the pick by its first arm, each handoff
// (meet point, the giver's and the receiver's moves), the place by its last arm; each
// leg planned for one arm with priority while the others stand where they are (or, for
// the centralised baseline, in the composite joint space of the sequence's arms).
#include "ssg_core/manipulation.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "stopwatch.h"

namespace ssg
{
namespace
{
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

const char* const kNoPlace = "no collision-free configuration within its limits holds it there with its grasp";

// The tool poses that hold the object at object_pose with the tool at tool_in_object,
// the object upright or upside down.
std::vector<Eigen::Isometry3d> bothWays(const Eigen::Isometry3d& object_pose, const Eigen::Isometry3d& tool_in_object)
{
  Eigen::Isometry3d flipped = object_pose;
  flipped.linear() = flipped.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return std::vector<Eigen::Isometry3d>{object_pose * tool_in_object, flipped * tool_in_object};
}
}  // namespace

/// The state of one plan while it is planned: the collision world as the legs so far
/// leave it, the plan's clock, what the first arm holds.
class ManipulationPlanner::Task
{
public:
  Task(ManipulationPlanner& planner, const std::string& object, const Eigen::Isometry3d& goal,
       const ManipulationOptions& options, const SequenceExclusions& without, SequenceExclusions& blocked);
  /// Plans the task; puts the collision world back as built afterwards.
  TaskPlan run();

private:
  struct Motion
  {
    std::size_t arm;
    std::vector<double> goal;
    PlanResult result;
  };

  // The stages, in order. Each is false when the plan fails there, with fail()'s code
  // and message.
  bool prepare();       ///< the object and its goal
  bool applyStart();    ///< ManipulationOptions::start: the arms, and the object when held
  bool findSequence();  ///< stage 1: arm sets and arm sequence on the graph
  bool startsClear();   ///< every arm of the sequence starts clear
  bool pick();          ///< stage 2 from here: the first arm grasps and lifts the object
  bool takeHeld();      ///< or, held at the start, its holder lifts it off what it rests on
  bool handoff(std::size_t k);
  bool place();
  bool fail(TaskCode code, std::string message);
  /// The plan as it ended, with its times; the collision world put back.
  TaskPlan finish();
  void stage(const std::string& name) const;

  bool planar(std::size_t a) const;
  double halfDepth(const Eigen::Vector3d& dir) const;
  Eigen::Vector3d lateralOf(std::size_t a) const;
  Eigen::Isometry3d toolInObject(std::size_t a, double s, double sigma, const Eigen::Vector3d& dir) const;
  IkOptions ikOptions(std::size_t a) const;
  void allowGripper(std::size_t a, bool on);
  void allowHands(std::size_t a, std::size_t b, bool on);
  void allowPartner(std::size_t a, int partner, bool on);
  std::vector<std::string> supports(const Eigen::Isometry3d& pose) const;
  void allowSupports(const std::vector<std::string>& sup, bool on);
  void addLeg(std::size_t a, Leg::Kind kind, const std::string& purpose, const PlanResult& r,
              const Eigen::Isometry3d& grasp, bool advance = true);
  bool moveAll(std::vector<Motion>& motions, PlanResult& r, bool straight_known = false);
  bool move(std::size_t a, const std::vector<double>& goal_q, PlanResult& r, bool straight_known = false);
  bool solveTool(std::size_t a, const Eigen::Isometry3d& object_pose, const Eigen::Isometry3d& tool_in_object,
                 std::vector<double>& q, const std::function<bool(const std::vector<double>&)>& accept = {});
  bool shifted(std::size_t a, const std::vector<double>& from, const Eigen::Vector3d& dir, std::vector<double>& q_to,
               const std::vector<double>& distances = {0.10, 0.05});
  bool above(std::size_t a, const std::vector<double>& from, std::vector<double>& q_up);
  bool offObject(std::size_t a, const std::vector<double>& q, const Eigen::Vector3d& away, std::vector<double>& q_off,
                 const std::vector<double>& distances = {0.10, 0.05}, int partner = -1);
  Eigen::Vector3d back(std::size_t a, const std::vector<double>& q) const;
  bool goHome(std::size_t a, const Eigen::Vector3d& away, PlanResult& r, int partner = -1);

  ManipulationPlanner& planner_;
  const World& world_;
  CollisionWorld& cw_;
  const std::vector<int>& collision_arm_;
  const std::vector<std::vector<double>>& home_;
  const std::vector<Eigen::Vector3d>& approach_;
  const std::vector<double>& palm_gap_;
  const MotionPlanner& motion_;
  const ManipulationOptions& opt_;
  const SequenceExclusions& without_;
  SequenceExclusions& blocked_;
  const std::string object_, owner_;  // owner_: the object's name in the collision world
  const Eigen::Isometry3d goal_;
  const Clock::time_point t0_;
  const BodySpec* body_ = nullptr;
  Eigen::Isometry3d start_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d holding_ = Eigen::Isometry3d::Identity();  // the object in the tool frame of its holder
  TaskPlan tp_;
  double time_ = 0.0;  // the plan's clock: when the next leg starts [s]
  double t_meet_ = 0.0, t_motion_ = 0.0, t_ik_ = 0.0;  // [ms]
};

ManipulationPlanner::Task::Task(ManipulationPlanner& planner, const std::string& object,
                                const Eigen::Isometry3d& goal, const ManipulationOptions& options,
                                const SequenceExclusions& without, SequenceExclusions& blocked)
  : planner_(planner)
  , world_(planner.world_)
  , cw_(*planner.collision_)
  , collision_arm_(planner.collision_arm_)
  , home_(planner.home_)
  , approach_(planner.approach_)
  , palm_gap_(planner.palm_gap_)
  , motion_(planner.motion_)
  , opt_(options)
  , without_(without)
  , blocked_(blocked)
  , object_(object)
  , owner_("object/" + object)
  , goal_(goal)
  , t0_(Clock::now())
{
  tp_.object = object;
  tp_.t_graph = world_.graphBuildMs();  // the D-SSG the plan uses, built at load and kept up to date
}

TaskPlan ManipulationPlanner::Task::run()
{
  bool ok = prepare() && applyStart() && findSequence() && startsClear() &&
            (opt_.start.holder >= 0 ? takeHeld() : pick());
  for (std::size_t k = 0; ok && k + 1 < tp_.sequence.size(); ++k)
    ok = handoff(k);
  if (ok && place())
  {
    if (opt_.overlap && !opt_.centralized)
    {
      const auto tm = Clock::now();
      planner_.overlapLegs(tp_);
      t_motion_ += ms(tm, Clock::now());
    }
    tp_.code = TaskCode::SUCCESS;
    tp_.message = std::to_string(tp_.sequence.size()) + " arms, " + std::to_string(tp_.meet_points.size()) +
                  " handoffs, " + std::to_string(tp_.legs.size()) + " legs";
  }
  return finish();
}

bool ManipulationPlanner::Task::fail(TaskCode code, std::string message)
{
  tp_.code = code;
  tp_.message = std::move(message);
  return false;
}

TaskPlan ManipulationPlanner::Task::finish()
{
  // A plan stopped by a cancel fails where it was (a leg, or the handoffs it then
  // tried): that is the cancel's doing.
  if (tp_.code != TaskCode::SUCCESS && opt_.motion.isCanceled())
  {
    tp_.code = TaskCode::CANCELED;
    if (tp_.message.find("canceled") == std::string::npos)
      tp_.message = "canceled: " + tp_.message;
  }
  tp_.t_meet_points = t_meet_;
  tp_.t_motion = t_motion_;
  tp_.t_ik = t_ik_;
  tp_.t_total = ms(t0_, Clock::now());
  planner_.reset();
  return tp_;
}

void ManipulationPlanner::Task::stage(const std::string& name) const
{
  if (opt_.progress)
    opt_.progress(name);
}

// ---- Grasp geometry, allowed contacts, motions ----

bool ManipulationPlanner::Task::planar(std::size_t a) const
{
  return world_.arms()[a].chain->dof() < 6;
}

// How deep the object reaches towards the palm from its axis, approached along `dir`
// (object frame, across the axis).
double ManipulationPlanner::Task::halfDepth(const Eigen::Vector3d& dir) const
{
  const auto& d = body_->shape.dimensions;
  if (body_->shape.type == Shape::BOX)
    return 0.5 * (std::abs(dir.x()) * d[0] + std::abs(dir.y()) * d[1]);
  return d.empty() ? 0.0 : d[0];  // a cylinder's or a sphere's radius
}

Eigen::Vector3d ManipulationPlanner::Task::lateralOf(std::size_t a) const
{
  const Eigen::Vector3d& ap = approach_[a];
  Eigen::Vector3d e = Eigen::Vector3d::UnitZ();
  if (std::abs(ap.z()) > 0.9)
    e = Eigen::Vector3d::UnitX();
  return Eigen::Vector3d((e - e.dot(ap) * ap).normalized());
}

// Grasps are side grasps: the approach axis across the object's axis (its z), the
// tool's lateral axis along it, the tool point a quarter of the object's length from
// its centre, so that two grippers can hold the two ends at a handoff; on the axis, or
// as near it as the palm and the open fingers let (a deep object stays in front of
// them). A planar arm holds the object at its tool point.
//
// The tool of arm a in the object frame: at height s, approaching along `dir` (object
// frame, across the axis), its lateral axis along sigma * z; on the axis, or as far
// back from it along `dir` as keeps the object clear of the palm and the open fingers.
Eigen::Isometry3d ManipulationPlanner::Task::toolInObject(std::size_t a, double s, double sigma,
                                                          const Eigen::Vector3d& dir) const
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (planar(a))
    return t;
  const Eigen::Vector3d ap = approach_[a], lat = lateralOf(a);
  Eigen::Matrix3d tool_axes, object_axes;
  tool_axes << ap, lat, ap.cross(lat);
  const Eigen::Vector3d z = sigma * Eigen::Vector3d::UnitZ();
  object_axes << dir, z, dir.cross(z);
  t.linear() = object_axes * tool_axes.inverse();
  t.translation() = Eigen::Vector3d(0, 0, s);
  // As far ahead of the tool point as keeps the object clear of the palm and of the open
  // fingers (measured: the MOVO's knuckles stand off the axis, ahead of its palm; a
  // pringles can held on the axis was pushed 2.9 cm by them as the gripper came on).
  const double k = planner_.clearOfGripper(a, body_->shape, t, std::max(0.0, halfDepth(dir) - palm_gap_[a]));
  t.translation() -= k * dir;
  return t;
}

IkOptions ManipulationPlanner::Task::ikOptions(std::size_t a) const
{
  IkOptions ik;
  ik.orientation = world_.arms()[a].chain->dof() >= 6;
  ik.free_roll = true;
  ik.roll_axis = lateralOf(a);  // spins the approach about the object's axis
  ik.seed = opt_.motion.seed;
  ik.restarts = 60;  // only a failing search uses them all
  if (planar(a))
    ik.position_tolerance = 5e-3;  // a single-link arm reaches a circle only
  return ik;
}

void ManipulationPlanner::Task::allowGripper(std::size_t a, bool on)
{
  for (const auto& g : cw_.gripperOwners(collision_arm_[a]))
    cw_.allow(g, owner_, on);
}

// Two arms' grippers touch each other only where both may touch the object: from the
// start of the receiver's last move onto it (its approach, or its whole way when there
// is none) to the end of the giver's first move off it (its back off, or its whole way
// home), as checkPlan has it.
void ManipulationPlanner::Task::allowHands(std::size_t a, std::size_t b, bool on)
{
  for (const auto& ga : cw_.gripperOwners(collision_arm_[a]))
    for (const auto& gb : cw_.gripperOwners(collision_arm_[b]))
      cw_.allow(ga, gb, on);
}

// The same with a handoff's partner arm, or nothing when there is none (-1).
void ManipulationPlanner::Task::allowPartner(std::size_t a, int partner, bool on)
{
  if (partner >= 0)
    allowHands(a, static_cast<std::size_t>(partner), on);
}

// What the object at `pose` touches, or nearly (5 mm), the arms aside: the table it
// stands on.
std::vector<std::string> ManipulationPlanner::Task::supports(const Eigen::Isometry3d& pose) const
{
  Shape grown = body_->shape;
  for (double& d : grown.dimensions)
    d += 0.005;
  std::vector<std::string> out;
  for (const auto& hit : cw_.shapeContacts(grown, pose, false))
    if (hit != owner_)
      out.push_back(hit);
  return out;
}

void ManipulationPlanner::Task::allowSupports(const std::vector<std::string>& sup, bool on)
{
  for (const auto& o : sup)
    if (o.rfind("obstacle/", 0) == 0 || o.rfind("object/", 0) == 0 || o == "octree")
      cw_.allow(owner_, o, on);
}

void ManipulationPlanner::Task::addLeg(std::size_t a, Leg::Kind kind, const std::string& purpose,
                                      const PlanResult& r, const Eigen::Isometry3d& grasp, bool advance)
{
  Leg leg;
  leg.arm = static_cast<int>(a);
  leg.kind = kind;
  leg.purpose = purpose;
  leg.grasp = grasp;
  leg.start_time = time_;
  leg.trajectory = r.trajectory;
  leg.planning_ms = 1e3 * r.planning_time;
  if (advance)
    time_ += r.trajectory.duration();
  tp_.legs.push_back(std::move(leg));
  cw_.setConfiguration(collision_arm_[a], r.path.back());
}

// Plans arms from where they are to goal configurations. SSG moves one arm at a time,
// alone. The centralised baseline plans the sequence's arms in their composite joint
// space (those without a goal end where they start) and hands each moving arm its
// part of the composite path and trajectory (one clock for all).
// With @p straight_known, the one arm's straight move is already known to be free in
// the world as it is (checked as ArmPlanner::plan checks it): it is only timed.
bool ManipulationPlanner::Task::moveAll(std::vector<Motion>& motions, PlanResult& r, bool straight_known)
{
  if (opt_.motion.isCanceled())
  {
    r = PlanResult();
    r.code = PlanCode::CANCELED;
    r.message = "canceled";
    return false;
  }
  const auto tm = Clock::now();
  PlanOptions o = opt_.motion;
  // (A seed per leg; the baseline's "make way" legs do not count, so that its plans
  // are the ones it planned before it recorded them.)
  const auto planned = std::count_if(tp_.legs.begin(), tp_.legs.end(),
                                     [](const Leg& l) { return l.purpose != "make way"; });
  o.seed = opt_.motion.seed * 31 + static_cast<std::uint64_t>(planned);
  if (!opt_.centralized || tp_.sequence.size() < 2)
  {
    const std::size_t a = motions.at(0).arm;
    const std::vector<double> from = cw_.configuration(collision_arm_[a]);
    const ArmPlanner local(cw_, collision_arm_[a]);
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
    std::vector<double> start, goal_all;
    std::vector<std::size_t> offsets(motions.size(), 0);
    std::size_t offset = 0;
    for (int n : tp_.sequence)
    {
      const int c = collision_arm_[n];
      const auto& q_now = cw_.configuration(c);
      const std::vector<double>* q_goal = &q_now;
      for (std::size_t k = 0; k < motions.size(); ++k)
        if (motions[k].arm == static_cast<std::size_t>(n))
        {
          offsets[k] = offset;
          q_goal = &motions[k].goal;
        }
      arms.push_back(c);
      start.insert(start.end(), q_now.begin(), q_now.end());
      goal_all.insert(goal_all.end(), q_goal->begin(), q_goal->end());
      offset += q_now.size();
    }
    r = CompositePlanner(cw_, arms).plan(start, goal_all, o);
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
    for (std::size_t i = 0; i < tp_.sequence.size() && r.ok(); ++i)
    {
      const auto n = static_cast<std::size_t>(tp_.sequence[i]);
      const std::size_t from = offset;
      offset += cw_.configuration(arms[i]).size();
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
      const bool holds = cw_.heldObject(arms[i], held);
      addLeg(n, holds ? Leg::TRANSFER : Leg::TRANSIT, "make way", part,
             holds ? held.pose : Eigen::Isometry3d::Identity(), false);
    }
  }
  t_motion_ += ms(tm, Clock::now());
  return r.ok();
}

bool ManipulationPlanner::Task::move(std::size_t a, const std::vector<double>& goal_q, PlanResult& r,
                                    bool straight_known)
{
  std::vector<Motion> one{{a, goal_q, {}}};
  const bool ok = moveAll(one, r, straight_known);
  if (ok)
    r = one[0].result;
  return ok;
}

// IK for arm a holding the object at object_pose with its tool at tool_in_object
// (or with the object upside down).
bool ManipulationPlanner::Task::solveTool(std::size_t a, const Eigen::Isometry3d& object_pose,
                                         const Eigen::Isometry3d& tool_in_object, std::vector<double>& q,
                                         const std::function<bool(const std::vector<double>&)>& accept)
{
  const auto tm = Clock::now();
  const ArmPlanner p(cw_, collision_arm_[a]);
  const bool found =
      p.ik(bothWays(object_pose, tool_in_object), cw_.configuration(collision_arm_[a]), ikOptions(a), q, accept);
  t_motion_ += ms(tm, Clock::now());
  t_ik_ += ms(tm, Clock::now());
  return found;
}

// The arm's configuration with its tool 10 cm further along `dir` (world frame, unit),
// or 5 cm when that is out of reach or in collision (or the first of `distances` [m]
// that is not), near `from`, such that the straight joint move between the two moves
// the tool straight: at its quarters, within 2 cm of the line and turned by at most
// 0.2 rad (an IK solution across a wrist flip would sweep the gripper around). The IK
// starts from `from` only: a solution from a random seed is hardly ever on the line
// (on the cereal task, random seeds were 2.7 of the 3.9 ms its IK took).
bool ManipulationPlanner::Task::shifted(std::size_t a, const std::vector<double>& from, const Eigen::Vector3d& dir,
                                       std::vector<double>& q_to, const std::vector<double>& distances)
{
  const int c = collision_arm_[a];
  IkOptions ik = ikOptions(a);
  ik.free_roll = false;
  ik.restarts = 0;
  ik.collision_free = false;  // checked in `along`
  const Eigen::Isometry3d t0 = cw_.toolPose(c, from);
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
        const Eigen::Isometry3d tx = cw_.toolPose(c, x);
        const Eigen::Vector3d off = tx.translation() - t0.translation();
        if ((off - off.dot(dir) * dir).norm() > 0.02 ||
            Eigen::AngleAxisd(t0.linear().transpose() * tx.linear()).angle() > 0.2)
          return false;
      }
      return !cw_.inCollision(c, q);
    };
    if (ArmPlanner(cw_, c).ik({t}, from, ik, q_to, along))
      return true;
  }
  return false;
}

bool ManipulationPlanner::Task::above(std::size_t a, const std::vector<double>& from, std::vector<double>& q_up)
{
  return shifted(a, from, Eigen::Vector3d::UnitZ(), q_up);
}

// Grippers touch the object only on straight moves along their approach: arm a's
// configuration `q_off` with its tool 10 (or 5) cm (or `distances`) from where it is at
// `q` along `away` (world frame, unit), clear of the object, and a straight move
// between the two that is free with the gripper touching the object. In the world as
// it is; leaves the gripper allowed to touch the object. False when there is none.
// With a `partner` arm at a handoff, its gripper is the object's too: clear of a at
// q_off, free to touch it on the way (and left so).
bool ManipulationPlanner::Task::offObject(std::size_t a, const std::vector<double>& q, const Eigen::Vector3d& away,
                                         std::vector<double>& q_off, const std::vector<double>& distances, int partner)
{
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
  ok = ok && ArmPlanner(cw_, c).straightFree(q_off, q, opt_.motion);
  t_motion_ += ms(tm, Clock::now());
  return ok;
}

// Against the tool's approach at q.
Eigen::Vector3d ManipulationPlanner::Task::back(std::size_t a, const std::vector<double>& q) const
{
  return Eigen::Vector3d(-(cw_.toolPose(collision_arm_[a], q).linear() * approach_[a]));
}

// Arm a, which has just let go of the object, goes home: straight off the object along
// `away` first (20 cm, else 10 or 5: the further, the freer the way home), then home
// with its gripper clear of it (or, when it cannot back off, home directly, its gripper
// free to leave the object it touches). After a handoff, the same holds for the
// receiver's gripper, `partner` (7 cm as well: see the receiver's approach).
bool ManipulationPlanner::Task::goHome(std::size_t a, const Eigen::Vector3d& away, PlanResult& r, int partner)
{
  std::vector<double> q_off;
  const std::vector<double> distances =
      partner >= 0 ? std::vector<double>{0.20, 0.10, 0.07, 0.05} : std::vector<double>{0.20, 0.10, 0.05};
  if (offObject(a, cw_.configuration(collision_arm_[a]), away, q_off, distances, partner) &&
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
}

// ---- Stages (Algorithm 2) ----

bool ManipulationPlanner::Task::prepare()
{
  body_ = world_.scene().object(object_);
  if (!body_)
    return fail(TaskCode::UNKNOWN_OBJECT, "no object '" + object_ + "' in the scene");
  if (!goal_.matrix().allFinite())
    return fail(TaskCode::INVALID_INPUT, "the goal pose is not finite");
  start_pose_ = world_.objectPose(object_);
  tp_.object_start = tp_.object_end = start_pose_;
  {
    // The object at its goal, a little smaller (it may rest on a table), must be clear of
    // everything that stays where it is (the arms move).
    Shape inner = body_->shape;
    for (double& d : inner.dimensions)
      d = std::max(1e-4, d - 0.01);
    for (const auto& hit : cw_.shapeContacts(inner, goal_, false))
      if (hit != "object/" + object_)
        return fail(TaskCode::GOAL_IN_COLLISION, "the object at its goal would be inside " + hit);
  }
  return true;
}

bool ManipulationPlanner::Task::applyStart()
{
  const ManipulationOptions::Start& st = opt_.start;
  const std::size_t n_arms = world_.arms().size();
  for (const auto& [a, q] : st.joints)
  {
    if (a >= n_arms)
      return fail(TaskCode::INVALID_INPUT, "start: no arm " + std::to_string(a) + " (the world has " +
                                               std::to_string(n_arms) + ")");
    const auto& chain = *world_.arms()[a].chain;
    const std::string& id = world_.arms()[a].id;
    if (q.size() != chain.dof())
      return fail(TaskCode::INVALID_INPUT, "start: arm " + id + " has " + std::to_string(chain.dof()) +
                                               " joints, given " + std::to_string(q.size()));
    for (std::size_t j = 0; j < q.size(); ++j)
      if (!std::isfinite(q[j]))
        return fail(TaskCode::INVALID_INPUT, "start: joint " + chain.jointNames()[j] + " of " + id + " is not finite");
    cw_.setConfiguration(collision_arm_[a], q);
  }
  if (st.holder < 0)
    return true;
  if (static_cast<std::size_t>(st.holder) >= n_arms)
    return fail(TaskCode::INVALID_INPUT, "start: no holder arm " + std::to_string(st.holder));
  if (!st.grasp.matrix().allFinite())
    return fail(TaskCode::INVALID_INPUT, "start: the grasp is not finite");
  const int c = collision_arm_[static_cast<std::size_t>(st.holder)];
  start_pose_ = cw_.toolPose(c, cw_.configuration(c)) * st.grasp;
  tp_.object_start = tp_.object_end = start_pose_;
  // In its gripper (taken there by takeHeld, after the start checks).
  cw_.removeObject(object_);
  cw_.addObject(Obstacle{object_, body_->shape, start_pose_});
  return true;
}

bool ManipulationPlanner::Task::findSequence()
{
  // Stage 1: arm sets and arm sequence on the graph (Algorithm 2, lines 1-5); from the
  // holder when the object is held at the start.
  stage("arm sequence");
  const auto t_seq = Clock::now();
  SequenceExclusions without = without_;
  if (opt_.start.holder >= 0)
    for (int a = 0; a < static_cast<int>(world_.arms().size()); ++a)
      if (a != opt_.start.holder)
        without.init.push_back(a);
  const ArmSequence seq = shortestSequence(world_.graph(), start_pose_.translation(), goal_.translation(),
                                           world_.searchMethod(), &without);
  tp_.t_sequence = ms(t_seq, Clock::now());
  switch (seq.status)
  {
    case ArmSequence::NO_INIT_ARM: return fail(TaskCode::NO_INIT_ARM, "no arm reaches the object");
    case ArmSequence::NO_GOAL_ARM: return fail(TaskCode::NO_GOAL_ARM, "no arm reaches the goal");
    case ArmSequence::DISCONNECTED:
      return fail(TaskCode::DISCONNECTED, "no chain of shared workspaces joins the object to the goal");
    case ArmSequence::OK: break;
  }
  // Graph node index -> World arm index (same order: the World adds arms in order).
  for (int n : seq.arms)
    tp_.sequence.push_back(n);
  return true;
}

bool ManipulationPlanner::Task::startsClear()
{
  // Every arm of the sequence starts clear of everything but the object (its gripper
  // may touch that): one that starts in collision (with an obstacle that has appeared,
  // say) can move nowhere, and no handoff needs to be looked for.
  for (const int n : tp_.sequence)
  {
    const std::size_t a = static_cast<std::size_t>(n);
    const int c = collision_arm_[a];
    const std::vector<double>& q_now = cw_.configuration(c);
    allowGripper(a, true);
    const bool hit = cw_.inCollision(c, q_now);
    const std::string note = hit ? cw_.contactNote(c, q_now) : std::string();
    allowGripper(a, false);
    if (hit)
      return fail(TaskCode::START_IN_COLLISION, world_.arms()[a].id + " starts in collision" + note);
  }
  return true;
}

bool ManipulationPlanner::Task::pick()
{
  // Stage 2: the primitive tasks (Algorithm 2, lines 6-7).
  const std::size_t first = static_cast<std::size_t>(tp_.sequence.front());
  const double offset = 0.25 * axialLength(body_->shape);
  stage("pick by " + world_.arms()[first].id);
  std::vector<double> q;
  PlanResult r;
  const int c_first = collision_arm_[first];
  allowGripper(first, true);
  // A grasp from which the arm can lift the object off its support (checked with the
  // object in the gripper, then put back).
  const auto sup = supports(start_pose_);
  const bool lifts = !sup.empty() && !planar(first);
  std::vector<double> q_up, lift_from;  // the lift found, and the grasp it lifts from
  const auto liftable = [&](const std::vector<double>& q_grasp) {
    const std::vector<double> q_now = cw_.configuration(c_first);
    cw_.setConfiguration(c_first, q_grasp);
    cw_.attach(c_first, object_, body_->shape, cw_.toolPose(c_first, q_grasp).inverse() * start_pose_);
    allowSupports(sup, true);
    const bool up = above(first, q_grasp, q_up);
    if (up)
      lift_from = q_grasp;
    allowSupports(sup, false);
    cw_.detach(c_first, true);  // back where it stands
    allowGripper(first, true);  // the detach took the gripper's pairs back
    cw_.setConfiguration(c_first, q_now);
    return up;
  };
  // The grasp's tool poses, in groups tried in turn: from any side (the roll about the
  // object's axis free), or, a box, across a side face (the fingers close on the two
  // faces beside it): first across the faces that leave it on the tool's axis, in front
  // of the palm, then across the others.
  const bool box = body_->shape.type == Shape::BOX && !planar(first);
  const Eigen::Isometry3d side = toolInObject(first, -offset, 1.0, Eigen::Vector3d::UnitX());  // any side, rolled
  std::vector<std::vector<Eigen::Isometry3d>> grasp_groups;
  if (box)
  {
    std::vector<Eigen::Isometry3d> centred, off_axis;
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
    for (const Eigen::Vector3d& dir : {x, Eigen::Vector3d(-x), y, Eigen::Vector3d(-y)})
      for (const auto& t : bothWays(start_pose_, toolInObject(first, -offset, 1.0, dir)))
        (halfDepth(dir) <= palm_gap_[first] ? centred : off_axis).push_back(t);
    for (auto* goals : {&centred, &off_axis})
      if (!goals->empty())
        grasp_groups.push_back(std::move(*goals));
  }
  else
    grasp_groups.push_back(bothWays(start_pose_, side));
  // With @p fresh, from random seeds of its own (a search after one that found nothing
  // it took would otherwise go through the same seeds again).
  auto solvePick = [&](std::vector<double>& q, const std::function<bool(const std::vector<double>&)>& accept,
                       bool fresh = false) {
    const auto tm = Clock::now();
    const ArmPlanner p(cw_, c_first);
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
      if ((found = p.ik(goals, cw_.configuration(c_first), ik, q, accept)))
        break;
    }
    t_motion_ += ms(tm, Clock::now());
    t_ik_ += ms(tm, Clock::now());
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
      blocked_.init.push_back(static_cast<int>(first));
      const std::string why =
          grasps == 0   ? "no collision-free configuration within its limits grasps it"
          : grasps == 1 ? "the one configuration that grasps it cannot lift it straight up"
                        : "of the " + std::to_string(grasps) +
                              " configurations that grasp it, none can lift it straight up";
      return fail(TaskCode::NO_IK_SOLUTION, "arm " + world_.arms()[first].id + " cannot grasp " + object_ +
                                                (lifts ? " and lift it" : "") + ": " + why);
    }
    pick_approach = offObject(first, q, back(first, q), q_pre);
  }
  // To the grasp, the last of the way the straight approach (when there is one).
  allowGripper(first, !pick_approach);
  if (!move(first, pick_approach ? q_pre : q, r))
    return fail(taskCode(r.code), world_.arms()[first].id + " pick: " + r.message);
  addLeg(first, Leg::TRANSIT, "pick", r, Eigen::Isometry3d::Identity());
  allowGripper(first, true);
  if (pick_approach)
  {
    if (!move(first, q, r, true))
      return fail(taskCode(r.code), world_.arms()[first].id + " approach: " + r.message);
    addLeg(first, Leg::TRANSIT, "approach", r, Eigen::Isometry3d::Identity());
  }
  const Eigen::Isometry3d grasp_first = cw_.toolPose(c_first, q).inverse() * start_pose_;
  cw_.attach(c_first, object_, body_->shape, grasp_first);
  tp_.events.push_back({GraspEvent::GRASP, static_cast<int>(first), time_});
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
      blocked_.init.push_back(static_cast<int>(first));
      return fail(TaskCode::NO_IK_SOLUTION, world_.arms()[first].id + " cannot lift " + object_);
    }
    std::vector<double> q_high;
    if (shifted(first, q, Eigen::Vector3d::UnitZ(), q_high, {0.20}))
      q_up = q_high;
    if (!move(first, q_up, r))
      return fail(taskCode(r.code), world_.arms()[first].id + " lift: " + r.message);
    addLeg(first, Leg::TRANSFER, "lift", r, grasp_first);
    allowSupports(sup, false);
  }
  holding_ = grasp_first;
  return true;
}

bool ManipulationPlanner::Task::takeHeld()
{
  const std::size_t first = static_cast<std::size_t>(tp_.sequence.front());
  stage("carry by " + world_.arms()[first].id);
  holding_ = opt_.start.grasp;
  cw_.attach(collision_arm_[first], object_, body_->shape, holding_);
  const auto sup = supports(start_pose_);
  if (sup.empty() || planar(first))
    return true;
  // Stopped while it lifted the object (or before): off its support as pick() lifts it.
  PlanResult r;
  std::vector<double> q_up;
  const std::vector<double> q = cw_.configuration(collision_arm_[first]);
  allowSupports(sup, true);
  if (!shifted(first, q, Eigen::Vector3d::UnitZ(), q_up, {0.20}) && !above(first, q, q_up))
    return fail(TaskCode::NO_IK_SOLUTION, world_.arms()[first].id + " cannot lift " + object_);
  if (!move(first, q_up, r))
    return fail(taskCode(r.code), world_.arms()[first].id + " lift: " + r.message);
  addLeg(first, Leg::TRANSFER, "lift", r, holding_);
  allowSupports(sup, false);
  return true;
}

// Handoff k: from the sequence's arm k to arm k + 1.
bool ManipulationPlanner::Task::handoff(std::size_t k)
{
  PlanResult r;
  const std::size_t a = static_cast<std::size_t>(tp_.sequence[k]);
  const std::size_t b = static_cast<std::size_t>(tp_.sequence[k + 1]);
  stage("handoff " + world_.arms()[a].id + " -> " + world_.arms()[b].id);
  const int ca = collision_arm_[a], cb = collision_arm_[b];
  const auto tm = Clock::now();
  const auto& na = world_.graph().nodes()[tp_.sequence[k]];
  const auto& nb = world_.graph().nodes()[tp_.sequence[k + 1]];
  HandoffOptions ho = opt_.handoff;
  ho.orientation = !planar(a) && !planar(b);
  ho.giver_approach = approach_[a];
  ho.giver_lateral = lateralOf(a);
  ho.seed = opt_.motion.seed;
  // The giver goes home after the handoff: its IK also starts from there (not for
  // planar arms: on the planar scenes it found the same handoffs, 0.1 ms later each).
  if (!planar(a))
    ho.giver_home = home_[a];
  ho.giver_reach = {na.center, na.arm.sphere.radius, na.arm.sphere.inner};
  ho.receiver_reach = {nb.center, nb.arm.sphere.radius, nb.arm.sphere.inner};
  if (ho.orientation)
  {
    // The receiver takes the other end, from the other side.
    const Eigen::Isometry3d giver_in_object = holding_.inverse();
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
  const Eigen::Vector3d receiver_tool = cw_.toolPose(cb, cw_.configuration(cb)).translation();
  const bool in_plane = planar(a) && planar(b);
  const bool sampled = opt_.centralized && opt_.sampled_handoffs > 0;  // (the baseline's own draws instead)
  const auto candidates =
      sampled ? std::vector<Eigen::Vector3d>()
              : meetPointCandidates(cw_, na.center, na.arm.sphere.radius, nb.center, nb.arm.sphere.radius,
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
      const std::vector<double> qa_now = cw_.configuration(ca);
      cw_.setConfiguration(ca, sol.giver_q);
      std::vector<double> pre;
      // (7 cm as well: the MOVO's fingertips still touch the giver's 6 cm back, and
      // its wrist folds onto its forearm 8 cm back.)
      if (!offObject(b, sol.receiver_q, back(b, sol.receiver_q), pre, {0.10, 0.07, 0.05}, static_cast<int>(a)))
        pre.clear();
      cw_.setConfiguration(ca, qa_now);
      it = pre_of.emplace(sol.receiver_q, pre).first;
    }
    return it->second;
  };
  // Of the feasible handoffs, one that both arms reach in a straight line is taken
  // first when there is one (the giver with the receiver where it is, the receiver
  // with the giver at the handoff, to where it approaches from): no search, and
  // shorter motions. Until the receiver approaches, its gripper stays clear of the
  // object. (Where the two arms are before the handoff; solveHandoff puts them back there.)
  const std::vector<double> qa_before = cw_.configuration(ca), qb_before = cw_.configuration(cb);
  // (The solver lets the grippers touch; each move here keeps them as the plan will.)
  const auto straight = [&](const HandoffSolution& sol) {
    receiverTouches(false);
    bool ok = ArmPlanner(cw_, ca).straightFree(qa_before, sol.giver_q, opt_.motion);
    receiverTouches(true);
    if (!ok)
      return false;
    const std::vector<double>& pre = receiverPre(sol);
    receiverTouches(pre.empty());
    cw_.setConfiguration(ca, sol.giver_q);
    ok = ArmPlanner(cw_, cb).straightFree(qb_before, pre.empty() ? sol.receiver_q : pre, opt_.motion);
    cw_.setConfiguration(ca, qa_before);
    receiverTouches(true);
    return ok;
  };
  const Handoff h = sampled ? sampleHandoff(cw_, ca, cb, ho, opt_.sampled_handoffs, 10000)
                            : solveHandoff(cw_, ca, cb, candidates, ho, straight);
  t_meet_ += ms(tm, Clock::now());
  const std::pair<int, int> giver_receiver(static_cast<int>(a), static_cast<int>(b));
  if (!h.ok)
  {
    blocked_.handoffs.push_back(giver_receiver);
    return fail(TaskCode::NO_MEET_POINT, "no feasible handoff between " + world_.arms()[a].id + " and " +
                                             world_.arms()[b].id + " (" + h.why() + ")");
  }
  // The giver brings the object and the receiver comes to take it, grippers facing;
  // when the receiver stands in the giver's way, it goes first (prioritised planning).
  // When the arms cannot get to a handoff, the next one is tried. The grippers may
  // touch each other on the moves where the receiver's may touch the object (each
  // move sets it; the giver's way home leaves it forbidden).
  const HandoffSolution* chosen = nullptr;
  std::string failure;
  const std::size_t legs_before = tp_.legs.size();
  const double time_before = time_;
  TaskCode code = TaskCode::NO_MEET_POINT;
  for (const auto& sol : h.solutions)
  {
    const std::vector<double>& pre = receiverPre(sol);
    receiverTouches(false);  // (as the giver comes)
    const bool receiver_first = cw_.inCollision(ca, sol.giver_q);
    const bool approach = !pre.empty();
    const std::vector<double>& receive_q = approach ? pre : sol.receiver_q;
    bool moved = true;
    if (opt_.centralized)
    {
      // Both arms to the handoff at once, in the composite space.
      receiverTouches(!approach);
      std::vector<Motion> both{{a, sol.giver_q, {}}, {b, receive_q, {}}};
      if ((moved = moveAll(both, r)))
      {
        addLeg(a, Leg::TRANSFER, "to meet point", both[0].result, holding_, false);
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
    for (int step = 0; step < 2 && moved && !opt_.centralized; ++step)
    {
      const bool giver_now = (step == 0) != receiver_first;
      // The receiver's gripper keeps clear of the object but for its last straight move
      // onto it (without an approach: all of its way, and then while it waits there).
      receiverTouches(!approach && (!giver_now || receiver_first));
      if (giver_now && (moved = move(a, sol.giver_q, r, straight_known)))
        addLeg(a, Leg::TRANSFER, "to meet point", r, holding_);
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
    tp_.legs.resize(legs_before);
    time_ = time_before;
    cw_.setConfiguration(ca, qa_before);
    cw_.setConfiguration(cb, qb_before);
  }
  if (!chosen)
  {
    blocked_.handoffs.push_back(giver_receiver);
    return fail(code, failure + " (" + std::to_string(h.solutions.size()) + " handoffs tried)");
  }
  const HandoffSolution& hs = *chosen;
  const Eigen::Isometry3d object_pose = cw_.toolPose(ca, hs.giver_q) * holding_;
  tp_.meet_points.push_back(object_pose.translation());
  cw_.detach(ca, false);
  holding_ = cw_.toolPose(cb, hs.receiver_q).inverse() * object_pose;
  cw_.attach(cb, object_, body_->shape, holding_);
  tp_.events.push_back({GraspEvent::GRASP, static_cast<int>(b), time_});
  tp_.events.push_back({GraspEvent::RELEASE, static_cast<int>(a), time_});
  // The giver goes home, backing off against its approach first.
  if (!goHome(a, back(a, hs.giver_q), r, static_cast<int>(b)))
    return fail(taskCode(r.code), world_.arms()[a].id + " retreat: " + r.message);
  return true;
}

bool ManipulationPlanner::Task::place()
{
  std::vector<double> q;
  PlanResult r;
  const std::size_t last = static_cast<std::size_t>(tp_.sequence.back());
  stage("place by " + world_.arms()[last].id);
  const int cl = collision_arm_[last];
  // When the last arm cannot carry the object to the goal, another arm may carry it part
  // of the way: one that picks and hands it over (the arm alone), or the last arm
  // handed it elsewhere (a sequence without this handoff).
  const auto carryBlocked = [&] {
    if (tp_.sequence.size() == 1)
      blocked_.init.push_back(tp_.sequence[0]);
    else
      blocked_.handoffs.emplace_back(tp_.sequence[tp_.sequence.size() - 2], tp_.sequence.back());
  };
  // Place: the tool where the held object sits at the goal (any turn about the
  // vertical), reached from just above it; a planar arm puts it down where it is.
  if (planar(last))
  {
    if (!solveTool(last, goal_, holding_.inverse(), q))
    {
      blocked_.goal.push_back(static_cast<int>(last));
      return fail(TaskCode::NO_IK_SOLUTION, "arm " + world_.arms()[last].id + " cannot place " + object_ +
                                                " at the goal: " + kNoPlace);
    }
    if (!move(last, q, r))
    {
      carryBlocked();
      return fail(taskCode(r.code), world_.arms()[last].id + " place: " + r.message);
    }
    addLeg(last, Leg::TRANSFER, "place", r, holding_);
  }
  else
  {
    // The arm at the goal with the object resting on its support, and just above it,
    // clear of the support, from where it lowers the object straight down onto it (a
    // place whose way down is blocked, by a box beside the goal, is passed over).
    const std::vector<double> here = cw_.configuration(cl);
    const std::vector<std::string> sup = supports(goal_);
    const ArmPlanner p(cw_, cl);
    std::vector<double> q_up;
    IkOptions ik = ikOptions(last);
    ik.then = home_[last];                   // where it goes after the place
    ik.roll_center = holding_.translation();  // turning the object about its own axis
    // Four times the other searches' random restarts: the places that only random seeds
    // find are often found late, and a place missed ends the sequence (with the objects
    // and goals of the MOVO and grocery scenes moved by up to 10 cm, 5 seeds each, 2
    // places in 650 plans were found after the 120th seed; goals that 480 seeds do not
    // reach, 8000 did not either).
    ik.restarts *= 4;
    allowSupports(sup, true);
    const auto tm = Clock::now();
    int holds = 0;  // collision-free configurations that hold the object at the goal
    const bool found = p.ik(bothWays(goal_, holding_.inverse()), here, ik, q, [&](const std::vector<double>& q_place) {
      ++holds;
      allowSupports(sup, false);  // above the goal, clear of the support too
      const bool up = above(last, q_place, q_up);
      allowSupports(sup, true);
      return up && p.straightFree(q_up, q_place, opt_.motion);
    });
    allowSupports(sup, false);
    t_motion_ += ms(tm, Clock::now());
    t_ik_ += ms(tm, Clock::now());
    if (!found)
    {
      blocked_.goal.push_back(static_cast<int>(last));
      const std::string why =
          holds == 0   ? kNoPlace
          : holds == 1 ? "the one configuration that holds it there cannot lower it straight onto the goal"
                       : "of the " + std::to_string(holds) +
                             " configurations that hold it there, none can lower it straight onto the goal";
      return fail(TaskCode::NO_IK_SOLUTION,
                  "arm " + world_.arms()[last].id + " cannot place " + object_ + " at the goal: " + why);
    }
    if (!move(last, q_up, r))
    {
      carryBlocked();
      return fail(taskCode(r.code), world_.arms()[last].id + " to the goal: " + r.message);
    }
    addLeg(last, Leg::TRANSFER, "to goal", r, holding_);
    allowSupports(sup, true);
    if (!move(last, q, r, true))
      return fail(taskCode(r.code), world_.arms()[last].id + " place: " + r.message);
    addLeg(last, Leg::TRANSFER, "place", r, holding_);
    allowSupports(sup, false);
  }
  const Eigen::Isometry3d put_down = cw_.detach(cl, true);
  tp_.events.push_back({GraspEvent::RELEASE, static_cast<int>(last), time_});
  // Home, backing off against its approach first (the grasp is from the side).
  if (!goHome(last, back(last, cw_.configuration(cl)), r))
    return fail(taskCode(r.code), world_.arms()[last].id + " retreat: " + r.message);

  tp_.object_end = put_down;
  return true;
}

TaskPlan ManipulationPlanner::planAlong(const std::string& object, const Eigen::Isometry3d& goal,
                                        const ManipulationOptions& opt, const SequenceExclusions& without,
                                        SequenceExclusions& blocked)
{
  return Task(*this, object, goal, opt, without, blocked).run();
}
}  // namespace ssg
