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
  // OctoMap's own bounding box drops every ray whose end lies outside it; here a ray to a
  // point beyond the bounds still clears its part within them (the table behind a box
  // taken away is often outside the arms' workspace). Each point is discretised to its
  // voxel first; occupied voxels win over free ones, as in insertPointCloud.
  octomap::OcTree& t = *tree_;
  const Eigen::AlignedBox3d& box = options_.bounds;
  const auto pt = [](const Eigen::Vector3d& v) {
    return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
  };
  octomap::KeySet ends, occupied, free;
  std::size_t n = 0;
  for (const auto& p : points)
  {
    octomap::OcTreeKey k;
    if (p.allFinite() && t.coordToKeyChecked(p.x(), p.y(), p.z(), k) && ends.insert(k).second)
      ++n;
  }
  octomap::KeyRay ray;
  for (const auto& k : ends)
  {
    const octomap::point3d c = t.keyToCoord(k);
    Eigen::Vector3d end(c.x(), c.y(), c.z());
    Eigen::Vector3d d = end - origin;
    double len = d.norm();
    if (len < 1e-9)
      continue;
    d /= len;
    const bool hit = box.contains(end) && (options_.max_range < 0 || len <= options_.max_range);
    if (options_.max_range >= 0)
      len = std::min(len, options_.max_range);
    // the part of the ray within the box (slabs)
    double t0 = 0.0, t1 = len;
    for (int a = 0; a < 3 && t0 <= t1; ++a)
    {
      if (std::abs(d[a]) < 1e-12)
      {
        if (origin[a] < box.min()[a] || origin[a] > box.max()[a])
          t1 = -1.0;
        continue;
      }
      double u = (box.min()[a] - origin[a]) / d[a], v = (box.max()[a] - origin[a]) / d[a];
      if (u > v)
        std::swap(u, v);
      t0 = std::max(t0, u);
      t1 = std::min(t1, v);
    }
    if (t0 < t1 && t.computeRayKeys(pt(origin + t0 * d), pt(origin + t1 * d), ray))
      free.insert(ray.begin(), ray.end());
    if (hit)
      occupied.insert(k);
  }
  for (const auto& k : free)
    if (!occupied.count(k))
      t.updateNode(k, false, true);
  for (const auto& k : occupied)
    t.updateNode(k, true, true);
  t.updateInnerOccupancy();
  return n;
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
