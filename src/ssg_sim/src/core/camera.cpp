#include "ssg_sim/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssg_sim
{
DepthCamera::DepthCamera(const SimWorld& sim, const ssg::CameraSpec& spec, std::uint64_t seed)
  : sim_(sim), spec_(spec), rng_(seed)
{
  const std::string who = "camera '" + spec.name + "': ";
  if (spec.width <= 0 || spec.height <= 0)
    throw SimError(who + "width and height must be > 0");
  if (!(spec.fov > 0.0 && spec.fov < M_PI))
    throw SimError(who + "fov must be in (0, pi) rad");
  if (!(spec.range_min >= 0.0 && spec.range_max > spec.range_min && std::isfinite(spec.range_max)))
    throw SimError(who + "range must be [min, max] with 0 <= min < max");
  if (!(spec.noise >= 0.0 && std::isfinite(spec.noise)))
    throw SimError(who + "noise must be finite and >= 0");
  if (spec.parent != "world" && spec.parent != sim.world().scene().frame)
    sim.linkPose(spec.parent);  // throws for an unknown link
  f_ = 0.5 * spec.width / std::tan(0.5 * spec.fov);
  const double cx = 0.5 * (spec.width - 1), cy = 0.5 * (spec.height - 1);
  rays_.reserve(static_cast<std::size_t>(spec.width) * spec.height);
  for (int v = 0; v < spec.height; ++v)
    for (int u = 0; u < spec.width; ++u)
      rays_.push_back(Eigen::Vector3f(static_cast<float>((u - cx) / f_), static_cast<float>((v - cy) / f_), 1.0f)
                          .normalized());
  min_z_ = 1.0f;
  for (const auto& r : rays_)
    min_z_ = std::min(min_z_, r.z());
  cloud_.width = spec.width;
  cloud_.height = spec.height;
  cloud_.xyz.assign(rays_.size() * 3, std::numeric_limits<float>::quiet_NaN());
}

Eigen::Isometry3d DepthCamera::pose() const
{
  const bool in_world = spec_.parent == "world" || spec_.parent == sim_.world().scene().frame;
  return (in_world ? Eigen::Isometry3d::Identity() : sim_.linkPose(spec_.parent)) * spec_.pose;
}

const DepthCloud& DepthCamera::capture()
{
  const Eigen::Isometry3d T = pose();
  const Eigen::Matrix3f R = T.linear().cast<float>();
  world_rays_.resize(rays_.size());
  for (std::size_t i = 0; i < rays_.size(); ++i)
    world_rays_[i] = R * rays_[i];
  // the range bounds the depth: the corner rays go further than the centre's
  sim_.castRays(T.translation(), world_rays_, 0.0, spec_.range_max / min_z_ + 3.0 * spec_.noise, hit_);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(spec_.noise));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud_.optical_in_world = T;
  cloud_.valid = 0;
  for (std::size_t i = 0; i < rays_.size(); ++i)
  {
    float* p = &cloud_.xyz[3 * i];
    if (std::isnan(hit_[i]))
    {
      p[0] = p[1] = p[2] = nan;
      continue;
    }
    // depth along the optical axis, with noise; the point on the pixel's ray at that depth
    const float z = hit_[i] * rays_[i].z() + (spec_.noise > 0.0 ? noise(rng_) : 0.0f);
    if (z < spec_.range_min || z > spec_.range_max)
    {
      p[0] = p[1] = p[2] = nan;
      continue;
    }
    const float s = z / rays_[i].z();
    p[0] = s * rays_[i].x();
    p[1] = s * rays_[i].y();
    p[2] = z;
    ++cloud_.valid;
  }
  return cloud_;
}
std::vector<Eigen::Vector3f> DepthCloud::worldPoints() const
{
  const Eigen::Isometry3f T = optical_in_world.cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(xyz.size() / 3);
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
    out.push_back(T * Eigen::Vector3f(xyz[i], xyz[i + 1], xyz[i + 2]));
  return out;
}
}  // namespace ssg_sim
