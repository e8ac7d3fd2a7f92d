// Reach models: the sphere from the chain and the sampled, cached reach volume.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "ssg_core/reach.h"
#include "test_helpers.h"

namespace
{
ssg::ArmModel arm(const std::string& model, const std::string& root, const std::string& tip,
                  const std::map<std::string, std::string>& args = {})
{
  return ssg::RobotModel(ssg::expandXacro(ssg_test::robotsDir() + "/" + model + ".urdf.xacro", args)).arm(root, tip);
}
}  // namespace

TEST(ReachSphere, PlanarArmsReachTheSumOfTheirLinks)
{
  const auto s1 = ssg::reachSphere(arm("planar_arm", "base_link", "tool_link", {{"links", "0.3"}}));
  EXPECT_NEAR(s1.radius, 0.3, 1e-9);
  EXPECT_TRUE(s1.center.isZero(1e-12));
  const auto s3 = ssg::reachSphere(arm("planar_arm", "base_link", "tool_link", {{"links", "0.3 0.3 0.15"}}));
  EXPECT_NEAR(s3.radius, 0.75, 1e-9);
  EXPECT_TRUE(s3.center.isZero(1e-12));
}

TEST(ReachSphere, InnerRadiusBoundsTheToolFromBelow)
{
  // A single link reaches its circle only; 0.5 and 0.1 m links no nearer than 0.4 m;
  // 0.3 0.3 0.15 m folds back onto the centre.
  for (const auto& [links, inner] : std::vector<std::pair<std::string, double>>{
           {"0.3", 0.3}, {"0.5 0.1", 0.4}, {"0.3 0.3 0.15", 0.0}})
  {
    SCOPED_TRACE(links);
    const auto a = arm("planar_arm", "base_link", "tool_link", {{"links", links}});
    const auto s = ssg::reachSphere(a);
    EXPECT_NEAR(s.inner, inner, 1e-9);
    // Every configuration's tool point lies between the two radii, and a bound above 0
    // is reached: some come within 1 mm of it.
    std::mt19937_64 rng(3);
    double nearest = 1e9;
    for (int k = 0; k < 20000; ++k)
    {
      std::vector<double> q;
      for (const auto& l : a.limits())
        q.push_back(std::uniform_real_distribution<double>(l.lower, l.upper)(rng));
      const double d = (a.forward(q).translation() - s.center).norm();
      EXPECT_GE(d, s.inner - 1e-9);
      EXPECT_LE(d, s.radius + 1e-9);
      nearest = std::min(nearest, d);
    }
    if (s.inner > 0.0)
    {
      EXPECT_LT(nearest, s.inner + 1e-3);
    }
  }
  // A spatial arm's chain folds onto itself: no inner bound.
  EXPECT_NEAR(ssg::reachSphere(arm("movo", "left_base_link", "left_ee_link")).inner, 0.0, 1e-9);
}

TEST(ReachSphere, JacoFromTheShoulder)
{
  const auto a = arm("movo", "left_base_link", "left_ee_link");
  const auto s = ssg::reachSphere(a);
  // Centre on the pan axis at the shoulder lift; radius the straight chain from there.
  EXPECT_NEAR(s.center.norm(), 0.18125, 1e-6);
  // The straight arm reaches 1.166 - 0.18125 m from there (robot_facts 1b); the chain
  // sum is an upper bound within a millimetre of it.
  const double straight = (a.forward(std::vector<double>(7, 0.0)).translation() - s.center).norm();
  EXPECT_NEAR(straight, 1.166 - 0.18125, 1e-3);
  EXPECT_GE(s.radius, straight - 1e-9);
  EXPECT_LE(s.radius, straight + 1e-3);
  // No configuration reaches beyond the sphere.
  std::mt19937_64 rng(7);
  for (int k = 0; k < 2000; ++k)
  {
    std::vector<double> q;
    for (const auto& l : a.limits())
      q.push_back(std::uniform_real_distribution<double>(l.lower, l.upper)(rng));
    EXPECT_LE((a.forward(q).translation() - s.center).norm(), s.radius + 1e-9);
  }
}

TEST(ReachSphere, LrMateSkipsTheWristRolls)
{
  const auto a = arm("lrmate200ic", "base_link", "tool_link");
  const auto s = ssg::reachSphere(a);
  EXPECT_TRUE(s.center.isApprox(Eigen::Vector3d(0, 0, 0.33), 1e-9));
  // J1 axis -> J2 (0.075), J2 -> J3 (0.3), J3 -> wrist centre (0.3287), then the flange
  // (0.08) and the tool (0.12) along the last axis.
  const double expected = 0.075 + 0.3 + std::hypot(0.075, 0.32) + 0.08 + 0.12;
  EXPECT_NEAR(s.radius, expected, 1e-6);
}

TEST(ReachVolume, SamplesStayInTheSphereAndCacheRoundTrips)
{
  const auto a = arm("planar_arm", "base_link", "tool_link", {{"links", "0.3 0.3 0.15"}});
  const auto sphere = ssg::reachSphere(a);
  ssg::ReachVolumeOptions o;
  o.voxel_size = 0.05;
  o.samples = 20000;
  o.cache_dir = ssg_test::tempDir() + "/reach_cache";
  const auto v = ssg::reachVolume(a, "planar3", o);
  ASSERT_FALSE(v->voxels.empty());
  for (auto k : v->voxels)
  {
    const Eigen::Vector3d c = ssg::voxelCenter(k, o.voxel_size);
    EXPECT_LE((c - sphere.center).norm(), sphere.radius + o.voxel_size);
    EXPECT_NEAR(c.z(), 0.5 * o.voxel_size, 1e-9);  // a planar arm stays in z = 0
  }
  // The disc of radius 0.75 holds about pi 15^2 = 707 voxels of 5 cm.
  EXPECT_GT(v->voxels.size(), 550u);
  EXPECT_LT(v->voxels.size(), 800u);
  EXPECT_TRUE(v->contains(ssg::voxelKey(Eigen::Vector3d(0.5, 0.2, 0.0), o.voxel_size)));
  EXPECT_FALSE(v->contains(ssg::voxelKey(Eigen::Vector3d(0.9, 0.0, 0.0), o.voxel_size)));

  ASSERT_EQ(std::distance(std::filesystem::directory_iterator(o.cache_dir), {}), 1);
  const auto again = ssg::reachVolume(a, "planar3", o);
  EXPECT_EQ(again->voxels, v->voxels);
  // Another model key is another cache entry.
  ssg::reachVolume(a, "planar3-other", o);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(o.cache_dir), {}), 2);
  // A damaged cache file is sampled again.
  for (const auto& f : std::filesystem::directory_iterator(o.cache_dir))
    std::ofstream(f.path(), std::ios::trunc) << "junk";
  EXPECT_EQ(ssg::reachVolume(a, "planar3", o)->voxels, v->voxels);
}

TEST(ReachVolume, VoxelKeysRoundTrip)
{
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.01, -0.02, 0.03), Eigen::Vector3d(-3.2, 4.4, -0.01)})
  {
    const auto k = ssg::voxelKey(p, 0.05);
    EXPECT_LE((ssg::voxelCenter(k, 0.05) - p).cwiseAbs().maxCoeff(), 0.025 + 1e-12);
  }
}
