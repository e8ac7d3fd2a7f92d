// ssg_check_plan: re-checks a plan file (the JSON of ssg_plan --json, or one written from
// a PlanTransfer result) against its scene, independently of the planner: limits,
// velocities, continuity, contacts at fine interpolation, the object at each meet point
// and at its goal (ssg_core/plan_check.h).
#include <iostream>
#include <string>
#include <vector>

#include "ssg_core/plan_check.h"

namespace
{
const char* const kUsage = "usage: ssg_check_plan --scene FILE --plan PLAN.json [--robots-dir DIR]\n";

int usage(const std::string& why)
{
  std::cerr << "ssg_check_plan: " << why << "\n" << kUsage;
  return 2;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string scene, plan, robots_dir;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
    {
      std::cout << kUsage
                << "Replays the successful tasks of the plan together, each from its start_time, in a\n"
                   "freshly built collision world of the scene (the objects where the scene has them\n"
                   "until taken, where they were put down after) and prints what is wrong with each\n"
                   "(each leg within the joint and velocity limits, starting where its arm is, free of\n"
                   "contact every 0.005 rad; the object at each meet point and put down at its goal,\n"
                   "within 1 cm), or that it is sound.\n"
                   "Exit code: 0 every task sound, 3 a problem found, 1 a bad scene or plan file,\n"
                   "2 bad arguments.\n";
      return 0;
    }
    if (a != "--scene" && a != "--plan" && a != "--robots-dir")
      return usage(a.rfind("--", 0) == 0 ? "unknown option " + a : "unexpected argument '" + a + "'");
    if (i + 1 >= argc)
      return usage(a + " needs a value");
    (a == "--scene" ? scene : a == "--plan" ? plan : robots_dir) = argv[++i];
  }
  if (scene.empty() || plan.empty())
    return usage(scene.empty() ? "--scene is missing" : "--plan is missing");
  try
  {
    ssg::WorldOptions wo;
    wo.robots_dir = robots_dir;
    const ssg::World world = ssg::World::load(scene, wo);
    // The file's numbers have 9 significant digits: limits and starts to 1e-7 rad,
    // velocities to 0.1 %.
    ssg::PlanCheckOptions o;
    o.limit_tolerance = 1e-7;
    o.velocity_tolerance = 1e-3;
    int bad = 0;
    const auto tasks = ssg::readPlanFile(world, plan);
    std::vector<ssg::TaskPlan> plans;
    std::vector<Eigen::Isometry3d> goals;
    std::vector<double> starts;
    for (const auto& t : tasks)
      if (t.plan.ok())
      {
        plans.push_back(t.plan);
        goals.push_back(t.goal);
        starts.push_back(t.start_time);
      }
    const auto problems = ssg::checkPlans(world, plans, goals, starts, o);
    std::size_t checked = 0;
    for (const auto& t : tasks)
    {
      std::cout << "task " << t.plan.task << " (" << t.plan.object << "): ";
      if (!t.plan.ok())
      {
        std::cout << "not checked, " << ssg::taskCodeName(t.plan.code) << "\n";
        continue;
      }
      const auto& found = problems[checked++];
      if (found.empty())
      {
        std::size_t points = 0;
        for (const auto& leg : t.plan.legs)
          points += leg.trajectory.q.size();
        std::cout << "sound (" << t.plan.legs.size() << " legs, " << points << " points)\n";
        continue;
      }
      ++bad;
      std::cout << found.size() << (found.size() == 1 ? " problem" : " problems") << "\n";
      for (const auto& p : found)
        std::cout << "  " << p << "\n";
    }
    return bad ? 3 : 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "ssg_check_plan: " << e.what() << "\n";
    return 1;
  }
}
