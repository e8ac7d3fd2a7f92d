// planJson: the plan as `ssg_plan --json` writes it (the schema is in the README).
#include "ssg_core/manipulation.h"

#include <iomanip>
#include <sstream>

namespace ssg
{
namespace
{
std::string num(double v)
{
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

std::string arr(const std::vector<double>& v)
{
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

std::string vec3(const Eigen::Vector3d& v)
{
  return arr({v.x(), v.y(), v.z()});
}

std::string str(const std::string& s)
{
  std::string out = "\"";
  for (char c : s)
    out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

std::string pose(const Eigen::Isometry3d& p)
{
  return "{\"xyz\": " + vec3(p.translation()) + ", \"rpy\": " + vec3(rpyFromRotation(p.linear())) + "}";
}
}  // namespace

std::string planJson(const World& world, const ManipulationPlanner& planner, const std::vector<TaskPlan>& plans,
                     const std::vector<Eigen::Isometry3d>& goals, const Schedule& schedule)
{
  const Scene& s = world.scene();
  std::ostringstream j;
  j << "{\n  \"scene\": " << str(s.name) << ",\n  \"arms\": [";
  for (std::size_t a = 0; a < world.arms().size(); ++a)
  {
    const WorldArm& wa = world.arms()[a];
    const RobotSpec& rs = s.robots[wa.robot];
    const auto& node = world.graph().nodes()[world.graph().find(wa.id)];
    j << (a ? "," : "") << "\n    {\"name\": " << str(wa.id) << ", \"urdf\": "
      << str(robotsDirFor(s.file) + "/" + rs.model + ".urdf.xacro") << ", \"xacro_args\": {";
    bool first = true;
    for (const auto& [k, v] : rs.args)
    {
      j << (first ? "" : ", ") << str(k) << ": " << str(v);
      first = false;
    }
    j << "}, \"base_pose\": " << pose(node.arm.base_pose) << ", \"root_link\": " << str(wa.chain->root())
      << ", \"joint_names\": [";
    for (std::size_t k = 0; k < wa.chain->jointNames().size(); ++k)
      j << (k ? ", " : "") << str(wa.chain->jointNames()[k]);
    j << "], \"gripper_link\": " << str(wa.chain->tip()) << ", \"start_q\": " << arr(planner.home(a)) << "}";
  }
  j << "\n  ],\n  \"bodies\": [";
  bool first = true;
  auto body = [&](const std::string& name, const Shape& sh, const Eigen::Isometry3d& p, bool movable) {
    j << (first ? "" : ",") << "\n    {\"name\": " << str(name) << ", \"shape\": " << str(Shape::typeName(sh.type))
      << ", \"dimensions\": " << arr(sh.dimensions) << ", \"pose\": " << pose(p)
      << ", \"movable\": " << (movable ? "true" : "false") << "}";
    first = false;
  };
  for (const auto& o : world.graph().obstacles())
    body(o.id, o.shape, o.pose, false);
  for (const auto& o : s.objects)
    body(o.name, o.shape, world.objectPose(o.name), true);
  j << "\n  ],\n  \"tasks\": [";
  double t_graph = 0, t_seq = 0, t_mp = 0, t_motion = 0, t_total = 0;
  for (std::size_t i = 0; i < plans.size(); ++i)
  {
    const TaskPlan& tp = plans[i];
    j << (i ? "," : "") << "\n    {\"name\": " << str(tp.task) << ", \"object\": " << str(tp.object)
      << ", \"goal\": " << pose(goals[i]) << ", \"result\": " << str(taskCodeName(tp.code))
      << ", \"message\": " << str(tp.message) << ", \"start_time\": " << num(schedule.offsets.at(i))
      << ", \"concurrent\": " << (schedule.concurrent.at(i) ? "true" : "false") << ", \"arm_sequence\": [";
    for (std::size_t k = 0; k < tp.sequence.size(); ++k)
      j << (k ? ", " : "") << str(world.arms()[tp.sequence[k]].id);
    j << "], \"meet_points\": [";
    for (std::size_t k = 0; k < tp.meet_points.size(); ++k)
      j << (k ? ", " : "") << vec3(tp.meet_points[k]);
    j << "], \"legs\": [";
    for (std::size_t k = 0; k < tp.legs.size(); ++k)
    {
      const Leg& leg = tp.legs[k];
      j << (k ? "," : "") << "\n      {\"arm\": " << str(world.arms()[leg.arm].id)
        << ", \"kind\": " << str(leg.kind == Leg::TRANSIT ? "transit" : "transfer")
        << ", \"purpose\": " << str(leg.purpose);
      if (leg.kind == Leg::TRANSFER)
        j << ", \"grasp\": " << pose(leg.grasp);
      j << ", \"points\": [";
      for (std::size_t p = 0; p < leg.trajectory.q.size(); ++p)
        j << (p ? ", " : "") << "{\"t\": " << num(leg.start_time + leg.trajectory.t[p])
          << ", \"q\": " << arr(leg.trajectory.q[p]) << "}";
      j << "]}";
    }
    j << "]}";
    t_graph = tp.t_graph;  // one graph serves every task
    t_seq += tp.t_sequence;
    t_mp += tp.t_meet_points;
    t_motion += tp.t_motion;
    t_total += tp.t_total;
  }
  j << "\n  ],\n  \"timing_ms\": {\"graph\": " << num(t_graph) << ", \"sequence\": " << num(t_seq)
    << ", \"meet_points\": " << num(t_mp) << ", \"motion\": " << num(t_motion) << ", \"total\": " << num(t_total)
    << "}\n}\n";
  return j.str();
}
}  // namespace ssg

