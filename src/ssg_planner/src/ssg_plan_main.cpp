// ssg_plan: plans a scene's tasks with no ROS master (the graph, the arm sequence, the
// meet points and every arm's motion) and prints a summary; --json writes the plan.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "ssg_core/manipulation.h"

namespace
{
const char* const kUsage =
    "usage: ssg_plan --scene FILE [--task N|NAME] [--planner rrtconnect|rrtstar] [--seed S]\n"
    "                [--time-limit T] [--baseline centralized] [--overlap] [--json OUT.json]\n"
    "                [--robots-dir DIR]\n";

/// Bad arguments: what is wrong, then the usage; exit code 2.
int usage(const std::string& why)
{
  std::cerr << "ssg_plan: " << why << "\n" << kUsage;
  return 2;
}

/// --help: the usage and what the options do, on stdout; exit code 0.
int help()
{
  std::cout << kUsage
            << "Plans the scene's tasks (or the one given by its index or name) with no ROS master and prints\n"
               "each one's result, arm sequence, meet points, legs and times.\n"
               "  --scene FILE       the scene (config/scenes/*.yaml)\n"
               "  --task N|NAME      only this task\n"
               "  --planner P        rrtconnect (the default) or rrtstar, for every motion\n"
               "  --seed S           random seed of the planners and the IK (default 1)\n"
               "  --time-limit T     seconds per motion (default 1)\n"
               "  --baseline centralized\n"
               "                     every motion in the composite joint space of the sequence's arms\n"
               "  --overlap          legs at the same time where a space-time check shows it safe (the\n"
               "                     receiver comes while the giver carries; the giver goes home while the\n"
               "                     receiver carries on): shorter plans, longer planning\n"
               "  --json OUT.json    writes the plan (the README gives its fields)\n"
               "  --robots-dir DIR   the robot models (default: robots/ beside the scene's folder)\n"
               "Exit code: 0 every task planned, 3 one failed, 1 a bad scene or task, 2 bad arguments.\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string scene, json, robots_dir, task;
  ssg::ManipulationOptions opt;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
      return help();
    if (a.rfind("--", 0) != 0)
      return usage("unexpected argument '" + a + "'");
    if (a == "--overlap")
    {
      opt.overlap = true;
      continue;
    }
    if (i + 1 >= argc)
      return usage(a + " needs a value");
    const std::string v = argv[++i];
    try
    {
      if (a == "--scene")
        scene = v;
      else if (a == "--task")
        task = v;
      else if (a == "--planner")
      {
        if (v == "rrtconnect")
          opt.motion.planner = ssg::PlanOptions::RRT_CONNECT;
        else if (v == "rrtstar")
          opt.motion.planner = ssg::PlanOptions::RRT_STAR;
        else
          return usage("--planner: '" + v + "' is neither rrtconnect nor rrtstar");
      }
      else if (a == "--seed")
      {
        if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos)
          return usage("--seed: '" + v + "' is not a whole number >= 0");
        opt.motion.seed = std::stoull(v);
      }
      else if (a == "--time-limit")
      {
        std::size_t used = 0;
        const double t = std::stod(v, &used);
        if (used != v.size() || !std::isfinite(t) || t <= 0.0)
          return usage("--time-limit: '" + v + "' is not a time > 0 [s]");
        opt.motion.time_limit = t;
      }
      else if (a == "--baseline")
      {
        if (v != "centralized")
          return usage("--baseline: '" + v + "' is not centralized");
        opt.centralized = true;
      }
      else if (a == "--json")
        json = v;
      else if (a == "--robots-dir")
        robots_dir = v;
      else
        return usage("unknown option " + a);
    }
    catch (const std::exception&)
    {
      return usage(a + ": '" + v + "' is not a number");
    }
  }
  if (scene.empty())
    return usage("--scene is missing");
  try
  {
    ssg::WorldOptions wo;
    wo.robots_dir = robots_dir;
    ssg::World world = ssg::World::load(scene, wo);
    // --task: an index into the scene's tasks, or a task's name.
    const auto& tasks = world.scene().tasks;
    int only = -1;
    if (!task.empty())
    {
      for (std::size_t k = 0; k < tasks.size(); ++k)
        if (tasks[k].name == task || std::to_string(k) == task)
          only = static_cast<int>(k);
      if (only < 0)
      {
        std::string names;
        for (std::size_t k = 0; k < tasks.size(); ++k)
          names += (k ? ", " : "") + std::to_string(k) + " " + tasks[k].name;
        std::cerr << "ssg_plan: --task " << task << " does not exist; the scene's tasks: "
                  << (names.empty() ? "none" : names) << "\n";
        return 1;
      }
    }
    ssg::ManipulationPlanner planner(world);
    // The tasks in order, each where the ones before it leave the objects.
    std::vector<ssg::TaskSpec> todo;
    std::vector<Eigen::Isometry3d> goals;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (only < 0 || static_cast<int>(i) == only)
      {
        todo.push_back(tasks[i]);
        goals.push_back(tasks[i].goal);
      }
    const std::vector<ssg::TaskPlan> plans = ssg::planTasks(world, planner, todo, opt);
    bool all_ok = true;
    for (const ssg::TaskPlan& tp : plans)
    {
      all_ok &= tp.ok();
      std::string seq;
      for (int a : tp.sequence)
        seq += (seq.empty() ? "" : " -> ") + world.arms()[a].id;
      std::printf("task %s (%s): %s: %s\n", tp.task.c_str(), tp.object.c_str(), ssg::taskCodeName(tp.code),
                  tp.message.c_str());
      std::printf("  arm sequence: %s\n", seq.empty() ? "(none)" : seq.c_str());
      for (const auto& mp : tp.meet_points)
        std::printf("  meet point: [%.3f %.3f %.3f] m\n", mp.x(), mp.y(), mp.z());
      for (const auto& leg : tp.legs)
        std::printf("  leg %-14s %-8s %-13s %3zu points, %6.2f s from t %6.2f s, planned in %.3f ms\n",
                    world.arms()[leg.arm].id.c_str(), leg.kind == ssg::Leg::TRANSIT ? "transit" : "transfer",
                    leg.purpose.c_str(), leg.trajectory.q.size(), leg.trajectory.duration(), leg.start_time,
                    leg.planning_ms);
      std::printf("  times [ms]: sequence %.3f, meet points %.3f, motion %.3f (of which IK %.3f), total %.3f; "
                  "execution %.2f s\n",
                  tp.t_sequence, tp.t_meet_points, tp.t_motion, tp.t_ik, tp.t_total, tp.end());
    }
    const ssg::Schedule schedule = ssg::scheduleTasks(planner, plans);
    if (plans.size() > 1)
      for (std::size_t i = 0; i < plans.size(); ++i)
        if (plans[i].ok())
          std::printf("schedule: %s starts at %.2f s%s\n", plans[i].task.c_str(), schedule.offsets[i],
                      schedule.concurrent[i] ? " (concurrently: disjoint arms, no space-time contact)" : "");
    if (!json.empty())
    {
      std::ofstream out(json);
      out << ssg::planJson(world, planner, plans, goals, schedule);
      if (!out)
      {
        std::cerr << "ssg_plan: cannot write " << json << "\n";
        return 1;
      }
      std::printf("wrote %s\n", json.c_str());
    }
    return all_ok ? 0 : 3;
  }
  catch (const std::exception& e)
  {
    std::cerr << "ssg_plan: " << e.what() << "\n";
    return 1;
  }
}
