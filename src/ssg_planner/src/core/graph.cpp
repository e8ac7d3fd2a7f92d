#include "ssg_core/graph.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace ssg
{
namespace
{
constexpr double WEIGHT_EPS = 1e-12;

double sphereVolume(double r)
{
  return 4.0 / 3.0 * M_PI * r * r * r;
}

/// Volume of the intersection of two spheres at distance d that overlap partly.
double lensVolume(double r1, double r2, double d)
{
  const double t = r1 + r2 - d;
  return M_PI * t * t * (d * d + 2 * d * r2 - 3 * r2 * r2 + 2 * d * r1 + 6 * r1 * r2 - 3 * r1 * r1) / (12 * d);
}

bool poseMoved(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double pos_tol, double ang_tol)
{
  if ((a.translation() - b.translation()).norm() > pos_tol)
    return true;
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() > ang_tol;
}
}  // namespace

const char* reachModelName(ReachModel m)
{
  return m == ReachModel::SPHERE ? "sphere" : "volume";
}

const char* weightModeName(WeightMode w)
{
  return w == WeightMode::HOPS ? "hops" : w == WeightMode::OBSTACLE_COUNT ? "obstacle_count" : "obstacle_volume";
}

double GraphNode::workspaceVolume(ReachModel m) const
{
  if (m == ReachModel::VOLUME && arm.volume)
    return arm.volume->volume();
  return sphereVolume(arm.sphere.radius);
}

bool GraphNode::contains(const Eigen::Vector3d& p, ReachModel m) const
{
  if ((p - center).norm() >= arm.sphere.radius)
    return false;
  if (m == ReachModel::SPHERE)
    return true;
  return std::binary_search(world_voxels.begin(), world_voxels.end(), voxelKey(p, arm.volume->voxel_size));
}

SharedSpaceGraph::SharedSpaceGraph(GraphOptions options) : options_(options) {}

std::uint64_t SharedSpaceGraph::pairKey(int a, int b)
{
  if (a > b)
    std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

int SharedSpaceGraph::addArm(const ArmDescription& arm)
{
  if (index_.count(arm.id))
    throw std::invalid_argument("duplicate arm id '" + arm.id + "'");
  if (!(arm.sphere.radius > 0.0) || !std::isfinite(arm.sphere.radius))
    throw std::invalid_argument("arm '" + arm.id + "' has no positive reach radius");
  if (options_.reach_model == ReachModel::VOLUME && (!arm.volume || arm.volume->voxels.empty()))
    throw std::invalid_argument("arm '" + arm.id + "' has no reach volume, which the volume model needs");
  const int i = static_cast<int>(nodes_.size());
  GraphNode n;
  n.arm = arm;
  nodes_.push_back(std::move(n));
  adj_.emplace_back();
  cell_of_.push_back(0);
  index_[arm.id] = i;
  built_ = false;
  return i;
}

int SharedSpaceGraph::find(const std::string& id) const
{
  auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

void SharedSpaceGraph::place(int i)
{
  GraphNode& n = nodes_[i];
  n.center = n.arm.base_pose * n.arm.sphere.center;
  if (options_.reach_model == ReachModel::VOLUME)
  {
    const double s = n.arm.volume->voxel_size;
    n.world_voxels.clear();
    n.world_voxels.reserve(n.arm.volume->voxels.size());
    for (VoxelKey k : n.arm.volume->voxels)
      n.world_voxels.push_back(voxelKey(n.arm.base_pose * voxelCenter(k, s), s));
    std::sort(n.world_voxels.begin(), n.world_voxels.end());
    n.world_voxels.erase(std::unique(n.world_voxels.begin(), n.world_voxels.end()), n.world_voxels.end());
  }
  countObstacles(n);
}

void SharedSpaceGraph::countObstacles(GraphNode& n) const
{
  n.obstacle_count = 0;
  n.obstacle_volume = 0.0;
  for (const auto& o : obstacles_)
    if (n.contains(o.center(), options_.reach_model))
    {
      ++n.obstacle_count;
      n.obstacle_volume += o.shape.volume();
    }
}

double SharedSpaceGraph::weightOf(int a, int b) const
{
  const GraphNode& na = nodes_[a];
  const GraphNode& nb = nodes_[b];
  switch (options_.weight)
  {
    case WeightMode::HOPS:
      return 1.0;
    case WeightMode::OBSTACLE_COUNT:
      return 1.0 + 0.5 * (na.obstacle_count + nb.obstacle_count);
    case WeightMode::OBSTACLE_VOLUME:
      return 1.0 + options_.volume_gain * 0.5 *
                       (na.obstacle_volume / na.workspaceVolume(options_.reach_model) +
                        nb.obstacle_volume / nb.workspaceVolume(options_.reach_model));
  }
  return 1.0;
}

bool SharedSpaceGraph::edgeBetween(int i, int j, GraphEdge& e) const
{
  const GraphNode& ni = nodes_[i];
  const GraphNode& nj = nodes_[j];
  const double ri = ni.arm.sphere.radius, rj = nj.arm.sphere.radius;
  const Eigen::Vector3d delta = nj.center - ni.center;
  const double d = delta.norm();
  if (d >= ri + rj)
    return false;
  e.a = std::min(i, j);
  e.b = std::max(i, j);
  e.distance = d;
  if (options_.reach_model == ReachModel::VOLUME)
  {
    const double s = ni.arm.volume->voxel_size;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t shared = 0;
    auto x = ni.world_voxels.begin(), y = nj.world_voxels.begin();
    while (x != ni.world_voxels.end() && y != nj.world_voxels.end())
    {
      if (*x < *y)
        ++x;
      else if (*y < *x)
        ++y;
      else
      {
        sum += voxelCenter(*x, s);
        ++shared;
        ++x;
        ++y;
      }
    }
    if (shared == 0)
      return false;
    e.shared_center = sum / static_cast<double>(shared);
    e.shared_volume = static_cast<double>(shared) * s * s * s;
    e.shared_radius = std::cbrt(3.0 * e.shared_volume / (4.0 * M_PI));
  }
  else if (d <= std::abs(ri - rj))
  {
    // One sphere holds the other: the shared region is the smaller one.
    const bool i_small = ri <= rj;
    e.shared_center = i_small ? ni.center : nj.center;
    e.shared_radius = std::min(ri, rj);
    e.shared_volume = sphereVolume(e.shared_radius);
  }
  else
  {
    // The spheres' intersection circle lies in the radical plane at a from x_i.
    const double a = (d * d + ri * ri - rj * rj) / (2.0 * d);
    e.shared_center = ni.center + a * delta / d;
    e.shared_radius = std::sqrt(std::max(0.0, ri * ri - a * a));
    e.shared_volume = lensVolume(ri, rj, d);
  }
  e.weight = weightOf(e.a, e.b);
  return true;
}

std::uint64_t SharedSpaceGraph::cellKey(const Eigen::Vector3d& p) const
{
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a)
  {
    const auto c = static_cast<std::int64_t>(std::floor(p[a] / cell_)) + (1 << 20);
    key |= (static_cast<std::uint64_t>(std::clamp<std::int64_t>(c, 0, (1 << 21) - 1))) << (21 * a);
  }
  return key;
}

void SharedSpaceGraph::gridInsert(int i)
{
  cell_of_[i] = cellKey(nodes_[i].center);
  grid_[cell_of_[i]].push_back(i);
}

void SharedSpaceGraph::gridRemove(int i)
{
  auto it = grid_.find(cell_of_[i]);
  if (it == grid_.end())
    return;
  auto& v = it->second;
  v.erase(std::find(v.begin(), v.end(), i));
  if (v.empty())
    grid_.erase(it);
}

std::vector<int> SharedSpaceGraph::candidates(int i) const
{
  // cell_ >= 2 * max radius >= r_i + r_j, so every neighbour sits in an adjacent cell.
  std::vector<int> out;
  const Eigen::Vector3d& c = nodes_[i].center;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
      {
        auto it = grid_.find(cellKey(c + cell_ * Eigen::Vector3d(dx, dy, dz)));
        if (it == grid_.end())
          continue;
        for (int j : it->second)
          if (j != i)
            out.push_back(j);
      }
  return out;
}

void SharedSpaceGraph::removeEdge(int a, int b)
{
  edges_.erase(pairKey(a, b));
  auto drop = [](std::vector<int>& v, int x) { v.erase(std::find(v.begin(), v.end(), x)); };
  drop(adj_[a], b);
  drop(adj_[b], a);
}

void SharedSpaceGraph::insertEdge(const GraphEdge& e)
{
  auto [it, fresh] = edges_.insert_or_assign(pairKey(e.a, e.b), e);
  (void)it;
  if (fresh)
  {
    adj_[e.a].push_back(e.b);
    adj_[e.b].push_back(e.a);
  }
}

GraphChanges SharedSpaceGraph::build()
{
  max_radius_ = 0.0;
  for (const auto& n : nodes_)
    max_radius_ = std::max(max_radius_, n.arm.sphere.radius);
  cell_ = std::max(2.0 * max_radius_, 1e-3);
  grid_.clear();
  for (int i = 0; i < static_cast<int>(nodes_.size()); ++i)
  {
    place(i);
    gridInsert(i);
  }
  std::unordered_map<std::uint64_t, GraphEdge> fresh;
  fresh.reserve(edges_.size() + nodes_.size());
  GraphEdge e;
  for (int i = 0; i < static_cast<int>(nodes_.size()); ++i)
    for (int j : candidates(i))
      if (j > i && edgeBetween(i, j, e))
        fresh.emplace(pairKey(i, j), e);

  GraphChanges ch;
  for (const auto& [k, old] : edges_)
    if (!fresh.count(k))
      ch.removed.emplace_back(old.a, old.b);
  for (const auto& [k, ne] : fresh)
  {
    auto it = edges_.find(k);
    if (it == edges_.end())
      ch.added.emplace_back(ne.a, ne.b);
    else if (std::abs(it->second.weight - ne.weight) > WEIGHT_EPS)
      ch.reweighted.emplace_back(ne.a, ne.b);
  }
  std::sort(ch.added.begin(), ch.added.end());
  std::sort(ch.removed.begin(), ch.removed.end());
  std::sort(ch.reweighted.begin(), ch.reweighted.end());
  edges_ = std::move(fresh);
  for (auto& a : adj_)
    a.clear();
  for (const auto& [k, ed] : edges_)
  {
    adj_[ed.a].push_back(ed.b);
    adj_[ed.b].push_back(ed.a);
  }
  if (!built_ || !ch.empty())
    ++version_;
  built_ = true;
  return ch;
}

GraphChanges SharedSpaceGraph::setBasePose(int i, const Eigen::Isometry3d& pose)
{
  return setBasePoses({{i, pose}});
}

GraphChanges SharedSpaceGraph::setBasePoses(const std::vector<std::pair<int, Eigen::Isometry3d>>& moves)
{
  if (!built_)
    throw std::logic_error("SharedSpaceGraph::setBasePose before build()");
  for (const auto& m : moves)
    if (m.first < 0 || m.first >= static_cast<int>(nodes_.size()))
      throw std::out_of_range("SharedSpaceGraph::setBasePose: no node " + std::to_string(m.first));
  // The edges of the moved arms before and after, diffed: exact even when two moved
  // arms share an edge that one move removes and the other brings back.
  auto edgesOf = [&](const std::vector<int>& nodes) {
    std::map<std::pair<int, int>, double> m;
    for (int i : nodes)
      for (int j : adj_[i])
        m[{std::min(i, j), std::max(i, j)}] = edges_.at(pairKey(i, j)).weight;
    return m;
  };
  std::vector<int> touched;
  for (const auto& m : moves)
    touched.push_back(m.first);
  const auto before = edgesOf(touched);
  GraphChanges ch;
  for (const auto& [i, pose] : moves)
    moveNode(i, pose, ch);
  if (ch.moved.empty())
    return ch;
  const auto after = edgesOf(touched);
  for (const auto& [k, w] : after)
  {
    auto it = before.find(k);
    if (it == before.end())
      ch.added.push_back(k);
    else if (std::abs(it->second - w) > WEIGHT_EPS)
      ch.reweighted.push_back(k);
  }
  for (const auto& [k, w] : before)
    if (!after.count(k))
      ch.removed.push_back(k);
  ++version_;
  return ch;
}

void SharedSpaceGraph::moveNode(int i, const Eigen::Isometry3d& pose, GraphChanges& ch)
{
  GraphNode& n = nodes_[i];
  if (!poseMoved(n.arm.base_pose, pose, options_.position_tolerance, options_.angle_tolerance))
    return;
  const int old_count = n.obstacle_count;
  const double old_volume = n.obstacle_volume;
  gridRemove(i);
  n.arm.base_pose = pose;
  place(i);
  gridInsert(i);
  ch.moved.push_back(i);
  if (n.obstacle_count != old_count || n.obstacle_volume != old_volume)
    ch.restated.push_back(i);

  const std::vector<int> before = adj_[i];
  std::vector<int> now;
  GraphEdge e;
  for (int j : candidates(i))
  {
    if (!edgeBetween(i, j, e))
      continue;
    now.push_back(j);
    insertEdge(e);
  }
  for (int j : before)
    if (std::find(now.begin(), now.end(), j) == now.end())
      removeEdge(i, j);
}

GraphChanges SharedSpaceGraph::setObstacles(std::vector<Obstacle> obstacles)
{
  obstacles_ = std::move(obstacles);
  GraphChanges ch;
  if (!built_)
    return ch;  // counted by the first build
  std::set<std::pair<int, int>> reweighted;
  for (int i = 0; i < static_cast<int>(nodes_.size()); ++i)
  {
    GraphNode& n = nodes_[i];
    const int old_count = n.obstacle_count;
    const double old_volume = n.obstacle_volume;
    countObstacles(n);
    if (n.obstacle_count == old_count && n.obstacle_volume == old_volume)
      continue;
    ch.restated.push_back(i);
    for (int j : adj_[i])
    {
      GraphEdge& ed = edges_.at(pairKey(i, j));
      const double w = weightOf(ed.a, ed.b);
      if (std::abs(w - ed.weight) > WEIGHT_EPS)
      {
        ed.weight = w;
        reweighted.insert({ed.a, ed.b});
      }
    }
  }
  ch.reweighted.assign(reweighted.begin(), reweighted.end());
  if (!ch.empty())
    ++version_;
  return ch;
}

std::vector<int> SharedSpaceGraph::neighbors(int node) const
{
  std::vector<int> v = adj_.at(node);
  std::sort(v.begin(), v.end());
  return v;
}

const GraphEdge* SharedSpaceGraph::edge(int a, int b) const
{
  auto it = edges_.find(pairKey(a, b));
  return it == edges_.end() ? nullptr : &it->second;
}

std::vector<GraphEdge> SharedSpaceGraph::edges() const
{
  std::vector<GraphEdge> out;
  out.reserve(edges_.size());
  for (const auto& [k, e] : edges_)
    out.push_back(e);
  std::sort(out.begin(), out.end(), [](const GraphEdge& x, const GraphEdge& y) {
    return std::make_pair(x.a, x.b) < std::make_pair(y.a, y.b);
  });
  return out;
}
}  // namespace ssg
