#include "ssg_planner/markers.h"

#include <algorithm>

#include "ssg_planner/conversions.h"

namespace ssg
{
namespace
{
std_msgs::ColorRGBA rgba(float r, float g, float b, float a)
{
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

visualization_msgs::Marker base(const std::string& frame, const ros::Time& stamp, const std::string& ns, int id,
                                int type)
{
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  return m;
}
}  // namespace

std_msgs::ColorRGBA weightColor(double w, double w_min, double w_max)
{
  const double t = w_max > w_min ? std::clamp((w - w_min) / (w_max - w_min), 0.0, 1.0) : 0.0;
  // green (0, 0.8, 0) -> yellow (1, 0.85, 0) -> red (0.9, 0, 0)
  if (t < 0.5)
    return rgba(static_cast<float>(2 * t), static_cast<float>(0.8 + 0.1 * t), 0.0f, 1.0f);
  return rgba(static_cast<float>(1.0 - 0.2 * (t - 0.5)), static_cast<float>(0.85 * (2 - 2 * t)), 0.0f, 1.0f);
}

visualization_msgs::MarkerArray graphMarkers(const SharedSpaceGraph& g, const std::vector<DrawnSequence>& sequences,
                                             const std::string& frame, const ros::Time& stamp)
{
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray out;
  Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = stamp;
  clear.action = Marker::DELETEALL;
  out.markers.push_back(clear);

  const auto& nodes = g.nodes();
  const bool volume = g.options().reach_model == ReachModel::VOLUME;
  for (std::size_t i = 0; i < nodes.size(); ++i)
  {
    const auto& n = nodes[i];
    if (volume && n.arm.volume)
    {
      Marker m = base(frame, stamp, "reach", static_cast<int>(i), Marker::CUBE_LIST);
      const double s = n.arm.volume->voxel_size;
      m.scale.x = m.scale.y = m.scale.z = s;
      m.color = rgba(0.2f, 0.5f, 1.0f, 0.08f);
      for (VoxelKey k : n.world_voxels)
        m.points.push_back(toMsg(voxelCenter(k, s)));
      out.markers.push_back(m);
    }
    else
    {
      Marker m = base(frame, stamp, "reach", static_cast<int>(i), Marker::SPHERE);
      m.pose.position = toMsg(n.center);
      m.scale.x = m.scale.y = m.scale.z = 2.0 * n.arm.sphere.radius;
      m.color = rgba(0.2f, 0.5f, 1.0f, 0.12f);
      out.markers.push_back(m);
    }
    Marker label = base(frame, stamp, "labels", static_cast<int>(i), Marker::TEXT_VIEW_FACING);
    label.pose.position = toMsg(Eigen::Vector3d(n.center + Eigen::Vector3d(0, 0, 0.08)));
    label.scale.z = 0.06;
    label.color = rgba(1.0f, 1.0f, 1.0f, 1.0f);
    label.text = n.arm.id + (n.obstacle_count ? " (" + std::to_string(n.obstacle_count) + " obst.)" : "");
    out.markers.push_back(label);
  }

  const auto edges = g.edges();
  if (!edges.empty())
  {
    double w_min = edges.front().weight, w_max = w_min;
    for (const auto& e : edges)
    {
      w_min = std::min(w_min, e.weight);
      w_max = std::max(w_max, e.weight);
    }
    Marker m = base(frame, stamp, "edges", 0, Marker::LINE_LIST);
    m.scale.x = 0.015;
    m.color = rgba(0.0f, 0.8f, 0.0f, 1.0f);
    for (const auto& e : edges)
    {
      const auto c = weightColor(e.weight, w_min, w_max);
      m.points.push_back(toMsg(nodes[e.a].center));
      m.points.push_back(toMsg(nodes[e.b].center));
      m.colors.push_back(c);
      m.colors.push_back(c);
    }
    out.markers.push_back(m);
  }

  for (std::size_t k = 0; k < sequences.size(); ++k)
  {
    const auto& s = sequences[k];
    if (s.sequence.status != ArmSequence::OK)
      continue;
    // The object's route: o_init, each meet point, o_goal.
    Marker path = base(frame, stamp, "sequence", static_cast<int>(k), Marker::LINE_STRIP);
    path.scale.x = 0.025;
    path.color = rgba(1.0f, 0.0f, 1.0f, 1.0f);
    path.points.push_back(toMsg(s.o_init));
    for (const auto& mp : s.meet_points)
      path.points.push_back(toMsg(mp.position));
    path.points.push_back(toMsg(s.o_goal));
    out.markers.push_back(path);
    Marker mps = base(frame, stamp, "meet_points", static_cast<int>(k), Marker::SPHERE_LIST);
    mps.scale.x = mps.scale.y = mps.scale.z = 0.05;
    mps.color = rgba(1.0f, 0.6f, 0.0f, 1.0f);
    for (const auto& mp : s.meet_points)
      mps.points.push_back(toMsg(mp.position));
    if (!mps.points.empty())
      out.markers.push_back(mps);
  }
  return out;
}
}  // namespace ssg
