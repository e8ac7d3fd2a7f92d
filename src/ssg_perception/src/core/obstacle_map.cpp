#include "ssg_perception/obstacle_map.h"

#include <cmath>

#include <sstream>
#include <unordered_map>

#include "ssg_perception/segmentation.h"
#include <stdexcept>

namespace ssg_perception
{
MapPoints mapPoints(const Segmentation& seg, const std::vector<ssg::Obstacle>& not_obstacles, bool supports_marked,
                    double band, double margin)
{
  MapPoints out;
  out.marked.reserve(seg.seen.size());
  for (const auto& p : seg.seen)
  {
    bool clear = false;
    for (const auto& h : not_obstacles)
      clear = clear || h.distance(p.cast<double>()) <= 0.015;
    for (const auto& sup : seg.supports)
      clear = clear || (!supports_marked && std::abs(p.z() - sup.height) <= band &&
                        sup.extent.exteriorDistance(Eigen::Vector2d(p.x(), p.y())) <= margin);
    (clear ? out.clearing : out.marked).push_back(p);
  }
  return out;
}

ObstacleMap::ObstacleMap(const ObstacleMapOptions& options) : options_(options)
{
  if (!(options.resolution > 0.0))
    throw std::invalid_argument("ObstacleMap: resolution must be > 0");
  tree_ = std::make_unique<octomap::OcTree>(options.resolution);
  tree_->setProbHit(options.prob_hit);
  tree_->setProbMiss(options.prob_miss);
  tree_->setClampingThresMax(options.clamp_max);
  tree_->setClampingThresMin(options.clamp_min);
}

std::size_t ObstacleMap::insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin,
                                const std::vector<Eigen::Vector3f>& clear_to)
{
  // OctoMap's own bounding box drops every ray whose end lies outside it; here a ray to a
  // point beyond the bounds still clears its part within them (the table behind a box
  // taken away is often outside the arms' workspace). One ray per voxel the points fall
  // in; occupied voxels win over free ones, as in insertPointCloud.
  octomap::OcTree& t = *tree_;
  const Eigen::AlignedBox3d& box = options_.bounds;
  const auto pt = [](const Eigen::Vector3d& v) {
    return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
  };
  // one ray per voxel, to the first point in it: to its centre, the rays would go through
  // the same few voxels of each row near the surface they end on, and miss the others
  std::unordered_map<octomap::OcTreeKey, Eigen::Vector3d, octomap::OcTreeKey::KeyHash> ends;
  octomap::KeySet occupied, free;
  for (const auto& p : points)
  {
    octomap::OcTreeKey k;
    if (p.allFinite() && t.coordToKeyChecked(p.x(), p.y(), p.z(), k))
      ends.emplace(k, p.cast<double>());
  }
  std::unordered_map<std::uint64_t, Eigen::Vector3d> clear_ends;  // by half voxel
  const double half = 0.5 * t.getResolution();
  for (const auto& p : clear_to)
  {
    octomap::OcTreeKey k;
    if (!p.allFinite() || !t.coordToKeyChecked(p.x(), p.y(), p.z(), k) || ends.count(k))
      continue;
    const auto cell = [&](float c) { return static_cast<std::uint64_t>(std::floor(c / half) + (1 << 20)) & 0x1FFFFF; };
    clear_ends.emplace(cell(p.x()) | cell(p.y()) << 21 | cell(p.z()) << 42, p.cast<double>());
  }
  octomap::KeyRay ray;
  const auto cast = [&](const Eigen::Vector3d& end, const octomap::OcTreeKey* mark) {
    Eigen::Vector3d d = end - origin;
    double len = d.norm();
    if (len < 1e-9)
      return;
    d /= len;
    const bool hit = mark && box.contains(end) && (options_.max_range < 0 || len <= options_.max_range);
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
      occupied.insert(*mark);
  };
  for (const auto& [k, p] : ends)
    cast(p, &k);
  for (const auto& [c, p] : clear_ends)
    cast(p, nullptr);
  for (const auto& k : free)
    if (!occupied.count(k))
      t.updateNode(k, false, true);
  for (const auto& k : occupied)
    t.updateNode(k, true, true);
  t.updateInnerOccupancy();
  return ends.size();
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

bool ObstacleMap::occupiedWithin(const ssg::Obstacle& shape) const
{
  const double r = tree_->getResolution(), reach = shape.shape.boundingRadius() + r;
  const Eigen::Vector3d c = shape.center();
  for (double x = c.x() - reach; x <= c.x() + reach; x += r)
    for (double y = c.y() - reach; y <= c.y() + reach; y += r)
      for (double z = c.z() - reach; z <= c.z() + reach; z += r)
      {
        const Eigen::Vector3d p(x, y, z);
        if (shape.distance(p) <= r && occupiedAt(p))
          return true;
      }
  return false;
}

std::string ObstacleMap::binary() const
{
  std::ostringstream s;
  tree_->writeBinaryData(s);
  return s.str();
}
}  // namespace ssg_perception
