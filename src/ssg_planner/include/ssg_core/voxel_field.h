#pragma once
/// @file voxel_field.h
/// Distances from the occupied voxels of an OctoMap octree, kept on a grid, for cheap
/// lower bounds on the clearance of capsules (links, and the capsules that hold boxes
/// and cylinders). The collision world uses them so that its motion certificates are
/// not left without a bound near an octree; contacts and exact distances come from its
/// own walk down the octree.
/// Lengths in metres, in the octree's frame.

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace octomap
{
class OcTree;
}

namespace ssg
{
class VoxelField
{
public:
  /// Distances are known up to @p reach [m] (larger ones read as @p reach) on cells of
  /// the octree's resolution, or @p min_cell when that is coarser; a cell that any
  /// occupied leaf overlaps counts as occupied.
  explicit VoxelField(const octomap::OcTree& tree, double reach = 0.15, double min_cell = 0.02);

  /// A lower bound on the distance from the point @p p to the occupied voxels, at most
  /// about reach() (infinity when there are none).
  double pointBound(const Eigen::Vector3d& p) const;
  /// A lower bound on the distance from the segment @p c ± @p u to the occupied voxels;
  /// where one lookup at its middle shows that it is at least @p enough, that one.
  double segmentBound(const Eigen::Vector3d& c, const Eigen::Vector3d& u,
                      double enough = std::numeric_limits<double>::infinity()) const;

  double reach() const { return reach_; }
  double cell() const { return h_; }
  bool empty() const { return empty_; }

private:
  double reach_, h_ = 0.0;
  bool empty_ = true;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();  // corner of cell (0, 0, 0)
  Eigen::Vector3i n_ = Eigen::Vector3i::Zero();
  Eigen::Vector3d occ_lo_ = Eigen::Vector3d::Zero(), occ_hi_ = Eigen::Vector3d::Zero();  // occupied leaves' box
  std::vector<float> d_;  // per cell: distance from its centre to the nearest occupied cell [m], capped
};
}  // namespace ssg
