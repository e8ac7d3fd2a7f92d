#pragma once
/// @file yaml_reader.h
/// (Private to ssg_core.) The YAML reading that scene files and plan files share: each
/// value read with its key path, so that a bad file fails naming the file, the key and
/// the reason.

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ssg_core/geometry.h"

namespace ssg
{
/// Reads YAML nodes while keeping the key path for error messages, which name the file
/// and the path and are thrown as @p Error (a std::runtime_error taking the message).
template <class Error>
class YamlReader
{
public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const
  {
    throw Error(file_ + ": " + (path.empty() ? std::string("(top level)") : path) + ": " + reason);
  }

  static std::string kindOf(const YAML::Node& n)
  {
    switch (n.Type())
    {
      case YAML::NodeType::Null: return "null";
      case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a mapping";
      default: return "nothing";
    }
  }

  /// A mapping whose keys are all in @p allowed and which holds all of @p required.
  void keys(const YAML::Node& n, const std::string& path, const std::set<std::string>& allowed,
            const std::set<std::string>& required) const
  {
    if (!n.IsMap())
      fail(path, "expected a mapping, got " + kindOf(n));
    for (const auto& kv : n)
    {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k))
      {
        std::string list;
        for (const auto& a : allowed)
          list += (list.empty() ? "" : ", ") + a;
        fail(join(path, k), "unknown key (allowed: " + list + ")");
      }
    }
    for (const auto& r : required)
      if (!n[r])
        fail(join(path, r), "missing required key");
  }

  static std::string join(const std::string& path, const std::string& key)
  {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, std::size_t i)
  {
    return path + "[" + std::to_string(i) + "]";
  }

  std::string str(const YAML::Node& n, const std::string& path) const
  {
    if (!n.IsScalar() || n.Scalar().empty())
      fail(path, "expected a non-empty string, got " + kindOf(n));
    return n.Scalar();
  }

  double num(const YAML::Node& n, const std::string& path) const
  {
    if (!n.IsScalar())
      fail(path, "expected a number, got " + kindOf(n));
    double v;
    try
    {
      v = n.as<double>();
    }
    catch (const YAML::Exception&)
    {
      fail(path, "expected a number, got " + kindOf(n));
    }
    if (!std::isfinite(v))
      fail(path, "expected a finite number, got " + kindOf(n));
    return v;
  }

  double positive(const YAML::Node& n, const std::string& path) const
  {
    const double v = num(n, path);
    if (v <= 0.0)
      fail(path, "expected a positive number, got " + kindOf(n));
    return v;
  }

  int positiveInt(const YAML::Node& n, const std::string& path) const
  {
    const double v = num(n, path);
    if (v <= 0.0 || v != std::floor(v) || v > 1e9)
      fail(path, "expected a positive whole number, got " + kindOf(n));
    return static_cast<int>(v);
  }

  bool boolean(const YAML::Node& n, const std::string& path) const
  {
    try
    {
      if (n.IsScalar())
        return n.as<bool>();
    }
    catch (const YAML::Exception&)
    {
    }
    fail(path, "expected true or false, got " + kindOf(n));
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& path, std::size_t count) const
  {
    if (!n.IsSequence())
      fail(path, "expected a list of " + (count ? std::to_string(count) + " " : std::string()) +
                     "numbers, got " + kindOf(n));
    if (count && n.size() != count)
      fail(path, "expected a list of " + std::to_string(count) + " numbers, got " + std::to_string(n.size()));
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i)
      out.push_back(num(n[i], index(path, i)));
    return out;
  }

  YAML::Node list(const YAML::Node& n, const std::string& path) const
  {
    if (!n.IsSequence())
      fail(path, "expected a list, got " + kindOf(n));
    return n;
  }

  /// {xyz: [x, y, z], rpy: [r, p, y]} or {xyz, quat: [x, y, z, w]}; the rotation is optional.
  Eigen::Isometry3d pose(const YAML::Node& n, const std::string& path) const
  {
    keys(n, path, {"xyz", "rpy", "quat"}, {"xyz"});
    const auto xyz = numbers(n["xyz"], join(path, "xyz"), 3);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    if (n["rpy"] && n["quat"])
      fail(path, "give either rpy or quat, not both");
    if (n["rpy"])
    {
      const auto rpy = numbers(n["rpy"], join(path, "rpy"), 3);
      t = poseFromXyzRpy(Eigen::Vector3d::Zero(), Eigen::Vector3d(rpy[0], rpy[1], rpy[2]));
    }
    else if (n["quat"])
    {
      const auto q = numbers(n["quat"], join(path, "quat"), 4);
      Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      if (std::abs(quat.norm() - 1.0) > 1e-3)
      {
        std::ostringstream s;
        s << "quaternion [x, y, z, w] must have unit norm, its norm is " << quat.norm();
        fail(join(path, "quat"), s.str());
      }
      t.linear() = quat.normalized().toRotationMatrix();
    }
    t.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    return t;
  }

private:
  std::string file_;
};
}  // namespace ssg
