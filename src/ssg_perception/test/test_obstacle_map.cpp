// The obstacle map: a wall seen from a camera is occupied where it is, and the space
// between is free; when the wall goes, the next view through where it stood clears it.
#include <gtest/gtest.h>

#include "ssg_perception/obstacle_map.h"

namespace
{
/// A wall of points at x = @p x, y and z in [-0.3, 0.3] + (0, 0, 1), 5 mm apart.
std::vector<Eigen::Vector3f> wall(float x)
{
  std::vector<Eigen::Vector3f> p;
  for (int i = -60; i <= 60; ++i)
    for (int j = -60; j <= 60; ++j)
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
