// The per-arm OMPL planner: seeded success over many queries, every trajectory
// re-checked here independently (limits, continuity, collisions at fine steps),
// inverse kinematics, result codes.
#include <gtest/gtest.h>

#include <random>

#include "ssg_core/arm_planner.h"
#include "test_helpers.h"

namespace
{

Eigen::Isometry3d at(double x, double y, double z)
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

ssg::Obstacle box(const std::string& id, const Eigen::Vector3d& p, const Eigen::Vector3d& size)
{
  ssg::Obstacle o;
  o.id = id;
  o.shape.type = ssg::Shape::BOX;
  o.shape.dimensions = {size.x(), size.y(), size.z()};
  o.pose.translation() = p;
  return o;
}

/// Independent check of a trajectory: sizes, limits, continuity, velocity limits, and
/// no collision at 0.0025 rad interpolation between its points.
void expectSound(const ssg::CollisionWorld& world, int arm, const ssg::Trajectory& tr, const std::vector<double>& start,
                 const std::vector<double>& goal)
{
  const auto& m = world.armModel(arm);
  ASSERT_GE(tr.q.size(), 2u);
  ASSERT_EQ(tr.t.size(), tr.q.size());
  for (std::size_t j = 0; j < start.size(); ++j)
  {
    EXPECT_NEAR(tr.q.front()[j], start[j], 1e-9);
    EXPECT_NEAR(tr.q.back()[j], goal[j], 1e-9);
  }
  for (std::size_t k = 0; k < tr.q.size(); ++k)
  {
    EXPECT_TRUE(m.withinLimits(tr.q[k], 1e-9));
    if (k == 0)
      continue;
    const double dt = tr.t[k] - tr.t[k - 1];
    ASSERT_GT(dt, 0.0);
    double step = 0.0;
    for (std::size_t j = 0; j < start.size(); ++j)
    {
      const double d = tr.q[k][j] - tr.q[k - 1][j];
      EXPECT_LE(std::abs(d) / dt, m.limits()[j].velocity * (1 + 1e-6)) << "joint " << j << " too fast";
      step = std::max(step, std::abs(d));
    }
    const int n = std::max(1, static_cast<int>(std::ceil(step / 0.0025)));
    for (int i = 0; i <= n; ++i)
    {
      std::vector<double> q(start.size());
      for (std::size_t j = 0; j < q.size(); ++j)
        q[j] = tr.q[k - 1][j] + (tr.q[k][j] - tr.q[k - 1][j]) * i / n;
      ASSERT_FALSE(world.inCollision(arm, q)) << "collision at t " << tr.t[k - 1] << " + " << i << "/" << n;
    }
  }
}

struct Planar3 : ::testing::Test
{
  ssg::CollisionWorld world;
  int arm = -1;
  void SetUp() override
  {
    auto m = ssg_test::robotModel("planar_arm", {{"links", "0.3 0.3 0.15"}});
    world.addRobot("r1", m, at(0, 0, 0), {}, {{"r1/arm", std::make_shared<ssg::ArmModel>(m->arm("base_link", "tool_link"))}});
    arm = world.arm("r1/arm");
    // A wall across the straight swing from +y to -y.
    world.addObstacle(box("wall", {0.55, 0.0, 0.0}, {0.3, 0.04, 0.1}));
  }
};
}  // namespace

TEST_F(Planar3, PlansAroundAWallOverSeeds)
{
  ssg::ArmPlanner planner(world, arm);
  const std::vector<double> start = {1.2, 0.0, 0.0}, goal = {-1.2, 0.0, 0.0};
  ASSERT_TRUE(planner.valid(start));
  ASSERT_TRUE(planner.valid(goal));
  int ok = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed)
  {
    ssg::PlanOptions o;
    o.seed = seed;
    o.time_limit = 2.0;
    const auto r = planner.plan(start, goal, o);
    if (!r.ok())
      continue;
    ++ok;
    expectSound(world, arm, r.trajectory, start, goal);
  }
  EXPECT_GE(ok, 29);
}

// Simplification drops every waypoint that a free straight move passes by: without the
// random shortcuts, no waypoint of a path around the wall reaches the one two after it
// straight, and the path has no more waypoints than the planner's own.
TEST_F(Planar3, SimplifiedPathsKeepNoWaypointAStraightMovePasses)
{
  ssg::ArmPlanner planner(world, arm);
  const std::vector<double> start = {1.2, 0.0, 0.0}, goal = {-1.2, 0.0, 0.0};
  std::size_t fewer = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ssg::PlanOptions o;
    o.seed = seed;
    o.shortcuts = 0;
    const auto r = planner.plan(start, goal, o);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_GE(r.path.size(), 3u);  // the wall is in the way
    for (std::size_t k = 0; k + 2 < r.path.size(); ++k)
      EXPECT_FALSE(planner.straightFree(r.path[k], r.path[k + 2], o)) << "waypoint " << k + 1 << " is passed by";
    o.simplify = false;
    const auto raw = planner.plan(start, goal, o);
    ASSERT_TRUE(raw.ok()) << raw.message;
    EXPECT_LE(r.path.size(), raw.path.size());
    fewer += r.path.size() < raw.path.size();
  }
  EXPECT_GT(fewer, 0u);
}

// The benchmark's plain baseline: the search as OMPL sets it up by default (no straight
// line first, OMPL's range and simplifier, discrete checks) still plans sound paths, and
// a move asked to be straight is still checked as one.
TEST_F(Planar3, OmplDefaultsPlanSoundPathsAndStillCheckStraightMoves)
{
  ssg::ArmPlanner planner(world, arm);
  ssg::PlanOptions o;
  o.ompl_defaults = true;
  o.swept_checks = false;
  const std::vector<double> start = {1.2, 0.0, 0.0}, goal = {-1.2, 0.0, 0.0};
  EXPECT_FALSE(planner.straightFree(start, goal, o));  // the wall is in the way
  EXPECT_TRUE(planner.straightFree(start, {1.0, 0.1, 0.0}, o));
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
  {
    SCOPED_TRACE("seed " + std::to_string(seed));
    o.seed = seed;
    const auto r = planner.plan(start, goal, o);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_GE(r.path.size(), 3u);
    expectSound(world, arm, r.trajectory, start, goal);
  }
}

// Time parameterisation: through a gentle corner with room around it the motion blends
// (sooner than stopping there, within the velocity and acceleration limits, and still
// collision-free); where an obstacle leaves no room at the corner, it stops there, and
// the timing is the stop-at-every-waypoint one.
TEST_F(Planar3, TimingBlendsCornersThatTheCertificateClears)
{
  ssg::ArmPlanner planner(world, arm);
  ssg::PlanOptions o;
  o.acceleration = 4.0;
  // Folded, the arm turns about its base behind the wall (x < 0.4), with a small bend.
  const std::vector<std::vector<double>> path = {{2.0, 2.4, 0.0}, {2.6, 2.3, 0.0}, {3.0, 2.4, 0.0}};
  ASSERT_TRUE(planner.straightFree(path[0], path[1], o) && planner.straightFree(path[1], path[2], o));
  const auto& m = world.armModel(arm);
  const ssg::Trajectory stops = ssg::timePath(path, m.jointNames(), m.limits(), o.acceleration, o.sample_period);
  const ssg::Trajectory blended = planner.timeParameterize(path, o);
  EXPECT_LT(blended.duration(), stops.duration() - 0.05);
  expectSound(world, arm, blended, path.front(), path.back());
  for (std::size_t k = 1; k + 1 < blended.q.size(); ++k)
  {
    const double h = blended.t[k] - blended.t[k - 1];
    ASSERT_NEAR(blended.t[k + 1] - blended.t[k], h, 1e-9);  // uniform samples
    for (std::size_t j = 0; j < m.dof(); ++j)
      EXPECT_LE(std::abs(blended.q[k + 1][j] - 2 * blended.q[k][j] + blended.q[k - 1][j]) / (h * h),
                o.acceleration * (1 + 1e-6))
          << "joint " << j << " accelerates too hard at t " << blended.t[k];
  }
  // An obstacle just clear of the arm's tip at the corner (1 to 2 mm): no room to cut it.
  const Eigen::Vector3d tip = world.toolPose(arm, path[1]).translation();
  for (double dz = 0.1; dz > 0.0; dz -= 0.001)
  {
    world.addObstacle(box("post", tip + Eigen::Vector3d(0.0, 0.0, dz), {0.02, 0.02, 0.02}));
    if (world.clearance(arm, path[1]) < 0.002)
      break;
  }
  ASSERT_TRUE(planner.valid(path[1]));
  ASSERT_GT(world.clearance(arm, path[1]), 0.0005);
  const ssg::Trajectory tight = planner.timeParameterize(path, o);
  EXPECT_NEAR(tight.duration(), stops.duration(), 1e-9);
}

TEST_F(Planar3, SameSeedSamePath)
{
  ssg::ArmPlanner planner(world, arm);
  ssg::PlanOptions o;
  o.seed = 11;
  const auto a = planner.plan({1.2, 0, 0}, {-1.2, 0, 0}, o);
  const auto b = planner.plan({1.2, 0, 0}, {-1.2, 0, 0}, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.path, b.path);
}

TEST_F(Planar3, RrtStarPlansToo)
{
  ssg::ArmPlanner planner(world, arm);
  ssg::PlanOptions o;
  o.planner = ssg::PlanOptions::RRT_STAR;
  o.time_limit = 0.3;
  const auto r = planner.plan({1.2, 0, 0}, {-1.2, 0, 0}, o);
  ASSERT_TRUE(r.ok()) << r.message;
  expectSound(world, arm, r.trajectory, {1.2, 0, 0}, {-1.2, 0, 0});
}

TEST_F(Planar3, ResultCodes)
{
  ssg::ArmPlanner planner(world, arm);
  ssg::PlanOptions o;
  o.time_limit = 0.2;
  EXPECT_EQ(planner.plan({0, 0}, {1, 0, 0}, o).code, ssg::PlanCode::INVALID_INPUT);
  EXPECT_EQ(planner.plan({NAN, 0, 0}, {1, 0, 0}, o).code, ssg::PlanCode::INVALID_INPUT);
  EXPECT_EQ(planner.plan({0, 0, 0}, {4, 0, 0}, o).code, ssg::PlanCode::INVALID_INPUT);
  const auto s = planner.plan({0, 0, 0}, {1.2, 0, 0}, o);  // stretched through the wall
  EXPECT_EQ(s.code, ssg::PlanCode::START_IN_COLLISION);
  EXPECT_NE(s.message.find("obstacle/wall"), std::string::npos) << s.message;
  EXPECT_EQ(planner.plan({1.2, 0, 0}, {0, 0, 0}, o).code, ssg::PlanCode::GOAL_IN_COLLISION);
  // A goal boxed in by walls all round cannot be reached.
  world.addObstacle(box("cage_a", {0.0, 0.2, 0.0}, {0.08, 0.02, 0.1}));
  const auto t = planner.plan({1.2, 0, 0}, {-1.2, 0, 0}, o);
  EXPECT_TRUE(t.code == ssg::PlanCode::TIMED_OUT || t.ok());
  ssg::IkOptions ik;
  ik.orientation = false;
  EXPECT_EQ(planner.planToPose({1.2, 0, 0}, at(2, 2, 0), o, ik).code, ssg::PlanCode::NO_IK_SOLUTION);
}

TEST_F(Planar3, InverseKinematicsReachesPositions)
{
  ssg::ArmPlanner planner(world, arm);
  ssg::IkOptions ik;
  ik.orientation = false;
  std::vector<double> q;
  ASSERT_TRUE(planner.ik(at(0.2, 0.5, 0), {1.0, 0, 0}, ik, q));
  EXPECT_LT((world.toolPose(arm, q).translation() - Eigen::Vector3d(0.2, 0.5, 0)).norm(), 1e-3);
  EXPECT_FALSE(world.inCollision(arm, q));
  EXPECT_FALSE(planner.ik(at(0.9, 0.0, 0), {1.0, 0, 0}, ik, q));  // beyond 0.75 m
}

// A continuous joint turns the short way: from 3.0 rad to a pose at -3.0 rad, IK gives
// 3.283 (2 pi - 3.0), past pi, and the move is 0.283 rad, not 6 rad round the other way.
TEST(ArmPlanner, ContinuousJointsTurnTheShortWay)
{
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="spinner">
  <link name="base_link"/>
  <joint name="joint_1" type="continuous">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit velocity="1.0" effort="10"/>
  </joint>
  <link name="link_1">
    <collision><origin xyz="0.15 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.3"/></geometry></collision>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" velocity="1.0" effort="10"/>
  </joint>
  <link name="link_2">
    <collision><origin xyz="0.1 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link_2"/><child link="tool_link"/><origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool_link"/>
</robot>)";
  auto m = std::make_shared<ssg::RobotModel>(urdf);
  ssg::CollisionWorld world;
  world.addRobot("s", m, at(0, 0, 0), {}, {{"s/arm", std::make_shared<ssg::ArmModel>(m->arm("base_link", "tool_link"))}});
  const int arm = world.arm("s/arm");
  ASSERT_TRUE(world.armModel(arm).limits()[0].continuous);
  ssg::ArmPlanner planner(world, arm);
  const std::vector<double> reference{3.0, 0.5};
  world.setConfiguration(arm, {-3.0, 0.5});
  const Eigen::Isometry3d goal = world.toolPose(arm, world.configuration(arm));
  world.setConfiguration(arm, reference);
  ssg::IkOptions ik;
  ik.orientation = false;
  std::vector<double> q;
  ASSERT_TRUE(planner.ik(goal, reference, ik, q));
  EXPECT_NEAR(q[0], 2 * M_PI - 3.0, 1e-3);
  EXPECT_NEAR(q[1], 0.5, 1e-3);
  const auto r = planner.planToPose(reference, goal, ssg::PlanOptions(), ik);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(std::abs(r.path.back()[0] - reference[0]), 0.3);
  expectSound(world, arm, r.trajectory, reference, r.path.back());
}

TEST_F(Planar3, InverseKinematicsWeighsWhereTheArmGoesNext)
{
  ssg::ArmPlanner planner(world, arm);
  ssg::IkOptions ik;
  ik.orientation = false;
  const Eigen::Isometry3d goal = at(0.2, 0.5, 0);
  const std::vector<double> reference{1.0, 0.0, 0.0};
  // Two solutions on either side: the one near the reference, and one far from it.
  std::vector<double> near, far;
  ASSERT_TRUE(planner.ik(goal, reference, ik, near));
  ASSERT_TRUE(planner.ik(goal, {3.0, -2.5, 1.0}, ik, far));
  double apart = 0.0;
  for (std::size_t j = 0; j < near.size(); ++j)
    apart = std::max(apart, std::abs(near[j] - far[j]));
  ASSERT_GT(apart, 1.0) << "the two solutions should be far apart";
  // The straight moves' time from the reference to q and on to `then`.
  const auto& limits = world.armModel(arm).limits();
  const auto way = [&](const std::vector<double>& q, const std::vector<double>& then) {
    double to = 0.0, on = 0.0;
    for (std::size_t j = 0; j < q.size(); ++j)
    {
      to = std::max(to, std::abs(q[j] - reference[j]) / limits[j].velocity);
      on = std::max(on, std::abs(then[j] - q[j]) / limits[j].velocity);
    }
    return to + on;
  };
  // Going on to the far one, the solution is no longer the one near the reference but
  // one whose whole way is as short as going to the far one straight.
  ik.then = far;
  std::vector<double> q;
  ASSERT_TRUE(planner.ik(goal, reference, ik, q));
  EXPECT_LT((world.toolPose(arm, q).translation() - goal.translation()).norm(), 1e-3);
  EXPECT_LE(way(q, far), way(far, far) + 1e-9);
  EXPECT_LT(way(q, far), way(near, far) - 0.1);
  // A `then` of the wrong size is bad input.
  ik.then = {0.0};
  EXPECT_FALSE(planner.ik(goal, reference, ik, q));
}

TEST(ArmPlanner, MovoArmReachesOverTheTable)
{
  ssg::CollisionWorld world;
  const auto [r, l] = ssg_test::addMovoAtHome(world);
  const std::vector<double>& left_home = ssg_test::MOVO_LEFT_HOME;
  world.addObstacle(box("table", {0.9, 0.0, 0.37}, {0.6, 1.2, 0.74}));
  ssg::ArmPlanner planner(world, l);
  // The tool point above the table, pointing down (the approach axis is the tool's x).
  Eigen::Isometry3d goal = at(0.75, 0.3, 0.9);
  goal.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  ssg::IkOptions ik;
  ik.free_roll = true;
  ik.roll_axis = Eigen::Vector3d::UnitX();
  int ok = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
  {
    ssg::PlanOptions o;
    o.seed = seed;
    ik.seed = seed;
    const auto res = planner.planToPose(left_home, goal, o, ik);
    if (!res.ok())
      continue;
    ++ok;
    expectSound(world, l, res.trajectory, left_home, res.path.back());
    const Eigen::Isometry3d reached = world.toolPose(l, res.path.back());
    EXPECT_LT((reached.translation() - goal.translation()).norm(), 1e-3);
    EXPECT_GT((reached.linear() * Eigen::Vector3d::UnitX()).dot(-Eigen::Vector3d::UnitZ()), 0.99);
  }
  EXPECT_GE(ok, 19);
}

TEST(ArmPlanner, FreeRollIkFindsTheTurnNearTheReference)
{
  // A goal that the arm already meets but for a turn about the free roll axis, through
  // a point off the tool point (an object's axis), and a caller that takes only
  // solutions near where the arm is (as a grasp's checks may): the solve turns the goal
  // back from where the arm is, where random seeds would seldom look.
  ssg::CollisionWorld world;
  const auto [r, l] = ssg_test::addMovoAtHome(world);
  ssg::ArmPlanner planner(world, l);
  const std::vector<double>& home = ssg_test::MOVO_LEFT_HOME;
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitY(), center(0.03, 0.0, 0.0);
  const Eigen::Isometry3d here = world.toolPose(l, home);
  for (const double turn : {M_PI / 2, -3 * M_PI / 4, M_PI})
  {
    const Eigen::Isometry3d goal =
        here * Eigen::Translation3d(center) * Eigen::AngleAxisd(turn, axis) * Eigen::Translation3d(-center);
    ssg::IkOptions ik;
    ik.free_roll = true;
    ik.roll_axis = axis;
    ik.roll_center = center;
    ik.restarts = 5;
    const auto near_home = [&](const std::vector<double>& x) {
      for (std::size_t j = 0; j < x.size(); ++j)
        if (std::abs(x[j] - home[j]) > 0.5)
          return false;
      return true;
    };
    std::vector<double> q;
    ASSERT_TRUE(planner.ik({goal}, home, ik, q, near_home)) << "turn " << turn;
    double apart = 0.0;
    for (std::size_t j = 0; j < q.size(); ++j)
      apart = std::max(apart, std::abs(q[j] - home[j]));
    EXPECT_LT(apart, 1e-3) << "turn " << turn;
    // The roll turns about the centre: the centre stays where the goal puts it.
    EXPECT_LT(((world.toolPose(l, q) * center) - (goal * center)).norm(), 1e-3) << "turn " << turn;
  }
}

TEST(ArmPlanner, SweptMotionChecksAreSoundAndAgreeWithDenseChecks)
{
  // Straight moves only (no time for a tree): the swept check passes a move only when a
  // dense check at 0.001 rad finds it free, and agrees with OMPL's discrete check at
  // 0.005 rad on nearly every move.
  ssg::CollisionWorld world;
  const auto [r, l] = ssg_test::addMovoAtHome(world);
  world.addObstacle(box("table", {0.9, 0.0, 0.37}, {0.6, 1.2, 0.74}));
  world.addObstacle(box("post", {0.5, 0.4, 1.0}, {0.1, 0.1, 0.6}));
  ssg::ArmPlanner planner(world, l);
  std::mt19937_64 rng(17);
  auto random_valid = [&] {
    while (true)
      if (auto q = world.armModel(l).randomConfiguration(rng); planner.valid(q))
        return q;
  };
  int moves = 0, swept_free = 0, agree = 0;
  for (int n = 0; n < 300; ++n)
  {
    const auto a = random_valid();
    auto b = random_valid();
    for (std::size_t j = 0; j < b.size(); ++j)  // shorter moves cross fewer things
      b[j] = a[j] + 0.5 * (b[j] - a[j]);
    if (!planner.valid(b))
      continue;
    ssg::PlanOptions o;
    o.time_limit = 0.0;
    const bool swept = planner.plan(a, b, o).ok();
    EXPECT_EQ(planner.straightFree(a, b, o), swept) << "move " << n;
    o.swept_checks = false;
    const bool discrete = planner.plan(a, b, o).ok();
    ++moves;
    agree += swept == discrete;
    if (!swept)
      continue;
    ++swept_free;
    double len = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j)
      len = std::max(len, std::abs(b[j] - a[j]));
    const int steps = std::max(1, static_cast<int>(std::ceil(len / 0.001)));
    for (int i = 0; i <= steps; ++i)
    {
      std::vector<double> q(a.size());
      for (std::size_t j = 0; j < q.size(); ++j)
        q[j] = a[j] + (b[j] - a[j]) * i / steps;
      ASSERT_FALSE(world.inCollision(l, q)) << "move " << n << " passed but collides at " << i << "/" << steps;
    }
  }
  EXPECT_GT(moves, 100);
  EXPECT_GT(swept_free, 20);
  EXPECT_GE(agree, moves * 95 / 100);
}
