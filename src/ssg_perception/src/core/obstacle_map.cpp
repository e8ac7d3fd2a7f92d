#include "ssg_perception/obstacle_map.h"

#include <sstream>
#include <stdexcept>

namespace ssg_perception
{
ObstacleMap::ObstacleMap(const ObstacleMapOptions& options) : options_(options)
{
  if (!(options.resolution > 0.0))
    throw std::invalid_argument("ObstacleMap: resolution must be > 0");
  tree_ = std::make_unique<octomap::OcTree>(options.resolution);
  tree_->setProbHit(options.prob_hit);
  tree_->setProbMiss(options.prob_miss);
  tree_->setClampingThresMax(options.clamp_max);
}

std::size_t ObstacleMap::insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin)
{
  octomap::Pointcloud scan;
  scan.reserve(points.size());
  for (const auto& p : points)
    if (p.allFinite() && options_.bounds.contains(p.cast<double>()))
      scan.push_back(p.x(), p.y(), p.z());
  tree_->insertPointCloud(scan, octomap::point3d(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                                 static_cast<float>(origin.z())),
                          options_.max_range, false, true);
  return scan.size();
}

std::vector<Eigen::Vector3d> ObstacleMap::occupied() const
{
  std::vector<Eigen::Vector3d> out;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
    if (tree_->isNodeOccupied(*it))
    {
      // a leaf above the finest depth stands for all the voxels it holds
      const double size = it.getSize(), r = tree_->getResolution();
      const int n = static_cast<int>(std::lround(size / r));
      const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k)
            out.push_back(c + r * Eigen::Vector3d(i - 0.5 * (n - 1), j - 0.5 * (n - 1), k - 0.5 * (n - 1)));
    }
  return out;
}

bool ObstacleMap::occupiedAt(const Eigen::Vector3d& p) const
{
  const octomap::OcTreeNode* n = tree_->search(p.x(), p.y(), p.z());
  return n && tree_->isNodeOccupied(n);
}

std::string ObstacleMap::binary() const
{
  std::ostringstream s;
  tree_->writeBinaryData(s);
  return s.str();
}
}  // namespace ssg_perception
