// The FCL collision world: arms, bodies, obstacles, octree, held objects, allowed pairs.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <limits>
#include <random>
#include <tuple>

#include "ssg_core/collision_world.h"
#include "ssg_core/voxel_field.h"
#include "test_helpers.h"

namespace
{

Eigen::Isometry3d at(double x, double y, double z, double yaw = 0.0)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

ssg::Obstacle sphere(const std::string& id, const Eigen::Vector3d& p, double r)
{
  ssg::Obstacle o;
  o.id = id;
  o.shape.type = ssg::Shape::SPHERE;
  o.shape.dimensions = {r};
  o.pose.translation() = p;
  return o;
}

/// Two single-link planar arms (0.3 m, capsule radius 0.02) facing each other.
struct PlanarPair : ::testing::Test
{
  ssg::CollisionWorld world;
  int a = -1, b = -1;
  void SetUp() override
  {
    auto m = ssg_test::robotModel("planar_arm", {{"links", "0.3"}});
    world.addRobot("r1", m, at(0, 0, 0), {}, {{"r1/arm", std::make_shared<ssg::ArmModel>(m->arm("base_link", "tool_link"))}});
    world.addRobot("r2", m, at(0.5, 0, 0, M_PI), {},
                   {{"r2/arm", std::make_shared<ssg::ArmModel>(m->arm("base_link", "tool_link"))}});
    a = world.arm("r1/arm");
    b = world.arm("r2/arm");
  }
};
}  // namespace

TEST_F(PlanarPair, ArmsCollideOnlyWhenTheyOverlap)
{
  EXPECT_FALSE(world.inCollision(a, {M_PI / 2}));  // r2 points at r1 (q = 0) but ends 0.2 m from it
  EXPECT_TRUE(world.inCollision(a, {0.0}));        // tips overlap: 0.3 + 0.3 > 0.5
  const auto c = world.contacts(a, {0.0});
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c[0].first, "r1/link_1");
  EXPECT_EQ(c[0].second, "r2/link_1");
  world.setConfiguration(b, {M_PI / 2});
  EXPECT_FALSE(world.inCollision(a, {0.0}));
  EXPECT_FALSE(world.inCollision());
}

TEST_F(PlanarPair, ObstaclesAndClearance)
{
  world.setConfiguration(b, {M_PI / 2});
  world.addObstacle(sphere("ball", {0.15, 0.1, 0.0}, 0.05));
  EXPECT_FALSE(world.inCollision(a, {0.0}));
  // The link is a capsule of radius 0.02 along x: 0.1 - 0.02 - 0.05 = 0.03 from the ball.
  EXPECT_NEAR(world.clearance(a, {0.0}), 0.03, 1e-4);
  EXPECT_TRUE(world.inCollision(a, {std::atan2(0.1, 0.15)}));
  EXPECT_NEAR(world.pointClearance(Eigen::Vector3d(0.15, 0.3, 0.0)), 0.15, 1e-3);
  EXPECT_TRUE(world.removeObstacle("ball"));
  EXPECT_FALSE(world.inCollision(a, {std::atan2(0.1, 0.15)}));
}

TEST_F(PlanarPair, HeldObjectMovesWithTheGripper)
{
  world.setConfiguration(b, {M_PI / 2});
  ssg::Shape puck;
  puck.type = ssg::Shape::CYLINDER;
  puck.dimensions = {0.03, 0.04};
  world.addObject({"puck", puck, at(0.3, 0, 0)});
  EXPECT_TRUE(world.inCollision(a, {0.0}));  // the free puck is an obstacle to the link
  world.attach(a, "puck", puck, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(world.holding(a));
  EXPECT_FALSE(world.inCollision(a, {0.0}));  // held: the link may touch it
  world.addObstacle(sphere("post", {0.0, 0.3, 0.0}, 0.02));
  EXPECT_TRUE(world.inCollision(a, {M_PI / 2}));  // the puck at the tip hits the post
  world.setConfiguration(a, {-M_PI / 2});
  const Eigen::Isometry3d put = world.detach(a);
  EXPECT_TRUE(put.translation().isApprox(Eigen::Vector3d(0, -0.3, 0), 1e-9));
  EXPECT_FALSE(world.holding(a));
  EXPECT_TRUE(world.inCollision(a, {-M_PI / 2}));  // a free object again
}

TEST_F(PlanarPair, OctreeVoxelsAreObstacles)
{
  world.setConfiguration(b, {M_PI / 2});
  auto tree = std::make_shared<octomap::OcTree>(0.02);
  for (double x = 0.10; x <= 0.16; x += 0.01)
    for (double y = 0.05; y <= 0.11; y += 0.01)
      tree->updateNode(octomap::point3d(x, y, 0.0), true);
  world.setOctree(tree);
  EXPECT_TRUE(world.inCollision(a, {std::atan2(0.08, 0.13)}));
  EXPECT_FALSE(world.inCollision(a, {-M_PI / 2}));
  world.setOctree(nullptr);
  EXPECT_FALSE(world.inCollision(a, {std::atan2(0.08, 0.13)}));
}

TEST(Collision, MovoHomeIsFreeAndArmsCanHitEachOther)
{
  ssg::CollisionWorld world;
  const auto [r, l] = ssg_test::addMovoAtHome(world);
  const std::vector<double>& right_home = ssg_test::MOVO_RIGHT_HOME;
  const std::vector<double>& left_home = ssg_test::MOVO_LEFT_HOME;
  for (const auto& [x, y] : world.contacts(r, right_home))
    ADD_FAILURE() << "home contact " << x << " - " << y;
  for (const auto& [x, y] : world.contacts(l, left_home))
    ADD_FAILURE() << "home contact " << x << " - " << y;
  EXPECT_FALSE(world.inCollision());
  EXPECT_GT(world.clearance(r, right_home), 0.0);
  // Adjacent links may touch; the gripper links are the arm's last links.
  EXPECT_TRUE(world.allowed("movo/left_shoulder_link", "movo/left_arm_half_1_link"));
  const auto grip = world.gripperOwners(l);
  EXPECT_NE(std::find(grip.begin(), grip.end(), "movo/left_gripper_base_link"), grip.end());
  // Some configurations of the left arm reach into the right arm at home.
  world.setConfiguration(r, right_home);
  std::mt19937_64 rng(3);
  int crossing = 0;
  for (int n = 0; n < 3000 && crossing == 0; ++n)
  {
    std::vector<double> q;
    for (const auto& lim : world.armModel(l).limits())
      q.push_back(std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng));
    for (const auto& [x, y] : world.contacts(l, q))
      crossing += (x.rfind("movo/left", 0) == 0 && y.rfind("movo/right", 0) == 0) ||
                  (y.rfind("movo/left", 0) == 0 && x.rfind("movo/right", 0) == 0);
  }
  EXPECT_GT(crossing, 0);
  // The tool point of the straight arm is 1.166 m from its base.
  EXPECT_NEAR((world.toolPose(l, std::vector<double>(7, 0.0)).translation() - world.armBase(l).translation()).norm(),
              1.166, 1e-3);
}

TEST_F(PlanarPair, CapsuleBoxTestsMatchADenseSearch)
{
  world.setConfiguration(b, {M_PI / 2});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-0.15, 0.45), size(0.02, 0.2), ang(-M_PI, M_PI);
  int agree = 0, cases = 0;
  for (int n = 0; n < 400; ++n)
  {
    ssg::Obstacle o;
    o.id = "box";
    o.shape.type = ssg::Shape::BOX;
    o.shape.dimensions = {size(rng), size(rng), size(rng)};
    o.pose = at(pos(rng), pos(rng) - 0.15, pos(rng) * 0.3);
    o.pose.linear() = (Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
    // The link: a capsule of radius 0.02 from (0, 0, 0) to (0.3, 0, 0) at q = 0.
    double best = 1e9;
    for (int k = 0; k <= 3000; ++k)
    {
      const Eigen::Vector3d p = o.pose.inverse() * Eigen::Vector3d(0.3 * k / 3000.0, 0, 0);
      const Eigen::Vector3d half(o.shape.dimensions[0] / 2, o.shape.dimensions[1] / 2, o.shape.dimensions[2] / 2);
      best = std::min(best, (p.cwiseAbs() - half).cwiseMax(0.0).norm());
    }
    if (std::abs(best - 0.02) < 1e-3)
      continue;  // too close to call by sampling
    world.addObstacle(o);
    ++cases;
    agree += world.inCollision(a, {0.0}) == (best < 0.02);
    world.removeObstacle("box");
  }
  EXPECT_GT(cases, 300);
  EXPECT_EQ(agree, cases);
}

namespace
{
/// The MOVO at home before a table, a box and a cylinder, the left arm holding a cylinder.
struct MovoScene : ::testing::Test
{
  ssg::CollisionWorld world;
  int r = -1, l = -1;
  std::mt19937_64 rng{11};
  void SetUp() override { populate(world, r, l); }
  static void populate(ssg::CollisionWorld& world, int& r, int& l)
  {
    std::tie(r, l) = ssg_test::addMovoAtHome(world);
    ssg::Obstacle table;
    table.id = "table";
    table.shape.type = ssg::Shape::BOX;
    table.shape.dimensions = {0.6, 1.2, 0.05};
    table.pose = at(0.75, 0.0, 0.72);
    world.addObstacle(table);
    ssg::Obstacle post = table;
    post.id = "post";
    post.shape.dimensions = {0.1, 0.1, 0.6};
    post.pose = at(0.55, 0.45, 1.0, 0.4);
    world.addObstacle(post);
    ssg::Obstacle bottle = table;  // (cylinders against cylinders, capsules and boxes)
    bottle.id = "bottle";
    bottle.shape.type = ssg::Shape::CYLINDER;
    bottle.shape.dimensions = {0.04, 0.3};
    bottle.pose = at(0.6, -0.3, 0.9, 0.3);
    bottle.pose.linear() = bottle.pose.linear() * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX()).toRotationMatrix();
    world.addObstacle(bottle);
    ssg::Shape can;
    can.type = ssg::Shape::CYLINDER;
    can.dimensions = {0.035, 0.12};
    world.attach(l, "can", can, at(0.0, 0.0, 0.06));
  }
  std::vector<double> randomQ(int arm) { return world.armModel(arm).randomConfiguration(rng); }
};
}  // namespace

TEST_F(MovoScene, ClearanceBoundIsALowerBoundAndAgreesOnContact)
{
  int free = 0, bounded = 0;
  for (int n = 0; n < 2000; ++n)
  {
    const auto q = randomQ(l);
    const double cap = n % 2 ? 0.05 : 0.5;
    const double b = world.clearanceBound(l, q, cap);
    const bool hit = world.inCollision(l, q);
    ASSERT_EQ(b < 0.0, hit) << "sample " << n;
    if (hit)
      continue;
    ++free;
    const double c = world.clearance(l, q);
    EXPECT_LE(b, std::min(cap, c) + 1e-9) << "sample " << n;
    bounded += b > 0.0;
  }
  EXPECT_GT(free, 200);
  EXPECT_GT(bounded, free / 2);  // the bound is useful, not just 0
}

TEST_F(MovoScene, SweepChannelsCertifyTheMovesTheyClear)
{
  const auto channels = world.sweepChannels(l);
  ASSERT_GT(channels.size(), 7u);
  const auto radii = world.sweepRadii(l);
  std::normal_distribution<double> dir(0.0, 0.3);
  int moves = 0, longer = 0;
  for (int n = 0; n < 600; ++n)
  {
    const auto q1 = randomQ(l);
    std::vector<double> bounds(channels.size(), 0.2);
    const double least = world.channelClearances(l, q1, bounds);
    ASSERT_EQ(least < 0.0, world.inCollision(l, q1)) << "sample " << n;
    if (least < 0.0)
      continue;
    EXPECT_LE(least, world.clearance(l, q1) + 1e-9) << "sample " << n;
    std::vector<double> dq(q1.size());
    for (double& d : dq)
      d = dir(rng);
    // The stretch of q1 + s dq that the channels clear, and the one the whole-arm bound clears.
    double step = 1.0, sweep = 0.0;
    for (std::size_t c = 0; c < channels.size(); ++c)
    {
      double d = 0.0;
      for (std::size_t j = 0; j < dq.size(); ++j)
        d += channels[c].radii[j] * std::abs(dq[j]);
      if (d > 0.0)
        step = std::min(step, bounds[c] / d);
    }
    for (std::size_t j = 0; j < dq.size(); ++j)
      sweep += radii[j] * std::abs(dq[j]);
    const double whole = std::min(1.0, world.clearanceBound(l, q1, 0.2) / sweep);
    EXPECT_GE(step, whole - 1e-12) << "sample " << n;
    longer += step > 1.5 * whole;
    ++moves;
    for (int k = 1; k <= 100; ++k)
    {
      auto q = q1;
      for (std::size_t j = 0; j < q.size(); ++j)
        q[j] += step * k / 100.0 * dq[j];
      ASSERT_FALSE(world.inCollision(l, q)) << "sample " << n << " at " << k << "% of a certified stretch";
    }
  }
  EXPECT_GT(moves, 100);
  EXPECT_GT(longer, moves / 4);  // the channels matter: a close pair that hardly moves no longer bounds all
}

TEST_F(MovoScene, ArmQueriesMissNothingNearAmongMany)
{
  // Two hundred small balls about the MOVO, near each arm and out of its reach. An
  // arm's queries look only through what lies within reach of its bounding box (the
  // held can included); they must find what a world without the balls finds, and each
  // ball as the per-object distance (which looks at every part of the arm) does.
  ssg::CollisionWorld bare;
  int br = -1, bl = -1;
  populate(bare, br, bl);
  std::uniform_real_distribution<double> off(-1.2, 1.2), radius(0.02, 0.04);
  const Eigen::Vector3d c = 0.5 * (world.armBase(l).translation() + world.armBase(r).translation());
  std::vector<std::string> ids;
  for (int k = 0; k < 200; ++k)
  {
    ids.push_back("ball" + std::to_string(k));
    world.addObject(sphere(ids.back(), c + Eigen::Vector3d(off(rng), off(rng), off(rng)), radius(rng)));
  }
  const double inf = std::numeric_limits<double>::infinity();
  int touching = 0, by_ball = 0;
  for (int n = 0; n < 800; ++n)
  {
    const int a = n % 2 ? l : r;
    const auto ql = randomQ(l), qr = randomQ(r);
    for (auto* w : {&world, &bare})
    {
      w->setConfiguration(l, ql);
      w->setConfiguration(r, qr);
    }
    const auto& q = a == l ? ql : qr;
    double ball = inf;
    for (const auto& id : ids)
      ball = std::min(ball, world.objectDistance(a, id));
    if (ball <= 0.0)
    {
      EXPECT_TRUE(world.inCollision(a, q)) << "sample " << n;
      ++touching;
      continue;
    }
    EXPECT_EQ(world.inCollision(a, q), bare.inCollision(a, q)) << "sample " << n;
    // Caps near the distances found, where a query that looked too short a way would
    // miss the ball that is nearest.
    for (const double cap : {0.03, 0.06, 0.1, 0.3, inf})
    {
      const double rest = bare.clearance(a, q, cap);
      EXPECT_NEAR(world.clearance(a, q, cap), std::min(rest, ball), 1e-9) << "sample " << n << ", cap " << cap;
      if (cap < inf)
      {
        EXPECT_LE(world.clearanceBound(a, q, cap), std::min({cap, rest, ball}) + 1e-9) << "sample " << n;
      }
      by_ball += ball < std::min(cap, rest);
    }
  }
  EXPECT_GT(touching, 80);
  EXPECT_GT(by_ball, 80);  // a ball is what is nearest, often
}

TEST_F(MovoScene, SweepRadiiBoundHowFarTheArmMoves)
{
  const auto radii = world.sweepRadii(l);
  ASSERT_EQ(radii.size(), 7u);
  std::normal_distribution<double> step(0.0, 0.05);
  for (int n = 0; n < 1000; ++n)
  {
    const auto q1 = randomQ(l);
    auto q2 = q1;
    double bound = 0.0;
    for (std::size_t j = 0; j < q2.size(); ++j)
    {
      q2[j] += step(rng);
      bound += radii[j] * std::abs(q2[j] - q1[j]);
    }
    // The tool point, and the clearance (1-Lipschitz in how far any point of the arm or
    // the held can moves), move by no more than the bound.
    const double tool = (world.toolPose(l, q2).translation() - world.toolPose(l, q1).translation()).norm();
    EXPECT_LE(tool, bound + 1e-9);
    if (world.inCollision(l, q1) || world.inCollision(l, q2))
      continue;
    EXPECT_LE(std::abs(world.clearance(l, q2) - world.clearance(l, q1)), bound + 1e-6) << "sample " << n;
  }
}

namespace
{
/// MovoScene with clutter in an octree (2 cm voxels scattered about the left arm and a
/// solid block that prunes to one larger leaf), and a second world with each occupied
/// leaf as a box obstacle instead: the reference for the octree's own queries.
struct MovoVoxels : MovoScene
{
  ssg::CollisionWorld boxes;
  std::shared_ptr<octomap::OcTree> tree = std::make_shared<octomap::OcTree>(0.02);
  std::vector<std::pair<Eigen::Vector3d, double>> leaves;  // occupied: centre, size
  void SetUp() override
  {
    MovoScene::SetUp();
    int br, bl;
    populate(boxes, br, bl);
    std::uniform_real_distribution<double> x(0.3, 1.0), y(-0.2, 0.8), z(0.6, 1.3);
    // A block on a node of 16 cm (8 voxels a side): x 0.48..0.64, y 0.16..0.32, z 0.96..1.12
    // (the scattered voxels keep out of it, so that it stays one leaf).
    const Eigen::AlignedBox3d block(Eigen::Vector3d(0.48, 0.16, 0.96), Eigen::Vector3d(0.64, 0.32, 1.12));
    for (int n = 0; n < 250; ++n)
    {
      const Eigen::Vector3d p(x(rng), y(rng), z(rng));
      if (!block.contains(p))
        tree->updateNode(octomap::point3d(p.x(), p.y(), p.z()), true);
    }
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        for (int k = 0; k < 8; ++k)
          tree->updateNode(octomap::point3d(0.49 + 0.02 * i, 0.17 + 0.02 * j, 0.97 + 0.02 * k), true);
    tree->updateInnerOccupancy();
    tree->prune();
    world.setOctree(tree);
    for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it)
      if (tree->isNodeOccupied(*it))
      {
        const auto key = it.getKey();
        const unsigned depth = it.getDepth();
        const Eigen::Vector3d c(tree->keyToCoord(key[0], depth), tree->keyToCoord(key[1], depth),
                                tree->keyToCoord(key[2], depth));  // (in double precision)
        leaves.emplace_back(c, tree->getNodeSize(depth));
        ssg::Obstacle v;
        v.id = "voxel" + std::to_string(leaves.size());
        v.shape.type = ssg::Shape::BOX;
        v.shape.dimensions.assign(3, leaves.back().second);
        v.pose = at(c.x(), c.y(), c.z());
        boxes.addObstacle(v);
      }
  }
  /// Distance from @p p to the nearest occupied leaf, by brute force.
  double leafDistance(const Eigen::Vector3d& p) const
  {
    double best = 1e9;
    for (const auto& [c, size] : leaves)
      best = std::min(best, ((p - c).cwiseAbs() - Eigen::Vector3d::Constant(0.5 * size)).cwiseMax(0.0).norm());
    return best;
  }
};
}  // namespace

TEST_F(MovoVoxels, OctreeChecksMatchTheVoxelsAsBoxes)
{
  ASSERT_TRUE(std::any_of(leaves.begin(), leaves.end(), [](const auto& v) { return v.second > 0.1; }));
  int hits = 0, free = 0, bounded = 0;
  for (int n = 0; n < 3000; ++n)
  {
    const auto q = randomQ(l);
    const bool hit = world.inCollision(l, q);
    ASSERT_EQ(hit, boxes.inCollision(l, q)) << "sample " << n;
    const double b = world.clearanceBound(l, q, 0.1);
    ASSERT_EQ(b < 0.0, hit) << "sample " << n;
    if (hit)
    {
      ++hits;
      continue;
    }
    ++free;
    const double c = world.clearance(l, q);
    EXPECT_NEAR(c, boxes.clearance(l, q), 1e-5) << "sample " << n;
    EXPECT_LE(b, std::min(0.1, c) + 1e-9) << "sample " << n;
    bounded += b > 0.0;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(free, 200);
  EXPECT_GT(bounded, free / 2);  // the voxel field bounds it, not just 0
  std::uniform_real_distribution<double> x(0.3, 1.0), y(-0.2, 0.8), z(0.6, 1.3);
  for (int n = 0; n < 200; ++n)
  {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    EXPECT_NEAR(world.pointClearance(p), boxes.pointClearance(p), 1e-6) << "point " << n;
  }
}

TEST_F(MovoVoxels, VoxelFieldBoundsTheDistanceToTheVoxels)
{
  const ssg::VoxelField field(*tree, 0.15);
  ASSERT_FALSE(field.empty());
  std::uniform_real_distribution<double> x(0.1, 1.2), y(-0.4, 1.0), z(0.4, 1.5), d(-0.15, 0.15);
  int near = 0;
  for (int n = 0; n < 3000; ++n)
  {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    const double truth = leafDistance(p), b = field.pointBound(p);
    ASSERT_LE(b, truth + 1e-9) << "point " << n;
    if (truth < 0.1)
    {
      ++near;
      // Within a cell's half diagonal and the cell's own half diagonal of the truth.
      EXPECT_GE(b, truth - std::sqrt(3.0) * field.cell() - 1e-9) << "point " << n;
    }
    // A segment: its bound is below the distance of any of its points.
    const Eigen::Vector3d u(d(rng), d(rng), d(rng));
    const double sb = field.segmentBound(p, u);
    for (int k = 0; k <= 50; ++k)
      ASSERT_LE(sb, leafDistance(p + (2.0 * k / 50 - 1.0) * u) + 1e-9) << "segment " << n << " at " << k;
  }
  EXPECT_GT(near, 300);
  // At the cells' centres (the cells are the voxels here), the field is the distance to
  // the nearest occupied voxel, up to its reach.
  std::uniform_int_distribution<int> kx(5, 60), ky(-20, 50), kz(20, 75);
  int exact = 0;
  for (int n = 0; n < 3000; ++n)
  {
    const Eigen::Vector3d p = 0.02 * Eigen::Vector3d(kx(rng) + 0.5, ky(rng) + 0.5, kz(rng) + 0.5);
    const double truth = leafDistance(p);
    if (truth > 0.14)
      continue;
    ++exact;
    ASSERT_NEAR(field.pointBound(p), truth, 1e-5) << "cell centre " << n;
  }
  EXPECT_GT(exact, 500);
  const ssg::VoxelField none(octomap::OcTree(0.02));
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(std::isinf(none.pointBound(Eigen::Vector3d::Zero())));
}
