#include "ssg_core/geometry.h"

#include <algorithm>
#include <cmath>

namespace ssg
{
double Shape::volume() const
{
  switch (type)
  {
    case BOX:
      return dimensions[0] * dimensions[1] * dimensions[2];
    case CYLINDER:
      return M_PI * dimensions[0] * dimensions[0] * dimensions[1];
    case SPHERE:
      return 4.0 / 3.0 * M_PI * std::pow(dimensions[0], 3);
  }
  return 0.0;
}

double Shape::boundingRadius() const
{
  switch (type)
  {
    case BOX:
      return 0.5 * std::sqrt(dimensions[0] * dimensions[0] + dimensions[1] * dimensions[1] +
                             dimensions[2] * dimensions[2]);
    case CYLINDER:
      return std::hypot(dimensions[0], 0.5 * dimensions[1]);
    case SPHERE:
      return dimensions[0];
  }
  return 0.0;
}

std::size_t Shape::dimensionCount(Type t)
{
  return t == BOX ? 3 : t == CYLINDER ? 2 : 1;
}

const char* Shape::typeName(Type t)
{
  return t == BOX ? "box" : t == CYLINDER ? "cylinder" : "sphere";
}

double Obstacle::distance(const Eigen::Vector3d& p) const
{
  const Eigen::Vector3d local = pose.inverse() * p;
  const auto& d = shape.dimensions;
  switch (shape.type)
  {
    case Shape::BOX:
    {
      const Eigen::Vector3d half(0.5 * d[0], 0.5 * d[1], 0.5 * d[2]);
      const Eigen::Vector3d out = (local.cwiseAbs() - half).cwiseMax(0.0);
      return out.norm();
    }
    case Shape::CYLINDER:
    {
      const double radial = std::max(0.0, std::hypot(local.x(), local.y()) - d[0]);
      const double axial = std::max(0.0, std::abs(local.z()) - 0.5 * d[1]);
      return std::hypot(radial, axial);
    }
    case Shape::SPHERE:
      return std::max(0.0, local.norm() - d[0]);
  }
  return 0.0;
}

Eigen::Isometry3d poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = xyz;
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& r)
{
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}
}  // namespace ssg
