// ssg_graph: builds the D-SSG of a scene with no ROS master and prints the graph, and
// for every task of the scene (or for --o-init/--o-goal) the arm sequence and meet points.
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "ssg_core/report.h"
#include "ssg_core/world.h"

namespace
{
int usage()
{
  std::cerr << "usage: ssg_graph --scene FILE [--robots-dir DIR] [--o-init X Y Z --o-goal X Y Z]\n"
               "                 [--no-disturbances]\n"
               "Prints the D-SSG of the scene, and the arm sequence and meet points of every task\n"
               "(or of the query), then replays the scene's scripted disturbances and prints what\n"
               "each changes.\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string scene, robots_dir;
  std::vector<double> o_init, o_goal;
  bool disturbances = true;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto three = [&](std::vector<double>& v) {
      for (int k = 0; k < 3; ++k)
      {
        char* end = nullptr;
        v.push_back(std::strtod(argv[++i], &end));
        if (!end || *end)
          return false;
      }
      return true;
    };
    if (a == "--scene" && i + 1 < argc)
      scene = argv[++i];
    else if (a == "--no-disturbances")
      disturbances = false;
    else if (a == "--robots-dir" && i + 1 < argc)
      robots_dir = argv[++i];
    else if (a == "--o-init" && i + 3 < argc)
    {
      if (!three(o_init))
        return usage();
    }
    else if (a == "--o-goal" && i + 3 < argc)
    {
      if (!three(o_goal))
        return usage();
    }
    else
      return usage();
  }
  if (scene.empty() || o_init.size() != o_goal.size())
    return usage();
  try
  {
    ssg::WorldOptions opts;
    opts.robots_dir = robots_dir;
    ssg::World world = ssg::World::load(scene, opts);
    const auto& g = world.graph();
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
    }  }
  catch (const std::exception& e)
  {
    std::cerr << "ssg_graph: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
