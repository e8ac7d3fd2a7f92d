#pragma once
/// @file meet_point_solver.h
/// Meet points: both arms' joint angles at a handoff, solved together with NLopt's
/// SLSQP so that the grippers face each other at the handoff distance, within the
/// joint limits, collision-free, near the meet point candidate. Positions in the world
/// frame [m], angles in rad.

#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "ssg_core/arm_planner.h"
#include "ssg_core/reach.h"

namespace ssg
{
struct HandoffOptions
{
  /// The receiver's tool frame in the giver's at the handoff: the grippers' relative
  /// distance and rotation (both hold the object).
  Eigen::Isometry3d receiver_in_giver = Eigen::Isometry3d::Identity();
  bool orientation = true;        ///< false: only the tool points' offset counts (planar arms)
  Eigen::Vector3d giver_approach = Eigen::Vector3d::UnitZ();  ///< giver's approach axis, tool frame
  Eigen::Vector3d giver_lateral = Eigen::Vector3d::UnitX();   ///< giver's axis held vertical at the start, tool frame
  int candidates = 24;            ///< candidate points tried, best clearance first
  double min_clearance = 0.005;   ///< both arms' clearance from everything else, grippers aside [m]
  int feasible = 1;               ///< feasible candidates to find before taking the one with most clearance
  /// With a preference (solveHandoff's @p prefer): feasible candidates to look through
  /// for one it accepts.
  int prefer_tries = 6;
  int ik_restarts = 10;           ///< random IK seeds per arm and candidate (the joint solve does the rest)
  /// Where the giver goes after the handoff (its home, a value per joint), or empty:
  /// its IK takes it as IkOptions::then. (An arm that picked behind itself would
  /// otherwise often reach over its back to hand over, and its way home would be long
  /// to find and to run.)
  std::vector<double> giver_home;
  /// The two arms' reach spheres, here in the world frame (radius 0: none given). A
  /// candidate that puts an arm's tool point outside its sphere, or nearer the centre
  /// than ReachSphere::inner, is out of its reach without an IK search.
  ReachSphere giver_reach, receiver_reach;
  double position_tolerance = 1e-3;  ///< [m]
  double angle_tolerance = 0.02;     ///< [rad]
  std::uint64_t seed = 1;
};

/// Both arms' configurations at one feasible handoff.
struct HandoffSolution
{
  std::vector<double> giver_q, receiver_q;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< midpoint of the two tool points [m]
  double clearance = 0.0;                              ///< the arms' least clearance there [m]
  double travel = 0.0;                                 ///< joint travel from where the arms are [rad]
  bool preferred = false;                              ///< solveHandoff's prefer() accepted it
};

struct Handoff
{
  bool ok = false;
  /// The feasible handoffs found, best first: the most clearance (to the centimetre),
  /// then the least joint travel. The caller falls back on the next when the arms
  /// cannot move to one.
  std::vector<HandoffSolution> solutions;
  int tried = 0;                                       ///< candidates tried
  /// Why candidates failed: no IK for the giver, for the receiver, the joint solve
  /// missed the handoff, a collision, too little clearance.
  int no_giver_ik = 0, no_receiver_ik = 0, missed = 0, colliding = 0, tight = 0;
  bool drawn = false;  ///< sampleHandoff's: `tried` counts draws, not candidates
  std::string why() const;
};

/// Candidate points in the shared region of two reach spheres, best first: the
/// intersection circle's disc, sampled, ordered by clearance in @p world (capped) and
/// then by nearness to the disc's centre (the graph's candidate; its distance weighed by
/// @p centre_weight), plus nearness to @p toward when given (the receiver's tool point:
/// its way to the handoff is then short, where the giver carries the object anyway).
/// With @p in_plane, only the points of the disc in the horizontal plane of the two
/// centres (for planar arms).
std::vector<Eigen::Vector3d> meetPointCandidates(const CollisionWorld& world, const Eigen::Vector3d& center_a,
                                                 double radius_a, const Eigen::Vector3d& center_b, double radius_b,
                                                 int count, bool in_plane = false,
                                                 const Eigen::Vector3d* toward = nullptr, double centre_weight = 1.0);

/// Solves the handoff between @p giver and @p receiver, each starting from its
/// configuration in @p world, trying @p candidates in order. Each arm is checked
/// against the world with the other arm at its handoff configuration. With @p prefer,
/// the search goes on (up to options.prefer_tries feasible handoffs) until one that
/// prefer() accepts, which then comes first (the world as solveHandoff found it, the
/// grippers allowed to touch).
Handoff solveHandoff(CollisionWorld& world, int giver, int receiver, const std::vector<Eigen::Vector3d>& candidates,
                     const HandoffOptions& options,
                     const std::function<bool(const HandoffSolution&)>& prefer = {});

/// The handoff as a planner without the shared space graph finds it (the centralised
/// baseline's `sampled` variant): giver configurations drawn uniformly within its
/// limits, holding the object (a draw in collision with the receiver where it stands
/// is passed over before any IK), then the receiver's IK (options.ik_restarts seeds) to
/// the tool pose the relative transform puts it at; kept when both arms are
/// collision-free, each with the other there, with options.min_clearance, and the giver
/// free to go home (options.giver_home, when given) with the receiver there. No
/// meet-point candidates and no joint solve; the receiver's reach sphere
/// (options.receiver_reach, when given) only screens out draws beyond its reach before
/// its IK. Up to @p wanted solutions from at most @p draws draws (seeded by
/// options.seed), least joint travel first; Handoff::tried counts the draws.
Handoff sampleHandoff(CollisionWorld& world, int giver, int receiver, const HandoffOptions& options, int wanted,
                      int draws);
}  // namespace ssg
