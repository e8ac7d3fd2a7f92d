#pragma once
/// @file camera.h
/// A simulated depth camera: the scene's camera spec as a pinhole, one ray per pixel cast
/// into the simulated world (SimWorld::castRays), the hits within its range with depth
/// noise, as an organised cloud in its optical frame (REP 103: z forward, x right, y
/// down). No ROS here.

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "ssg_core/scene.h"
#include "ssg_sim/sim_world.h"

namespace ssg_sim
{
/// One frame: width * height points, row by row, x y z each [m, optical frame]; NaN where
/// no surface lies within the range.
struct DepthCloud
{
  int width = 0, height = 0;
  std::vector<float> xyz;
  Eigen::Isometry3d optical_in_world = Eigen::Isometry3d::Identity();
  int valid = 0;  ///< points that are not NaN

  /// Every point in the world frame, in the frame's order (NaN where it is NaN).
  std::vector<Eigen::Vector3f> worldPoints() const;
};

class DepthCamera
{
public:
  /// @throws SimError for a spec with no pixels, a field of view outside (0, pi), a bad
  /// range, negative noise, or a parent that is neither "world" nor a robot link.
  DepthCamera(const SimWorld& sim, const ssg::CameraSpec& spec, std::uint64_t seed = 1);

  const ssg::CameraSpec& spec() const { return spec_; }
  /// The optical frame's name for messages: "<camera name>_optical".
  std::string frame() const { return spec_.name + "_optical"; }
  /// Where the optical frame is now (its parent's pose times the spec's pose).
  Eigen::Isometry3d pose() const;
  /// Focal length [pixels] (square pixels, from the horizontal field of view) and the
  /// principal point (the image centre).
  double focal() const { return f_; }
  /// Takes a frame of the world as it is now: each pixel's ray, its first hit within the
  /// range, the depth along the optical axis perturbed by Gaussian noise (spec.noise),
  /// points outside the range after the noise dropped.
  const DepthCloud& capture();

private:
  const SimWorld& sim_;
  ssg::CameraSpec spec_;
  double f_ = 0.0;
  float min_z_ = 1.0f;  // the smallest optical-axis component of a pixel's ray (a corner's)
  std::vector<Eigen::Vector3f> rays_;  // per pixel, unit, optical frame
  std::vector<Eigen::Vector3f> world_rays_;
  std::vector<float> hit_;
  std::mt19937_64 rng_;
  DepthCloud cloud_;
};
}  // namespace ssg_sim
