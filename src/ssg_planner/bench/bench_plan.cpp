// Benchmark of the handoff planner: for each scene, planning time (median, 95th
// percentile) and success over seeds, end to end (sequence, meet points, every leg's
// motion, simplification and timing). Fixed seeds 1..N.
// The centralised baseline (every motion in the composite joint space of the
// sequence's arms, giver and receiver moving to each handoff together; the same
// certified motion checks as SSG) runs side by side on the same seeds; with --discrete
// also the same baseline with OMPL's discrete motion checks (every 0.005 rad), as it
// is usually set up; with --plain also the baseline as OMPL sets it up by default
// (discrete checks, no straight line tried first, OMPL's range and PathSimplifier:
// PlanOptions::ompl_defaults); with --sampled K also the certified baseline with handoffs it draws
// itself (sampleHandoff, the least travel of K), not the graph's. Rows of arms, object
// at one end, goal at the other: --chains MAX, 2..MAX planar 3-DOF arms (links 0.3 0.3
// 0.15 m, 0.9 m apart, free space);
// --fenced-rows MAX, 2..MAX FANUC LR Mate 200iC on pedestals 1.1 m apart, facing in
// turn, with a fence between neighbours and a 0.5 x 0.5 m window in it to hand through
// (the discrete baseline is left out there, and the plain one but at the time limits
// given with --fenced-plain: they take minutes).
// Usage: bench_plan [--seeds N] [--time-limit T] [--chains MAX] [--fenced-rows MAX]
//                   [--chain-seeds N] [--robots-dir DIR] [--csv OUT.csv] [--legs] [--discrete] [--plain]
//                   [--voxels RES] [--fenced-time-limits T1,T2,...] [--fenced-plain T1,...] [--sampled K]
//                   [--overlap]
//                   SCENE.yaml...
// --fenced-time-limits: the fenced rows again at each of these time limits per motion
// (success when planning time is short, as for replanning), each in its own table.
// --fenced-plain: the plain baseline on the fenced rows too, at these of their time limits
// (a 5 s limit takes it about 15 minutes; 0.1 s about 2).
// --overlap: each scene task and each fenced row (at --time-limit) again with
// ManipulationOptions::overlap (ssg-overlap): legs at the same time where the space-time
// check shows it safe. (The planar arms' legs cannot overlap: the chains are left out.)
// --legs: after each scene task, where the SSG planner's time goes (IK, meet points, each
// leg) and how long the plan takes to run.
// --voxels RES: each scene with obstacles again with them as the voxels of an octree
// (RES m), as perception gives them (SSG and the certified baseline).
// For tuning: --no-baseline (SSG only, rows too), --cap M and --range RAD (PlanOptions::clearance_cap, range),
// --rrtstar (every motion by RRT*, which runs for the whole time limit where it searches).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "row_scenes.h"
#include "voxelize.h"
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

struct Stats
{
  std::vector<double> total, mp, motion, ik, duration, rest;
  /// per leg of the plan, in order ("arm purpose"): planning times of the successful runs
  std::vector<std::pair<std::string, std::vector<double>>> legs;
  int ok = 0, runs = 0;
  std::string first_failure;
};

/// Planner settings to try instead of the defaults (0: the default).
struct Tuning
{
  double clearance_cap = 0.0, range = 0.0;
  bool rrt_star = false;
} tuning;

/// How the motions are checked and searched: as tuned (certified checks), with OMPL's
/// discrete checks, or all as OMPL sets it up by default (PlanOptions::ompl_defaults,
/// discrete checks).
enum Setup
{
  TUNED,
  DISCRETE,
  PLAIN
};

/// With @p voxels > 0, the scene's obstacles as voxels of that size.
Stats run(const ssg::World& world, const ssg::TaskSpec& task, int seeds, double time_limit, bool centralized,
          Setup setup = TUNED, double voxels = 0.0, int sampled = 0, bool overlap = false)
{
  ssg::ManipulationPlanner planner(world);
  if (voxels > 0.0)
    ssg_bench::useVoxels(planner.collisionWorld(), world.graph().obstacles(),
                         ssg_bench::voxelize(world.graph().obstacles(), voxels));
  Stats st;
  for (int s = 1; s <= seeds; ++s)
  {
    ssg::ManipulationOptions o;
    o.motion.seed = static_cast<std::uint64_t>(s);
    o.motion.time_limit = time_limit;
    o.centralized = centralized;
    o.sampled_handoffs = sampled;
    o.overlap = overlap;
    o.motion.swept_checks = setup == TUNED;
    o.motion.ompl_defaults = setup == PLAIN;
    if (tuning.clearance_cap > 0.0)
      o.motion.clearance_cap = tuning.clearance_cap;
    if (tuning.range > 0.0)
      o.motion.range = tuning.range;
    if (tuning.rrt_star)
      o.motion.planner = ssg::PlanOptions::RRT_STAR;
    const auto t0 = std::chrono::steady_clock::now();
    const auto tp = planner.plan(task.object, task.goal, o);
    st.total.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    st.mp.push_back(tp.t_meet_points);
    st.motion.push_back(tp.t_motion);
    st.ik.push_back(tp.t_ik);
    if (tp.ok() && !tp.legs.empty())
      st.duration.push_back(tp.end());
    if (tp.ok())
    {
      double rest = tp.t_total - tp.t_ik - tp.t_meet_points;
      for (const auto& leg : tp.legs)
        rest -= leg.planning_ms;
      st.rest.push_back(rest);
    }
    if (tp.ok())
      for (std::size_t k = 0; k < tp.legs.size(); ++k)
      {
        const std::string name = world.arms()[tp.legs[k].arm].id + " " + tp.legs[k].purpose;
        if (st.legs.size() <= k)
          st.legs.emplace_back(name, std::vector<double>());
        if (st.legs[k].first == name)
          st.legs[k].second.push_back(tp.legs[k].planning_ms);
      }
    st.ok += tp.ok();
    if (!tp.ok() && st.first_failure.empty())
      st.first_failure = "seed " + std::to_string(s) + ": " + tp.message;
    ++st.runs;
  }
  return st;
}

void row(const std::string& scene, const std::string& task, const char* planner, const Stats& st, std::FILE* csv,
         int arms, double time_limit)
{
  std::printf("| %s | %s | %s | %d | %.0f %% | %.2f | %.2f | %.2f | %.2f | %.1f |\n", scene.c_str(), task.c_str(),
              planner, st.runs, 100.0 * st.ok / st.runs, percentile(st.total, 0.5), percentile(st.total, 0.95),
              percentile(st.mp, 0.5), percentile(st.motion, 0.5), percentile(st.duration, 0.5));
  if (!st.first_failure.empty())
    std::fprintf(stderr, "%s %s %s: %d of %d failed, the first %s\n", scene.c_str(), task.c_str(), planner,
                 st.runs - st.ok, st.runs, st.first_failure.c_str());
  std::fflush(stdout);
  if (csv)
    std::fprintf(csv, "%s,%s,%s,%d,%g,%d,%.4f,%.4f,%.4f\n", scene.c_str(), task.c_str(), planner, arms, time_limit,
                 st.runs, static_cast<double>(st.ok) / st.runs, percentile(st.total, 0.5), percentile(st.total, 0.95));
}

/// The heading of a table of rows at @p time_limit per motion.
void header(double time_limit)
{
  std::printf("Time limit %.1f s per motion%s; times are end to end per task (sequence, meet points, every leg).\n\n",
              time_limit, tuning.rrt_star ? ", every motion by RRT*" : "");
  std::printf("| scene | task | planner | seeds | success | median [ms] | p95 [ms] | meet points median [ms] | motion "
              "median [ms] | plan runs, median [s] |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
}

/// Microseconds per state check of the first arm of @p world at random configurations
/// within its limits (fixed seed): the yes/no test and the clearance bound the motion
/// validator uses (capped at @p cap), medians over batches of 1000.
void stateChecks(const ssg::World& world, double cap)
{
  ssg::ManipulationPlanner planner(world);
  ssg::CollisionWorld& cw = planner.collisionWorld();
  const int arm = planner.collisionArm(0);
  std::mt19937_64 rng(1);
  std::vector<std::vector<double>> qs;
  for (int n = 0; n < 1000; ++n)
    qs.push_back(cw.armModel(arm).randomConfiguration(rng));
  auto time = [&](double c) {
    std::vector<double> us;
    int hits = 0;
    for (int batch = 0; batch < 20; ++batch)
    {
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& q : qs)
        hits += cw.clearanceBound(arm, q, c) < 0.0;
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
                   static_cast<double>(qs.size()));
    }
    return std::make_pair(percentile(us, 0.5), hits / 20);
  };
  const auto [check_us, colliding] = time(0.0);
  const double bound_us = time(cap).first;
  std::printf("State checks, %s arm %s, %zu random configurations (%d in collision): yes/no %.2f us, "
              "clearance bound to %.2f m %.2f us (medians of 20 runs).\n\n",
              world.scene().name.c_str(), world.arms()[0].id.c_str(), qs.size(), colliding, check_us, cap, bound_us);
}

/// After a world change (the scene's disturbances applied; without any, its obstacles
/// set again), what bringing a planner up to date costs against building one anew
/// (medians of 21; the first task planned after each, seeds 1-21).
void worldChange(const std::string& file)
{
  ssg::World world = ssg::World::load(file);
  ssg::ManipulationPlanner kept(world);
  if (world.scene().disturbances.empty())
    world.graph().setObstacles(world.graph().obstacles());
  for (const auto& d : world.scene().disturbances)
    world.apply(d);
  const auto& task = world.scene().tasks.at(0);
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::vector<double> build, update, after_build, after_update;
  int same = 0;
  for (int s = 1; s <= 21; ++s)
  {
    ssg::ManipulationOptions o;
    o.motion.seed = static_cast<std::uint64_t>(s);
    const auto t0 = Clock::now();
    ssg::ManipulationPlanner fresh(world);
    const auto t1 = Clock::now();
    const ssg::TaskPlan a = fresh.plan(task.object, task.goal, o);
    const auto t2 = Clock::now();
    kept.update();
    const auto t3 = Clock::now();
    const ssg::TaskPlan b = kept.plan(task.object, task.goal, o);
    const auto t4 = Clock::now();
    build.push_back(ms(t0, t1));
    after_build.push_back(ms(t1, t2));
    update.push_back(ms(t2, t3));
    after_update.push_back(ms(t3, t4));
    same += a.code == b.code && a.legs.size() == b.legs.size();
  }
  std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %d of 21 |\n", world.scene().name.c_str(),
              world.scene().disturbances.size(), percentile(build, 0.5), percentile(after_build, 0.5),
              percentile(update, 0.5), percentile(after_update, 0.5), same);
  std::fflush(stdout);
}

/// Where the time of one task goes: IK, meet points and each leg's motion (medians).
void breakdown(const std::string& scene, const std::string& task, const Stats& st)
{
  std::printf("\n%s %s, ssg, medians over %d seeds: the plan runs %.1f s; IK %.2f ms, meet points %.2f ms, the rest "
              "outside the legs' planners %.2f ms; legs:",
              scene.c_str(), task.c_str(), st.runs, percentile(st.duration, 0.5), percentile(st.ik, 0.5),
              percentile(st.mp, 0.5), percentile(st.rest, 0.5));
  for (const auto& [name, t] : st.legs)
    std::printf(" %s %.2f (p95 %.2f, %zu runs);", name.c_str(), percentile(t, 0.5), percentile(t, 0.95), t.size());
  std::printf("\n\n");
}

/// The baselines' rows of one task: the certified one, the discrete one with
/// @p discrete, the plain one with @p plain, the sampled one with @p sampled > 0.
void baselineRows(const ssg::World& world, const ssg::TaskSpec& task, int seeds, double time_limit, bool discrete,
                  bool plain, int sampled, std::FILE* csv, int arms)
{
  const std::string& scene = world.scene().name;
  row(scene, task.name, "centralized", run(world, task, seeds, time_limit, true), csv, arms, time_limit);
  if (discrete)
    row(scene, task.name, "centralized-discrete", run(world, task, seeds, time_limit, true, DISCRETE), csv, arms,
        time_limit);
  if (plain)
    row(scene, task.name, "centralized-plain", run(world, task, seeds, time_limit, true, PLAIN), csv, arms,
        time_limit);
  if (sampled > 0)
    row(scene, task.name, "centralized-sampled", run(world, task, seeds, time_limit, true, TUNED, 0.0, sampled), csv,
        arms, time_limit);
}

/// Rows of 2..@p max arms made by @p scene (n -> scene text), written to a temporary
/// directory: SSG and the baseline on each (the discrete and plain baselines with
/// @p discrete and @p plain, the sampled one with @p sampled > 0, SSG with overlapped
/// legs with @p overlap).
void rows(const std::string& family, const std::function<std::string(int)>& scene, int max, int seeds,
          double time_limit, bool baseline, bool discrete, bool plain, int sampled, bool overlap,
          const std::string& robots_dir, std::FILE* csv)
{
  const auto dir = std::filesystem::temp_directory_path() / "ssg_bench_rows";
  std::filesystem::create_directories(dir);
  for (int n = 2; n <= max; ++n)
  {
    const auto file = dir / (family + "_" + std::to_string(n) + ".yaml");
    std::ofstream(file) << scene(n);
    ssg::WorldOptions wo;
    wo.robots_dir = robots_dir;
    const ssg::World world = ssg::World::load(file.string(), wo);
    const auto& task = world.scene().tasks.at(0);
    row(world.scene().name, task.name, "ssg", run(world, task, seeds, time_limit, false), csv, n, time_limit);
    if (overlap)
      row(world.scene().name, task.name, "ssg-overlap", run(world, task, seeds, time_limit, false, TUNED, 0.0, 0, true),
          csv, n, time_limit);
    if (baseline)
      baselineRows(world, task, seeds, time_limit, discrete, plain, sampled, csv, n);
  }
}
}  // namespace

int benchMain(int argc, char** argv);

int main(int argc, char** argv)
{
  try
  {
    return benchMain(argc, argv);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "bench_plan: %s\n", e.what());
    return 1;
  }
}

int benchMain(int argc, char** argv)
{
  int seeds = 50, chains = 0, fenced_rows = 0, chain_seeds = 10, sampled = 0;
  bool legs = false, baseline = true, discrete = false, plain = false, overlap = false;
  double time_limit = 5.0, voxels = 0.0;
  std::vector<double> fenced_time_limits, fenced_plain;
  std::string robots_dir, csv_path;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc)
      seeds = std::stoi(argv[++i]);
    else if (a == "--time-limit" && i + 1 < argc)
      time_limit = std::stod(argv[++i]);
    else if (a == "--chains" && i + 1 < argc)
      chains = std::stoi(argv[++i]);
    else if (a == "--fenced-rows" && i + 1 < argc)
      fenced_rows = std::stoi(argv[++i]);
    else if (a == "--chain-seeds" && i + 1 < argc)
      chain_seeds = std::stoi(argv[++i]);
    else if (a == "--robots-dir" && i + 1 < argc)
      robots_dir = argv[++i];
    else if (a == "--legs")
      legs = true;
    else if (a == "--overlap")
      overlap = true;
    else if (a == "--no-baseline")
      baseline = false;
    else if (a == "--discrete")
      discrete = true;
    else if (a == "--plain")
      plain = true;
    else if (a == "--fenced-plain" && i + 1 < argc)
    {
      std::stringstream list(argv[++i]);
      for (std::string t; std::getline(list, t, ',');)
        fenced_plain.push_back(std::stod(t));
    }
    else if (a == "--sampled" && i + 1 < argc)
      sampled = std::stoi(argv[++i]);
    else if (a == "--cap" && i + 1 < argc)
      tuning.clearance_cap = std::stod(argv[++i]);
    else if (a == "--range" && i + 1 < argc)
      tuning.range = std::stod(argv[++i]);
    else if (a == "--rrtstar")
      tuning.rrt_star = true;
    else if (a == "--voxels" && i + 1 < argc)
      voxels = std::stod(argv[++i]);
    else if (a == "--fenced-time-limits" && i + 1 < argc)
    {
      std::stringstream list(argv[++i]);
      for (std::string t; std::getline(list, t, ',');)
        fenced_time_limits.push_back(std::stod(t));
    }
    else if (a == "--csv" && i + 1 < argc)
      csv_path = argv[++i];
    else if (a.rfind("--", 0) == 0)
      throw std::invalid_argument("unknown option or missing value: " + a +
                                  " (the options are at the top of src/ssg_planner/bench/bench_plan.cpp)");
    else
      scenes.push_back(a);
  }
  if (!scenes.empty())
    stateChecks(ssg::World::load(scenes.front()), ssg::PlanOptions().clearance_cap);
  std::FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (csv)
    std::fprintf(csv, "scene,task,planner,arms,time_limit_s,runs,success,median_ms,p95_ms\n");
  header(time_limit);
  for (const auto& file : scenes)
  {
    const ssg::World world = ssg::World::load(file);
    for (const auto& task : world.scene().tasks)
    {
      const int arms = static_cast<int>(world.arms().size());
      const Stats st = run(world, task, seeds, time_limit, false);
      row(world.scene().name, task.name, "ssg", st, csv, arms, time_limit);
      if (overlap)
        row(world.scene().name, task.name, "ssg-overlap",
            run(world, task, seeds, time_limit, false, TUNED, 0.0, 0, true), csv, arms, time_limit);
      if (baseline)
        baselineRows(world, task, seeds, time_limit, discrete, plain, sampled, csv, arms);
      if (legs)
        breakdown(world.scene().name, task.name, st);
      if (voxels > 0.0 && !world.graph().obstacles().empty())
      {
        char name[128];
        std::snprintf(name, sizeof name, "%s (voxels %.0f mm)", world.scene().name.c_str(), 1e3 * voxels);
        const Stats vs = run(world, task, seeds, time_limit, false, TUNED, voxels);
        row(name, task.name, "ssg", vs, csv, arms, time_limit);
        if (baseline)
          row(name, task.name, "centralized", run(world, task, seeds, time_limit, true, TUNED, voxels), csv, arms,
              time_limit);
        if (legs)
          breakdown(name, task.name, vs);
      }
    }
  }
  rows("chain", ssg_bench::chainScene, chains, chain_seeds, time_limit, baseline, discrete, plain, sampled, false,
       robots_dir, csv);
  auto plainAt = [&](double t) {
    return std::find(fenced_plain.begin(), fenced_plain.end(), t) != fenced_plain.end();
  };
  rows("fenced_row", ssg_bench::fencedRowScene, fenced_rows, chain_seeds, time_limit, baseline, false,
       plainAt(time_limit), sampled, overlap, robots_dir, csv);
  for (double t : fenced_time_limits)
  {
    std::printf("\n");
    header(t);
    rows("fenced_row", ssg_bench::fencedRowScene, fenced_rows, chain_seeds, t, baseline, false, plainAt(t), sampled,
         false, robots_dir, csv);
  }
  if (!scenes.empty())
  {
    std::printf("\nReplanning after a world change (the scene's disturbances, or its obstacles set again): a planner "
                "built anew against one brought up to date (ManipulationPlanner::update), each followed by the first "
                "task's plan; medians of 21 (seeds 1-21).\n\n");
    std::printf("| scene | disturbances | new planner [ms] | then plan [ms] | update [ms] | then plan [ms] | same "
                "result |\n|---|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& file : scenes)
      worldChange(file);
  }
  if (csv)
    std::fclose(csv);
  return 0;
}
