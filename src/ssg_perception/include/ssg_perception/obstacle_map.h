#pragma once
/// @file obstacle_map.h
/// The obstacles as an OctoMap: what a camera sees (less the objects to be manipulated)
/// inserted with ray casting from the camera, so that space a ray passes through clears
/// and what was taken away goes. Within a box (the arms' workspace), no ROS.

#include <octomap/OcTree.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "ssg_core/geometry.h"

namespace ssg_perception
{
struct ObstacleMapOptions
{
  double resolution = 0.02;  ///< voxel size [m]
  double max_range = 3.0;    ///< rays are inserted to this far from the camera [m] (-1: all)
  Eigen::AlignedBox3d bounds{Eigen::Vector3d(-5, -5, 0.0), Eigen::Vector3d(5, 5, 2.5)};  ///< points kept [m]
  /// A hit's and a miss's probability, and the most a voxel may hold: an obstacle seen
  /// many times clears after 5 views through where it stood (OctoMap's own 0.4 miss
  /// takes 9: about 2 s at 5 Hz).
  /// The least a voxel may hold: space rays have cleared many times takes a new obstacle
  /// at its first hit (at OctoMap's own 0.12, only at the third: 0.6 s at 5 Hz).
  double prob_hit = 0.7, prob_miss = 0.3, clamp_max = 0.97, clamp_min = 0.4;
};

/// The points the obstacle map marks, and those whose rays only clear, of a segmented
/// cloud (Segmentation::seen): every point but those within 1.5 cm of @p not_obstacles
/// (the objects to be manipulated, what the grippers hold) and, unless @p supports_marked,
/// the supports' tops (within @p band of their height, and of their extent by
/// @p margin): their voxels would stand above the table, and an object resting there
/// would be inside them.
struct MapPoints
{
  std::vector<Eigen::Vector3f> marked, clearing;
};
struct Segmentation;
MapPoints mapPoints(const Segmentation& seg, const std::vector<ssg::Obstacle>& not_obstacles, bool supports_marked,
                    double band, double margin);

class ObstacleMap
{
public:
  explicit ObstacleMap(const ObstacleMapOptions& options = ObstacleMapOptions());

  /// Inserts @p points (world frame; NaN skipped) seen from @p origin, one ray per voxel
  /// they fall in (to the first point in it): the rays clear and the points mark only within the bounds (a ray
  /// to a point beyond them still clears its part inside), to max_range. @return the
  /// voxels the points fell in. The rays to @p clear_to (what is seen but is no
  /// obstacle: a table's top, an object to be manipulated) clear on their way and mark
  /// nothing: a box taken off a table clears by the rays to the table behind it. Their
  /// rays go one per half voxel (one per voxel leaves rows of voxels near the surface
  /// they end on that no ray crosses).
  std::size_t insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin,
                     const std::vector<Eigen::Vector3f>& clear_to = {});

  const octomap::OcTree& tree() const { return *tree_; }
  /// The centres of the occupied leaves at the finest depth.
  std::vector<Eigen::Vector3d> occupied() const;
  /// Whether the voxel at @p p is occupied (false when unknown or free).
  bool occupiedAt(const Eigen::Vector3d& p) const;
  /// Whether an occupied voxel lies within @p shape (its centre within a voxel of it).
  bool occupiedWithin(const ssg::Obstacle& shape) const;
  /// The tree in OctoMap's binary format (octomap::OcTree::writeBinaryData).
  std::string binary() const;
  const ObstacleMapOptions& options() const { return options_; }

private:
  ObstacleMapOptions options_;
  std::unique_ptr<octomap::OcTree> tree_;
};
}  // namespace ssg_perception
