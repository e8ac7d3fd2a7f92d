// The D-SSG: Def. 4.2.1 edges, Def. 4.2.5 weights, and incremental updates that equal
// a full rebuild, on hand-made and on random seeded scenes.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "ssg_core/graph.h"
#include "test_helpers.h"

namespace
{
using ssg_test::arm;

ssg::Obstacle box(const std::string& id, const Eigen::Vector3d& p, double s = 0.1)
{
  ssg::Obstacle o;
  o.id = id;
  o.shape.type = ssg::Shape::BOX;
  o.shape.dimensions = {s, s, s};
  o.pose.translation() = p;
  return o;
}

std::map<std::pair<int, int>, double> edgeMap(const ssg::SharedSpaceGraph& g)
{
  std::map<std::pair<int, int>, double> m;
  for (const auto& e : g.edges())
    m[{e.a, e.b}] = e.weight;
  return m;
}

/// Random arms: reach 0.2..0.8 in a 4 m cube, random yaw, offset sphere centres.
std::vector<ssg::ArmDescription> randomArms(int n, std::mt19937_64& rng)
{
  std::uniform_real_distribution<double> pos(0.0, 4.0), r(0.2, 0.8), yaw(-M_PI, M_PI);
  std::vector<ssg::ArmDescription> arms;
  for (int i = 0; i < n; ++i)
  {
    auto a = arm("a" + std::to_string(i), {pos(rng), pos(rng), pos(rng)}, r(rng));
    a.base_pose.linear() = Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    a.sphere.center = Eigen::Vector3d(0.1, 0.0, 0.2);
    arms.push_back(a);
  }
  return arms;
}
}  // namespace

TEST(Graph, EdgeWhenDistanceBelowSumOfReaches)
{
  ssg::SharedSpaceGraph g;
  g.addArm(arm("a", {0, 0, 0}, 0.3));
  g.addArm(arm("b", {0.59, 0, 0}, 0.3));
  g.addArm(arm("c", {1.19, 0, 0}, 0.3));  // d(b, c) = 0.6 = l_b + l_c exactly: no edge (strict)
  const auto ch = g.build();
  EXPECT_EQ(g.version(), 1u);
  ASSERT_EQ(g.edgeCount(), 1u);
  ASSERT_NE(g.edge(0, 1), nullptr);
  EXPECT_EQ(g.edge(0, 1), g.edge(1, 0));
  EXPECT_EQ(g.edge(1, 2), nullptr);
  EXPECT_EQ(ch.added.size(), 1u);
  const auto* e = g.edge(0, 1);
  EXPECT_NEAR(e->distance, 0.59, 1e-12);
  EXPECT_TRUE(e->shared_center.isApprox(Eigen::Vector3d(0.295, 0, 0), 1e-12));  // equal radii: midpoint
  EXPECT_NEAR(e->shared_radius, std::sqrt(0.09 - 0.295 * 0.295), 1e-12);
  EXPECT_DOUBLE_EQ(e->weight, 1.0);
}

TEST(Graph, SharedRegionOfUnequalAndNestedSpheres)
{
  ssg::SharedSpaceGraph g;
  g.addArm(arm("big", {0, 0, 0}, 1.0));
  g.addArm(arm("small", {0.9, 0, 0}, 0.3));
  g.addArm(arm("inner", {0.2, 0, 0}, 0.2));
  g.build();
  // Radical plane at a = (d^2 + r1^2 - r2^2) / 2d from the big sphere's centre.
  const double a = (0.81 + 1.0 - 0.09) / 1.8;
  EXPECT_NEAR(g.edge(0, 1)->shared_center.x(), a, 1e-12);
  // A sphere inside another shares all of itself.
  EXPECT_TRUE(g.edge(0, 2)->shared_center.isApprox(Eigen::Vector3d(0.2, 0, 0), 1e-12));
  EXPECT_NEAR(g.edge(0, 2)->shared_volume, 4.0 / 3.0 * M_PI * 0.008, 1e-12);
}

TEST(Graph, ObstacleCountAndVolumeWeights)
{
  ssg::GraphOptions o;
  o.weight = ssg::WeightMode::OBSTACLE_COUNT;
  ssg::SharedSpaceGraph g(o);
  g.addArm(arm("a", {0, 0, 0}, 0.3));
  g.addArm(arm("b", {0.5, 0, 0}, 0.3));
  g.setObstacles({box("o1", {0.05, 0.1, 0}), box("o2", {-0.1, 0, 0}), box("far", {3, 3, 3})});
  g.build();
  EXPECT_EQ(g.nodes()[0].obstacle_count, 2);
  EXPECT_EQ(g.nodes()[1].obstacle_count, 0);
  EXPECT_DOUBLE_EQ(g.edge(0, 1)->weight, 1.0 + 0.5 * 2);
  EXPECT_NEAR(g.nodes()[0].obstacle_volume, 2e-3, 1e-12);

  // An obstacle moving from a's workspace to b's reweights, and makes a new version.
  const auto v = g.version();
  const auto ch = g.setObstacles({box("o1", {0.55, 0, 0})});
  EXPECT_EQ(g.version(), v + 1);
  // 1 + (2 + 0) / 2 = 2.0 before, 1 + (0 + 1) / 2 = 1.5 after.
  EXPECT_EQ(ch.reweighted, (std::vector<std::pair<int, int>>{{0, 1}}));
  EXPECT_DOUBLE_EQ(g.edge(0, 1)->weight, 1.5);
  EXPECT_EQ(ch.restated.size(), 2u);
  // The same obstacles again change nothing.
  EXPECT_TRUE(g.setObstacles({box("o1", {0.55, 0, 0})}).empty());
  EXPECT_EQ(g.version(), v + 1);

  ssg::GraphOptions ov;
  ov.weight = ssg::WeightMode::OBSTACLE_VOLUME;
  ov.volume_gain = 10.0;
  ssg::SharedSpaceGraph gv(ov);
  gv.addArm(arm("a", {0, 0, 0}, 0.3));
  gv.addArm(arm("b", {0.5, 0, 0}, 0.3));
  gv.setObstacles({box("o1", {0.0, 0.1, 0}, 0.2)});
  gv.build();
  const double f = 0.008 / (4.0 / 3.0 * M_PI * 0.027);
  EXPECT_NEAR(gv.edge(0, 1)->weight, 1.0 + 10.0 * 0.5 * f, 1e-12);
}

TEST(Graph, NoChangeMakesNoVersion)
{
  ssg::SharedSpaceGraph g;
  g.addArm(arm("a", {0, 0, 0}, 0.3));
  g.addArm(arm("b", {0.5, 0, 0}, 0.3));
  g.build();
  const auto v = g.version();
  EXPECT_TRUE(g.setBasePose(1, g.nodes()[1].arm.base_pose).empty());
  Eigen::Isometry3d tiny = g.nodes()[1].arm.base_pose;
  tiny.translation().x() += 1e-6;  // below the tolerance
  EXPECT_TRUE(g.setBasePose(1, tiny).empty());
  EXPECT_TRUE(g.build().empty());
  EXPECT_EQ(g.version(), v);
}

TEST(Graph, MovingABaseAddsAndRemovesEdges)
{
  ssg::SharedSpaceGraph g;
  g.addArm(arm("a", {0, 0, 0}, 0.3));
  g.addArm(arm("b", {0.5, 0, 0}, 0.3));
  g.addArm(arm("c", {2.0, 0, 0}, 0.3));
  g.build();
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(1.6, 0, 0);
  auto ch = g.setBasePose(1, p);
  EXPECT_EQ(ch.removed, (std::vector<std::pair<int, int>>{{0, 1}}));
  EXPECT_EQ(ch.added, (std::vector<std::pair<int, int>>{{1, 2}}));
  EXPECT_EQ(ch.moved, std::vector<int>{1});
  EXPECT_EQ(g.version(), 2u);
  EXPECT_EQ(g.neighbors(1), std::vector<int>{2});
  EXPECT_TRUE(g.neighbors(0).empty());
}

TEST(Graph, RandomScenesEdgesAreSymmetricAndMatchAllPairs)
{
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
  {
    std::mt19937_64 rng(seed);
    const auto arms = randomArms(60, rng);
    ssg::SharedSpaceGraph g;
    for (const auto& a : arms)
      g.addArm(a);
    g.build();
    std::size_t expected = 0;
    for (int i = 0; i < 60; ++i)
      for (int j = 0; j < 60; ++j)
      {
        if (i == j)
          continue;
        const Eigen::Vector3d ci = arms[i].base_pose * arms[i].sphere.center;
        const Eigen::Vector3d cj = arms[j].base_pose * arms[j].sphere.center;
        const bool want = (ci - cj).norm() < arms[i].sphere.radius + arms[j].sphere.radius;
        EXPECT_EQ(g.edge(i, j) != nullptr, want) << "seed " << seed << " pair " << i << "," << j;
        EXPECT_EQ(g.edge(i, j), g.edge(j, i));
        if (want && i < j)
          ++expected;
        const auto n = g.neighbors(i);
        EXPECT_EQ(std::find(n.begin(), n.end(), j) != n.end(), want);
      }
    EXPECT_EQ(g.edgeCount(), expected);
  }
}

TEST(Graph, IncrementalUpdatesEqualAFullRebuild)
{
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
  {
    std::mt19937_64 rng(100 + seed);
    auto arms = randomArms(50, rng);
    ssg::GraphOptions o;
    o.weight = ssg::WeightMode::OBSTACLE_COUNT;
    std::vector<ssg::Obstacle> obstacles;
    std::uniform_real_distribution<double> pos(0.0, 4.0);
    for (int k = 0; k < 15; ++k)
      obstacles.push_back(box("o" + std::to_string(k), {pos(rng), pos(rng), pos(rng)}));

    ssg::SharedSpaceGraph inc(o);
    for (const auto& a : arms)
      inc.addArm(a);
    inc.setObstacles(obstacles);
    inc.build();
    std::uniform_int_distribution<int> pick(0, 49);
    std::uniform_real_distribution<double> step(-0.6, 0.6), turn(-1.0, 1.0);
    for (int m = 0; m < 100; ++m)
    {
      const int i = pick(rng);
      Eigen::Isometry3d p = arms[i].base_pose;
      p.translation() += Eigen::Vector3d(step(rng), step(rng), step(rng));
      p.linear() = p.linear() * Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      arms[i].base_pose = p;
      const auto before = edgeMap(inc);
      const auto ch = inc.setBasePose(i, p);
      // The reported changes are exactly the difference.
      auto after = edgeMap(inc);
      for (const auto& pr : ch.added)
        EXPECT_TRUE(!before.count(pr) && after.count(pr));
      for (const auto& pr : ch.removed)
        EXPECT_TRUE(before.count(pr) && !after.count(pr));
      std::size_t diff = 0;
      for (const auto& [k, w] : after)
        diff += !before.count(k);
      for (const auto& [k, w] : before)
        diff += !after.count(k);
      EXPECT_EQ(diff, ch.added.size() + ch.removed.size());
    }
    ssg::SharedSpaceGraph full(o);
    for (const auto& a : arms)
      full.addArm(a);
    full.setObstacles(obstacles);
    full.build();
    EXPECT_EQ(edgeMap(inc), edgeMap(full)) << "seed " << seed;
    for (int i = 0; i < 50; ++i)
    {
      EXPECT_EQ(inc.nodes()[i].obstacle_count, full.nodes()[i].obstacle_count);
      EXPECT_TRUE(inc.nodes()[i].center.isApprox(full.nodes()[i].center, 1e-12));
    }
  }
}

TEST(Graph, VolumeModelNeedsSharedVoxels)
{
  // Two "arms" whose reach volumes are thin shells: the spheres overlap but no voxel is shared.
  auto shell = [](double r) {
    auto v = std::make_shared<ssg::ReachVolume>();
    v->voxel_size = 0.05;
    for (int k = 0; k < 360; ++k)
    {
      const double t = k * M_PI / 180.0;
      v->voxels.push_back(ssg::voxelKey(Eigen::Vector3d(r * std::cos(t), r * std::sin(t), 0.0), 0.05));
    }
    std::sort(v->voxels.begin(), v->voxels.end());
    v->voxels.erase(std::unique(v->voxels.begin(), v->voxels.end()), v->voxels.end());
    return v;
  };
  ssg::GraphOptions o;
  o.reach_model = ssg::ReachModel::VOLUME;
  ssg::SharedSpaceGraph g(o);
  auto a = arm("a", {0, 0, 0}, 1.0);
  a.volume = shell(1.0);
  auto b = arm("b", {0.1, 0, 0}, 0.3);  // inside a's sphere, far from its shell
  b.volume = shell(0.3);
  auto c = arm("c", {1.2, 0, 0}, 0.3);  // crosses a's shell
  c.volume = shell(0.3);
  g.addArm(a);
  g.addArm(b);
  g.addArm(c);
  g.build();
  EXPECT_EQ(g.edge(0, 1), nullptr);
  ASSERT_NE(g.edge(0, 2), nullptr);
  EXPECT_GT(g.edge(0, 2)->shared_volume, 0.0);
  EXPECT_FALSE(g.nodes()[0].contains(Eigen::Vector3d(0.1, 0, 0), ssg::ReachModel::VOLUME));
  EXPECT_TRUE(g.nodes()[0].contains(Eigen::Vector3d(0.99, 0.0, 0.0), ssg::ReachModel::VOLUME));
}

TEST(Graph, BadInput)
{
  ssg::SharedSpaceGraph g;
  g.addArm(arm("a", {0, 0, 0}, 0.3));
  EXPECT_THROW(g.addArm(arm("a", {1, 0, 0}, 0.3)), std::invalid_argument);
  EXPECT_THROW(g.addArm(arm("z", {1, 0, 0}, 0.0)), std::invalid_argument);
  EXPECT_THROW(g.setBasePose(0, Eigen::Isometry3d::Identity()), std::logic_error);
  g.build();
  EXPECT_THROW(g.setBasePose(5, Eigen::Isometry3d::Identity()), std::out_of_range);
  ssg::GraphOptions o;
  o.reach_model = ssg::ReachModel::VOLUME;
  ssg::SharedSpaceGraph gv(o);
  EXPECT_THROW(gv.addArm(arm("a", {0, 0, 0}, 0.3)), std::invalid_argument);
}

TEST(Graph, MovingSeveralBasesMakesOneVersion)
{
  ssg::SharedSpaceGraph g;
  g.addArm(arm("left", {0, 0.13, 1}, 0.3));   // two arms of one robot, 0.26 m apart
  g.addArm(arm("right", {0, -0.13, 1}, 0.3));
  g.addArm(arm("far", {2.0, 0, 1}, 0.3));
  g.build();
  const auto v = g.version();
  // The robot drives to the far arm: both arms move; their shared edge stays.
  Eigen::Isometry3d l = Eigen::Isometry3d::Identity(), r = Eigen::Isometry3d::Identity();
  l.translation() = Eigen::Vector3d(1.6, 0.13, 1);
  r.translation() = Eigen::Vector3d(1.6, -0.13, 1);
  const auto ch = g.setBasePoses({{0, l}, {1, r}});
  EXPECT_EQ(g.version(), v + 1);
  EXPECT_EQ(ch.added, (std::vector<std::pair<int, int>>{{0, 2}, {1, 2}}));
  EXPECT_TRUE(ch.removed.empty());  // (0, 1) went and came back within the batch: no change
  EXPECT_TRUE(ch.reweighted.empty());
  EXPECT_EQ(ch.moved, (std::vector<int>{0, 1}));
  ASSERT_NE(g.edge(0, 1), nullptr);
  EXPECT_TRUE(g.edge(0, 1)->shared_center.isApprox(Eigen::Vector3d(1.6, 0, 1), 1e-12));
  EXPECT_TRUE(g.setBasePoses({{0, l}, {1, r}}).empty());
  EXPECT_EQ(g.version(), v + 1);
}
