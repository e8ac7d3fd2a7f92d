// The obstacle map: a wall seen from a camera is occupied where it is, and the space
// between is free; when the wall goes, the next view through where it stood clears it,
// also when what is seen behind it is no obstacle (a table's top).
#include <gtest/gtest.h>

#include <cmath>

#include "ssg_perception/obstacle_map.h"
#include "ssg_perception/segmentation.h"

namespace
{
/// A wall of points at x = @p x, y and z in [-@p half, @p half] + (0, 0, 1), 5 mm apart.
std::vector<Eigen::Vector3f> wall(float x, float half = 0.3f)
{
  std::vector<Eigen::Vector3f> p;
  const int n = static_cast<int>(std::lround(half / 0.005f));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      p.emplace_back(x, 0.005f * i, 1.0f + 0.005f * j);
  return p;
}
}  // namespace

TEST(ObstacleMap, WhatIsSeenIsOccupiedAndWhatRaysCrossIsFree)
{
  ssg_perception::ObstacleMap map;  // 2 cm
  const Eigen::Vector3d eye(0.0, 0.0, 1.0);
  EXPECT_GT(map.insert(wall(1.0f), eye), 800u);  // the voxels the wall's points fall in
  EXPECT_TRUE(map.occupiedAt({1.0, 0.0, 1.0}));
  EXPECT_TRUE(map.occupiedAt({1.0, 0.25, 1.25}));
  EXPECT_FALSE(map.occupiedAt({0.5, 0.0, 1.0}));  // free: the rays crossed it
  const octomap::OcTreeNode* between = map.tree().search(0.5, 0.0, 1.0);
  ASSERT_NE(between, nullptr);                    // known, not just unknown
  EXPECT_FALSE(map.tree().isNodeOccupied(between));
  const auto occ = map.occupied();
  EXPECT_GT(occ.size(), 800u);  // about (0.6 / 0.02)^2 voxels of wall
  for (const auto& c : occ)
    EXPECT_NEAR(c.x(), 1.0, 0.03);
  // bounds and NaN: not inserted
  ssg_perception::ObstacleMapOptions o;
  o.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(0.9, 1, 2));
  ssg_perception::ObstacleMap cropped(o);
  auto pts = wall(1.0f);
  pts.push_back(Eigen::Vector3f(0.5f, 0.0f, std::nanf("")));
  EXPECT_GT(cropped.insert(pts, eye), 800u);  // (the NaN left out)
  EXPECT_FALSE(cropped.occupiedAt({1.0, 0.0, 1.0}));  // beyond the bounds: not marked
  EXPECT_FALSE(cropped.occupiedAt({0.5, 0.0, 1.0}));
  ASSERT_NE(cropped.tree().search(0.5, 0.0, 1.0), nullptr);  // but the rays cleared within them
  EXPECT_FALSE(map.binary().empty());
  // a shape holds an occupied voxel: one across the wall does, one in the free space not
  const auto at = [](double x) {
    return ssg::Obstacle{"", ssg::Shape{ssg::Shape::BOX, {0.05, 0.05, 0.05}},
                         Eigen::Isometry3d(Eigen::Translation3d(x, 0.1, 1.1))};
  };
  EXPECT_TRUE(map.occupiedWithin(at(1.0)));
  EXPECT_FALSE(map.occupiedWithin(at(0.6)));
}

TEST(ObstacleMap, AWallTakenAwayClears)
{
  ssg_perception::ObstacleMap map;
  const Eigen::Vector3d eye(0.0, 0.0, 1.0);
  for (int k = 0; k < 20; ++k)  // seen many times: its voxels at their most
    map.insert(wall(1.0f), eye);
  ASSERT_TRUE(map.occupiedAt({1.0, 0.0, 1.0}));
  // the wall is gone: the camera now sees one further back, through where it stood; five
  // views clear it (a second of a 5 Hz camera)
  for (int k = 0; k < 5; ++k)
    map.insert(wall(1.5f), eye);
  EXPECT_FALSE(map.occupiedAt({1.0, 0.0, 1.0}));
  EXPECT_TRUE(map.occupiedAt({1.5, 0.0, 1.0}));
}

TEST(ObstacleMap, RaysToWhatIsNoObstacleClearAndMarkNothing)
{
  // A box on a table taken away: the camera sees the table's top behind where it stood,
  // which is no obstacle (its rays only clear), and the box's voxels go.
  ssg_perception::ObstacleMap map;
  const Eigen::Vector3d eye(0.0, 0.0, 1.0);
  for (int k = 0; k < 20; ++k)
    map.insert(wall(1.0f), eye);
  ASSERT_TRUE(map.occupiedAt({1.0, 0.0, 1.0}));
  for (int k = 0; k < 5; ++k)
    map.insert({}, eye, wall(1.5f, 0.5f));  // (wider: behind every voxel of the first)
  EXPECT_FALSE(map.occupiedAt({1.0, 0.0, 1.0}));
  EXPECT_FALSE(map.occupiedAt({1.5, 0.0, 1.0}));  // (not marked)
  EXPECT_TRUE(map.occupied().empty());
  // space cleared many times takes a new obstacle at its first sight
  map.insert(wall(1.0f), eye);
  EXPECT_TRUE(map.occupiedAt({1.0, 0.0, 1.0}));
}

TEST(ObstacleMap, TheSupportsTopAndTheObjectsOnlyClear)
{
  // mapPoints: the points of a table's top and of an object to be manipulated clear;
  // the rest (the table's edge below its top, a box) is marked
  ssg_perception::Segmentation seg;
  ssg_perception::Support top;
  top.height = 0.74;
  top.extent = Eigen::AlignedBox2d(Eigen::Vector2d(0.7, -0.6), Eigen::Vector2d(1.5, 0.6));
  seg.supports.push_back(top);
  seg.seen = {{1.0f, 0.0f, 0.745f}, {0.7f, 0.0f, 0.6f}, {1.2f, 0.3f, 0.80f}, {0.9f, 0.5f, 0.80f}};
  const ssg::Obstacle can{"pringles", ssg::Shape{ssg::Shape::CYLINDER, {0.035, 0.12}},
                          Eigen::Isometry3d(Eigen::Translation3d(0.9, 0.5, 0.8))};
  auto mp = ssg_perception::mapPoints(seg, {can}, false, 0.02, 0.02);
  ASSERT_EQ(mp.marked.size(), 2u);
  EXPECT_FLOAT_EQ(mp.marked[0].z(), 0.6f);
  EXPECT_FLOAT_EQ(mp.marked[1].y(), 0.3f);
  EXPECT_EQ(mp.clearing.size(), 2u);
  mp = ssg_perception::mapPoints(seg, {}, true, 0.02, 0.02);  // the supports marked, no objects held out
  EXPECT_EQ(mp.marked.size(), 4u);
  EXPECT_TRUE(mp.clearing.empty());
}
