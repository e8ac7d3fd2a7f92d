// Robot models: each xacro model loads through urdfdom and kdl_parser, and its forward
// kinematics matches shared/reference/robot_facts.md.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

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

/// The model's own kinematics (forward, segment frames, Jacobian) against KDL's
/// solvers on the same chain, at random configurations.
void expectKinematicsAsKdl(const ssg::ArmModel& arm, std::uint64_t seed)
{
  KDL::ChainFkSolverPos_recursive fk(arm.chain());
  KDL::ChainJntToJacSolver jac(arm.chain());
  const unsigned n = static_cast<unsigned>(arm.dof());
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Isometry3d> frames;
  const Eigen::Isometry3d root(Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  for (int k = 0; k < 200; ++k)
  {
    const auto q = arm.randomConfiguration(rng);
    KDL::JntArray x(n);
    for (unsigned j = 0; j < n; ++j)
      x(j) = q[j];
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(x, f), 0);
    const Eigen::Isometry3d expected = ssg::toEigen(f);
    EXPECT_TRUE(arm.forward(q).isApprox(expected, 1e-12)) << "configuration " << k;
    arm.segmentFrames(q.data(), root, frames);
    ASSERT_EQ(frames.size(), arm.chain().getNrOfSegments());
    EXPECT_TRUE(frames.back().isApprox(root * expected, 1e-12)) << "configuration " << k;
    KDL::Jacobian kj(n);
    ASSERT_GE(jac.JntToJac(x, kj), 0);
    Eigen::Isometry3d tip;
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    arm.jacobian(q, tip, J);
    EXPECT_LT((J - kj.data).cwiseAbs().maxCoeff(), 1e-12) << "configuration " << k;
  }
}
}  // namespace

TEST(RobotModel, KinematicsMatchKdlSolvers)
{
  const auto movo = load("movo");
  expectKinematicsAsKdl(movo.arm("left_base_link", "left_ee_link"), 1);
  expectKinematicsAsKdl(movo.arm("right_base_link", "right_ee_link"), 2);
  const auto lrmate = load("lrmate200ic");
  expectKinematicsAsKdl(lrmate.arm("base_link", "tool0"), 3);
  expectKinematicsAsKdl(lrmate.arm("base_link", "tool_link"), 6);
  expectKinematicsAsKdl(load("planar_arm", {{"links", "0.3 0.3 0.15"}}).arm("base_link", "tool_link"), 4);

  // A chain by hand with every kind of joint the walk knows, off-axis: a turn about a
  // slanted axis through an offset origin, a slide, a fixed segment, a turn about x.
  KDL::Chain chain;
  const KDL::Vector slant = KDL::Vector(0.3, -0.5, 0.8) / KDL::Vector(0.3, -0.5, 0.8).Norm();
  chain.addSegment(KDL::Segment(KDL::Joint("a", KDL::Vector(0.1, 0.2, 0.0), slant, KDL::Joint::RotAxis),
                                KDL::Frame(KDL::Rotation::RPY(0.1, 0.2, 0.3), KDL::Vector(0.3, 0.0, 0.1))));
  const KDL::Joint slide("b", KDL::Vector(0.0, 0.1, 0.0), KDL::Vector(0, 0, 1), KDL::Joint::TransAxis);
  chain.addSegment(KDL::Segment(slide, KDL::Frame(KDL::Rotation::RPY(-0.4, 0.0, 0.2), KDL::Vector(0.0, 0.2, 0.2))));
  chain.addSegment(KDL::Segment(KDL::Joint("c", KDL::Joint::None), KDL::Frame(KDL::Vector(0.05, 0.0, 0.0))));
  chain.addSegment(KDL::Segment(KDL::Joint("d", KDL::Joint::RotX), KDL::Frame(KDL::Vector(0.0, 0.0, 0.25))));
  std::vector<ssg::JointLimits> limits(3, ssg::JointLimits{-2.0, 2.0, 1.0, false});
  limits[1] = {-0.2, 0.3, 0.1, false};
  expectKinematicsAsKdl(ssg::ArmModel(chain, {"a", "b", "d"}, limits, "root", "tip"), 5);

  // A joint with a scale would move otherwise: refused when the model is made.
  KDL::Chain scaled;
  scaled.addSegment(KDL::Segment(KDL::Joint("s", KDL::Joint::RotZ, 2.0), KDL::Frame(KDL::Vector(0.3, 0, 0))));
  try
  {
    ssg::ArmModel(scaled, {"s"}, {ssg::JointLimits{-1.0, 1.0, 1.0, false}}, "root", "tip");
    ADD_FAILURE() << "a scaled joint was accepted";
  }
  catch (const ssg::ModelError& e)
  {
    EXPECT_NE(std::string(e.what()).find("scale or an offset"), std::string::npos) << e.what();
  }
}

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

TEST(RobotModel, LocalIkGivesUpOnATargetOutOfReach)
{
  // Out of reach, the error levels off far from zero: the solve stops within a few
  // steps of that, not after crawling on for its 100.
  const auto robot = load("movo");
  const auto arm = robot.arm("left_base_link", "left_ee_link");
  std::mt19937_64 rng(9);
  for (int n = 0; n < 20; ++n)
  {
    Eigen::Isometry3d far = arm.forward(arm.randomConfiguration(rng));
    far.translation() = 3.0 * far.translation().normalized();
    std::vector<double> q;
    int iterations = 0;
    EXPECT_FALSE(arm.localIk(arm.randomConfiguration(rng), far, 0.3, q, 100, &iterations));
    EXPECT_LT(iterations, 30) << "target " << n;
    EXPECT_TRUE(std::isfinite(q[0]));
  }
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
