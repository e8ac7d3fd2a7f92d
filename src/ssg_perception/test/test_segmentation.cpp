// Segmentation against the simulator's ground truth: the MOVO head Kinect's cloud (the
// head turned to the tables), the robot's own points removed by its links' shapes; each
// thesis object found with its shape class, its position within 1.5 cm and its
// dimensions within 1 cm, and nothing invented from the robot's arms.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "ssg_perception/segmentation.h"
#include "ssg_sim/camera.h"
#include "ssg_sim/sim_world.h"

namespace
{
const ssg::World& world(const std::string& name)
{
  static std::map<std::string, ssg::World> worlds;
  auto it = worlds.find(name);
  if (it == worlds.end())
  {
    ssg::WorldOptions o;
    o.robots_dir = std::string(SSG_TOP) + "/config/robots";
    it = worlds.emplace(name, ssg::World::load(std::string(SSG_TOP) + "/config/scenes/" + name + ".yaml", o)).first;
  }
  return it->second;
}

/// The cloud of the scene's camera @p k (at the robots' poses of @p sim) in the world frame.
std::vector<Eigen::Vector3f> cameraCloud(ssg_sim::SimWorld& sim, std::size_t k)
{
  sim.step(1);
  ssg_sim::DepthCamera cam(sim, sim.world().scene().cameras.at(k), 3);
  return cam.capture().worldPoints();
}

/// The head's camera cloud in the world frame, its head at @p pan and @p tilt.
std::vector<Eigen::Vector3f> headCloud(ssg_sim::SimWorld& sim, double pan, double tilt)
{
  sim.resetJoint(sim.jointIndex("movo/pan_joint"), pan);
  sim.resetJoint(sim.jointIndex("movo/tilt_joint"), tilt);
  return cameraCloud(sim, 0);
}

/// Every robot's links at the simulator's poses.
std::vector<ssg::Obstacle> selfShapes(const ssg_sim::SimWorld& sim)
{
  return ssg_perception::robotShapes(
      sim.world(), [&](const std::string& frame) { return std::optional<Eigen::Isometry3d>(sim.linkPose(frame)); });
}

/// Each thing of @p names (objects or static bodies of the scene) found as what it is,
/// where it is, as large as it is; and every detection is one of the scene's things on a
/// table (its objects and small bodies): nothing invented.
void expectFound(const ssg::World& w, const ssg_sim::SimWorld& sim, const ssg_perception::Segmentation& seg,
                 const std::vector<std::string>& names)
{
  std::vector<const ssg::BodySpec*> things;
  for (const auto& o : w.scene().objects)
    things.push_back(&o);
  for (const auto& b : w.scene().bodies)
    if (b.shape.volume() < 0.01)
      things.push_back(&b);
  for (const auto& d : seg.objects)
  {
    double nearest = 1e9;
    for (const auto* t : things)
      nearest = std::min(nearest, (d.pose.translation() - sim.bodyPose(t->name).translation()).norm());
    EXPECT_LT(nearest, 0.03) << "a detection at " << d.pose.translation().transpose() << " is none of the scene's";
  }
  for (const auto& name : names)
  {
    SCOPED_TRACE(name);
    const ssg::BodySpec* spec = nullptr;
    for (const auto* t : things)
      if (t->name == name)
        spec = t;
    ASSERT_NE(spec, nullptr);
    const Eigen::Vector3d truth = sim.bodyPose(name).translation();
    const ssg_perception::DetectedObject* best = nullptr;
    for (const auto& d : seg.objects)
      if (!best || (d.pose.translation() - truth).norm() < (best->pose.translation() - truth).norm())
        best = &d;
    ASSERT_NE(best, nullptr);
    EXPECT_EQ(best->shape.type, spec->shape.type) << "cylinder rms " << best->cylinder_rms << ", box rms "
                                                  << best->box_rms;
    EXPECT_LT((best->pose.translation() - truth).norm(), 0.015)
        << best->pose.translation().transpose() << " against " << truth.transpose();
    ASSERT_EQ(best->shape.dimensions.size(), spec->shape.dimensions.size());
    std::vector<double> want = spec->shape.dimensions, got = best->shape.dimensions;
    if (spec->shape.type == ssg::Shape::BOX)  // x along the longer side, as the detections have it
    {
      if (want[1] > want[0])
        std::swap(want[0], want[1]);
    }
    for (std::size_t k = 0; k < want.size(); ++k)
      EXPECT_NEAR(got[k], want[k], 0.01) << "dimension " << k;
  }
}
}  // namespace

TEST(Segmentation, ThePringlesOnTheTwoTables)
{
  const ssg::World& w = world("movo_two_tables");
  ssg_sim::SimWorld sim(w);
  const auto cloud = headCloud(sim, 0.3, 0.5);
  const auto seg = ssg_perception::segment(cloud, selfShapes(sim));
  EXPECT_GT(seg.points_in, 50000);
  EXPECT_LT(seg.after_self, seg.points_in);
  ASSERT_GE(seg.supports.size(), 1u);
  expectFound(w, sim, seg, {"pringles"});
}

TEST(Segmentation, ThePringlesTheCerealAndTheClutterOnTheThreeTables)
{
  const ssg::World& w = world("movo_three_tables");
  ssg_sim::SimWorld sim(w);
  // The cereal stands on the table to the left, in its clutter: the head turned there,
  // it and the two things beside it. (In views that cut a thing at the image's edge, or
  // hide most of it behind another, its fit is wrong: see the note of the issue.)
  const auto b = ssg_perception::segment(headCloud(sim, 1.2, 0.5), selfShapes(sim));
  expectFound(w, sim, b, {"cereal", "box3", "can3"});
  // The head turned to table2, cropped to the arms' reach as the node crops: the pringles
  // and the can beside it (box1 lies beyond the arms' reach; can1 at its edge, cut).
  ssg_perception::SegmentOptions o;
  o.workspace = ssg_perception::armsWorkspace(w);
  const auto a = ssg_perception::segment(headCloud(sim, 0.45, 0.5), selfShapes(sim), o);
  expectFound(w, sim, a, {"pringles", "can2"});
}

TEST(Segmentation, TheGroceriesOnTheShelfTable)
{
  // The grocery scene's overhead Kinect over the shelf table and the fanucs: the soup can
  // and the tea box standing beside it, cropped to the arms' reach as the node crops.
  const ssg::World& w = world("grocery_four_arms");
  ssg_sim::SimWorld sim(w);
  ssg_perception::SegmentOptions o;
  o.workspace = ssg_perception::armsWorkspace(w);
  const auto seg = ssg_perception::segment(cameraCloud(sim, 1), selfShapes(sim), o);
  expectFound(w, sim, seg, {"soup_can", "tea_box"});
}

TEST(Segmentation, TheOwnArmIsNotAnObject)
{
  // The left arm raised over table2, in the camera's view: with the self filter it is
  // not seen; without it, its points are something.
  const ssg::World& w = world("movo_two_tables");
  ssg_sim::SimWorld sim(w);
  const auto& joints = sim.armJoints(1);
  const std::vector<double> q{1.0, 0.8, 0.0, 1.2, 0.0, 0.5, 0.0};
  for (std::size_t j = 0; j < joints.size(); ++j)
    sim.resetJoint(joints[j], q[j]);
  const auto cloud = headCloud(sim, 0.3, 0.5);
  const auto with = ssg_perception::segment(cloud, selfShapes(sim));
  expectFound(w, sim, with, {"pringles"});
  const auto without = ssg_perception::segment(cloud, {});
  EXPECT_GT(without.after_self, with.after_self);
}

TEST(Segmentation, WhatStandsOnNoSupportIsALooseBox)
{
  // A crate on the floor beside table2, lower than its top, in the camera's view and the
  // arms' reach: no object (it stands on no table), one of the loose clusters, about its
  // size; the pringles is still found.
  const ssg::World& w = world("movo_two_tables");
  ssg_sim::SimWorld sim(w);
  ssg::BodySpec b;
  b.name = "crate";
  b.shape = ssg::Shape{ssg::Shape::BOX, {0.15, 0.15, 0.7}};  // (its top too small to be a support)
  b.pose = Eigen::Isometry3d(Eigen::Translation3d(0.9, 0.75, 0.35));
  sim.addObstacle(b);
  ssg_perception::SegmentOptions o;
  o.workspace = ssg_perception::armsWorkspace(w);
  const auto seg = ssg_perception::segment(headCloud(sim, 0.3, 0.5), selfShapes(sim), o);
  expectFound(w, sim, seg, {"pringles"});
  const ssg_perception::DetectedObject* crate = nullptr;
  for (const auto& l : seg.loose)
    if ((l.pose.translation().head<2>() - Eigen::Vector2d(0.9, 0.75)).norm() < 0.1)
      crate = &l;
  ASSERT_NE(crate, nullptr) << seg.loose.size() << " loose clusters, none at the crate";
  EXPECT_EQ(crate->shape.type, ssg::Shape::BOX);
  // the faces the camera sees: its box within the crate's, its top at the crate's
  for (int k = 0; k < 2; ++k)
  {
    EXPECT_GT(crate->shape.dimensions[k], 0.05) << "side " << k;
    EXPECT_LT(crate->shape.dimensions[k], 0.17) << "side " << k;
  }
  EXPECT_NEAR(crate->pose.translation().z() + crate->shape.dimensions[2] / 2, 0.70, 0.01);
  for (const auto& d : seg.objects)
    EXPECT_GT((d.pose.translation().head<2>() - Eigen::Vector2d(0.9, 0.75)).norm(), 0.2);
}

TEST(Segmentation, OutlinesOfACircleAndARectangle)
{
  std::vector<Eigen::Vector2d> circle, rect;
  for (int k = 0; k < 200; ++k)
  {
    const double a = 2 * M_PI * k / 200;
    circle.emplace_back(1.0 + 0.05 * std::cos(a), 2.0 + 0.05 * std::sin(a));
  }
  for (int i = -14; i <= 14; ++i)
    for (int j = -6; j <= 6; ++j)
    {
      const double x = 0.005 * i, y = 0.005 * j;
      rect.emplace_back(0.5 + x * std::cos(0.3) - y * std::sin(0.3), x * std::sin(0.3) + y * std::cos(0.3));
    }
  const auto c = ssg_perception::fitOutline(circle);
  EXPECT_NEAR(c.radius, 0.05, 1e-3);
  EXPECT_NEAR((c.circle_centre - Eigen::Vector2d(1.0, 2.0)).norm(), 0.0, 1e-3);
  EXPECT_LT(c.circle_rms, c.rect_rms);
  const auto r = ssg_perception::fitOutline(rect);
  EXPECT_LT(r.rect_rms, r.circle_rms);
  EXPECT_NEAR(std::max(r.rect_half.x(), r.rect_half.y()), 0.07, 2e-3);
  EXPECT_NEAR(std::min(r.rect_half.x(), r.rect_half.y()), 0.03, 2e-3);
}
