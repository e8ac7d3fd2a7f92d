#include "ssg_core/report.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace ssg
{
namespace
{
std::string fmt(const char* f, ...)
{
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

std::string vec(const Eigen::Vector3d& v)
{
  return fmt("[%6.3f %6.3f %6.3f]", v.x(), v.y(), v.z());
}

std::string armList(const SharedSpaceGraph& g, const std::vector<int>& v)
{
  std::string s;
  for (int i : v)
    s += (s.empty() ? "" : ", ") + g.nodes()[i].arm.id;
  return s.empty() ? "(none)" : s;
}
}  // namespace

void printGraph(std::ostream& out, const SharedSpaceGraph& g)
{
  out << fmt("D-SSG version %llu: %zu arms, %zu edges (reach model %s, weight %s)\n",
             static_cast<unsigned long long>(g.version()), g.nodes().size(), g.edgeCount(),
             reachModelName(g.options().reach_model), weightModeName(g.options().weight));
  out << "  arms (reach centre x_i and radius l_i in the world frame, obstacles in the workspace):\n";
  for (std::size_t i = 0; i < g.nodes().size(); ++i)
  {
    const auto& n = g.nodes()[i];
    out << fmt("    %2zu %-18s %s x_i %s l_i %.3f m, obstacles %d (%.4f m^3)\n", i, n.arm.id.c_str(),
               n.arm.mobile ? "mobile" : "fixed ", vec(n.center).c_str(), n.arm.sphere.radius, n.obstacle_count,
               n.obstacle_volume);
  }
  out << "  edges (shared workspaces):\n";
  for (const auto& e : g.edges())
    out << fmt("    %-18s -- %-18s weight %.3f  d %.3f m  shared centre %s\n", g.nodes()[e.a].arm.id.c_str(),
               g.nodes()[e.b].arm.id.c_str(), e.weight, e.distance, vec(e.shared_center).c_str());
  if (g.edgeCount() == 0)
    out << "    (none)\n";
}

void printChanges(std::ostream& out, const SharedSpaceGraph& g, const GraphChanges& ch)
{
  auto pairs = [&](const char* what, const std::vector<std::pair<int, int>>& v) {
    for (const auto& [a, b] : v)
    {
      const GraphEdge* e = g.edge(a, b);
      out << fmt("  %s %s -- %s%s\n", what, g.nodes()[a].arm.id.c_str(), g.nodes()[b].arm.id.c_str(),
                 e ? fmt(" (weight %.3f)", e->weight).c_str() : "");
    }
  };
  pairs("edge added:     ", ch.added);
  pairs("edge removed:   ", ch.removed);
  pairs("edge reweighted:", ch.reweighted);
  for (int i : ch.moved)
    out << fmt("  arm moved:       %s, reach centre now %s\n", g.nodes()[i].arm.id.c_str(),
               vec(g.nodes()[i].center).c_str());
  for (int i : ch.restated)
    out << fmt("  obstacles:       %s now has %d in its workspace\n", g.nodes()[i].arm.id.c_str(),
               g.nodes()[i].obstacle_count);
}

void printSequence(std::ostream& out, const SharedSpaceGraph& g, const Eigen::Vector3d& o_init,
                   const Eigen::Vector3d& o_goal, const ArmSequence& seq, const std::vector<MeetPoint>& mps)
{
  out << "  o_init " << vec(o_init) << " reached by: " << armList(g, armsReaching(g, o_init)) << "\n";
  out << "  o_goal " << vec(o_goal) << " reached by: " << armList(g, armsReaching(g, o_goal)) << "\n";
  if (seq.status != ArmSequence::OK)
  {
    out << "  arm sequence: none (" << ArmSequence::statusName(seq.status) << ")\n";
    return;
  }
  std::string arms;
  for (int i : seq.arms)
    arms += (arms.empty() ? "" : " -> ") + g.nodes()[i].arm.id;
  out << fmt("  arm sequence: %s  (%zu handoffs, cost %.3f)\n", arms.c_str(), seq.hops(), seq.cost);
  for (const auto& mp : mps)
    out << fmt("  meet point %s -> %s at %s m, clearance %s\n", g.nodes()[mp.giver].arm.id.c_str(),
               g.nodes()[mp.receiver].arm.id.c_str(), vec(mp.position).c_str(),
               std::isfinite(mp.clearance) ? fmt("%.3f m", mp.clearance).c_str() : "inf (no obstacle)");
}
}  // namespace ssg
