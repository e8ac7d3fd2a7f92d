// Benchmark of the D-SSG core: full build and single-base update for N random arms.
// Fixed seeds; medians over repeated runs; the full rebuild is the baseline that the
// incremental update replaces. Usage: bench_graph [--sizes 10,100,1000,10000] [--updates K]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ssg_core/graph.h"

namespace
{
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double p)
{
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

// Arms with reach 0.3 to 1.0 m in a cube whose volume grows with N, so that the mean
// degree stays about the same (about 8) at every N.
std::vector<ssg::ArmDescription> randomArms(int n, std::mt19937_64& rng, double& side)
{
  side = std::cbrt(static_cast<double>(n) * 1.4);
  std::uniform_real_distribution<double> pos(0.0, side), reach(0.3, 1.0), yaw(-M_PI, M_PI);
  std::vector<ssg::ArmDescription> arms;
  for (int i = 0; i < n; ++i)
  {
    ssg::ArmDescription a;
    a.id = "arm" + std::to_string(i);
    a.robot = a.id;
    a.arm = "arm";
    a.mobile = true;
    a.base_pose = Eigen::Isometry3d::Identity();
    a.base_pose.translation() = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
    a.base_pose.linear() = Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    a.sphere.center = Eigen::Vector3d(0.0, 0.0, 0.2);
    a.sphere.radius = reach(rng);
    arms.push_back(a);
  }
  return arms;
}

std::vector<ssg::Obstacle> randomObstacles(int n, double side, std::mt19937_64& rng)
{
  std::uniform_real_distribution<double> pos(0.0, side), size(0.05, 0.3);
  std::vector<ssg::Obstacle> out;
  for (int i = 0; i < n; ++i)
  {
    ssg::Obstacle o;
    o.id = "obstacle" + std::to_string(i);
    o.shape.type = ssg::Shape::BOX;
    o.shape.dimensions = {size(rng), size(rng), size(rng)};
    o.pose.translation() = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
    out.push_back(o);
  }
  return out;
}

double ms(Clock::duration d)
{
  return std::chrono::duration<double, std::milli>(d).count();
}
}  // namespace

int main(int argc, char** argv)
{
  std::vector<int> sizes = {10, 100, 1000, 10000};
  int updates = 2000;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--sizes" && i + 1 < argc)
    {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      std::string tok;
      while (std::getline(ss, tok, ','))
        sizes.push_back(std::stoi(tok));
    }
    else if (a == "--updates" && i + 1 < argc)
      updates = std::stoi(argv[++i]);
    else
    {
      std::fprintf(stderr, "usage: bench_graph [--sizes 10,100,1000,10000] [--updates K]\n");
      return 2;
    }
  }

  std::printf("D-SSG core benchmark (sphere reach model, obstacle-count weights, one thread)\n");
  std::printf("full build: median of repeated builds from scratch; update: one base moved by up to\n");
  std::printf("0.3 m and turned, median over %d updates; the rebuild is the baseline.\n\n", updates);
  std::printf("| N arms | edges | mean degree | full build median [ms] | update median [ms] | update p95 [ms] "
              "| update / rebuild |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int n : sizes)
  {
    std::mt19937_64 rng(42 + static_cast<unsigned>(n));
    double side = 0.0;
    const auto arms = randomArms(n, rng, side);
    const auto obstacles = randomObstacles(std::max(5, n / 20), side, rng);
    ssg::GraphOptions opts;
    opts.weight = ssg::WeightMode::OBSTACLE_COUNT;

    // Full build, repeated on fresh graphs.
    const int builds = n >= 10000 ? 7 : n >= 1000 ? 21 : 51;
    std::vector<double> build_ms;
    std::size_t edges = 0;
    for (int r = 0; r < builds; ++r)
    {
      ssg::SharedSpaceGraph g(opts);
      for (const auto& a : arms)
        g.addArm(a);
      g.setObstacles(obstacles);
      const auto t0 = Clock::now();
      g.build();
      build_ms.push_back(ms(Clock::now() - t0));
      edges = g.edgeCount();
    }

    // Single-base updates on one graph.
    ssg::SharedSpaceGraph g(opts);
    for (const auto& a : arms)
      g.addArm(a);
    g.setObstacles(obstacles);
    g.build();
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::uniform_real_distribution<double> step(-0.3, 0.3), turn(-0.5, 0.5);
    std::vector<double> update_ms;
    for (int u = 0; u < updates; ++u)
    {
      const int i = pick(rng);
      Eigen::Isometry3d p = g.nodes()[i].arm.base_pose;
      p.translation() += Eigen::Vector3d(step(rng), step(rng), step(rng));
      p.linear() = p.linear() * Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const auto t0 = Clock::now();
      g.setBasePose(i, p);
      update_ms.push_back(ms(Clock::now() - t0));
    }
    const double b = median(build_ms), u = median(update_ms);
    std::printf("| %d | %zu | %.2f | %.4f | %.5f | %.5f | %.2e |\n", n, edges, 2.0 * edges / n, b, u,
                percentile(update_ms, 0.95), u / b);
  }
  std::printf("\nGoals: at N = 1000, update median < 0.1 ms and full build median < 5 ms.\n");
  return 0;
}
