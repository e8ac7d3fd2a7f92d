// The simulated world against the planner's models: link poses as KDL gives them, the
// motors tracking and holding, objects at rest on their tables, grippers that hold
// only what they touch, contacts named, disturbances carried out.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "ssg_sim/sim_world.h"
#include "ssg_sim/trajectory.h"
#include "sim_test_helpers.h"

namespace
{
using ssg_sim_test::world;

double angle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b)
{
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

/// Arm @p a's joint values now.
std::vector<double> armQ(const ssg_sim::SimWorld& sim, std::size_t a)
{
  const auto q = sim.jointPositions();
  std::vector<double> out;
  for (int j : sim.armJoints(a))
    out.push_back(q[j]);
  return out;
}
}  // namespace

// Every arm's tool point where the planner's kinematics put it, at random
// configurations, on the MOVO (a prismatic torso, fixed joints merged) and the FANUCs.
TEST(SimWorld, ToolPosesMatchThePlannersKinematics)
{
  for (const std::string name : {"movo_two_tables", "grocery_four_arms", "planar_6arm"})
  {
    const ssg::World& w = world(name);
    ssg_sim::SimWorld sim(w);
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 20; ++trial)
      for (std::size_t a = 0; a < w.arms().size(); ++a)
      {
        const auto& wa = w.arms()[a];
        const auto q = wa.chain->randomConfiguration(rng);
        for (std::size_t i = 0; i < q.size(); ++i)
          sim.resetJoint(sim.armJoints(a)[i], q[i]);
        const auto& rs = w.scene().robots[wa.robot];
        const Eigen::Isometry3d expected = w.armPose(a, rs.base_pose) * wa.chain->forward(q);
        const Eigen::Isometry3d got = sim.linkPose(rs.name + "/" + rs.arms[wa.arm].tip);
        ASSERT_LT((got.translation() - expected.translation()).norm(), 1e-9) << name << " " << wa.id;
        ASSERT_LT(angle(got, expected), 1e-9) << name << " " << wa.id;
      }
  }
}

TEST(SimWorld, JointNamesAreUniqueAcrossRobots)
{
  ssg_sim::SimWorld sim(world("grocery_four_arms"));
  std::set<std::string> names(sim.jointNames().begin(), sim.jointNames().end());
  EXPECT_EQ(names.size(), sim.jointNames().size());
  EXPECT_GE(sim.jointIndex("fanuc_a/joint_1"), 0);
  EXPECT_GE(sim.jointIndex("fanuc_b/joint_1"), 0);
  EXPECT_GE(sim.jointIndex("movo/left_gripper_finger1_joint"), 0);
  EXPECT_EQ(sim.jointIndex("joint_1"), -1);
}

// The arms hold their home configuration, and follow a moving target.
TEST(SimWorld, MotorsHoldAndTrack)
{
  const ssg::World& w = world("movo_two_tables");
  ssg_sim::SimWorld sim(w);
  const auto home = armQ(sim, 0);
  sim.step(500);  // 1 s
  const auto held = armQ(sim, 0);
  for (std::size_t i = 0; i < home.size(); ++i)
    EXPECT_NEAR(held[i], home[i], 2e-3) << i;

  // a ramp of 0.3 rad on every joint over 1.5 s, then 0.5 s to settle
  const double dq = 0.3, T = 1.5;
  double worst = 0.0;
  const int steps = static_cast<int>(2.0 / sim.options().step);
  for (int s = 0; s < steps; ++s)
  {
    const double t = s * sim.options().step, f = std::min(1.0, t / T);
    for (std::size_t i = 0; i < home.size(); ++i)
      sim.setJointTarget(sim.armJoints(0)[i], home[i] + f * dq, t < T ? dq / T : 0.0);
    sim.step();
    const auto q = armQ(sim, 0);
    for (std::size_t i = 0; i < home.size(); ++i)
      worst = std::max(worst, std::abs(q[i] - (home[i] + std::min(1.0, (t + sim.options().step) / T) * dq)));
  }
  EXPECT_LT(worst, 0.02);
  const auto end = armQ(sim, 0);
  for (std::size_t i = 0; i < home.size(); ++i)
    EXPECT_NEAR(end[i], home[i] + dq, 2e-3) << i;
}

TEST(SimWorld, ObjectsRestOnTheirTables)
{
  const ssg::World& w = world("movo_two_tables");
  ssg_sim::SimWorld sim(w);
  const Eigen::Isometry3d start = sim.bodyPose("pringles");
  sim.step(1000);
  const Eigen::Isometry3d end = sim.bodyPose("pringles");
  EXPECT_LT((end.translation() - start.translation()).norm(), 3e-3);
  EXPECT_LT(angle(start, end), 0.02);

  // taken off the table, it falls to the floor... which is not there: it falls on
  sim.moveObject("pringles", Eigen::Isometry3d(Eigen::Translation3d(2.0, 2.0, 1.0)));
  sim.step(250);
  EXPECT_LT(sim.bodyPose("pringles").translation().z(), 1.0 - 0.5 * 9.81 * 0.25 + 0.02);
}

// The gripper holds the object only while it touches it; held, the object goes where
// the gripper goes; released, it falls.
TEST(SimWorld, GripperHoldsOnlyWhatItTouches)
{
  const ssg::World& w = world("movo_two_tables");
  ssg_sim::SimWorld sim(w);
  const int left = sim.armIndex("movo/left");
  ASSERT_GE(left, 0);
  EXPECT_TRUE(sim.touchedObject(left).empty());
  EXPECT_THROW(sim.attach(left, "pringles"), ssg_sim::SimError);
  EXPECT_THROW(sim.attach(left, "no_such_object"), ssg_sim::SimError);
  ASSERT_EQ(sim.gripper(left).finger_joints.size(), 1u);  // finger1; fingers 2 and 3 follow it

  // the object where the fingers close: near the tool point, 3 cm out along the approach
  const Eigen::Isometry3d tool = sim.linkPose("movo/left_ee_link");
  Eigen::Isometry3d at = tool * Eigen::Translation3d(0.02, 0.0, 0.0);
  sim.moveObject("pringles", at);
  sim.setFingers(left, 1.0);
  for (int s = 0; s < 500 && sim.touchedObject(left).empty(); ++s)
    sim.step();
  ASSERT_EQ(sim.touchedObject(left), "pringles");
  sim.attach(left, "pringles");
  EXPECT_EQ(sim.gripper(left).held, "pringles");
  EXPECT_THROW(sim.attach(left, "pringles"), ssg_sim::SimError);
  const Eigen::Isometry3d rel = sim.linkPose("movo/left_ee_link").inverse() * sim.bodyPose("pringles");

  // move the arm's first joint by 0.4 rad over a second: the object keeps its place in the hand
  const auto q0 = armQ(sim, left);
  double worst = 0.0;
  for (int s = 0; s < 750; ++s)
  {
    const double f = std::min(1.0, s / 500.0);
    sim.setJointTarget(sim.armJoints(left)[0], q0[0] + 0.4 * f, s < 500 ? 0.4 : 0.0);
    sim.step();
    const Eigen::Isometry3d now = sim.linkPose("movo/left_ee_link").inverse() * sim.bodyPose("pringles");
    worst = std::max(worst, (now.translation() - rel.translation()).norm());
  }
  EXPECT_LT(worst, 2e-3);
  EXPECT_GT((sim.linkPose("movo/left_ee_link").translation() - tool.translation()).norm(), 0.05);

  sim.release(left);
  sim.setFingers(left, 0.0);
  EXPECT_TRUE(sim.gripper(left).held.empty());
  const double z = sim.bodyPose("pringles").translation().z();
  sim.step(200);
  EXPECT_LT(sim.bodyPose("pringles").translation().z(), z - 0.05);
}

// A box put into an arm is named in the contacts, with the link it touches.
TEST(SimWorld, ContactsNameTheLinksAndBodies)
{
  const ssg::World& w = world("grocery_four_arms");
  ssg_sim::SimWorld sim(w);
  sim.step(10);
  for (const auto& c : sim.contacts())
  {
    EXPECT_FALSE(c.a.rfind("fanuc_a/", 0) == 0 || c.b.rfind("fanuc_a/", 0) == 0) << c.a << " " << c.b;
  }
  ssg::BodySpec box;
  box.name = "intruder";
  box.shape.type = ssg::Shape::BOX;
  box.shape.dimensions = {0.1, 0.1, 0.1};
  box.pose = Eigen::Isometry3d(Eigen::Translation3d(sim.linkPose("fanuc_a/link_2").translation()));
  sim.addObstacle(box);
  EXPECT_THROW(sim.addObstacle(box), ssg_sim::SimError);
  sim.step(2);
  bool seen = false;
  for (const auto& c : sim.contacts())
    if ((c.a == "intruder" && c.b.rfind("fanuc_a/", 0) == 0) || (c.b == "intruder" && c.a.rfind("fanuc_a/", 0) == 0))
      seen = true;
  EXPECT_TRUE(seen);
  sim.removeObstacle("intruder");
  EXPECT_THROW(sim.removeObstacle("intruder"), ssg_sim::SimError);
  EXPECT_THROW(sim.bodyPose("intruder"), ssg_sim::SimError);
}

// The scene's scripted disturbances: the MOVO drives to its new pose, a box falls in.
TEST(SimWorld, DisturbancesMoveBasesAndAddObstacles)
{
  const ssg::World& w = world("grocery_four_arms");
  ssg_sim::SimWorld sim(w);
  ASSERT_FALSE(w.scene().disturbances.empty());
  const int movo = sim.robotIndex("movo");
  const Eigen::Isometry3d before = sim.linkPose("movo/left_ee_link");
  const Eigen::Isometry3d base0 = sim.basePose(movo);
  for (const auto& d : w.scene().disturbances)
    sim.apply(d);
  // The base drives there at SimOptions::base_speed (0.2 m/s), not at once.
  ASSERT_TRUE(sim.baseDriving(static_cast<std::size_t>(movo)));
  sim.step(50);  // 0.1 s
  const double went = (sim.basePose(movo).translation() - base0.translation()).norm();
  EXPECT_GT(went, 0.0);
  EXPECT_LT(went, 0.2 * 0.1 + 1e-6);
  for (int k = 0; k < 10000 && sim.baseDriving(static_cast<std::size_t>(movo)); ++k)
    sim.step(50);
  EXPECT_FALSE(sim.baseDriving(static_cast<std::size_t>(movo)));
  for (const auto& d : w.scene().disturbances)
  {
    if (d.action == ssg::DisturbanceSpec::MOVE_BASE)
    {
      EXPECT_LT((sim.basePose(movo).translation() - d.pose.translation()).norm(), 1e-9);
      EXPECT_LT(Eigen::AngleAxisd(sim.basePose(movo).linear().transpose() * d.pose.linear()).angle(), 1e-6);
      EXPECT_GT((sim.linkPose("movo/left_ee_link").translation() - before.translation()).norm(), 0.01);
    }
    if (d.action == ssg::DisturbanceSpec::ADD_OBSTACLE)
    {
      EXPECT_NO_THROW(sim.bodyPose(d.body->name));
    }
  }
  EXPECT_THROW(sim.linkPose("movo/no_link"), ssg_sim::SimError);
  EXPECT_THROW(sim.linkPose("nobody/base_link"), ssg_sim::SimError);
}

namespace
{
/// Arm @p arm from where it is by @p dq on every joint over @p T seconds, in @p n points.
ssg_sim::Trajectory ramp(const ssg_sim::SimWorld& sim, std::size_t arm, double dq, double T, int n)
{
  ssg_sim::Trajectory tr;
  const auto q0 = armQ(sim, arm);
  for (int j : sim.armJoints(arm))
    tr.joint_names.push_back(sim.jointNames()[j]);
  for (int p = 1; p <= n; ++p)
  {
    tr.t.push_back(T * p / n);
    tr.q.emplace_back();
    for (double q : q0)
      tr.q.back().push_back(q + dq * p / n);
  }
  return tr;
}

ssg_sim::ExecStatus execute(ssg_sim::SimWorld& sim, std::size_t arm, const ssg_sim::Trajectory& tr)
{
  const auto checked = ssg_sim::checkTrajectory(sim, arm, tr);
  if (checked.code != ssg_sim::ExecCode::SUCCESSFUL)
    return checked;
  ssg_sim::TrajectoryFollower f(sim, arm, tr);
  while (!f.update())
    sim.step();
  return f.status();
}
}  // namespace

TEST(Trajectory, FollowedToTheLastPoint)
{
  ssg_sim::SimWorld sim(world("movo_two_tables"));
  const auto tr = ramp(sim, 0, 0.3, 2.0, 4);
  const auto st = execute(sim, 0, tr);
  EXPECT_EQ(st.code, ssg_sim::ExecCode::SUCCESSFUL) << st.message;
  const auto q = armQ(sim, 0);
  for (std::size_t i = 0; i < q.size(); ++i)
    EXPECT_NEAR(q[i], tr.q.back()[i], 0.02);
  EXPECT_NEAR(sim.time(), 2.0, 0.5);
}

TEST(Trajectory, BadTrajectoriesAreRefusedWithTheirCode)
{
  using ssg_sim::ExecCode;
  ssg_sim::SimWorld sim(world("movo_two_tables"));
  const auto good = ramp(sim, 0, 0.2, 2.0, 4);
  auto code = [&](const ssg_sim::Trajectory& t) { return ssg_sim::checkTrajectory(sim, 0, t).code; };
  EXPECT_EQ(code(good), ExecCode::SUCCESSFUL);

  auto t = good;
  t.joint_names[0] = "movo/no_such_joint";
  EXPECT_EQ(code(t), ExecCode::INVALID_JOINTS);
  t = good;
  t.joint_names[0] = t.joint_names[1];
  EXPECT_EQ(code(t), ExecCode::INVALID_JOINTS);
  t = good;
  t.joint_names[0] = sim.jointNames()[sim.armJoints(1)[0]];  // the other arm's
  EXPECT_EQ(code(t), ExecCode::INVALID_JOINTS);
  t = good;
  t.t.clear();
  t.q.clear();
  EXPECT_EQ(code(t), ExecCode::INVALID_GOAL);
  t = good;
  t.q[2][3] = std::nan("");
  EXPECT_EQ(code(t), ExecCode::INVALID_GOAL);
  t = good;
  t.t[2] = t.t[1];
  EXPECT_EQ(code(t), ExecCode::INVALID_GOAL);
  t = good;
  t.q[3][0] += 1.0;  // 1 rad in 0.5 s: beyond 0.69 rad/s
  EXPECT_EQ(code(t), ExecCode::INVALID_GOAL);
  t = good;
  t.t[0] = 0.0;
  t.q[0][0] += 0.5;  // starts away from where the arm is
  EXPECT_EQ(code(t), ExecCode::INVALID_GOAL);
  t = good;
  t.q[1].pop_back();
  EXPECT_EQ(code(t), ExecCode::INVALID_GOAL);
  // the sim runs on after all that
  const double before = sim.time();
  sim.step(10);
  EXPECT_GT(sim.time(), before);
}

// An arm driven into a box stops with COLLISION, where it touched it.
TEST(Trajectory, ACollisionAbortsTheMotion)
{
  const ssg::World& w = world("grocery_four_arms");
  ssg_sim::SimWorld sim(w);
  const int a = sim.armIndex("fanuc_a/arm");
  const int j1 = sim.armJoints(a)[0];
  const double q1 = sim.jointPositions()[j1];
  sim.resetJoint(j1, q1 + 0.8);
  ssg::BodySpec box;
  box.name = "in_the_way";
  box.shape.type = ssg::Shape::BOX;
  box.shape.dimensions = {0.1, 0.1, 0.1};
  box.pose = Eigen::Isometry3d(Eigen::Translation3d(sim.linkPose("fanuc_a/tool_link").translation()));
  sim.resetJoint(j1, q1);
  sim.addObstacle(box);
  auto tr = ramp(sim, a, 0.0, 2.0, 2);
  tr.q.back()[0] = q1 + 1.0;
  const auto st = execute(sim, a, tr);
  EXPECT_EQ(st.code, ssg_sim::ExecCode::COLLISION) << st.message;
  EXPECT_NE(st.message.find("in_the_way"), std::string::npos) << st.message;
  EXPECT_LT(sim.jointPositions()[j1], q1 + 0.9);
}
