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

visualization_msgs::Marker deleteAll(const std::string& frame, const ros::Time& stamp)
{
  auto m = base(frame, stamp, "", 0, visualization_msgs::Marker::CUBE);
  m.action = visualization_msgs::Marker::DELETEALL;
  return m;
}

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
  out.markers.push_back(deleteAll(frame, stamp));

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
std_msgs::ColorRGBA armColor(std::size_t arm)
{
  static const float palette[6][3] = {{0.0f, 0.9f, 0.9f}, {1.0f, 1.0f, 0.0f}, {0.25f, 0.35f, 1.0f},
                                      {1.0f, 0.2f, 0.2f}, {0.6f, 1.0f, 0.6f}, {0.75f, 0.45f, 1.0f}};
  const float* c = palette[arm % 6];
  return rgba(c[0], c[1], c[2], 1.0f);
}

visualization_msgs::MarkerArray planMarkers(const ManipulationPlanner& planner, const TaskPlan& plan,
                                            const std::string& frame, const ros::Time& stamp)
{
  visualization_msgs::MarkerArray out;
  out.markers.push_back(deleteAll(frame, stamp));
  const CollisionWorld& cw = planner.collisionWorld();
  int id = 0;
  for (const auto& leg : plan.legs)
  {
    const auto a = static_cast<std::size_t>(leg.arm);
    // a transfer as one strip; a transit as a list of every other segment (dashed)
    auto m = base(frame, stamp, "planned_paths", id++,
                  leg.kind == Leg::TRANSFER ? visualization_msgs::Marker::LINE_STRIP : visualization_msgs::Marker::LINE_LIST);
    m.scale.x = leg.kind == Leg::TRANSFER ? 0.012 : 0.006;
    m.color = armColor(a);
    std::vector<geometry_msgs::Point> pts;
    for (const auto& q : leg.trajectory.q)
      pts.push_back(toMsg(Eigen::Vector3d(cw.toolPose(planner.collisionArm(a), q).translation())));
    if (leg.kind == Leg::TRANSFER)
      m.points = pts;
    else
      for (std::size_t k = 0; k + 1 < pts.size(); k += 2)
      {
        m.points.push_back(pts[k]);
        m.points.push_back(pts[k + 1]);
      }
    if (m.points.size() >= 2)
      out.markers.push_back(m);
  }
  for (std::size_t k = 0; k < plan.meet_points.size(); ++k)
  {
    auto m = base(frame, stamp, "plan_meet_points", static_cast<int>(k), visualization_msgs::Marker::SPHERE);
    m.pose.position = toMsg(plan.meet_points[k]);
    m.scale.x = m.scale.y = m.scale.z = 0.06;
    m.color = rgba(1.0f, 1.0f, 1.0f, 0.9f);
    out.markers.push_back(m);
  }
  int k = 0;
  for (const Eigen::Isometry3d* p : {&plan.object_start, &plan.object_end})
  {
    auto m = base(frame, stamp, "plan_object", k++, visualization_msgs::Marker::CUBE);
    m.pose = toMsg(*p);
    m.scale.x = m.scale.y = m.scale.z = 0.04;
    m.color = rgba(1.0f, 1.0f, 1.0f, 0.5f);
    out.markers.push_back(m);
  }
  return out;
}
visualization_msgs::MarkerArray bodyMarkers(const std::vector<Obstacle>& bodies, const std::string& ns,
                                            const std_msgs::ColorRGBA& color, const std::string& frame,
                                            const ros::Time& stamp)
{
  visualization_msgs::MarkerArray out;
  int id = 0;
  for (const auto& b : bodies)
  {
    const auto& d = b.shape.dimensions;
    auto m = base(frame, stamp, ns, id++, visualization_msgs::Marker::CUBE);
    switch (b.shape.type)
    {
      case Shape::BOX:
        m.scale.x = d.at(0), m.scale.y = d.at(1), m.scale.z = d.at(2);
        break;
      case Shape::CYLINDER:
        m.type = visualization_msgs::Marker::CYLINDER;
        m.scale.x = m.scale.y = 2.0 * d.at(0), m.scale.z = d.at(1);
        break;
      case Shape::SPHERE:
        m.type = visualization_msgs::Marker::SPHERE;
        m.scale.x = m.scale.y = m.scale.z = 2.0 * d.at(0);
        break;
    }
    m.pose = toMsg(b.pose);
    m.color = color;
    out.markers.push_back(m);
  }
  return out;
}

}  // namespace ssg
