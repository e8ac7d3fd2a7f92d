#pragma once
/// @file trajectory.h
/// Executing a joint trajectory on the simulated joints (no ROS include): the checks a
/// trajectory must pass before it runs, and a follower that sets the joint motors'
/// targets step by step and ends with a code.

#include <string>
#include <vector>

#include "ssg_core/arm_planner.h"
#include "ssg_sim/sim_world.h"

namespace ssg_sim
{
/// Result codes, as control_msgs/FollowJointTrajectory's where it has one.
enum class ExecCode
{
  SUCCESSFUL = 0,
  INVALID_GOAL = -1,              ///< empty, NaN, times not increasing, a jump beyond a velocity limit
  INVALID_JOINTS = -2,            ///< a joint unknown, repeated, or not of this arm
  PATH_TOLERANCE_VIOLATED = -4,   ///< a joint strayed from the path
  GOAL_TOLERANCE_VIOLATED = -5,   ///< not at the last point in time
  COLLISION = -6,                 ///< the arm touched another arm, a robot or a static body
  PREEMPTED = -7                  ///< cancelled, or replaced by a new trajectory
};
const char* execCodeName(ExecCode c);

/// The trajectories run here are the planner's (ssg::Trajectory), with joint names
/// "<robot>/<joint>" and velocities where given.
using ssg::Trajectory;

struct ExecOptions
{
  double path_tolerance = 0.15;   ///< largest error from the path [rad or m]
  double goal_tolerance = 0.02;   ///< at the end [rad or m]
  double goal_time = 1.0;         ///< after the last point's time, to get within goal_tolerance [s]
  double start_tolerance = 0.05;  ///< a first point at t = 0 this far from where the joint is: refused
  double velocity_margin = 1.05;  ///< a move faster than this times a joint's velocity limit: refused
  double collision_depth = 0.001; ///< contact deeper than this aborts [m] (Bullet keeps contacts shallow)
};

/// An outcome: the code and a message that says what and where.
struct ExecStatus
{
  ExecCode code = ExecCode::SUCCESSFUL;
  std::string message;
};

/// Checks @p tr for world arm @p arm of @p sim: joints (all of the arm's, each once),
/// points (non-empty, finite, sizes, times increasing), velocities within the limits,
/// and a start where the arm is. @return SUCCESSFUL or why not.
ExecStatus checkTrajectory(const SimWorld& sim, std::size_t arm, const Trajectory& tr, const ExecOptions& o = {});

/// Runs a checked trajectory: update() after every physics step until it is done.
class TrajectoryFollower
{
public:
  /// Starts at @p sim's current time, from where the arm is.
  TrajectoryFollower(SimWorld& sim, std::size_t arm, const Trajectory& tr, const ExecOptions& o = {});
  /// Sets the targets for the next step and checks the last: false while running.
  bool update();
  const ExecStatus& status() const { return status_; }
  /// Seconds since the start.
  double elapsed() const;
  /// The path's positions at time @p t from the start (one per joint of the trajectory).
  std::vector<double> desired(double t) const;
  /// The joints' positions now, in the trajectory's joint order.
  std::vector<double> actual() const;
  /// Stops the arm where it is, with PREEMPTED.
  void cancel(const std::string& why);

private:
  SimWorld& sim_;
  std::size_t arm_;
  ExecOptions o_;
  struct Point
  {
    double t = 0.0;
    std::vector<double> q, v;
  };
  std::vector<int> joints_;
  std::vector<Point> points_;  ///< the current state at 0 first when the first point is later
  double t0_ = 0.0;
  bool done_ = false;
  ExecStatus status_;
};
}  // namespace ssg_sim
