// Robot models: each xacro model loads through urdfdom and kdl_parser, and its forward
// kinematics matches shared/reference/robot_facts.md.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ssg_core/robot_model.h"
#include "test_helpers.h"

namespace
{
ssg::RobotModel load(const std::string& model, const std::map<std::string, std::string>& args = {})
{
  return ssg::RobotModel(ssg::expandXacro(ssg_test::robotsDir() + "/" + model + ".urdf.xacro", args));
}
}  // namespace

TEST(RobotModel, LrMateZeroPoseMatchesFacts)
{
  const auto robot = load("lrmate200ic");
  const auto arm = robot.arm("base_link", "flange");
  ASSERT_EQ(arm.dof(), 6u);
  const std::vector<double> zero(6, 0.0);
  const Eigen::Vector3d flange = arm.forward(zero).translation();
  EXPECT_NEAR(flange.x(), 0.475, 1e-6);
  EXPECT_NEAR(flange.y(), 0.0, 1e-6);
  EXPECT_NEAR(flange.z(), 0.705, 1e-6);
  // Joint origins at the zero pose (derived facts): J2, J3, J4, wrist centre J5.
  const auto frames = arm.jointFrames(zero);
  EXPECT_TRUE(frames[1].translation().isApprox(Eigen::Vector3d(0.075, 0, 0.33), 1e-9));
  EXPECT_TRUE(frames[2].translation().isApprox(Eigen::Vector3d(0.075, 0, 0.63), 1e-9));
  EXPECT_TRUE(frames[3].translation().isApprox(Eigen::Vector3d(0.075, 0, 0.705), 1e-9));
  EXPECT_TRUE(frames[4].translation().isApprox(Eigen::Vector3d(0.395, 0, 0.705), 1e-9));
  // Limits and velocities from the FN URDF.
  EXPECT_NEAR(arm.limits()[1].lower, -1.0472, 1e-9);
  EXPECT_NEAR(arm.limits()[2].upper, 4.0143, 1e-9);
  EXPECT_NEAR(arm.limits()[5].velocity, 12.5664, 1e-9);
  // J1 turns the arm about z: a quarter turn puts the flange on +y.
  std::vector<double> q = zero;
  q[0] = M_PI / 2;
  EXPECT_TRUE(arm.forward(q).translation().isApprox(Eigen::Vector3d(0, 0.475, 0.705), 1e-6));
  // tool0's z axis is the flange's x axis (the approach direction).
  const auto tool0 = robot.arm("base_link", "tool0").forward(zero);
  EXPECT_TRUE(tool0.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-6));
}

TEST(RobotModel, MovoStraightArmToolPoint)
{
  const auto robot = load("movo");
  for (const std::string side : {"left", "right"})
  {
    SCOPED_TRACE(side);
    const auto arm = robot.arm(side + "_base_link", side + "_ee_link");
    ASSERT_EQ(arm.dof(), 7u);
    const std::vector<double> zero(7, 0.0);
    EXPECT_NEAR(arm.forward(zero).translation().norm(), 1.166, 1e-3);
    EXPECT_NEAR(arm.limits()[1].upper, 2.238, 1e-9);
    EXPECT_NEAR(arm.limits()[3].upper, 2.809, 1e-9);
    EXPECT_NEAR(arm.limits()[5].upper, 2.78, 1e-9);
    EXPECT_NEAR(arm.limits()[6].velocity, 0.921533845, 1e-9);
    // The shoulder-lift axis sits 0.18125 m from the arm base (derived facts).
    EXPECT_NEAR(arm.jointFrames(zero)[1].translation().norm(), 0.18125, 1e-6);
  }
}

TEST(RobotModel, JacobianMatchesFiniteDifferencesAndLocalIkConverges)
{
  const auto robot = load("movo");
  const auto arm = robot.arm("left_base_link", "left_ee_link");
  std::mt19937_64 rng(5);
  int converged = 0;
  for (int n = 0; n < 50; ++n)
  {
    const auto q = arm.randomConfiguration(rng);
    Eigen::Isometry3d tip;
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    arm.jacobian(q, tip, J);
    ASSERT_EQ(J.cols(), 7);
    EXPECT_TRUE(tip.isApprox(arm.forward(q), 1e-12));
    for (int j = 0; j < 7; ++j)
    {
      auto qp = q, qm = q;
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      const Eigen::Isometry3d fp = arm.forward(qp), fm = arm.forward(qm);
      const Eigen::Vector3d v = (fp.translation() - fm.translation()) / 2e-6;
      const Eigen::AngleAxisd turn(fp.linear() * fm.linear().transpose());
      const Eigen::Vector3d w = turn.axis() * turn.angle() / 2e-6;
      EXPECT_LT((J.col(j).head<3>() - v).norm(), 1e-6) << "joint " << j;
      EXPECT_LT((J.col(j).tail<3>() - w).norm(), 1e-6) << "joint " << j;
    }
    // From a seed 0.2 rad away, one local solve reaches the pose.
    auto seed = q;
    for (double& v : seed)
      v += std::uniform_real_distribution<double>(-0.2, 0.2)(rng);
    std::vector<double> sol;
    if (arm.localIk(seed, tip, 0.3, sol))
    {
      ++converged;
      const Eigen::Isometry3d reached = arm.forward(sol);
      EXPECT_LT((reached.translation() - tip.translation()).norm(), 1e-6);
      EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * tip.linear()).angle(), 1e-5);
    }
  }
  EXPECT_GE(converged, 45);
}

TEST(RobotModel, MovoArmMountsAndForwardPointingArms)
{
  const auto robot = load("movo");
  for (double q_lin : {0.0, 0.35, 0.472})
    for (const auto& [side, y] : {std::pair<std::string, double>{"left", 0.13335}, {"right", -0.13335}})
    {
      SCOPED_TRACE(side + " at torso " + std::to_string(q_lin));
      const auto mount = robot.linkPose(side + "_base_link", {{"linear_joint", q_lin}});
      EXPECT_NEAR(mount.translation().x(), 0.10324, 1e-4);
      EXPECT_NEAR(mount.translation().y(), y, 1e-6);
      EXPECT_NEAR(mount.translation().z(), 0.75007 + q_lin, 1e-4);
      // Arm z -> base +x; arm x -> base -y; arm y -> base -z.
      EXPECT_TRUE(mount.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-5));
      EXPECT_TRUE(mount.linear().col(0).isApprox(-Eigen::Vector3d::UnitY(), 1e-5));
      EXPECT_TRUE(mount.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ(), 1e-5));
      // At q = 0 the arm points straight forward: the tool point is ~1.166 m ahead.
      const auto arm = robot.arm(side + "_base_link", side + "_ee_link");
      const Eigen::Vector3d tool = mount * arm.forward(std::vector<double>(7, 0.0)).translation();
      EXPECT_NEAR(tool.x(), 0.10324 + 1.166, 2e-3);
      EXPECT_NEAR(tool.y(), y, 0.015);
      EXPECT_NEAR(tool.z(), 0.75007 + q_lin, 0.015);
    }
  EXPECT_TRUE(robot.hasJoint("linear_joint"));
  EXPECT_TRUE(robot.hasLink("kinect_optical_frame"));
}

TEST(RobotModel, PlanarArms)
{
  const auto one = load("planar_arm", {{"links", "0.3"}});
  const auto a1 = one.arm("base_link", "tool_link");
  ASSERT_EQ(a1.dof(), 1u);
  EXPECT_TRUE(a1.forward({0.0}).translation().isApprox(Eigen::Vector3d(0.3, 0, 0), 1e-9));
  EXPECT_TRUE(a1.forward({M_PI / 2}).translation().isApprox(Eigen::Vector3d(0, 0.3, 0), 1e-9));
  EXPECT_NEAR(a1.limits()[0].lower, -M_PI, 1e-9);
  EXPECT_NEAR(a1.limits()[0].upper, M_PI, 1e-9);

  const auto three = load("planar_arm", {{"links", "0.3 0.3 0.15"}});
  const auto a3 = three.arm("base_link", "tool_link");
  ASSERT_EQ(a3.dof(), 3u);
  EXPECT_TRUE(a3.forward({0, 0, 0}).translation().isApprox(Eigen::Vector3d(0.75, 0, 0), 1e-9));
  const Eigen::Vector3d bent = a3.forward({M_PI / 2, -M_PI / 2, 0}).translation();
  EXPECT_TRUE(bent.isApprox(Eigen::Vector3d(0.45, 0.3, 0), 1e-9)) << bent.transpose();
  EXPECT_TRUE(a3.withinLimits({3.0, -3.0, 0.0}));
  EXPECT_FALSE(a3.withinLimits({3.2, 0.0, 0.0}));
}

TEST(RobotModel, ErrorsNameWhatIsWrong)
{
  EXPECT_THROW(ssg::RobotModel("<robot name='x'><link name="), ssg::ModelError);
  const auto robot = load("planar_arm");
  try
  {
    robot.arm("base_link", "hand");
    FAIL() << "expected a ModelError";
  }
  catch (const ssg::ModelError& e)
  {
    EXPECT_NE(std::string(e.what()).find("no link 'hand'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ssg::expandXacro(ssg_test::robotsDir() + "/nothing.urdf.xacro", {}), ssg::ModelError);
}
