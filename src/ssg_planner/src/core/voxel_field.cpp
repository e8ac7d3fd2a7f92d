#include "ssg_core/voxel_field.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>

#include "ssg_core/geometry.h"

namespace ssg
{
namespace
{
/// Per axis, the squared distance [cells] from a cell's centre to the cell k cells away
/// (as a cube): the squared distance to a cell is the sum of these over the three axes.
inline double axisCost(int k)
{
  const double d = std::abs(k) - 0.5;
  return d > 0.0 ? d * d : 0.0;
}

// Bounds are lowered by this much [m], for the round-off in cell indices and floats.
constexpr double kSlack = 1e-6;
}  // namespace

VoxelField::VoxelField(const octomap::OcTree& tree, double reach, double min_cell) : reach_(reach)
{
  h_ = std::max(tree.getResolution(), min_cell);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (tree.isNodeOccupied(*it))
    {
      // (the centre in double precision: the iterator's coordinates are floats)
      const octomap::OcTreeKey key = it.getKey();
      const Eigen::Vector3d centre(tree.keyToCoord(key[0], it.getDepth()), tree.keyToCoord(key[1], it.getDepth()),
                                   tree.keyToCoord(key[2], it.getDepth()));
      const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * tree.getNodeSize(it.getDepth()));
      boxes.emplace_back(centre - half, centre + half);
    }
  if (boxes.empty())
    return;
  empty_ = false;
  occ_lo_ = boxes[0].first;
  occ_hi_ = boxes[0].second;
  for (const auto& [lo, hi] : boxes)
  {
    occ_lo_ = occ_lo_.cwiseMin(lo);
    occ_hi_ = occ_hi_.cwiseMax(hi);
  }
  // The grid: the occupied leaves' box and reach (and a cell) around it, cell corners
  // at multiples of the cell size (so that they meet the octree's voxels).
  const double margin = reach_ + h_;
  for (int a = 0; a < 3; ++a)
  {
    origin_[a] = std::floor((occ_lo_[a] - margin) / h_) * h_;
    n_[a] = static_cast<int>(std::ceil((occ_hi_[a] + margin - origin_[a]) / h_));
  }
  const std::size_t nx = n_.x(), ny = n_.y(), nz = n_.z();
  auto at = [&](std::size_t x, std::size_t y, std::size_t z) { return x + nx * (y + ny * z); };
  std::vector<std::uint8_t> occupied(nx * ny * nz, 0);
  for (const auto& [lo, hi] : boxes)
  {
    Eigen::Vector3i from, to;  // the cells the leaf overlaps, inclusive
    for (int a = 0; a < 3; ++a)
    {
      from[a] = std::max(0, static_cast<int>(std::floor((lo[a] - origin_[a]) / h_ + 1e-6)));
      to[a] = std::min(n_[a] - 1, static_cast<int>(std::ceil((hi[a] - origin_[a]) / h_ - 1e-6)) - 1);
    }
    for (int z = from.z(); z <= to.z(); ++z)
      for (int y = from.y(); y <= to.y(); ++y)
        for (int x = from.x(); x <= to.x(); ++x)
          occupied[at(x, y, z)] = 1;
  }
  // Squared distances [cells^2] to the nearest occupied cell, one axis at a time (the
  // squared distance to a cube is a sum over the axes), capped at the reach.
  const double cap = reach_ / h_, cap2 = cap * cap;
  const int window = static_cast<int>(std::ceil(cap + 0.5));
  std::vector<double> d2(occupied.size(), cap2);
  // x: the nearest occupied cell along the row.
  for (std::size_t z = 0; z < nz; ++z)
    for (std::size_t y = 0; y < ny; ++y)
    {
      int last = -1;
      for (std::size_t x = 0; x < nx; ++x)
      {
        if (occupied[at(x, y, z)])
          last = static_cast<int>(x);
        if (last >= 0)
          d2[at(x, y, z)] = std::min(cap2, axisCost(static_cast<int>(x) - last));
      }
      last = -1;
      for (std::size_t x = nx; x-- > 0;)
      {
        if (occupied[at(x, y, z)])
          last = static_cast<int>(x);
        if (last >= 0)
          d2[at(x, y, z)] = std::min(d2[at(x, y, z)], axisCost(last - static_cast<int>(x)));
      }
    }
  // y, then z: each cell's value carried to the cells within the window along the
  // axis. The per-axis cost grows with the offset, so a cell whose neighbour on one side
  // is no larger carries nothing past that neighbour: only the cells on a slope down
  // towards a side carry to that side (none in empty space or inside solids).
  std::vector<double> line, out;
  auto pass = [&](int axis) {
    const std::size_t n = axis == 1 ? ny : nz;
    const std::size_t stride = axis == 1 ? nx : nx * ny;
    const std::size_t lines = nx * ny * nz / n;
    line.resize(n);
    for (std::size_t l = 0; l < lines; ++l)
    {
      // The line's first cell: x and z (axis y) or x and y (axis z) from l.
      const std::size_t base = axis == 1 ? (l % nx) + nx * ny * (l / nx) : l;
      for (std::size_t i = 0; i < n; ++i)
        line[i] = d2[base + i * stride];
      out = line;
      const int last = static_cast<int>(n) - 1;
      for (int j = 0; j <= last; ++j)
      {
        const double v = line[j];
        if (v >= cap2)
          continue;
        if (j == 0 || line[j - 1] > v)
          for (int i = std::max(0, j - window); i < j; ++i)
            out[i] = std::min(out[i], v + axisCost(j - i));
        if (j == last || line[j + 1] > v)
          for (int i = j + 1; i <= std::min(last, j + window); ++i)
            out[i] = std::min(out[i], v + axisCost(i - j));
      }
      for (std::size_t i = 0; i < n; ++i)
        d2[base + i * stride] = out[i];
    }
  };
  pass(1);
  pass(2);
  d_.resize(d2.size());
  for (std::size_t i = 0; i < d2.size(); ++i)
    d_[i] = static_cast<float>(std::sqrt(std::min(d2[i], cap2)) * h_);
}

double VoxelField::pointBound(const Eigen::Vector3d& p) const
{
  if (empty_)
    return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d g = (p - origin_) / h_;
  Eigen::Vector3i i;
  for (int a = 0; a < 3; ++a)
  {
    const double f = std::floor(g[a]);
    if (!(f >= 0.0 && f < n_[a]))  // off the grid: at least the margin away
      return std::sqrt(boxDistance2(p, p, occ_lo_, occ_hi_)) - kSlack;
    i[a] = static_cast<int>(f);
  }
  const Eigen::Vector3d centre = origin_ + (i.cast<double>() + Eigen::Vector3d::Constant(0.5)) * h_;
  const std::size_t k = static_cast<std::size_t>(i.x()) +
                        static_cast<std::size_t>(n_.x()) * (i.y() + static_cast<std::size_t>(n_.y()) * i.z());
  return d_[k] - (p - centre).norm() - kSlack;
}

double VoxelField::segmentBound(const Eigen::Vector3d& c, const Eigen::Vector3d& u, double enough) const
{
  if (empty_)
    return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d a = c - u, b = c + u;
  const double far = std::sqrt(boxDistance2(a.cwiseMin(b), a.cwiseMax(b), occ_lo_, occ_hi_));
  if (far >= reach_)
    return far - kSlack;
  // Every point of the segment lies within |u| of its middle.
  const double middle = pointBound(c) - u.norm();
  if (middle >= enough)
    return middle;
  const double len = 2.0 * u.norm();
  const int n = static_cast<int>(std::ceil(len / h_));
  if (n <= 0)
    return middle;  // a point
  // The distance is 1-Lipschitz along the segment: between two samples s apart that
  // bound it by v0 and v1, it is at least (v0 + v1 - s) / 2.
  const double s = len / n;
  double prev = pointBound(a), best = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= n; ++k)
  {
    const double v = pointBound(a + (b - a) * (static_cast<double>(k) / n));
    best = std::min(best, 0.5 * (prev + v - s));
    prev = v;
  }
  return best;
}
}  // namespace ssg
