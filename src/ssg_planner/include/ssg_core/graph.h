#pragma once
/// @file graph.h
/// The dynamic shared space graph D-SSG (thesis chapters 3 and 4): a node per arm, an
/// edge per pair of arms whose workspaces intersect (Def. 4.2.1), weights from the
/// obstacles in each workspace (Def. 4.2.5), and incremental updates when bases or
/// obstacles move. Every position is in the world frame [m].

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ssg_core/geometry.h"
#include "ssg_core/reach.h"

namespace ssg
{
enum class ReachModel
{
  SPHERE,  ///< edges by the sphere test d_ij < l_i + l_j (Def. 4.2.1)
  VOLUME   ///< edges when the sampled reach volumes share a voxel
};

enum class WeightMode
{
  HOPS,             ///< every edge costs 1 (Def. 4.2.4)
  OBSTACLE_COUNT,   ///< 1 + (n_a + n_b) / 2, n: obstacles in each workspace (Defs. 4.2.5, 4.2.7)
  OBSTACLE_VOLUME   ///< 1 + gain * (f_a + f_b) / 2, f: obstacle volume / workspace volume
};

struct GraphOptions
{
  ReachModel reach_model = ReachModel::SPHERE;
  WeightMode weight = WeightMode::HOPS;
  double volume_gain = 10.0;          ///< gain of OBSTACLE_VOLUME [1]
  double position_tolerance = 1e-4;   ///< a base that moves less is not moved [m]
  double angle_tolerance = 1e-4;      ///< a base that turns less is not moved [rad]
};

/// What an arm contributes to the graph.
struct ArmDescription
{
  std::string id;      ///< unique id, "<robot>/<arm>"
  std::string robot;
  std::string arm;
  bool mobile = false;
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  ///< arm root link in the world frame
  ReachSphere sphere;                                           ///< in the arm root frame
  std::shared_ptr<const ReachVolume> volume;                    ///< in the arm root frame; needed for VOLUME
};

/// A node of the graph: the arm and what is derived from its pose and the obstacles.
struct GraphNode
{
  ArmDescription arm;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< reach centre x_i in the world frame [m]
  std::vector<VoxelKey> world_voxels;                ///< VOLUME: reach voxels in the world frame, sorted
  int obstacle_count = 0;                            ///< obstacles whose centre is in the workspace
  double obstacle_volume = 0.0;                      ///< their volume [m^3]
  double workspaceVolume(ReachModel m) const;        ///< sphere or voxel volume [m^3]
  bool contains(const Eigen::Vector3d& p, ReachModel m) const;  ///< p (world) in the workspace
};

struct GraphEdge
{
  int a = 0, b = 0;                 ///< node indices, a < b
  double weight = 1.0;              ///< cost of the edge [1]
  double distance = 0.0;            ///< |x_a - x_b| [m]
  Eigen::Vector3d shared_center = Eigen::Vector3d::Zero();  ///< centre of the shared region [m]
  double shared_radius = 0.0;       ///< radius of the spheres' intersection circle [m]
  double shared_volume = 0.0;       ///< lens volume, or shared voxels' volume [m^3]
};

/// What an update changed. Pairs are (a, b) with a < b.
struct GraphChanges
{
  std::vector<std::pair<int, int>> added, removed, reweighted;
  std::vector<int> moved;           ///< nodes whose base pose changed
  std::vector<int> restated;        ///< nodes whose obstacle count or volume changed
  bool empty() const
  {
    return added.empty() && removed.empty() && reweighted.empty() && moved.empty() && restated.empty();
  }
};

class SharedSpaceGraph
{
public:
  explicit SharedSpaceGraph(GraphOptions options = {});

  /// Adds an arm; the graph is rebuilt on the next build(). @return its node index.
  int addArm(const ArmDescription& arm);
  /// Rebuilds every edge (all nodes, through the spatial index) and returns what
  /// differs from the graph before; the version grows when anything does.
  GraphChanges build();
  /// Moves one base: re-evaluates only that arm's edges (spatial index) and weights.
  GraphChanges setBasePose(int node, const Eigen::Isometry3d& base_pose);
  /// Moves several bases at once (say, the arms of one robot): one new version at most.
  GraphChanges setBasePoses(const std::vector<std::pair<int, Eigen::Isometry3d>>& moves);
  /// Replaces the obstacles; recounts every workspace and reweights what changed.
  GraphChanges setObstacles(std::vector<Obstacle> obstacles);

  const GraphOptions& options() const { return options_; }
  const std::vector<GraphNode>& nodes() const { return nodes_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  int find(const std::string& id) const;  ///< node index of an arm id, -1 if none
  /// Neighbours of @p node, sorted by index.
  std::vector<int> neighbors(int node) const;
  /// The edge between @p a and @p b, or nullptr.
  const GraphEdge* edge(int a, int b) const;
  /// Every edge, sorted by (a, b).
  std::vector<GraphEdge> edges() const;
  std::size_t edgeCount() const { return edges_.size(); }
  /// Grows by one with every change; 0 before the first build.
  std::uint64_t version() const { return version_; }

private:
  static std::uint64_t pairKey(int a, int b);
  void moveNode(int node, const Eigen::Isometry3d& base_pose, GraphChanges& changes);
  void place(int i);                  ///< derived node state from its base pose
  void countObstacles(GraphNode& n) const;
  bool edgeBetween(int i, int j, GraphEdge& e) const;
  double weightOf(int a, int b) const;
  std::uint64_t cellKey(const Eigen::Vector3d& p) const;
  void gridInsert(int i);
  void gridRemove(int i);
  std::vector<int> candidates(int i) const;
  void removeEdge(int a, int b);
  void insertEdge(const GraphEdge& e);

  GraphOptions options_;
  std::vector<GraphNode> nodes_;
  std::vector<Obstacle> obstacles_;
  std::unordered_map<std::uint64_t, GraphEdge> edges_;
  std::vector<std::vector<int>> adj_;  // unsorted neighbour lists
  std::unordered_map<std::string, int> index_;
  double cell_ = 1.0;                  // spatial index cell edge [m]: 2 * max reach radius
  double max_radius_ = 0.0;
  std::unordered_map<std::uint64_t, std::vector<int>> grid_;
  std::vector<std::uint64_t> cell_of_;
  std::uint64_t version_ = 0;
  bool built_ = false;
};

/// Converts a scene's graph choices.
const char* reachModelName(ReachModel m);
const char* weightModeName(WeightMode w);
}  // namespace ssg
