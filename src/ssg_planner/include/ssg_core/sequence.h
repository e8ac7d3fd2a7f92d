#pragma once
/// @file sequence.h
/// Arm sets, arm sequences and meet points on a shared space graph (thesis Defs.
/// 4.2.2 to 4.2.7). Positions in the world frame [m].

#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ssg_core/graph.h"

namespace ssg
{
/// Arms whose workspace holds @p p (ArmSet_init for o_init, ArmSet_goal for o_goal), by index.
std::vector<int> armsReaching(const SharedSpaceGraph& graph, const Eigen::Vector3d& p);

enum class SearchMethod
{
  BFS,       ///< fewest handoffs (Def. 4.2.4)
  DIJKSTRA   ///< least summed edge weight (Def. 4.2.7)
};

struct ArmSequence
{
  enum Status
  {
    OK,
    NO_INIT_ARM,    ///< no arm reaches o_init
    NO_GOAL_ARM,    ///< no arm reaches o_goal
    DISCONNECTED    ///< no path from an init arm to a goal arm
  };
  Status status = OK;
  std::vector<int> arms;   ///< node indices from an init arm to a goal arm
  double cost = 0.0;       ///< summed edge weights (BFS: hops)
  std::size_t hops() const { return arms.empty() ? 0 : arms.size() - 1; }
  static const char* statusName(Status s);
};

/// What a sequence search must do without: arms that reach o_init (or o_goal) by the
/// graph but could not pick there (place there), and handoffs (giver -> receiver) that
/// could not be made. Node indices.
struct SequenceExclusions
{
  std::vector<int> init, goal;
  std::vector<std::pair<int, int>> handoffs;
  bool empty() const { return init.empty() && goal.empty() && handoffs.empty(); }
};

/// Shortest arm sequence from any arm reaching @p o_init to any arm reaching @p o_goal
/// (but those that @p without names, when given, and through none of its handoffs).
/// Ties are broken deterministically: lower cost, then fewer hops, then the lower
/// predecessor index, then the lower goal index.
ArmSequence shortestSequence(const SharedSpaceGraph& graph, const Eigen::Vector3d& o_init,
                             const Eigen::Vector3d& o_goal, SearchMethod method,
                             const SequenceExclusions* without = nullptr);

struct MeetPoint
{
  int giver = -1;         ///< node index of the arm that hands over
  int receiver = -1;      ///< node index of the arm that takes
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world frame [m]
  double clearance = std::numeric_limits<double>::infinity();  ///< to the nearest obstacle [m]
};

/// Distance from @p p to the nearest obstacle of @p graph (+inf without obstacles) [m].
double clearance(const SharedSpaceGraph& graph, const Eigen::Vector3d& p);

/// The meet point candidate of an edge. SPHERE: the centre of the spheres' intersection
/// circle. VOLUME: the shared voxel with the most clearance (capped at @p clearance_cap),
/// ties going to the voxel nearest the shared region's centroid.
MeetPoint meetPointCandidate(const SharedSpaceGraph& graph, int giver, int receiver, double clearance_cap = 0.2);

/// One meet point per handoff of @p sequence.
std::vector<MeetPoint> meetPoints(const SharedSpaceGraph& graph, const ArmSequence& sequence,
                                  double clearance_cap = 0.2);
}  // namespace ssg
