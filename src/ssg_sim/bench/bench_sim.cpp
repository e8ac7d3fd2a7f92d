// Benchmark of the simulated world: physics steps per second on each scene given, with
// the arms holding still and with one arm following a trajectory (its contacts checked
// every step, as the trajectory action does), medians of --runs runs of --steps steps;
// then each scene camera's clouds per second (the whole frame: the rays, their casts,
// the noise), median of --runs runs of --frames frames, beside Bullet's own ray test
// one ray at a time (the baseline, on --baseline-rays rays of the first frame).
// Usage: bench_sim [--steps N] [--runs R] [--frames F] [--baseline-rays K] SCENE.yaml...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "ssg_sim/camera.h"
#include "ssg_sim/sim_world.h"
#include "ssg_sim/trajectory.h"

namespace
{
double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Steps per second over @p steps steps; with @p follow, arm 0 follows a slow ramp.
double rate(const ssg::World& world, int steps, bool follow)
{
  ssg_sim::SimWorld sim(world);
  std::unique_ptr<ssg_sim::TrajectoryFollower> f;
  if (follow)
  {
    ssg_sim::Trajectory tr;
    const auto q = sim.jointPositions();
    tr.t = {steps * sim.options().step};
    tr.q.emplace_back();
    for (int j : sim.armJoints(0))
    {
      tr.joint_names.push_back(sim.jointNames()[j]);
      const auto& l = sim.jointLimits(j);
      tr.q.back().push_back(std::clamp(q[j] + 0.1, l.lower, l.upper));
    }
    f = std::make_unique<ssg_sim::TrajectoryFollower>(sim, 0, tr);
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s)
  {
    if (f)
      f->update();
    sim.step();
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return steps / sec;
}
}  // namespace

int main(int argc, char** argv)
{
  try
  {
    int steps = 5000, runs = 5, frames = 5, baseline_rays = 20000;
    std::vector<std::string> scenes;
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (a == "--steps" && i + 1 < argc)
        steps = std::stoi(argv[++i]);
      else if (a == "--runs" && i + 1 < argc)
        runs = std::stoi(argv[++i]);
      else if (a == "--frames" && i + 1 < argc)
        frames = std::stoi(argv[++i]);
      else if (a == "--baseline-rays" && i + 1 < argc)
        baseline_rays = std::stoi(argv[++i]);
      else if (a.rfind("--", 0) == 0)
        throw std::invalid_argument("unknown option or missing value: " + a);
      else
        scenes.push_back(a);
    }
    std::printf("Physics steps per second (step 2 ms; median of %d runs of %d steps, one thread).\n\n", runs, steps);
    std::printf("| scene | joints | arms still [steps/s] | x real time | one arm following [steps/s] | x real time |\n");
    std::printf("|---|---:|---:|---:|---:|---:|\n");
    for (const auto& file : scenes)
    {
      const ssg::World world = ssg::World::load(file);
      std::vector<double> still, moving;
      for (int r = 0; r < runs; ++r)
      {
        still.push_back(rate(world, steps, false));
        moving.push_back(rate(world, steps, true));
      }
      const ssg_sim::SimWorld probe(world);
      const double s = median(still), m = median(moving), dt = probe.options().step;
      std::printf("| %s | %zu | %.0f | %.1f | %.0f | %.1f |\n", world.scene().name.c_str(), probe.jointNames().size(), s,
                  s * dt, m, m * dt);
    }
    std::printf("\nDepth camera clouds per second (one thread; median of %d runs of %d frames; the baseline: "
                "btCollisionWorld::rayTest per ray, %d rays, scaled to a frame).\n\n",
                runs, frames, baseline_rays);
    std::printf("| scene | camera | pixels | points seen | ms per cloud | clouds/s | rayTest per ray: ms per cloud | clouds/s |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
    using Clock = std::chrono::steady_clock;
    for (const auto& file : scenes)
    {
      const ssg::World world = ssg::World::load(file);
      for (const auto& spec : world.scene().cameras)
      {
        ssg_sim::SimWorld sim(world);
        sim.step(10);
        ssg_sim::DepthCamera cam(sim, spec, 1);
        std::vector<double> ms;
        int seen = 0;
        for (int r = 0; r < runs; ++r)
        {
          const auto t0 = Clock::now();
          for (int f = 0; f < frames; ++f)
            seen = cam.capture().valid;
          ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / frames);
        }
        // the baseline: the same frame's rays through Bullet's ray test one by one
        const auto& c = cam.capture();
        const Eigen::Isometry3d T = c.optical_in_world;
        const double fpx = cam.focal();
        const int n = std::min(baseline_rays, spec.width * spec.height);
        const auto t0 = Clock::now();
        for (int k = 0; k < n; ++k)
        {
          const int pix = static_cast<int>((static_cast<long>(k) * spec.width * spec.height) / n);
          const int u = pix % spec.width, v = pix / spec.width;
          const Eigen::Vector3d d = T.linear() * Eigen::Vector3d((u - 0.5 * (spec.width - 1)) / fpx,
                                                                  (v - 0.5 * (spec.height - 1)) / fpx, 1.0);
          sim.firstHit(T.translation(), d, spec.range_max * 1.5);
        }
        const double base_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count() *
                               (static_cast<double>(spec.width) * spec.height / n);
        const double m = median(ms);
        std::printf("| %s | %s | %dx%d | %d | %.1f | %.1f | %.1f | %.2f |\n", world.scene().name.c_str(),
                    spec.name.c_str(), spec.width, spec.height, seen, m, 1000.0 / m, base_ms, 1000.0 / base_ms);
      }
    }
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "bench_sim: %s\n", e.what());
    return 1;
  }
}
