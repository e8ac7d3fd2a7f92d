#pragma once
// Helpers shared by the core tests: temporary files, the project's folders, robot models, graph arms.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <map>
#include <memory>
#include <vector>

#include "ssg_core/collision_world.h"
#include "ssg_core/graph.h"
#include "ssg_core/robot_model.h"

namespace ssg_test
{
inline std::string top()
{
  return SSG_TOP;
}
inline std::string robotsDir()
{
  return top() + "/config/robots";
}
inline std::string scenesDir()
{
  return top() + "/config/scenes";
}

/// A folder of its own per test process, removed at exit.
inline std::string tempDir()
{
  static std::string dir = [] {
    std::string d = (std::filesystem::temp_directory_path() / ("ssg_test_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("ssg_test_" + std::to_string(::getpid())),
                                  ec);
    });
    return d;
  }();
  return dir;
}

inline std::string writeFile(const std::string& name, const std::string& text)
{
  const std::string path = tempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}
/// A robot model of config/robots, expanded with @p args.
inline std::shared_ptr<const ssg::RobotModel> robotModel(const std::string& name,
                                                         const std::map<std::string, std::string>& args = {})
{
  return std::make_shared<ssg::RobotModel>(ssg::expandXacro(robotsDir() + "/" + name + ".urdf.xacro", args));
}

/// A graph arm of its own robot: base at @p p, reach sphere of radius @p r [m].
inline ssg::ArmDescription arm(const std::string& id, const Eigen::Vector3d& p, double r)
{
  ssg::ArmDescription a;
  a.id = id;
  a.robot = id;
  a.arm = "arm";
  a.base_pose.translation() = p;
  a.sphere.radius = r;
  return a;
}

/// The thesis's movo_homed configurations of the MOVO's arms [rad].
inline const std::vector<double> MOVO_RIGHT_HOME = {-1.5, -0.2, -0.15, -2.0, 2.0, -1.24, -1.1};
inline const std::vector<double> MOVO_LEFT_HOME = {1.5, 0.2, 0.15, 2.0, -2.0, 1.24, 1.1};

/// Adds a MOVO at the origin (torso at 0.35 m) with both arms at home.
/// @return the collision-world indices of its right and left arms.
inline std::pair<int, int> addMovoAtHome(ssg::CollisionWorld& world)
{
  auto m = robotModel("movo");
  world.addRobot("movo", m, Eigen::Isometry3d::Identity(), {{"linear_joint", 0.35}},
                 {{"movo/right", std::make_shared<ssg::ArmModel>(m->arm("right_base_link", "right_ee_link"))},
                  {"movo/left", std::make_shared<ssg::ArmModel>(m->arm("left_base_link", "left_ee_link"))}});
  const int r = world.arm("movo/right"), l = world.arm("movo/left");
  world.setConfiguration(r, MOVO_RIGHT_HOME);
  world.setConfiguration(l, MOVO_LEFT_HOME);
  return {r, l};
}
}  // namespace ssg_test
