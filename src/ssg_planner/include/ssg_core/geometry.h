#pragma once
/// @file geometry.h
/// Primitive shapes and obstacles of the SSG core. Lengths in metres, poses in the
/// frame named by whoever holds them (the scene's world frame unless said otherwise).

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace ssg
{
/// A primitive solid.
struct Shape
{
  enum Type
  {
    BOX,       ///< dimensions: full sizes x, y, z [m]
    CYLINDER,  ///< dimensions: radius, length along the shape's z [m]
    SPHERE     ///< dimensions: radius [m]
  };
  Type type = BOX;
  std::vector<double> dimensions;

  /// Volume of the solid [m^3].
  double volume() const;
  /// Radius of the smallest sphere about the shape's centre that holds it [m].
  double boundingRadius() const;
  /// Number of dimensions a shape of type @p t takes.
  static std::size_t dimensionCount(Type t);
  /// "box", "cylinder" or "sphere".
  static const char* typeName(Type t);
};

/// An obstacle: a named shape at a pose (of the shape's centre) in the world frame.
struct Obstacle
{
  std::string id;
  Shape shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();

  Eigen::Vector3d center() const { return pose.translation(); }
  /// Euclidean distance from @p p (world frame) to the shape's surface [m]; 0 inside.
  double distance(const Eigen::Vector3d& p) const;
};

/// Squared distance between the axis-aligned boxes [alo, ahi] and [blo, bhi] (0 when
/// they meet). Branch-free: the collision world's hottest test.
inline double boxDistance2(const Eigen::Vector3d& alo, const Eigen::Vector3d& ahi, const Eigen::Vector3d& blo,
                           const Eigen::Vector3d& bhi)
{
  const Eigen::Array3d g = (blo - ahi).array().max((alo - bhi).array()).max(0.0);
  return g.matrix().squaredNorm();
}

/// Pose from a translation [m] and roll, pitch, yaw [rad] (fixed axes X, Y, Z, as URDF).
Eigen::Isometry3d poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);
/// Roll, pitch, yaw [rad] of a rotation (URDF convention).
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& r);
}  // namespace ssg
