// Obstacles as the occupied voxels of an octree, for the benchmark and the tests: the
// scene as a depth map would give it to the planner (issue 5's perception).
#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <vector>

#include "ssg_core/collision_world.h"
#include "ssg_core/geometry.h"

namespace ssg_bench
{
/// An octree of voxels of size @p res occupied where their centres lie within half a
/// voxel of one of @p obstacles (the solids, and their surfaces to within a voxel).
inline std::shared_ptr<octomap::OcTree> voxelize(const std::vector<ssg::Obstacle>& obstacles, double res)
{
  auto tree = std::make_shared<octomap::OcTree>(res);
  for (const auto& o : obstacles)
  {
    const double r = o.shape.boundingRadius() + res;
    const Eigen::Vector3d c = o.center();
    for (double x = c.x() - r; x <= c.x() + r; x += res)
      for (double y = c.y() - r; y <= c.y() + r; y += res)
        for (double z = c.z() - r; z <= c.z() + r; z += res)
        {
          const octomap::OcTreeKey key = tree->coordToKey(x, y, z);
          const Eigen::Vector3d v(tree->keyToCoord(key[0]), tree->keyToCoord(key[1]), tree->keyToCoord(key[2]));
          if (o.distance(v) <= 0.5 * res)
            tree->updateNode(key, true, true);
        }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

/// @p voxels in @p world in place of @p obstacles.
inline void useVoxels(ssg::CollisionWorld& world, const std::vector<ssg::Obstacle>& obstacles,
                      std::shared_ptr<const octomap::OcTree> voxels)
{
  for (const auto& o : obstacles)
    world.removeObstacle(o.id);
  world.setOctree(std::move(voxels));
}
}  // namespace ssg_bench
