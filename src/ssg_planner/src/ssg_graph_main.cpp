// ssg_graph: builds the D-SSG of a scene with no ROS master and prints the graph, and
// for every task of the scene (or for --o-init/--o-goal) the arm sequence and meet points.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "ssg_core/report.h"
#include "ssg_core/world.h"

namespace
{
const char* const kUsage =
    "usage: ssg_graph --scene FILE [--robots-dir DIR] [--o-init X Y Z --o-goal X Y Z]\n"
    "                 [--no-disturbances] [--reach-json FILE]\n";

/// Bad arguments: what is wrong, then the usage; exit code 2.
int usage(const std::string& why)
{
  std::cerr << "ssg_graph: " << why << "\n" << kUsage;
  return 2;
}

/// --help: the usage and what the tool does, on stdout; exit code 0.
int help()
{
  std::cout << kUsage
            << "Prints the D-SSG of the scene, and the arm sequence and meet points of every task\n"
               "(or of the query from --o-init to --o-goal, world frame, m), then replays the scene's\n"
               "scripted disturbances and prints what each changes (not with --no-disturbances).\n"
               "--reach-json FILE (- for stdout) writes, in place of the above, each arm's reach\n"
               "sphere in its robot's base frame, for the task layer: {\"frame\", \"arms\": [{\"id\", \"robot\",\n"
               "\"mobile\", \"base\": [x y z qx qy qz qw] (the robot's base in the world), \"center\": [x y z]\n"
               "(the reach centre in the robot's base frame), \"radius\", \"inner\", \"root\": [x y z qx qy qz qw]\n"
               "(the arm's root link in the robot's base frame)} [m]]}.\n"
               "Exit code: 0, 1 a bad scene, 2 bad arguments.\n";
  return 0;
}
/// --reach-json: each arm's reach sphere in its robot's base frame; exit code 0, or 1
/// when the file cannot be written.
int writeReach(const ssg::World& world, const std::string& path)
{
  std::ofstream file;
  if (path != "-")
  {
    file.open(path);
    if (!file)
    {
      std::cerr << "ssg_graph: cannot write " << path << "\n";
      return 1;
    }
  }
  std::ostream& out = path == "-" ? std::cout : file;
  out << std::setprecision(9) << "{\"frame\": \"" << world.scene().frame << "\", \"arms\": [";
  for (std::size_t k = 0; k < world.arms().size(); ++k)
  {
    const auto& a = world.arms()[k];
    const auto& robot = world.scene().robots[a.robot];
    const Eigen::Vector3d c = a.root_in_base * a.sphere.center;
    const Eigen::Vector3d t = robot.base_pose.translation();
    const Eigen::Quaterniond q(robot.base_pose.rotation());
    const Eigen::Vector3d rt = a.root_in_base.translation();
    const Eigen::Quaterniond rq(a.root_in_base.rotation());
    out << (k ? ", " : "") << "{\"id\": \"" << a.id << "\", \"robot\": \"" << robot.name
        << "\", \"mobile\": " << (robot.mobile ? "true" : "false") << ", \"base\": [" << t.x() << ", " << t.y()
        << ", " << t.z() << ", " << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "], \"center\": ["
        << c.x() << ", " << c.y() << ", " << c.z() << "], \"radius\": " << a.sphere.radius
        << ", \"inner\": " << a.sphere.inner << ", \"root\": [" << rt.x() << ", " << rt.y() << ", " << rt.z() << ", "
        << rq.x() << ", " << rq.y() << ", " << rq.z() << ", " << rq.w() << "]}";
  }
  out << "]}\n";
  return out ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string scene, robots_dir;
  std::vector<double> o_init, o_goal;
  bool disturbances = true;
  std::string reach_json;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    // The next three arguments as a point; false when they are not three finite numbers.
    auto three = [&](std::vector<double>& v) {
      for (int k = 0; k < 3; ++k)
      {
        if (i + 1 >= argc)
          return false;
        char* end = nullptr;
        const char* text = argv[++i];
        v.push_back(std::strtod(text, &end));
        if (end == text || *end || !std::isfinite(v.back()))
          return false;
      }
      return true;
    };
    if (a == "--help" || a == "-h")
      return help();
    if (a == "--no-disturbances")
      disturbances = false;
    else if (a == "--scene" || a == "--robots-dir" || a == "--reach-json")
    {
      if (i + 1 >= argc)
        return usage(a + " needs a value");
      (a == "--scene" ? scene : a == "--robots-dir" ? robots_dir : reach_json) = argv[++i];
    }
    else if (a == "--o-init" || a == "--o-goal")
    {
      std::vector<double>& v = a == "--o-init" ? o_init : o_goal;
      v.clear();
      if (!three(v))
        return usage(a + " needs three finite numbers (x y z, m)");
    }
    else if (a.rfind("--", 0) == 0)
      return usage("unknown option " + a);
    else
      return usage("unexpected argument '" + a + "'");
  }
  if (scene.empty())
    return usage("--scene is missing");
  if (o_init.empty() != o_goal.empty())
    return usage(o_init.empty() ? "--o-goal needs --o-init" : "--o-init needs --o-goal");
  try
  {
    ssg::WorldOptions opts;
    opts.robots_dir = robots_dir;
    ssg::World world = ssg::World::load(scene, opts);
    const auto& g = world.graph();
    if (!reach_json.empty())
      return writeReach(world, reach_json);
    std::cout << "scene " << world.scene().name << " (" << scene << ")\n";
    ssg::printGraph(std::cout, g);
    auto report = [&](const std::string& title, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      std::cout << title << "\n";
      const auto seq = ssg::shortestSequence(g, a, b, world.searchMethod());
      ssg::printSequence(std::cout, g, a, b, seq, ssg::meetPoints(g, seq));
    };
    auto tasks = [&]() {
      if (!o_init.empty())
        report("query", Eigen::Vector3d(o_init[0], o_init[1], o_init[2]),
               Eigen::Vector3d(o_goal[0], o_goal[1], o_goal[2]));
      else
        for (const auto& t : world.scene().tasks)
          report("task " + t.name + ": carry " + t.object, world.objectPose(t.object).translation(),
                 t.goal.translation());
    };
    tasks();
    if (!disturbances)
      return 0;
    for (const auto& d : world.scene().disturbances)
    {
      const auto version = g.version();
      const ssg::GraphChanges ch = world.apply(d);
      std::cout << "\nat t = " << d.t << " s: " << ssg::DisturbanceSpec::actionName(d.action) << " " << d.target
                << ": ";
      if (g.version() == version)
      {
        std::cout << "the graph does not change (version " << version << ")\n";
        continue;
      }
      std::cout << "version " << version << " -> " << g.version() << "\n";
      ssg::printChanges(std::cout, g, ch);
      tasks();
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "ssg_graph: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
