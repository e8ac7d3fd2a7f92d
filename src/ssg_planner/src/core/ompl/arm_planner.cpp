// All OMPL glue of the core lives in this folder.
#include "ssg_core/arm_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <utility>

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

}  // namespace

/// What certified motion checks need of the world, for states of n coordinates.
struct Certificate
{
  /// Per clearance channel, per coordinate: how far a unit of that coordinate's motion
  /// can bring the channel's parts together [m] (CollisionWorld::sweepChannels).
  std::vector<std::vector<double>> radii;
  /// -1 when the state is in collision; else lowers each bounds[c] (on entry channel c's
  /// cap [m]) to a lower bound on channel c's clearance.
  std::function<double(const std::vector<double>&, std::vector<double>&)> clearance;
  /// The exact least clearance over all the pairs [m] (a bound for every channel) of a
  /// state that `clearance` found free, or the cap (second argument) when it is at least
  /// that. For where the bounds are too small to clear a step.
  std::function<double(const std::vector<double>&, double)> exact;
};

namespace
{

/// Certified straight moves. A straight move by dq brings the two parts of a clearance
/// channel c nearer by at most D_c = sum_j radii_cj |dq_j|, so a state whose channel c
/// has clearance d_c clears the stretch of the move within min_c d_c / D_c of it. Where
/// the channels' bounds clear less than `resolution` rad of joint motion, the walk takes
/// the shorter certified steps, down to an eighth of it; below that the state's exact
/// clearance is asked whether it clears that much (a move that passes nearer than that
/// is refused as unproven); without an exact clearance, states are checked every
/// `resolution` rad there, as OMPL's discrete validator does. The move is walked from
/// both ends, after plain tests at its middle and quarters (most moves that fail, fail
/// there), the end with the shorter step first: that end is the nearer to something,
/// where a collision is likelier (1.6 to 5.3 % fewer instructions than ends in turn).
class StraightMove
{
public:
  StraightMove(Certificate certificate, std::size_t n, double resolution, double cap)
    : cert_(std::move(certificate))
    , resolution_(resolution)
    , cap_(cap)
    , n_(n)
    , a_(n)
    , b_(n)
    , q_(n)
    , sweep_(cert_.radii.size())
    , bounds_(cert_.radii.size())
  {
  }

  /// True when the move from @p x to @p y (n values each) is free.
  bool free(const double* x, const double* y) const
  {
    if (!setup(x, y))
      return step(b_, 0.0) >= 0.0;
    for (const double t : {0.5, 0.25, 0.75})
      if (std::min(t, 1.0 - t) * len_ > resolution_ && step(at(t), 0.0) < 0.0)
        return false;
    double lo = 0.0, hi = 1.0;
    double step_hi = step(b_, 1.0);
    if (step_hi < 0.0)
      return false;
    double step_lo = step(a_, 1.0);
    if (step_lo < 0.0)
      return false;
    while (lo + step_lo < hi - step_hi)
    {
      if (step_lo <= step_hi)
      {
        lo += step_lo;
        step_lo = step(at(lo), hi - lo);
      }
      else
      {
        hi -= step_hi;
        step_hi = step(at(hi), hi - lo);
      }
      if (step_lo < 0.0 || step_hi < 0.0)
        return false;
    }
    return true;
  }

  /// Walks the move from @p x: true when it is free; else false, with @p t the fraction
  /// of it that was found free.
  bool freeUntil(const double* x, const double* y, double& t) const
  {
    t = 0.0;
    if (!setup(x, y))
      return step(b_, 0.0) >= 0.0;
    double c = std::max(step(a_, 1.0), floor_);
    while (t < 1.0)
    {
      const double next = std::min(1.0, t + c);
      c = step(next >= 1.0 ? b_ : at(next), 1.0 - next);
      if (c < 0.0)
        return false;
      t = next;
    }
    return true;
  }

private:
  /// Reads the two ends and each channel's sweep; false when they coincide.
  bool setup(const double* x, const double* y) const
  {
    double len2 = 0.0;
    for (std::size_t j = 0; j < n_; ++j)
    {
      a_[j] = x[j];
      b_[j] = y[j];
      len2 += (y[j] - x[j]) * (y[j] - x[j]);
    }
    for (std::size_t c = 0; c < sweep_.size(); ++c)
    {
      sweep_[c] = 0.0;
      for (std::size_t j = 0; j < n_; ++j)
        sweep_[c] += cert_.radii[c][j] * std::abs(b_[j] - a_[j]);
    }
    len_ = std::sqrt(len2);
    floor_ = len_ > 0.0 ? resolution_ / len_ : 1.0;
    return len_ > 1e-12;
  }
  /// The stretch of the move (a fraction of it) that the state @p q clears, looking
  /// @p left ahead, at least the floor; -1 when @p q is in collision.
  double step(const std::vector<double>& q, double left) const
  {
    for (std::size_t c = 0; c < sweep_.size(); ++c)
      bounds_[c] = std::min(cap_, sweep_[c] * left);
    if (cert_.clearance(q, bounds_) < 0.0)
      return -1.0;
    double t = left, widest = 0.0;
    for (std::size_t c = 0; c < sweep_.size(); ++c)
      if (sweep_[c] > 0.0)
      {
        t = std::min(t, bounds_[c] / sweep_[c]);
        widest = std::max(widest, sweep_[c]);
      }
    if (t >= floor_ || left <= 0.0 || !cert_.exact || widest <= 0.0)
      return std::max(t, floor_);
    if (t >= floor_ / 8)
      return t;  // a shorter step, still certified
    const double want = std::min(floor_, left);
    const double te = std::min(cert_.exact(q, want * widest) / widest, want);
    return te >= floor_ / 8 || te >= left ? te : -1.0;
  }
  const std::vector<double>& at(double t) const
  {
    for (std::size_t j = 0; j < n_; ++j)
      q_[j] = a_[j] + t * (b_[j] - a_[j]);
    return q_;
  }
  Certificate cert_;
  double resolution_, cap_;
  std::size_t n_;
  mutable std::vector<double> a_, b_, q_, sweep_, bounds_;
  mutable double floor_ = 1.0, len_ = 0.0;  // len_: the move's length [rad]
};

/// OMPL's motion checks by StraightMove.
class SweptMotionValidator : public ob::MotionValidator
{
public:
  SweptMotionValidator(const ob::SpaceInformationPtr& si, const Certificate& certificate, double resolution,
                       double cap)
    : ob::MotionValidator(si), move_(certificate, si->getStateDimension(), resolution, cap)
  {
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override
  {
    return count(move_.free(values(s1), values(s2)));
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override
  {
    double t = 0.0;
    const bool ok = move_.freeUntil(values(s1), values(s2), t);
    if (!ok && last_valid.first)
      si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
    if (!ok)
      last_valid.second = t;
    return count(ok);
  }

private:
  static const double* values(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }
  bool count(bool ok) const
  {
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  StraightMove move_;
};

/// Drops the vertices of @p path that a straight move passes by: from each vertex in
/// turn, straight to the last later one that it reaches by a free move. (The planner's
/// trees leave detours that a few random shortcuts seldom all find, and each vertex is a
/// corner where the timing may stop.) With @p ends_known, the move from the first vertex
/// to the last is known not to be free.
void skipVertices(const ob::SpaceInformation& si, og::PathGeometric& path, bool ends_known)
{
  auto& states = path.getStates();
  for (std::size_t i = 0; i + 2 < states.size(); ++i)
    for (std::size_t j = states.size() - (i == 0 && ends_known ? 2 : 1); j > i + 1; --j)
      if (si.checkMotion(states[i], states[j]))
      {
        for (std::size_t k = i + 1; k < j; ++k)
          si.freeState(states[k]);
        states.erase(states.begin() + static_cast<std::ptrdiff_t>(i + 1), states.begin() + static_cast<std::ptrdiff_t>(j));
        break;
      }
}

/// Plans from @p start to @p goal in the joint space bounded by @p limits: a straight line
/// when it is free (only that with @p straight_only), else RRTConnect (or RRT*, grown
/// from the end with less clearance first) within the time left, then shortcutting
/// (with PlanOptions::ompl_defaults, the search and OMPL's simplifier alone).
/// States are checked with @p valid; motions with @p certificate (see
/// SweptMotionValidator), or every `resolution` rad when the options say so.
/// @return false when no path was found in time.
bool solveJointSpace(const std::vector<JointLimits>& limits,
                     const std::function<bool(const std::vector<double>&)>& valid, const Certificate& certificate,
                     const std::vector<double>& start, const std::vector<double>& goal, const PlanOptions& o,
                     Clock::time_point t0, std::vector<std::vector<double>>& path_out, bool straight_only = false)
{
  const std::size_t n = limits.size();
  path_out.clear();
  // A straight line is the best path when it is free (checked before any OMPL set-up).
  const bool straight_first = straight_only || !o.ompl_defaults;
  if (o.swept_checks && straight_first)
  {
    if (StraightMove(certificate, n, o.resolution, o.clearance_cap).free(start.data(), goal.data()))
    {
      path_out = {start, goal};
      return true;
    }
    if (straight_only)
      return false;
  }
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
  if (o.swept_checks)
    si->setMotionValidator(std::make_shared<SweptMotionValidator>(si, certificate, o.resolution, o.clearance_cap));
  si->setup();

  ob::ScopedState<> s(space), g(space);
  for (std::size_t j = 0; j < n; ++j)
  {
    s[j] = start[j];
    g[j] = goal[j];
  }
  if (!o.swept_checks && straight_first && si->checkMotion(s.get(), g.get()))
  {
    path_out = {start, goal};
    return true;
  }
  if (straight_only)
    return false;
  // RRT* grows one tree. From open space it seldom finds its way into a tight spot (only
  // the samples near the goal lead there), while a tree rooted in the tight spot grows
  // out of it. So it grows first from the end with less clearance, and when it has no
  // path by half the time, from the other end for the rest (its path, turned round when
  // it grew from the goal, is as long either way: the cost RRT* lowers). See the README
  // for what this measured.
  const bool star = o.planner == PlanOptions::RRT_STAR;
  bool from_goal = star && certificate.exact &&
                   certificate.exact(goal, o.clearance_cap) < certificate.exact(start, o.clearance_cap);
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const double now = elapsed(), half = now + 0.5 * std::max(0.0, o.time_limit - now);
  bool solved = false;
  ob::ProblemDefinitionPtr pdef;
  for (int attempt = 0; attempt < (star ? 2 : 1) && !solved; ++attempt)
  {
    if (attempt == 1)
      from_goal = !from_goal;
    pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(from_goal ? g : s, from_goal ? s : g);
    ob::PlannerPtr planner;
    if (star)
      planner = std::make_shared<Seeded<og::RRTstar>>(si, seed);
    else
      planner = std::make_shared<Seeded<og::RRTConnect>>(si, seed);
    planner->setProblemDefinition(pdef);
    if (o.range > 0.0 && !o.ompl_defaults)
      planner->params().setParam("range", std::to_string(o.range));
    planner->setup();
    // (RRT*'s first try gives up at half time only when it has no path by then.)
    const bool first_of_two = star && attempt == 0;
    const ob::PlannerTerminationCondition ptc([&] {
      const double t = elapsed();
      return t >= o.time_limit || (first_of_two && t >= half && !pdef->hasExactSolution()) ||
             o.isCanceled();
    });
    solved = planner->solve(ptc) == ob::PlannerStatus::EXACT_SOLUTION;
  }
  if (!solved)
    return false;
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  if (o.ompl_defaults)
    SeededSimplifier(si, seed).simplify(*path, std::max(0.0, o.time_limit - elapsed()));
  else if (o.simplify)
  {
    skipVertices(*si, *path, !from_goal);  // (the straight line was checked first)
    SeededSimplifier(si, seed).shortcutPath(*path, static_cast<unsigned>(std::max(0, o.shortcuts)), 1);
  }
  for (std::size_t k = 0; k < path->getStateCount(); ++k)
  {
    const double* v = path->getState(static_cast<unsigned>(k))->as<ob::RealVectorStateSpace::StateType>()->values;
    path_out.emplace_back(v, v + n);
  }
  if (from_goal)
    std::reverse(path_out.begin(), path_out.end());
  return true;
}

struct QuietOmpl
{
  QuietOmpl() { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
};
const QuietOmpl quiet_ompl;

/// Why a search for a @p what found none: its cancel, or its time limit.
std::pair<PlanCode, std::string> searchFailure(const PlanOptions& o, const std::string& what)
{
  if (o.isCanceled())
    return {PlanCode::CANCELED, "canceled"};
  return {PlanCode::TIMED_OUT, "no " + what + " within " + std::to_string(o.time_limit) + " s"};
}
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
    case PlanCode::CANCELED: return "CANCELED";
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
    return done(PlanCode::START_IN_COLLISION, "the start is in collision" + world_.contactNote(arm_, start));
  if (world_.inCollision(arm_, goal))
    return done(PlanCode::GOAL_IN_COLLISION, "the goal is in collision" + world_.contactNote(arm_, goal));

  const Certificate cert = certificate();
  if (!solveJointSpace(model.limits(), [this](const std::vector<double>& q) { return !world_.inCollision(arm_, q); },
                       cert, start, goal, o, t0, r.path))
  {
    const auto [code, why] = searchFailure(o, "path");
    return done(code, why);
  }
  r.trajectory = timed(r.path, o, cert);
  return done(PlanCode::SUCCESS, "planned " + std::to_string(r.path.size()) + " waypoints");
}

Certificate ArmPlanner::certificate() const
{
  Certificate cert;
  for (auto& c : world_.sweepChannels(arm_))
    cert.radii.push_back(std::move(c.radii));
  cert.clearance = [this](const std::vector<double>& q, std::vector<double>& bounds) {
    return world_.channelClearances(arm_, q, bounds);
  };
  cert.exact = [this](const std::vector<double>& q, double cap) { return world_.clearance(arm_, q, cap); };
  return cert;
}

bool ArmPlanner::straightFree(const std::vector<double>& start, const std::vector<double>& goal,
                              const PlanOptions& o) const
{
  const ArmModel& model = world_.armModel(arm_);
  if (start.size() != model.dof() || goal.size() != model.dof() || !finite(start) || !finite(goal) ||
      !model.withinLimits(start, 1e-6) || !model.withinLimits(goal, 1e-6))
    return false;
  std::vector<std::vector<double>> path;
  return solveJointSpace(model.limits(), [this](const std::vector<double>& q) { return !world_.inCollision(arm_, q); },
                         certificate(), start, goal, o, Clock::now(), path, true);
}

std::vector<double> Trajectory::at(double time) const
{
  if (q.empty())
    return {};
  if (time <= t.front())
    return q.front();
  if (time >= t.back())
    return q.back();
  std::size_t k = 1;
  while (k < t.size() && t[k] < time)
    ++k;
  const double f = std::clamp((time - t[k - 1]) / std::max(1e-12, t[k] - t[k - 1]), 0.0, 1.0);
  std::vector<double> out(q[k].size());
  for (std::size_t j = 0; j < out.size(); ++j)
    out[j] = q[k - 1][j] + f * (q[k][j] - q[k - 1][j]);
  return out;
}

bool ArmPlanner::ik(const Eigen::Isometry3d& goal, const std::vector<double>& reference, const IkOptions& o,
                    std::vector<double>& out) const
{
  return ik(std::vector<Eigen::Isometry3d>{goal}, reference, o, out);
}

bool ArmPlanner::ik(const std::vector<Eigen::Isometry3d>& goals, const std::vector<double>& reference,
                    const IkOptions& o, std::vector<double>& out,
                    const std::function<bool(const std::vector<double>&)>& accept) const
{
  const ArmModel& model = world_.armModel(arm_);
  const std::size_t n = model.dof();
  if (goals.empty() || reference.size() != n || !(o.then.empty() || o.then.size() == n))
    return false;
  std::vector<Eigen::Isometry3d> in_roots;
  for (const auto& goal : goals)
  {
    if (!goal.matrix().allFinite())
      return false;
    in_roots.push_back(world_.armBase(arm_).inverse() * goal);
  }
  const double w_rot = o.orientation ? 0.3 : 0.0;  // [m/rad]
  // A solution from `start` towards `target` (in_root, turned about the free roll axis
  // or not): within the limits, at the goal, collision-free (as asked).
  const auto solve = [&](const std::vector<double>& start, const Eigen::Isometry3d& target,
                         const Eigen::Isometry3d& in_root, std::vector<double>& q) {
    model.localIk(start, target, w_rot, q);  // not final: the reached pose is checked below
    for (std::size_t j = 0; j < n; ++j)
    {
      double& v = q[j];
      const auto& l = model.limits()[j];
      // Revolute joints: the equivalent angle within the limits, if there is one.
      if (!l.continuous)
      {
        while (v > l.upper && v - 2 * M_PI >= l.lower)
          v -= 2 * M_PI;
        while (v < l.lower && v + 2 * M_PI <= l.upper)
          v += 2 * M_PI;
      }
      else  // continuous: the turn nearest the reference, not the long way round
        v = reference[j] + std::remainder(v - reference[j], 2 * M_PI);
    }
    if (!model.withinLimits(q, 1e-9))
      return false;
    const Eigen::Isometry3d reached = model.forward(q);
    if ((reached.translation() - target.translation()).norm() > o.position_tolerance)
      return false;
    if (o.orientation)
    {
      double err;
      if (o.free_roll)
        err = std::acos(std::clamp((reached.linear() * o.roll_axis).dot(in_root.linear() * o.roll_axis), -1.0, 1.0));
      else
        err = Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle();
      if (err > o.angle_tolerance)
        return false;
    }
    return !(o.collision_free && world_.inCollision(arm_, q));
  };
  // The time of the straight moves from the reference to q and on to `then`, at the
  // joints' velocity limits.
  const auto cost = [&](const std::vector<double>& q) {
    double to = 0.0, on = 0.0;
    for (std::size_t j = 0; j < n; ++j)
    {
      const double v = model.limits()[j].velocity > 0.0 ? model.limits()[j].velocity : 1.0;
      to = std::max(to, std::abs(q[j] - reference[j]) / v);
      if (!o.then.empty())
        on = std::max(on, std::abs(o.then[j] - q[j]) / v);
    }
    return to + on;
  };
  int found = 0;
  double best = std::numeric_limits<double>::infinity();
  const auto take = [&](const std::vector<double>& q) {
    if (accept && !accept(q))
      return false;
    const double c = cost(q);
    if (c < best)
    {
      best = c;
      out = q;
    }
    return ++found >= o.solutions;
  };
  // A free roll turns the goal about the roll axis, through the roll centre.
  const auto rolled = [&](const Eigen::Isometry3d& in_root, double angle) {
    return Eigen::Isometry3d(in_root * Eigen::Translation3d(o.roll_center) * Eigen::AngleAxisd(angle, o.roll_axis) *
                             Eigen::Translation3d(-o.roll_center));
  };
  // From the reference (and from `then`) towards each goal, turned by each of `turns`
  // (0: as it is), the solutions offered to `accept` the cheapest first; true when one
  // is taken.
  const auto fromStarts = [&](const std::vector<double>& turns) {
    std::vector<std::pair<double, std::vector<double>>> near;
    for (const auto* start : {&reference, &o.then})
      for (std::size_t g = 0; g < in_roots.size() && !start->empty(); ++g)
        for (const double turn : turns)
        {
          std::vector<double> q;
          if (solve(*start, turn == 0.0 ? in_roots[g] : rolled(in_roots[g], turn), in_roots[g], q))
            near.emplace_back(cost(q), std::move(q));
        }
    std::stable_sort(near.begin(), near.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& c : near)
      if (take(c.second))
        return true;
    return false;
  };
  if (fromStarts({0.0}))
    return true;
  // With a free roll, then the goals turned by eighths of a turn: solutions near the
  // reference that random seeds seldom find.
  if (o.orientation && o.free_roll)
  {
    std::vector<double> eighths;
    for (int k = 1; k < 8; ++k)
      eighths.push_back(k * M_PI / 4);
    if (fromStarts(eighths))
      return true;
  }
  // Then from random seeds within the limits, the goals in turn.
  std::mt19937_64 rng(o.seed);
  const int n_goals = static_cast<int>(in_roots.size());
  for (int attempt = 0; attempt < o.restarts * n_goals; ++attempt)
  {
    const Eigen::Isometry3d& in_root = in_roots[static_cast<std::size_t>(attempt % n_goals)];
    const std::vector<double> start = model.randomConfiguration(rng);
    Eigen::Isometry3d target = in_root;
    if (o.orientation && o.free_roll)
      target = rolled(in_root, std::uniform_real_distribution<double>(-M_PI, M_PI)(rng));
    std::vector<double> q;
    if (solve(start, target, in_root, q) && take(q))
      return true;
  }
  return found > 0;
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

Trajectory ArmPlanner::timeParameterize(const std::vector<std::vector<double>>& path, const PlanOptions& o) const
{
  if (path.size() < 3)  // no corner to blend through: no certificate needed
    return timed(path, o, Certificate());
  return timed(path, o, certificate());
}

Trajectory ArmPlanner::timed(const std::vector<std::vector<double>>& path, const PlanOptions& o,
                             const Certificate& cert) const
{
  const ArmModel& model = world_.armModel(arm_);
  return timePath(path, model.jointNames(), model.limits(), o.acceleration, o.sample_period,
                  cert.clearance ? &cert : nullptr, o.clearance_cap);
}

namespace
{
/// One corner of a timed path (a waypoint): the half-widths of the blends that end the
/// segment before it and start the one after it, and whether the two are one blend
/// through the corner (else the motion stops there).
struct Corner
{
  double tau_in = 0.0, tau_out = 0.0;
  bool smooth = false;
};
}  // namespace

Trajectory timePath(const std::vector<std::vector<double>>& path_in, const std::vector<std::string>& joint_names,
                    const std::vector<JointLimits>& limits, double acceleration, double period,
                    const Certificate* cert, double cap)
{
  Trajectory tr;
  tr.joint_names = joint_names;
  if (path_in.empty())
    return tr;
  // Linear segments at the speed of their slowest joint, with parabolic blends (at the
  // acceleration limit) at their ends: from rest, through each corner that the
  // certificate clears, to rest. A blend through corner p between segment velocities
  // v_in and v_out stays within |q_j - p_j| <= tau max(|v_in_j|, |v_out_j|) of it, so it
  // is free when every channel's clearance at p exceeds sum_j radii_cj of that; other
  // corners are stops (the motion follows the path exactly there).
  std::vector<std::vector<double>> path{path_in.front()};
  for (std::size_t k = 1; k < path_in.size(); ++k)
  {
    double d = 0.0;
    for (std::size_t j = 0; j < path_in[k].size(); ++j)
      d = std::max(d, std::abs(path_in[k][j] - path.back()[j]));
    if (d > 1e-12)
      path.push_back(path_in[k]);  // repeated waypoints dropped
  }
  const std::size_t m = path.size() - 1, n = path.front().size();
  if (m == 0)
  {
    tr.t.push_back(0.0);
    tr.q.push_back(path.front());
    return tr;
  }
  auto vmax = [&](std::size_t j) { return limits[j].velocity > 0 ? limits[j].velocity : 1.0; };
  std::vector<double> T(m, 0.0);  // segment durations at cruise speed
  for (std::size_t k = 0; k < m; ++k)
    for (std::size_t j = 0; j < n; ++j)
      T[k] = std::max(T[k], std::abs(path[k + 1][j] - path[k][j]) / vmax(j));
  std::vector<Corner> corners(m + 1);
  auto velocity = [&](std::size_t k, std::size_t j) { return (path[k + 1][j] - path[k][j]) / T[k]; };
  // Corner k's blends at the current speeds: one through it (smooth) or stop.
  auto blendAt = [&](std::size_t k) {
    Corner& c = corners[k];
    double dv = 0.0;
    c.tau_in = c.tau_out = 0.0;
    for (std::size_t j = 0; j < n; ++j)
    {
      const double vi = k > 0 ? velocity(k - 1, j) : 0.0, vo = k < m ? velocity(k, j) : 0.0;
      dv = std::max(dv, std::abs(vo - vi));
      c.tau_in = std::max(c.tau_in, std::abs(vi) / (2 * acceleration));
      c.tau_out = std::max(c.tau_out, std::abs(vo) / (2 * acceleration));
    }
    if (c.smooth)
      c.tau_in = c.tau_out = dv / (2 * acceleration);
  };
  // Whether the certificate clears the blend through inner corner k at the current speeds.
  std::vector<std::vector<double>> clear(m + 1);  // the channels' clearances at the corner
  auto cleared = [&](std::size_t k) {
    const double tau = corners[k].tau_in;
    for (std::size_t ch = 0; ch < clear[k].size(); ++ch)
    {
      double sweep = 0.0;
      for (std::size_t j = 0; j < n; ++j)
        sweep += cert->radii[ch][j] * std::max(std::abs(velocity(k - 1, j)), std::abs(velocity(k, j)));
      if (tau * sweep >= clear[k][ch])
        return false;
    }
    return true;
  };
  // Blends go through the inner corners that the certificate clears at the cruise
  // speeds, where each fits in half of either segment (else a stop is faster).
  for (std::size_t k = 1; cert && k < m; ++k)
  {
    std::vector<double> bounds(cert->radii.size(), cap);
    if (cert->clearance(path[k], bounds) <= 0.0)
      continue;
    clear[k] = std::move(bounds);
    corners[k].smooth = true;
    blendAt(k);
    corners[k].smooth = cleared(k) && corners[k].tau_in <= 0.5 * std::min(T[k - 1], T[k]);
  }
  // Each segment must hold the blends at its two ends: the ones that do not slow down,
  // which can change the blends (a smooth corner that the certificate no longer clears
  // becomes a stop). Where both ends stop, the blends' need scales as 1 / T, and the
  // geometric mean is the shortest T that holds them (the trapezoid, or the triangle).
  for (int round = 0;; ++round)
  {
    for (std::size_t k = 0; k <= m; ++k)
    {
      blendAt(k);
      if (corners[k].smooth && !cleared(k))
      {
        corners[k].smooth = false;
        blendAt(k);
      }
    }
    bool ok = true;
    for (std::size_t k = 0; k < m; ++k)
    {
      const double need = corners[k].tau_out + corners[k + 1].tau_in;
      if (need > T[k] * (1 + 1e-9))
      {
        T[k] = std::sqrt(T[k] * need) * (1 + 1e-9);
        ok = false;
      }
    }
    if (ok || round > 1000)
      break;
    if (round == 100)
      for (auto& c : corners)
        c.smooth = false;  // blends that do not settle: stops everywhere (they settle at once)
  }
  // Nominal times at which the linear motion passes each waypoint.
  // (At a stop, the time of rest between the two blends; after the last waypoint, none.)
  std::vector<double> S(m, 0.0);
  S[0] = corners[0].tau_out;
  for (std::size_t k = 1; k < m; ++k)
    S[k] = S[k - 1] + T[k - 1] + (corners[k].smooth ? 0.0 : corners[k].tau_in + corners[k].tau_out);
  const double total = S[m - 1] + T[m - 1] + corners[m].tau_in;
  // Position at time t: on segment k (from its start blend to its end blend), or in the
  // blend around corner k.
  std::vector<double> q(n);
  auto at = [&](double t) {
    std::size_t k = 0;
    while (k + 1 < m && t > S[k + 1] - (corners[k + 1].smooth ? 0.0 : corners[k + 1].tau_out))
      ++k;
    // Segment k's nominal arrival at its end: S[k] + T[k].
    const double t_start = S[k], t_end = S[k] + T[k];
    const Corner &c0 = corners[k], &c1 = corners[k + 1];
    for (std::size_t j = 0; j < n; ++j)
    {
      const double v = velocity(k, j);
      const double vi = k > 0 ? velocity(k - 1, j) : 0.0;
      const double vo = k + 1 < m ? velocity(k + 1, j) : 0.0;
      if (t < t_start + c0.tau_out && c0.tau_out > 0.0)
      {
        // The blend into segment k, around its start.
        const double u = t - t_start, in = c0.smooth ? vi : 0.0;
        q[j] = path[k][j] + in * u + (v - in) * (u + c0.tau_out) * (u + c0.tau_out) / (4 * c0.tau_out);
      }
      else if (t > t_end - c1.tau_in && c1.tau_in > 0.0)
      {
        // The blend out of segment k, around its end.
        const double u = t - t_end, out = c1.smooth ? vo : 0.0;
        const double uu = std::min(u, c1.tau_in);
        q[j] = path[k + 1][j] + v * uu + (out - v) * (uu + c1.tau_in) * (uu + c1.tau_in) / (4 * c1.tau_in);
      }
      else
        q[j] = path[k][j] + v * (t - t_start);
    }
    return q;
  };
  const int steps = std::max(1, static_cast<int>(std::ceil(total / period)));
  for (int i = 0; i <= steps; ++i)
  {
    const double t = total * i / steps;
    tr.t.push_back(t);
    tr.q.push_back(i == 0 ? path.front() : i == steps ? path.back() : at(t));
  }
  return tr;
}

CompositePlanner::CompositePlanner(CollisionWorld& world, std::vector<int> arms) : world_(world), arms_(std::move(arms))
{
  for (int a : arms_)
    channel_counts_.push_back(world_.sweepChannels(a).size());
}

bool CompositePlanner::valid(const std::vector<double>& x) const
{
  return clearance(x, nullptr) >= 0.0;
}

std::vector<std::vector<double>> CompositePlanner::split(const std::vector<double>& x) const
{
  std::size_t k = 0;
  std::vector<std::vector<double>> qs;
  for (int a : arms_)
  {
    const std::size_t n = world_.armModel(a).dof();
    qs.emplace_back(x.begin() + static_cast<long>(k), x.begin() + static_cast<long>(k + n));
    k += n;
  }
  return qs;
}

double CompositePlanner::clearance(const std::vector<double>& x, std::vector<double>* bounds) const
{
  const std::vector<std::vector<double>> qs = split(x);
  for (std::size_t i = 0; i < arms_.size(); ++i)
    world_.setConfiguration(arms_[i], qs[i]);
  if (!bounds)
  {
    for (std::size_t i = 0; i < arms_.size(); ++i)
      if (world_.inCollision(arms_[i], qs[i]))
        return -1.0;
    return 0.0;
  }
  // Each arm's channels in turn, in the order of channels().
  double least = std::numeric_limits<double>::infinity();
  std::size_t c = 0;
  std::vector<double> part;
  for (std::size_t i = 0; i < arms_.size(); ++i)
  {
    const std::size_t m = channel_counts_.at(i);
    part.assign(bounds->begin() + static_cast<long>(c), bounds->begin() + static_cast<long>(c + m));
    const double v = world_.channelClearances(arms_[i], qs[i], part);
    if (v < 0.0)
      return -1.0;
    std::copy(part.begin(), part.end(), bounds->begin() + static_cast<long>(c));
    least = std::min(least, v);
    c += m;
  }
  return least;
}

std::vector<std::vector<double>> CompositePlanner::channels() const
{
  // Arm i's channels over the composite coordinates. A channel against the world also
  // sees the other arms move: their sweep is added (two arms that both move come closer
  // by at most the sum of their sweeps).
  std::vector<std::size_t> offsets;
  std::vector<std::vector<double>> sweeps;  // each arm's whole sweep
  std::size_t n = 0;
  for (int a : arms_)
  {
    offsets.push_back(n);
    n += world_.armModel(a).dof();
    sweeps.push_back(world_.sweepRadii(a));
  }
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < arms_.size(); ++i)
    for (const auto& ch : world_.sweepChannels(arms_[i]))
    {
      std::vector<double> r(n, 0.0);
      std::copy(ch.radii.begin(), ch.radii.end(), r.begin() + static_cast<long>(offsets[i]));
      if (ch.world)
        for (std::size_t k = 0; k < arms_.size(); ++k)
          if (k != i)
            std::copy(sweeps[k].begin(), sweeps[k].end(), r.begin() + static_cast<long>(offsets[k]));
      out.push_back(std::move(r));
    }
  return out;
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
  Certificate cert;
  cert.radii = channels();
  cert.clearance = [this](const std::vector<double>& x, std::vector<double>& bounds) { return clearance(x, &bounds); };
  cert.exact = [this](const std::vector<double>& x, double cap) {
    const std::vector<std::vector<double>> qs = split(x);
    double least = cap;
    for (std::size_t i = 0; i < arms_.size(); ++i)
      least = std::min(least, world_.clearance(arms_[i], qs[i], least));
    return least;
  };
  if (!solveJointSpace(limits, [this](const std::vector<double>& x) { return valid(x); }, cert, start, goal, o, t0,
                       r.path))
  {
    const auto [code, why] = searchFailure(o, "composite path");
    return done(code, why);
  }
  std::vector<std::string> names;
  for (int a : arms_)
    names.insert(names.end(), world_.armModel(a).jointNames().begin(), world_.armModel(a).jointNames().end());
  r.trajectory = timePath(r.path, names, limits, o.acceleration, o.sample_period, &cert, o.clearance_cap);
  return done(PlanCode::SUCCESS, "planned " + std::to_string(r.path.size()) + " composite waypoints");
}
}  // namespace ssg
