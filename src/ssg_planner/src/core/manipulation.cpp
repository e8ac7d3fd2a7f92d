// ManipulationPlanner: the collision world built from the World and kept up to date,
// and plan(): along the graph's arm sequence, then along others without what failed
// (one sequence's plan is manipulation_task.cpp's).
#include "ssg_core/manipulation.h"

#include <algorithm>
#include <cmath>

#include "stopwatch.h"

namespace ssg
{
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

double ManipulationPlanner::clearOfGripper(std::size_t a, const Shape& shape, const Eigen::Isometry3d& tool_in_object,
                                           double at_least) const
{
  std::vector<double> key{static_cast<double>(a), static_cast<double>(shape.type), at_least};
  key.insert(key.end(), shape.dimensions.begin(), shape.dimensions.end());
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      key.push_back(std::round(tool_in_object.matrix()(i, j) * 1e6) / 1e6);
  const auto hit = clear_of_gripper_.find(key);
  if (hit != clear_of_gripper_.end())
    return hit->second;
  const CollisionWorld& cw = *collision_;
  const int c = collision_arm_.at(a);
  const auto grippers = cw.gripperOwners(c);
  // The gripper's links stand rigid in the tool frame: where the arm is does not matter.
  const Eigen::Isometry3d tool = cw.toolPose(c, cw.configuration(c));
  const Eigen::Vector3d ahead = tool_in_object.linear() * approach_.at(a);  // the approach, object frame
  const auto touches = [&](double k) {
    Eigen::Isometry3d t = tool_in_object;
    t.translation() -= k * ahead;
    for (const auto& h : cw.shapeContacts(shape, tool * t.inverse()))
      if (std::find(grippers.begin(), grippers.end(), h) != grippers.end())
        return true;
    return false;
  };
  double k = at_least;
  for (double x = at_least; x <= at_least + 0.1 + 1e-9; x += 0.002)
    if (!touches(x))
    {
      k = x;
      break;
    }
  clear_of_gripper_[key] = k;
  return k;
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
}  // namespace ssg
