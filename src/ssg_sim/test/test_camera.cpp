// The simulated depth cameras: the batched ray casts agree with Bullet's own ray test;
// a box at a known distance gives points at that depth within the noise, where the
// pinhole puts it, in the optical frame of REP 103; the range and bad specs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ssg_sim/camera.h"
#include "ssg_sim/sim_world.h"
#include "sim_test_helpers.h"

namespace
{
using ssg_sim_test::world;

ssg::BodySpec box(const std::string& name, const Eigen::Vector3d& at, double size)
{
  ssg::BodySpec b;
  b.name = name;
  b.shape = ssg::Shape{ssg::Shape::BOX, {size, size, size}};
  b.pose = Eigen::Isometry3d(Eigen::Translation3d(at));
  return b;
}
}  // namespace

// Rays from the MOVO's head camera and from random free points, against
// btCollisionWorld::rayTest one by one.
TEST(Camera, RayCastsAgreeWithBulletsRayTest)
{
  const ssg::World& w = world("movo_two_tables");
  ssg_sim::SimWorld sim(w);
  ssg_sim::DepthCamera cam(sim, w.scene().cameras.at(0));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0, hits = 0;
  for (int trial = 0; trial < 40; ++trial)
  {
    const Eigen::Vector3d origin =
        trial == 0 ? Eigen::Vector3d(cam.pose().translation()) : Eigen::Vector3d(1.5 + u(rng), 1.0 + 0.5 * u(rng), 1.6);
    std::vector<Eigen::Vector3f> dirs;
    for (int k = 0; k < 200; ++k)
      dirs.push_back(Eigen::Vector3f(u(rng), u(rng), u(rng) - 0.5).normalized());
    std::vector<float> hit;
    sim.castRays(origin, dirs, 0.0, 5.0, hit);
    for (std::size_t k = 0; k < dirs.size(); ++k)
    {
      const double ref = sim.firstHit(origin, dirs[k].cast<double>(), 5.0);
      ++compared;
      if (std::isnan(ref) || std::isnan(hit[k]))
      {
        EXPECT_EQ(std::isnan(ref), std::isnan(hit[k])) << "trial " << trial << " ray " << k << ": " << ref << " vs "
                                                       << hit[k];
        continue;
      }
      ++hits;
      EXPECT_NEAR(hit[k], ref, 1.5e-3) << "trial " << trial << " ray " << k;  // (Bullet's convex cast is approximate)
    }
  }
  EXPECT_GT(hits, compared / 10);
}

// The planar six-arm scene's overhead camera (2 m up, looking down, 2 mm noise) over a
// 20 cm box whose top is 0.9 m below it, and a small box off to the optical x axis.
TEST(Camera, ABoxAtAKnownDistanceIsSeenAtThatDepth)
{
  const ssg::World& w = world("planar_6arm");
  ssg_sim::SimWorld sim(w);
  const ssg::CameraSpec& spec = w.scene().cameras.at(0);
  ssg_sim::DepthCamera cam(sim, spec, 7);
  const Eigen::Isometry3d T = cam.pose();
  const Eigen::Vector3d z_axis = T.linear().col(2), x_axis = T.linear().col(0);
  ASSERT_NEAR(z_axis.z(), -1.0, 1e-9);  // looking down
  sim.addObstacle(box("target", T.translation() + 1.0 * z_axis, 0.2));              // top 0.9 m away
  sim.addObstacle(box("marker", T.translation() + 1.5 * z_axis + 0.4 * x_axis, 0.1));  // right of centre
  const ssg_sim::DepthCloud& c = cam.capture();
  ASSERT_EQ(c.width, spec.width);
  ASSERT_EQ(c.height, spec.height);
  ASSERT_EQ(c.xyz.size(), static_cast<std::size_t>(3 * spec.width * spec.height));
  const auto at = [&](int u, int v) { return &c.xyz[3 * (static_cast<std::size_t>(v) * c.width + u)]; };
  // the box's top fills the middle of the image, at 0.9 m within the noise
  const double f = cam.focal(), half = 0.1 * f / 0.9;  // the top's half width in pixels
  int n = 0;
  double sum = 0.0, worst = 0.0;
  for (int v = c.height / 2 - static_cast<int>(0.8 * half); v <= c.height / 2 + static_cast<int>(0.8 * half); ++v)
    for (int u = c.width / 2 - static_cast<int>(0.8 * half); u <= c.width / 2 + static_cast<int>(0.8 * half); ++u)
    {
      const float* p = at(u, v);
      ASSERT_FALSE(std::isnan(p[2])) << u << " " << v;
      sum += p[2];
      worst = std::max(worst, std::abs(p[2] - 0.9));
      ++n;
      // the point is on the pixel's ray: x = (u - cx) z / f, y = (v - cy) z / f
      EXPECT_NEAR(p[0], (u - 0.5 * (c.width - 1)) * p[2] / f, 1e-4);
      EXPECT_NEAR(p[1], (v - 0.5 * (c.height - 1)) * p[2] / f, 1e-4);
    }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(sum / n, 0.9, 0.001);               // the mean: the noise has no bias
  EXPECT_LT(worst, 5.0 * spec.noise);              // each within 5 sigma
  EXPECT_GT(worst, 0.5 * spec.noise);              // and there is noise
  // the small box: on the optical x axis (right of centre, REP 103), 1.45 m down
  const int u_marker = static_cast<int>(std::lround(0.5 * (c.width - 1) + 0.4 * f / 1.45)), v_mid = c.height / 2;
  ASSERT_LT(u_marker, c.width);
  EXPECT_NEAR(at(u_marker, v_mid)[2], 1.45, 5.0 * spec.noise);
  EXPECT_NEAR(at(u_marker, v_mid)[0], 0.4, 0.02);
  // in the world, the box top's points lie on its plane
  const float* centre = at(c.width / 2, c.height / 2);
  const Eigen::Vector3d p_world = T * Eigen::Vector3d(centre[0], centre[1], centre[2]);
  EXPECT_NEAR(p_world.z(), T.translation().z() - 0.9, 5.0 * spec.noise);
  // nothing nearer than the range: a box 0.1 m in front of the lens is not seen, and it
  // hides what is behind it
  const int seen_before = c.valid;
  sim.addObstacle(box("too_near", T.translation() + 0.15 * z_axis, 0.1));
  const ssg_sim::DepthCloud& c2 = cam.capture();  // (the same cloud, taken again)
  const float* hidden = &c2.xyz[3 * (static_cast<std::size_t>(c2.height / 2) * c2.width + c2.width / 2)];
  EXPECT_TRUE(std::isnan(hidden[2]));
  EXPECT_LT(c2.valid, seen_before);
}

TEST(Camera, BadSpecsAreRefused)
{
  const ssg::World& w = world("planar_6arm");
  ssg_sim::SimWorld sim(w);
  ssg::CameraSpec good = w.scene().cameras.at(0);
  const auto refused = [&](ssg::CameraSpec s, const std::string& says) {
    try
    {
      ssg_sim::DepthCamera cam(sim, s);
      ADD_FAILURE() << "accepted: " << says;
    }
    catch (const ssg_sim::SimError& e)
    {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  ssg::CameraSpec s = good;
  s.width = 0;
  refused(s, "width and height");
  s = good;
  s.fov = 3.5;
  refused(s, "fov");
  s = good;
  s.range_max = s.range_min;
  refused(s, "range");
  s = good;
  s.noise = -1.0;
  refused(s, "noise");
  s = good;
  s.parent = "r1/no_link";
  refused(s, "no_link");
}
