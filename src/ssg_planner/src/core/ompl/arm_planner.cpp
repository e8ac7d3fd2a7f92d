// All OMPL glue of the core lives in this folder.
#include "ssg_core/arm_planner.h"

#include <kdl/chainiksolverpos_lma.hpp>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <random>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ssg
{
namespace
{
using Clock = std::chrono::steady_clock;

/// OMPL's planners, sampler and simplifier each own a generator; these seed it per query.
template <class Planner>
class Seeded : public Planner
{
public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint64_t seed) : Planner(si)
  {
    this->rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed));
  }
};

class SeededSimplifier : public og::PathSimplifier
{
public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint64_t seed) : og::PathSimplifier(si)
  {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed * 7919 + 1));
  }
};

class SeededSampler : public ob::RealVectorStateSampler
{
public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed) : ob::RealVectorStateSampler(space)
  {
    rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed * 104729 + 3));
  }
};

bool finite(const std::vector<double>& q)
{
  for (double v : q)
    if (!std::isfinite(v))
      return false;
  return true;
}

std::string vec(const std::vector<double>& q)
{
  std::string s = "[";
  for (std::size_t i = 0; i < q.size(); ++i)
  {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.3f", i ? ", " : "", q[i]);
    s += buf;
  }
  return s + "]";
}

/// Plans from @p start to @p goal in the joint space bounded by @p limits: a straight line
/// when it is free, else RRTConnect (or RRT*) within the time left, then shortcutting.
/// @return false when no path was found in time.
bool solveJointSpace(const std::vector<JointLimits>& limits, const std::function<bool(const std::vector<double>&)>& valid,
                     const std::vector<double>& start, const std::vector<double>& goal, const PlanOptions& o,
                     Clock::time_point t0, std::vector<std::vector<double>>& path_out)
{
  const std::size_t n = limits.size();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  double extent2 = 0.0;
  for (std::size_t j = 0; j < n; ++j)
  {
    const auto& l = limits[j];
    const double lo = l.continuous ? -M_PI : l.lower, hi = l.continuous ? M_PI : l.upper;
    bounds.setLow(static_cast<unsigned>(j), std::min(lo, std::min(start[j], goal[j])));
    bounds.setHigh(static_cast<unsigned>(j), std::max(hi, std::max(start[j], goal[j])));
    extent2 += (hi - lo) * (hi - lo);
  }
  space->setBounds(bounds);
  const std::uint64_t seed = o.seed;
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  std::vector<double> q(n);
  si->setStateValidityChecker([&valid, &q, n](const ob::State* s) {
    const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    q.assign(v, v + n);
    return valid(q);
  });
  si->setStateValidityCheckingResolution(o.resolution / std::sqrt(extent2));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(space), g(space);
  for (std::size_t j = 0; j < n; ++j)
  {
    s[j] = start[j];
    g[j] = goal[j];
  }
  pdef->setStartAndGoalStates(s, g);
  path_out.clear();
  // A straight line is the best path when it is free.
  if (si->checkMotion(s.get(), g.get()))
  {
    path_out = {start, goal};
    return true;
  }
  ob::PlannerPtr planner;
  if (o.planner == PlanOptions::RRT_STAR)
    planner = std::make_shared<Seeded<og::RRTstar>>(si, seed);
  else
    planner = std::make_shared<Seeded<og::RRTConnect>>(si, seed);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const double left = o.time_limit - std::chrono::duration<double>(Clock::now() - t0).count();
  if (planner->solve(ob::timedPlannerTerminationCondition(std::max(0.0, left))) != ob::PlannerStatus::EXACT_SOLUTION)
    return false;
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  if (o.simplify)
    SeededSimplifier(si, seed).shortcutPath(*path);
  for (std::size_t k = 0; k < path->getStateCount(); ++k)
  {
    const double* v = path->getState(static_cast<unsigned>(k))->as<ob::RealVectorStateSpace::StateType>()->values;
    path_out.emplace_back(v, v + n);
  }
  return true;
}

struct QuietOmpl
{
  QuietOmpl() { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
};
const QuietOmpl quiet_ompl;
}  // namespace

const char* planCodeName(PlanCode c)
{
  switch (c)
  {
    case PlanCode::SUCCESS: return "SUCCESS";
    case PlanCode::INVALID_INPUT: return "INVALID_INPUT";
    case PlanCode::START_IN_COLLISION: return "START_IN_COLLISION";
    case PlanCode::GOAL_IN_COLLISION: return "GOAL_IN_COLLISION";
    case PlanCode::NO_IK_SOLUTION: return "NO_IK_SOLUTION";
    case PlanCode::TIMED_OUT: return "TIMED_OUT";
  }
  return "?";
}

ArmPlanner::ArmPlanner(const CollisionWorld& world, int arm) : world_(world), arm_(arm) {}

bool ArmPlanner::valid(const std::vector<double>& q) const
{
  return world_.armModel(arm_).withinLimits(q) && !world_.inCollision(arm_, q);
}

PlanResult ArmPlanner::plan(const std::vector<double>& start, const std::vector<double>& goal,
                            const PlanOptions& o) const
{
  const auto t0 = Clock::now();
  const ArmModel& model = world_.armModel(arm_);
  const std::size_t n = model.dof();
  PlanResult r;
  auto done = [&](PlanCode code, std::string msg) {
    r.code = code;
    r.message = std::move(msg);
    r.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  };
  if (start.size() != n || goal.size() != n)
    return done(PlanCode::INVALID_INPUT, "expected " + std::to_string(n) + " joint values");
  if (!finite(start) || !finite(goal))
    return done(PlanCode::INVALID_INPUT, "a joint value is not finite");
  if (!model.withinLimits(start, 1e-6))
    return done(PlanCode::INVALID_INPUT, "the start " + vec(start) + " is outside the joint limits");
  if (!model.withinLimits(goal, 1e-6))
    return done(PlanCode::INVALID_INPUT, "the goal " + vec(goal) + " is outside the joint limits");
  if (world_.inCollision(arm_, start))
  {
    const auto c = world_.contacts(arm_, start);
    return done(PlanCode::START_IN_COLLISION,
                "the start is in collision" + (c.empty() ? std::string() : ": " + c[0].first + " with " + c[0].second));
  }
  if (world_.inCollision(arm_, goal))
  {
    const auto c = world_.contacts(arm_, goal);
    return done(PlanCode::GOAL_IN_COLLISION,
                "the goal is in collision" + (c.empty() ? std::string() : ": " + c[0].first + " with " + c[0].second));
  }

  const auto free = [this](const std::vector<double>& q) { return !world_.inCollision(arm_, q); };
  if (!solveJointSpace(model.limits(), free, start, goal, o, t0, r.path))
    return done(PlanCode::TIMED_OUT, "no path within " + std::to_string(o.time_limit) + " s");
  r.trajectory = timeParameterize(r.path, o.acceleration, o.sample_period);
  return done(PlanCode::SUCCESS, "planned " + std::to_string(r.path.size()) + " waypoints");
}

bool ArmPlanner::ik(const Eigen::Isometry3d& goal, const std::vector<double>& reference, const IkOptions& o,
                    std::vector<double>& out) const
{
  const ArmModel& model = world_.armModel(arm_);
  const std::size_t n = model.dof();
  if (!goal.matrix().allFinite() || reference.size() != n)
    return false;
  const Eigen::Isometry3d in_root = world_.armBase(arm_).inverse() * goal;
  Eigen::Matrix<double, 6, 1> weights;
  const double w_rot = o.orientation ? 0.3 : 0.0;
  weights << 1, 1, 1, w_rot, w_rot, w_rot;
  KDL::ChainIkSolverPos_LMA solver(model.chain(), weights, 1e-7, 300);
  std::mt19937_64 rng(o.seed);
  KDL::JntArray seed(static_cast<unsigned>(n)), sol(static_cast<unsigned>(n));
  bool found = false;
  double best = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt <= o.restarts; ++attempt)
  {
    // The first attempt starts from the reference, the others from random seeds.
    for (std::size_t j = 0; j < n; ++j)
    {
      const auto& l = model.limits()[j];
      seed(static_cast<unsigned>(j)) =
          attempt == 0 ? reference[j]
                       : std::uniform_real_distribution<double>(l.continuous ? -M_PI : l.lower,
                                                                l.continuous ? M_PI : l.upper)(rng);
    }
    Eigen::Isometry3d target = in_root;
    if (o.orientation && o.free_roll && attempt > 0)
      target.linear() =
          target.linear() *
          Eigen::AngleAxisd(std::uniform_real_distribution<double>(-M_PI, M_PI)(rng), o.roll_axis).toRotationMatrix();
    KDL::Frame f;
    for (int r = 0; r < 3; ++r)
    {
      f.p[r] = target.translation()[r];
      for (int c = 0; c < 3; ++c)
        f.M(r, c) = target.linear()(r, c);
    }
    solver.CartToJnt(seed, f, sol);  // its code is not final: the reached pose is checked below
    std::vector<double> q(n);
    for (std::size_t j = 0; j < n; ++j)
    {
      double v = sol(static_cast<unsigned>(j));
      const auto& l = model.limits()[j];
      // Revolute joints: the equivalent angle within the limits, if there is one.
      if (!l.continuous)
      {
        while (v > l.upper && v - 2 * M_PI >= l.lower)
          v -= 2 * M_PI;
        while (v < l.lower && v + 2 * M_PI <= l.upper)
          v += 2 * M_PI;
      }
      else
        v = std::remainder(v, 2 * M_PI);
      q[j] = v;
    }
    if (!model.withinLimits(q, 1e-9))
      continue;
    const Eigen::Isometry3d reached = model.forward(q);
    if ((reached.translation() - target.translation()).norm() > o.position_tolerance)
      continue;
    if (o.orientation)
    {
      double err;
      if (o.free_roll)
        err = std::acos(std::clamp((reached.linear() * o.roll_axis).dot(in_root.linear() * o.roll_axis), -1.0, 1.0));
      else
        err = Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle();
      if (err > o.angle_tolerance)
        continue;
    }
    if (o.collision_free && world_.inCollision(arm_, q))
      continue;
    double d = 0.0;
    for (std::size_t j = 0; j < n; ++j)
      d += (q[j] - reference[j]) * (q[j] - reference[j]);
    if (d < best)
    {
      best = d;
      out = q;
      found = true;
    }
    if (found && attempt >= 3)
      break;  // a few solutions to choose from are enough
  }
  return found;
}

PlanResult ArmPlanner::planToPose(const std::vector<double>& start, const Eigen::Isometry3d& goal,
                                  const PlanOptions& options, const IkOptions& ik_options) const
{
  std::vector<double> q;
  if (!ik(goal, start, ik_options, q))
  {
    PlanResult r;
    r.code = PlanCode::NO_IK_SOLUTION;
    r.message = "no collision-free configuration within the limits reaches the pose";
    return r;
  }
  return plan(start, q, options);
}

Trajectory ArmPlanner::timeParameterize(const std::vector<std::vector<double>>& path, double acceleration,
                                        double period) const
{
  const ArmModel& model = world_.armModel(arm_);
  Trajectory tr;
  tr.joint_names = model.jointNames();
  if (path.empty())
    return tr;
  tr.t.push_back(0.0);
  tr.q.push_back(path.front());
  double t_start = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const auto& a = path[k - 1];
    const auto& b = path[k];
    // Path parameter s in [0, 1] along the segment: the slowest joint bounds its rates.
    double v = std::numeric_limits<double>::infinity(), acc = v;
    for (std::size_t j = 0; j < a.size(); ++j)
    {
      const double d = std::abs(b[j] - a[j]);
      if (d < 1e-12)
        continue;
      const double vmax = model.limits()[j].velocity > 0 ? model.limits()[j].velocity : 1.0;
      v = std::min(v, vmax / d);
      acc = std::min(acc, acceleration / d);
    }
    if (!std::isfinite(v))
      continue;  // a repeated waypoint
    double t_acc, total;
    if (v * v / acc >= 1.0)
    {
      t_acc = std::sqrt(1.0 / acc);  // triangle: never reaches v
      total = 2 * t_acc;
      v = acc * t_acc;
    }
    else
    {
      t_acc = v / acc;
      total = 1.0 / v + t_acc;
    }
    auto s_at = [&](double t) {
      if (t < t_acc)
        return 0.5 * acc * t * t;
      if (t > total - t_acc)
        return 1.0 - 0.5 * acc * (total - t) * (total - t);
      return 0.5 * acc * t_acc * t_acc + v * (t - t_acc);
    };
    const int steps = std::max(1, static_cast<int>(std::ceil(total / period)));
    for (int i = 1; i <= steps; ++i)
    {
      const double t = total * i / steps;
      const double s = i == steps ? 1.0 : s_at(t);
      std::vector<double> q(a.size());
      for (std::size_t j = 0; j < a.size(); ++j)
        q[j] = a[j] + s * (b[j] - a[j]);
      tr.t.push_back(t_start + t);
      tr.q.push_back(q);
    }
    t_start += total;
  }
  return tr;
}
CompositePlanner::CompositePlanner(CollisionWorld& world, std::vector<int> arms) : world_(world), arms_(std::move(arms))
{
}

bool CompositePlanner::valid(const std::vector<double>& x) const
{
  std::size_t k = 0;
  std::vector<std::vector<double>> qs;
  for (int a : arms_)
  {
    const std::size_t n = world_.armModel(a).dof();
    qs.emplace_back(x.begin() + static_cast<long>(k), x.begin() + static_cast<long>(k + n));
    k += n;
  }
  for (std::size_t i = 0; i < arms_.size(); ++i)
    world_.setConfiguration(arms_[i], qs[i]);
  for (std::size_t i = 0; i < arms_.size(); ++i)
    if (world_.inCollision(arms_[i], qs[i]))
      return false;
  return true;
}

PlanResult CompositePlanner::plan(const std::vector<double>& start, const std::vector<double>& goal,
                                  const PlanOptions& o) const
{
  const auto t0 = Clock::now();
  PlanResult r;
  std::vector<std::vector<double>> saved;
  for (int a : arms_)
    saved.push_back(world_.configuration(a));
  auto done = [&](PlanCode code, std::string msg) {
    for (std::size_t i = 0; i < arms_.size(); ++i)
      world_.setConfiguration(arms_[i], saved[i]);
    r.code = code;
    r.message = std::move(msg);
    r.planning_time = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  };
  std::size_t n = 0;
  for (int a : arms_)
    n += world_.armModel(a).dof();
  if (start.size() != n || goal.size() != n || !finite(start) || !finite(goal))
    return done(PlanCode::INVALID_INPUT, "expected " + std::to_string(n) + " finite joint values");
  if (!valid(start))
    return done(PlanCode::START_IN_COLLISION, "the composite start is in collision");
  if (!valid(goal))
    return done(PlanCode::GOAL_IN_COLLISION, "the composite goal is in collision");

  std::vector<JointLimits> limits;
  for (int a : arms_)
    limits.insert(limits.end(), world_.armModel(a).limits().begin(), world_.armModel(a).limits().end());
  const auto free = [this](const std::vector<double>& x) { return valid(x); };
  if (!solveJointSpace(limits, free, start, goal, o, t0, r.path))
    return done(PlanCode::TIMED_OUT, "no composite path within " + std::to_string(o.time_limit) + " s");
  return done(PlanCode::SUCCESS, "planned " + std::to_string(r.path.size()) + " composite waypoints");
}
}  // namespace ssg
