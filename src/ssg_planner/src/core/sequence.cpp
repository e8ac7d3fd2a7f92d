#include "ssg_core/sequence.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <queue>
#include <tuple>

namespace ssg
{
std::vector<int> armsReaching(const SharedSpaceGraph& graph, const Eigen::Vector3d& p)
{
  std::vector<int> out;
  const auto& nodes = graph.nodes();
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
    if (nodes[i].contains(p, graph.options().reach_model))
      out.push_back(i);
  return out;
}

const char* ArmSequence::statusName(Status s)
{
  switch (s)
  {
    case OK: return "OK";
    case NO_INIT_ARM: return "NO_INIT_ARM";
    case NO_GOAL_ARM: return "NO_GOAL_ARM";
    case DISCONNECTED: return "DISCONNECTED";
  }
  return "?";
}

ArmSequence shortestSequence(const SharedSpaceGraph& graph, const Eigen::Vector3d& o_init,
                             const Eigen::Vector3d& o_goal, SearchMethod method, const SequenceExclusions* without)
{
  ArmSequence out;
  const SequenceExclusions none;
  const SequenceExclusions& ex = without ? *without : none;
  const auto named = [](const std::vector<int>& list, int i) {
    return std::find(list.begin(), list.end(), i) != list.end();
  };
  std::vector<int> init = armsReaching(graph, o_init);
  std::vector<int> goal = armsReaching(graph, o_goal);
  init.erase(std::remove_if(init.begin(), init.end(), [&](int i) { return named(ex.init, i); }), init.end());
  goal.erase(std::remove_if(goal.begin(), goal.end(), [&](int i) { return named(ex.goal, i); }), goal.end());
  const auto barred = [&](int u, int v) {
    return std::find(ex.handoffs.begin(), ex.handoffs.end(), std::make_pair(u, v)) != ex.handoffs.end();
  };
  if (init.empty())
  {
    out.status = ArmSequence::NO_INIT_ARM;
    return out;
  }
  if (goal.empty())
  {
    out.status = ArmSequence::NO_GOAL_ARM;
    return out;
  }
  const std::size_t n = graph.nodes().size();
  constexpr double INF = std::numeric_limits<double>::infinity();
  std::vector<double> cost(n, INF);
  std::vector<std::size_t> hops(n, 0);
  std::vector<int> pred(n, -1);

  if (method == SearchMethod::BFS)
  {
    std::deque<int> queue;
    for (int s : init)  // sorted by index
    {
      cost[s] = 0.0;
      queue.push_back(s);
    }
    while (!queue.empty())
    {
      const int u = queue.front();
      queue.pop_front();
      for (int v : graph.neighbors(u))
        if (cost[v] == INF && !barred(u, v))
        {
          cost[v] = cost[u] + 1.0;  // Def. 4.2.4
          hops[v] = hops[u] + 1;
          pred[v] = u;
          queue.push_back(v);
        }
    }
  }
  else
  {
    using Item = std::tuple<double, std::size_t, int>;  // cost, hops, node
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    for (int s : init)
    {
      cost[s] = 0.0;
      open.emplace(0.0, 0, s);
    }
    std::vector<bool> done(n, false);
    while (!open.empty())
    {
      const auto [c, h, u] = open.top();
      open.pop();
      if (done[u])
        continue;
      done[u] = true;
      for (int v : graph.neighbors(u))
      {
        if (done[v] || barred(u, v))
          continue;
        const double nc = c + graph.edge(u, v)->weight;  // Def. 4.2.7
        const std::size_t nh = h + 1;
        const bool better = nc < cost[v] - 1e-12 ||
                            (std::abs(nc - cost[v]) <= 1e-12 && (nh < hops[v] || (nh == hops[v] && u < pred[v])));
        if (better)
        {
          cost[v] = nc;
          hops[v] = nh;
          pred[v] = u;
          open.emplace(nc, nh, v);
        }
      }
    }
  }

  int best = -1;
  for (int g : goal)  // sorted by index: the first of equals wins
    if (cost[g] < INF &&
        (best < 0 || cost[g] < cost[best] - 1e-12 || (std::abs(cost[g] - cost[best]) <= 1e-12 && hops[g] < hops[best])))
      best = g;
  if (best < 0)
  {
    out.status = ArmSequence::DISCONNECTED;
    return out;
  }
  for (int v = best; v >= 0; v = pred[v])
    out.arms.push_back(v);
  std::reverse(out.arms.begin(), out.arms.end());
  out.cost = cost[best];
  return out;
}

double clearance(const SharedSpaceGraph& graph, const Eigen::Vector3d& p)
{
  double c = std::numeric_limits<double>::infinity();
  for (const auto& o : graph.obstacles())
    c = std::min(c, o.distance(p));
  return c;
}

MeetPoint meetPointCandidate(const SharedSpaceGraph& graph, int giver, int receiver, double clearance_cap)
{
  MeetPoint mp;
  mp.giver = giver;
  mp.receiver = receiver;
  const GraphEdge* e = graph.edge(giver, receiver);
  if (!e)
    return mp;
  if (graph.options().reach_model == ReachModel::SPHERE)
  {
    mp.position = e->shared_center;
    mp.clearance = clearance(graph, mp.position);
    return mp;
  }
  const GraphNode& a = graph.nodes()[giver];
  const GraphNode& b = graph.nodes()[receiver];
  const double s = a.arm.volume->voxel_size;
  double best_clear = -1.0, best_dist = 0.0;
  auto x = a.world_voxels.begin(), y = b.world_voxels.begin();
  while (x != a.world_voxels.end() && y != b.world_voxels.end())
  {
    if (*x < *y)
      ++x;
    else if (*y < *x)
      ++y;
    else
    {
      const Eigen::Vector3d c = voxelCenter(*x, s);
      const double raw = clearance(graph, c);
      const double cl = std::min(raw, clearance_cap);
      const double dist = (c - e->shared_center).norm();
      if (cl > best_clear + 1e-12 || (std::abs(cl - best_clear) <= 1e-12 && dist < best_dist))
      {
        best_clear = cl;
        best_dist = dist;
        mp.position = c;
        mp.clearance = raw;
      }
      ++x;
      ++y;
    }
  }
  return mp;
}

std::vector<MeetPoint> meetPoints(const SharedSpaceGraph& graph, const ArmSequence& sequence, double clearance_cap)
{
  std::vector<MeetPoint> out;
  for (std::size_t k = 0; k + 1 < sequence.arms.size(); ++k)
    out.push_back(meetPointCandidate(graph, sequence.arms[k], sequence.arms[k + 1], clearance_cap));
  return out;
}
}  // namespace ssg
