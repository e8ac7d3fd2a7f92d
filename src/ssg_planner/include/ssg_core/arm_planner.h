#pragma once
/// @file arm_planner.h
/// One arm's motion planning on OMPL in its joint space, validity from the FCL
/// collision world (self, environment, the other arms where they are), inverse
/// kinematics with KDL, path simplification and time parameterisation.
/// Angles in rad, times in s, poses in the world frame [m].

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ssg_core/collision_world.h"

namespace ssg
{
struct Certificate;

/// A time-stamped joint trajectory of one arm.
struct Trajectory
{
  std::vector<std::string> joint_names;
  std::vector<double> t;                  ///< from the start of the trajectory [s]
  std::vector<std::vector<double>> q;     ///< one configuration per time [rad or m]
  /// velocities per time [rad/s or m/s], or empty: not given (the planner gives none;
  /// a message may)
  std::vector<std::vector<double>> v;
  double duration() const { return t.empty() ? 0.0 : t.back(); }
  /// The configuration at time @p time from the start, linear between points; the first
  /// before the start, the last after the end (empty when there are no points).
  std::vector<double> at(double time) const;
};

struct PlanOptions
{
  enum Planner
  {
    RRT_CONNECT,  ///< the default
    /// The thesis's planner; runs for the whole time limit, its tree grown from the end
    /// of the move with less clearance, or from the other end when it has no path by
    /// half the time (the path turned round when it grew from the goal)
    RRT_STAR
  };
  Planner planner = RRT_CONNECT;
  double time_limit = 1.0;           ///< [s]
  std::uint64_t seed = 1;            ///< seeds the sampler, the planner and the simplifier
  /// Simplifies the planner's path: from each waypoint straight to the last later one it
  /// reaches by a free move (the waypoints between dropped), then `shortcuts`.
  bool simplify = true;
  /// Shortcut attempts on the planner's path (OMPL's shortcutPath), stopping at the first
  /// that fails. Each new shortcut adds corners where the timing may stop, so more buys
  /// little: on the MOVO handoff, 2 plans 0.9 ms sooner than OMPL's default (one per
  /// state; 0 here) and the plan runs 49.1 s instead of 50.5.
  int shortcuts = 2;
  /// Largest joint step between checked states [rad]. With links padded by p (see
  /// ManipulationPlanner) and a reach L, 2 p / L keeps the true shapes clear in between.
  double resolution = 0.005;
  /// Motions checked with a clearance certificate (CollisionWorld::sweepChannels and
  /// channelClearances): a state whose pairs of parts have clearances d_c clears the
  /// stretch of a move that cannot bring any pair nearer than its d_c; `resolution` is
  /// the step where that is too small.
  /// False: every state at `resolution` along the move (OMPL's discrete validator).
  bool swept_checks = true;
  double clearance_cap = 0.1;        ///< clearance computed up to this much [m]
  double range = 1.5;                ///< the planner's longest tree edge [rad]; 0: OMPL's default
  /// The search as OMPL sets it up by default, for the benchmark's plain baseline: no
  /// straight line tried first (but where only a straight move is asked for), OMPL's
  /// default range (`range` unused), and OMPL's PathSimplifier::simplify in the time left
  /// (in place of `simplify`). With swept_checks false, what an OMPL user gets out of
  /// the box, on our collision checks.
  bool ompl_defaults = false;
  double acceleration = 1.0;         ///< joint acceleration limit [rad/s^2]
  double sample_period = 0.05;       ///< time between trajectory points [s]
  /// When set, polled while the planner searches (and by ManipulationPlanner between
  /// legs): true stops the search, and the result is PlanCode::CANCELED.
  std::function<bool()> canceled;
  bool isCanceled() const { return canceled && canceled(); }
};

enum class PlanCode
{
  SUCCESS,
  INVALID_INPUT,        ///< wrong size, NaN, outside the limits
  START_IN_COLLISION,
  GOAL_IN_COLLISION,
  NO_IK_SOLUTION,
  TIMED_OUT,
  CANCELED              ///< PlanOptions::canceled said so
};
const char* planCodeName(PlanCode c);

struct PlanResult
{
  PlanCode code = PlanCode::INVALID_INPUT;
  std::string message;                       ///< readable reason
  std::vector<std::vector<double>> path;     ///< waypoints from start to goal
  Trajectory trajectory;
  double planning_time = 0.0;                ///< [s]
  bool ok() const { return code == PlanCode::SUCCESS; }
};

/// What a pose goal constrains.
struct IkOptions
{
  bool orientation = true;             ///< false: position only
  /// When set, only this tool-frame axis must point along the goal's same axis: the
  /// rotation about it is free (sampled on restarts).
  bool free_roll = false;
  Eigen::Vector3d roll_axis = Eigen::Vector3d::UnitZ();
  /// The point (tool frame) the free roll turns about: a grasp whose tool point is off
  /// the object's axis turns about the axis, not about the tool point.
  Eigen::Vector3d roll_center = Eigen::Vector3d::Zero();
  double position_tolerance = 1e-3;    ///< [m]
  double angle_tolerance = 1e-2;       ///< [rad]
  int restarts = 30;                   ///< random seeds within the limits (per goal)
  /// Solutions to find before taking the nearest (the first attempts start from the
  /// reference, so their solutions are usually the nearest).
  int solutions = 1;
  /// Where the arm goes next (a value per joint), or empty. Nearest then means the
  /// shortest straight moves from the reference to the solution and on to here, and
  /// the first attempts start from here too: an arm that is to go home after a handoff
  /// should not reach over its back to hand over, far from home.
  std::vector<double> then;
  bool collision_free = true;          ///< reject solutions in collision
  std::uint64_t seed = 1;
};

class ArmPlanner
{
public:
  /// Plans for arm @p arm of @p world; the world is consulted, never changed.
  ArmPlanner(const CollisionWorld& world, int arm);

  /// Collision-free joint path from @p start to @p goal, simplified and timed.
  PlanResult plan(const std::vector<double>& start, const std::vector<double>& goal,
                  const PlanOptions& options) const;
  /// Plans to a tool pose (world frame): IK near @p start, then plan().
  PlanResult planToPose(const std::vector<double>& start, const Eigen::Isometry3d& goal, const PlanOptions& options,
                        const IkOptions& ik) const;
  /// A configuration whose tool pose is @p goal (world frame), within the limits, the
  /// one nearest @p reference among the solutions found: the one whose straight move
  /// from there (and on to options.then) takes least time at the joints' velocity
  /// limits. @return false when none.
  bool ik(const Eigen::Isometry3d& goal, const std::vector<double>& reference, const IkOptions& options,
          std::vector<double>& q) const;
  /// The same for several alternative tool poses: first an attempt towards each goal
  /// from the reference (and from options.then), their solutions offered nearest first;
  /// with a free roll, then the same towards each goal turned by eighths of a turn; then
  /// attempts from random seeds, the goals in turn. Solutions that @p accept (when
  /// given) turns down are passed over.
  bool ik(const std::vector<Eigen::Isometry3d>& goals, const std::vector<double>& reference,
          const IkOptions& options, std::vector<double>& q,
          const std::function<bool(const std::vector<double>&)>& accept = {}) const;
  /// True when @p q is within the limits and collision-free.
  bool valid(const std::vector<double>& q) const;
  /// True when the straight joint-space move from @p start to @p goal is free (checked
  /// as plan() checks motions).
  bool straightFree(const std::vector<double>& start, const std::vector<double>& goal,
                    const PlanOptions& options) const;
  /// Times a joint path (timePath) within the URDF velocity limits and the options'
  /// acceleration, sampled every sample_period, blending through the corners that this
  /// arm's motion certificate clears (with clearances up to clearance_cap).
  Trajectory timeParameterize(const std::vector<std::vector<double>>& path, const PlanOptions& options) const;

private:
  /// The certificate of this arm's motion checks.
  Certificate certificate() const;
  /// timeParameterize with @p certificate (none: stops at every waypoint).
  Trajectory timed(const std::vector<std::vector<double>>& path, const PlanOptions& options,
                   const Certificate& certificate) const;
  const CollisionWorld& world_;
  int arm_;
};
/// Times a joint path for joints with @p limits: each segment straight at the speed of
/// its slowest joint, with parabolic blends at @p acceleration between segments. It
/// starts and ends at rest and stops at each inner waypoint, except where the
/// @p certificate (when given; clearances computed up to @p cap) clears a blend that cuts
/// the corner (see arm_planner.cpp). Sampled every @p period, first and last waypoint
/// exactly.
Trajectory timePath(const std::vector<std::vector<double>>& path, const std::vector<std::string>& joint_names,
                    const std::vector<JointLimits>& limits, double acceleration, double period,
                    const Certificate* certificate = nullptr, double cap = 0.0);

/// The centralised baseline: several arms planned together in their composite joint
/// space, with the same collision checker (for the benchmark and `--baseline centralized`).
/// The result's path and trajectory hold every arm's joints, in the order of the arms.
class CompositePlanner
{
public:
  /// Plans for @p arms of @p world; the world's configurations are put back after each plan.
  CompositePlanner(CollisionWorld& world, std::vector<int> arms);
  /// @p start and @p goal hold every arm's joint values in the order of the arms.
  PlanResult plan(const std::vector<double>& start, const std::vector<double>& goal, const PlanOptions& options) const;

private:
  bool valid(const std::vector<double>& x) const;
  /// Each arm's part of @p x, in the order of the arms.
  std::vector<std::vector<double>> split(const std::vector<double>& x) const;
  /// Every arm at its part of @p x; -1 when one is in collision. With @p bounds (the
  /// channels() caps on entry), each channel's clearance bound, and the least.
  double clearance(const std::vector<double>& x, std::vector<double>* bounds) const;
  /// Each arm's clearance channels over the composite coordinates (their radii).
  std::vector<std::vector<double>> channels() const;
  CollisionWorld& world_;
  std::vector<int> arms_;
  std::vector<std::size_t> channel_counts_;  // clearance channels per arm
};
}  // namespace ssg
