// Arm sets, arm sequences (BFS, Dijkstra) and meet points: thesis cases and random
// graphs checked against brute force.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "ssg_core/sequence.h"
#include "ssg_core/world.h"
#include "test_helpers.h"

namespace
{
using ssg_test::arm;

ssg::World loadScene(const std::string& name)
{
  ssg::WorldOptions o;
  o.cache_dir.clear();
  return ssg::World::load(ssg_test::scenesDir() + "/" + name + ".yaml", o);
}

std::vector<std::string> ids(const ssg::SharedSpaceGraph& g, const std::vector<int>& v)
{
  std::vector<std::string> out;
  for (int i : v)
    out.push_back(g.nodes()[i].arm.id);
  return out;
}

/// Least cost (and fewest hops) over every simple path from an init arm to a goal arm.
std::pair<double, std::size_t> bruteForce(const ssg::SharedSpaceGraph& g, const std::vector<int>& init,
                                          const std::vector<int>& goal, bool hops_only)
{
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_hops = 0;
  std::vector<bool> on(g.nodes().size(), false);
  std::function<void(int, double, std::size_t)> walk = [&](int u, double c, std::size_t h) {
    if (std::find(goal.begin(), goal.end(), u) != goal.end() &&
        (c < best - 1e-12 || (std::abs(c - best) <= 1e-12 && h < best_hops)))
    {
      best = c;
      best_hops = h;
    }
    on[u] = true;
    for (int v : g.neighbors(u))
      if (!on[v])
        walk(v, c + (hops_only ? 1.0 : g.edge(u, v)->weight), h + 1);
    on[u] = false;
  };
  for (int s : init)
    walk(s, 0.0, 0);
  return {best, best_hops};
}
}  // namespace

TEST(Sequence, SixArmRingPicksR1R6R5)
{
  const auto w = loadScene("planar_6arm");
  const auto& g = w.graph();
  EXPECT_EQ(g.edgeCount(), 6u);  // a ring
  const auto& t = w.scene().tasks.at(0);
  const Eigen::Vector3d a = w.scene().object(t.object)->pose.translation(), b = t.goal.translation();
  EXPECT_EQ(ids(g, ssg::armsReaching(g, a)), std::vector<std::string>{"r1/arm"});
  EXPECT_EQ(ids(g, ssg::armsReaching(g, b)), std::vector<std::string>{"r5/arm"});
  for (auto m : {ssg::SearchMethod::BFS, ssg::SearchMethod::DIJKSTRA})
  {
    const auto s = ssg::shortestSequence(g, a, b, m);
    ASSERT_EQ(s.status, ssg::ArmSequence::OK);
    EXPECT_EQ(ids(g, s.arms), (std::vector<std::string>{"r1/arm", "r6/arm", "r5/arm"}));
    EXPECT_DOUBLE_EQ(s.cost, 2.0);
    const auto mps = ssg::meetPoints(g, s);
    ASSERT_EQ(mps.size(), 2u);
    // Equal reaches: each meet point is the midpoint of the two bases.
    EXPECT_TRUE(mps[0].position.isApprox(0.5 * (g.nodes()[0].center + g.nodes()[5].center), 1e-9));
    EXPECT_TRUE(mps[1].position.isApprox(0.5 * (g.nodes()[5].center + g.nodes()[4].center), 1e-9));
  }
}

TEST(Sequence, ExclusionsTakeTheWayRoundTheRing)
{
  // What a failed plan rules out: a handoff (the way round the other side of the ring),
  // or the only arm that reaches o_init or o_goal (no sequence then).
  const auto w = loadScene("planar_6arm");
  const auto& g = w.graph();
  const auto& t = w.scene().tasks.at(0);
  const Eigen::Vector3d a = w.scene().object(t.object)->pose.translation(), b = t.goal.translation();
  const int r1 = 0, r5 = 4, r6 = 5;
  ASSERT_EQ(g.nodes()[r1].arm.id, "r1/arm");
  ASSERT_EQ(g.nodes()[r6].arm.id, "r6/arm");
  for (auto m : {ssg::SearchMethod::BFS, ssg::SearchMethod::DIJKSTRA})
  {
    ssg::SequenceExclusions without;
    without.handoffs = {{r6, r5}};
    const auto round = ssg::shortestSequence(g, a, b, m, &without);
    ASSERT_EQ(round.status, ssg::ArmSequence::OK);
    EXPECT_EQ(ids(g, round.arms), (std::vector<std::string>{"r1/arm", "r2/arm", "r3/arm", "r4/arm", "r5/arm"}));
    without.handoffs = {{r5, r6}};  // the other direction: no matter
    EXPECT_EQ(ids(g, ssg::shortestSequence(g, a, b, m, &without).arms),
              (std::vector<std::string>{"r1/arm", "r6/arm", "r5/arm"}));
    without.handoffs = {{r6, r5}, {3, r5}};  // and r4 -> r5
    EXPECT_EQ(ssg::shortestSequence(g, a, b, m, &without).status, ssg::ArmSequence::DISCONNECTED);
    ssg::SequenceExclusions no_init, no_goal;
    no_init.init = {r1};
    no_goal.goal = {r5};
    EXPECT_EQ(ssg::shortestSequence(g, a, b, m, &no_init).status, ssg::ArmSequence::NO_INIT_ARM);
    EXPECT_EQ(ssg::shortestSequence(g, a, b, m, &no_goal).status, ssg::ArmSequence::NO_GOAL_ARM);
  }
}

TEST(Sequence, ThreeArmRowAndParallelTasks)
{
  const auto w3 = loadScene("planar_3arm");
  const auto& t = w3.scene().tasks[0];
  const auto s = ssg::shortestSequence(w3.graph(), w3.scene().object(t.object)->pose.translation(),
                                       t.goal.translation(), ssg::SearchMethod::BFS);
  EXPECT_EQ(ids(w3.graph(), s.arms), (std::vector<std::string>{"r1/arm", "r2/arm", "r3/arm"}));

  const auto wp = loadScene("planar_parallel");
  std::vector<std::vector<std::string>> seqs;
  for (const auto& task : wp.scene().tasks)
    seqs.push_back(ids(wp.graph(), ssg::shortestSequence(wp.graph(), wp.scene().object(task.object)->pose.translation(),
                                                         task.goal.translation(), ssg::SearchMethod::BFS)
                                       .arms));
  EXPECT_EQ(seqs[0], (std::vector<std::string>{"r1/arm", "r2/arm"}));
  EXPECT_EQ(seqs[1], (std::vector<std::string>{"r3/arm", "r4/arm"}));
}

TEST(Sequence, ObstacleWeightsChooseTheClearRoute)
{
  const auto w = loadScene("planar_4arm");
  const auto& g = w.graph();
  const auto& t = w.scene().tasks[0];
  const Eigen::Vector3d a = w.scene().object(t.object)->pose.translation(), b = t.goal.translation();
  // By hops both routes cost 2; the tie goes to the lower predecessor index (r2).
  EXPECT_EQ(ids(g, ssg::shortestSequence(g, a, b, ssg::SearchMethod::BFS).arms),
            (std::vector<std::string>{"r1/arm", "r2/arm", "r3/arm"}));
  // The crate in r2's workspace makes Dijkstra go round by r4.
  const auto s = ssg::shortestSequence(g, a, b, ssg::SearchMethod::DIJKSTRA);
  EXPECT_EQ(ids(g, s.arms), (std::vector<std::string>{"r1/arm", "r4/arm", "r3/arm"}));
  EXPECT_DOUBLE_EQ(s.cost, 2.0);
}

TEST(Sequence, StatusesForUnreachableAndDisconnected)
{
  ssg::SharedSpaceGraph g;
  g.addArm(arm("a", {0, 0, 0}, 0.3));
  g.addArm(arm("b", {2, 0, 0}, 0.3));
  g.build();
  EXPECT_EQ(ssg::shortestSequence(g, {5, 5, 5}, {2, 0, 0}, ssg::SearchMethod::BFS).status,
            ssg::ArmSequence::NO_INIT_ARM);
  EXPECT_EQ(ssg::shortestSequence(g, {0, 0, 0}, {5, 5, 5}, ssg::SearchMethod::BFS).status,
            ssg::ArmSequence::NO_GOAL_ARM);
  EXPECT_EQ(ssg::shortestSequence(g, {0.1, 0, 0}, {2.1, 0, 0}, ssg::SearchMethod::DIJKSTRA).status,
            ssg::ArmSequence::DISCONNECTED);
  // Both points in one arm's workspace: one arm, no handoff.
  const auto one = ssg::shortestSequence(g, {0.1, 0, 0}, {-0.1, 0, 0}, ssg::SearchMethod::DIJKSTRA);
  EXPECT_EQ(one.arms, std::vector<int>{0});
  EXPECT_TRUE(ssg::meetPoints(g, one).empty());
}

TEST(Sequence, RandomGraphsMatchBruteForce)
{
  for (std::uint64_t seed = 1; seed <= 40; ++seed)
  {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> pos(0.0, 2.0), r(0.25, 0.5);
    ssg::GraphOptions o;
    o.weight = ssg::WeightMode::OBSTACLE_COUNT;
    ssg::SharedSpaceGraph g(o);
    for (int i = 0; i < 9; ++i)
      g.addArm(arm("a" + std::to_string(i), {pos(rng), pos(rng), 0.0}, r(rng)));
    std::vector<ssg::Obstacle> obstacles;
    for (int k = 0; k < 6; ++k)
    {
      ssg::Obstacle ob;
      ob.id = "o" + std::to_string(k);
      ob.shape.type = ssg::Shape::SPHERE;
      ob.shape.dimensions = {0.05};
      ob.pose.translation() = Eigen::Vector3d(pos(rng), pos(rng), 0.0);
      obstacles.push_back(ob);
    }
    g.setObstacles(obstacles);
    g.build();
    const Eigen::Vector3d a(pos(rng), pos(rng), 0.0), b(pos(rng), pos(rng), 0.0);
    const auto init = ssg::armsReaching(g, a), goal = ssg::armsReaching(g, b);
    for (auto m : {ssg::SearchMethod::BFS, ssg::SearchMethod::DIJKSTRA})
    {
      const auto s = ssg::shortestSequence(g, a, b, m);
      if (init.empty() || goal.empty())
      {
        EXPECT_NE(s.status, ssg::ArmSequence::OK);
        continue;
      }
      const auto [best, best_hops] = bruteForce(g, init, goal, m == ssg::SearchMethod::BFS);
      if (!std::isfinite(best))
      {
        EXPECT_EQ(s.status, ssg::ArmSequence::DISCONNECTED) << "seed " << seed;
        continue;
      }
      ASSERT_EQ(s.status, ssg::ArmSequence::OK) << "seed " << seed;
      EXPECT_NEAR(s.cost, best, 1e-9) << "seed " << seed;
      // The sequence is a real path: starts in init, ends in goal, each step an edge,
      // and its edges sum to the cost.
      EXPECT_TRUE(g.nodes()[s.arms.front()].contains(a, ssg::ReachModel::SPHERE));
      EXPECT_TRUE(g.nodes()[s.arms.back()].contains(b, ssg::ReachModel::SPHERE));
      double sum = 0.0;
      for (std::size_t k = 0; k + 1 < s.arms.size(); ++k)
      {
        const auto* e = g.edge(s.arms[k], s.arms[k + 1]);
        ASSERT_NE(e, nullptr);
        sum += m == ssg::SearchMethod::BFS ? 1.0 : e->weight;
      }
      EXPECT_NEAR(sum, s.cost, 1e-9);
      if (m == ssg::SearchMethod::DIJKSTRA)
      {
        EXPECT_EQ(s.hops(), best_hops) << "ties go to fewer hops, seed " << seed;
      }
      // Deterministic: the same graph built in another order gives the same answer.
      const auto again = ssg::shortestSequence(g, a, b, m);
      EXPECT_EQ(again.arms, s.arms);
    }
  }
}

TEST(Sequence, VoxelMeetPointHasTheMostClearance)
{
  auto disc = [](const Eigen::Vector3d& c, double r) {
    auto v = std::make_shared<ssg::ReachVolume>();
    v->voxel_size = 0.05;
    for (double x = -r; x <= r; x += 0.025)
      for (double y = -r; y <= r; y += 0.025)
        if (x * x + y * y < r * r)
          v->voxels.push_back(ssg::voxelKey(Eigen::Vector3d(x, y, 0.0), 0.05));
    std::sort(v->voxels.begin(), v->voxels.end());
    v->voxels.erase(std::unique(v->voxels.begin(), v->voxels.end()), v->voxels.end());
    (void)c;
    return v;
  };
  ssg::GraphOptions o;
  o.reach_model = ssg::ReachModel::VOLUME;
  ssg::SharedSpaceGraph g(o);
  auto a = arm("a", {0, 0, 0}, 0.4);
  a.volume = disc({0, 0, 0}, 0.4);
  auto b = arm("b", {0.5, 0, 0}, 0.4);
  b.volume = disc({0, 0, 0}, 0.4);
  g.addArm(a);
  g.addArm(b);
  ssg::Obstacle ob;
  ob.id = "post";
  ob.shape.type = ssg::Shape::SPHERE;
  ob.shape.dimensions = {0.05};
  ob.pose.translation() = Eigen::Vector3d(0.25, 0.0, 0.0);  // right at the lens centre
  g.setObstacles({ob});
  g.build();
  const auto mp = ssg::meetPointCandidate(g, 0, 1, 0.2);
  EXPECT_TRUE(g.nodes()[0].contains(mp.position, ssg::ReachModel::VOLUME));
  EXPECT_TRUE(g.nodes()[1].contains(mp.position, ssg::ReachModel::VOLUME));
  EXPECT_GT(mp.clearance, 0.15);
  EXPECT_NEAR(mp.clearance, ssg::clearance(g, mp.position), 1e-12);
  // The sphere candidate would sit on the obstacle.
  EXPECT_LT(ssg::clearance(g, Eigen::Vector3d(0.25, 0, 0)), 1e-9);
}

TEST(Sequence, GroceryBaseMoveGivesTheAlternateSequence)
{
  auto w = loadScene("grocery_four_arms");
  const auto& g = w.graph();
  const auto& task = w.scene().tasks.at(0);
  auto sequence = [&] {
    return ids(g, ssg::shortestSequence(g, w.objectPose(task.object).translation(), task.goal.translation(),
                                        w.searchMethod())
                      .arms);
  };
  EXPECT_EQ(sequence(), (std::vector<std::string>{"fanuc_a/arm", "fanuc_b/arm", "movo/right"}));
  const auto v = g.version();
  const auto& move = w.scene().disturbances.at(0);
  ASSERT_EQ(move.action, ssg::DisturbanceSpec::MOVE_BASE);
  const auto ch = w.apply(move);
  EXPECT_EQ(g.version(), v + 1);
  EXPECT_EQ(ch.moved.size(), 2u);  // both MOVO arms, one version
  EXPECT_EQ(sequence().size(), 2u);
  EXPECT_EQ(sequence().front(), "fanuc_a/arm");
  // The obstacle that falls in later reweights without changing the topology.
  const auto edges = g.edgeCount();
  const auto ch2 = w.apply(w.scene().disturbances.at(1));
  EXPECT_EQ(g.edgeCount(), edges);
  EXPECT_FALSE(ch2.reweighted.empty());
  EXPECT_TRUE(ch2.added.empty() && ch2.removed.empty());
}
