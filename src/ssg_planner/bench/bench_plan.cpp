// Benchmark of the handoff planner: for each scene, planning time (median, 95th
// percentile) and success over seeds, end to end (sequence, meet points, every leg's
// motion, simplification and timing). Fixed seeds 1..N.
// Usage: bench_plan [--seeds N] [--time-limit T] SCENE.yaml...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "ssg_core/manipulation.h"

namespace
{
double percentile(std::vector<double> v, double p)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(idx);
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}
}  // namespace

int main(int argc, char** argv)
{
  int seeds = 50;
  double time_limit = 5.0;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc)
      seeds = std::stoi(argv[++i]);
    else if (a == "--time-limit" && i + 1 < argc)
      time_limit = std::stod(argv[++i]);
    else
      scenes.push_back(a);
  }
  std::printf("| scene | task | planner | seeds | success | median [ms] | p95 [ms] | meet points median [ms] | motion median [ms] |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& file : scenes)
  {
    const ssg::World world = ssg::World::load(file);
    ssg::ManipulationPlanner planner(world);
    for (const auto& task : world.scene().tasks)
    {
      std::vector<double> total, mp, motion;
      int ok = 0;
      for (int s = 1; s <= seeds; ++s)
      {
        ssg::ManipulationOptions o;
        o.motion.seed = static_cast<std::uint64_t>(s);
        o.motion.time_limit = time_limit;
        const auto t0 = std::chrono::steady_clock::now();
        const auto tp = planner.plan(task.object, task.goal, o);
        const double t = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        total.push_back(t);
        mp.push_back(tp.t_meet_points);
        motion.push_back(tp.t_motion);
        ok += tp.ok();
      }
      std::printf("| %s | %s | ssg | %d | %.0f %% | %.2f | %.2f | %.2f | %.2f |\n", world.scene().name.c_str(),
                  task.name.c_str(), seeds, 100.0 * ok / seeds, percentile(total, 0.5), percentile(total, 0.95),
                  percentile(mp, 0.5), percentile(motion, 0.5));
      std::fflush(stdout);
    }
  }
  return 0;
}
