#pragma once
/// @file reach.h
/// Reach models of an arm, in the arm's root link frame: the thesis's sphere and a
/// sampled reachability volume (the voxels the tool point reaches).

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ssg_core/robot_model.h"

namespace ssg
{
/// The thesis's reach model: a sphere of radius l_i about x_i (Def. 4.2.1).
struct ReachSphere
{
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< x_i in the arm root frame [m]
  double radius = 0.0;                                ///< l_i [m]
  /// No tool point is nearer x_i than this [m]: the longest of the chain's lengths less
  /// the others (0 for most arms; a single-link arm reaches its circle only).
  double inner = 0.0;
};

/// Sphere from the chain: the centre is the point of the first joint's axis nearest the
/// second joint (the shoulder), the radius the length of the chain from there to the
/// tool point at the zero configuration, where a joint's origin is skipped when the next
/// one lies on its axis (it cannot change that distance). Exact for chains that can
/// straighten (planar arms, the Jaco); an upper bound otherwise.
ReachSphere reachSphere(const ArmModel& arm);

/// Integer voxel key; voxel (i, j, k) spans [i, i+1) * size along each axis.
using VoxelKey = std::uint64_t;
/// Key of the voxel holding @p p for voxels of edge @p size [m].
VoxelKey voxelKey(const Eigen::Vector3d& p, double size);
/// Centre of the voxel with key @p key [m].
Eigen::Vector3d voxelCenter(VoxelKey key, double size);

/// Sampled reachability volume: the voxels (root frame) that the tool point reaches.
struct ReachVolume
{
  double voxel_size = 0.05;        ///< [m]
  std::vector<VoxelKey> voxels;    ///< sorted, unique, root frame
  double volume() const;           ///< voxels * voxel_size^3 [m^3]
  bool contains(VoxelKey k) const;
};

struct ReachVolumeOptions
{
  double voxel_size = 0.05;   ///< [m]
  int samples = 200000;       ///< configurations sampled uniformly within the joint limits
  std::uint64_t seed = 1;     ///< sampler seed
  std::string cache_dir;      ///< where volumes are cached by model hash; empty: no cache
};

/// Samples (or loads from the cache) the reach volume of @p arm. The cache key hashes
/// @p model_key (the URDF text, say), the chain's root and tip and the options.
std::shared_ptr<const ReachVolume> reachVolume(const ArmModel& arm, const std::string& model_key,
                                               const ReachVolumeOptions& options);

/// The default cache folder: $SSG_CACHE_DIR, else $HOME/.cache/ssg/reach.
std::string defaultReachCacheDir();
}  // namespace ssg
