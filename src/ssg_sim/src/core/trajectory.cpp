#include "ssg_sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace ssg_sim
{
const char* execCodeName(ExecCode c)
{
  switch (c)
  {
    case ExecCode::SUCCESSFUL:
      return "SUCCESSFUL";
    case ExecCode::INVALID_GOAL:
      return "INVALID_GOAL";
    case ExecCode::INVALID_JOINTS:
      return "INVALID_JOINTS";
    case ExecCode::PATH_TOLERANCE_VIOLATED:
      return "PATH_TOLERANCE_VIOLATED";
    case ExecCode::GOAL_TOLERANCE_VIOLATED:
      return "GOAL_TOLERANCE_VIOLATED";
    case ExecCode::COLLISION:
      return "COLLISION";
    case ExecCode::PREEMPTED:
      return "PREEMPTED";
  }
  return "UNKNOWN";
}

namespace
{
ExecStatus fail(ExecCode c, const std::string& m) { return {c, m}; }
}  // namespace

ExecStatus checkTrajectory(const SimWorld& sim, std::size_t arm, const Trajectory& tr, const ExecOptions& o)
{
  if (arm >= sim.world().arms().size())
    return fail(ExecCode::INVALID_JOINTS, "no arm " + std::to_string(arm));
  const std::string& id = sim.world().arms()[arm].id;
  const auto& arm_joints = sim.armJoints(arm);
  std::set<int> seen;
  std::vector<int> idx;
  for (const auto& n : tr.joint_names)
  {
    const int j = sim.jointIndex(n);
    if (j < 0)
      return fail(ExecCode::INVALID_JOINTS, "unknown joint '" + n + "' (joints are \"<robot>/<joint>\")");
    if (std::find(arm_joints.begin(), arm_joints.end(), j) == arm_joints.end())
      return fail(ExecCode::INVALID_JOINTS, "joint '" + n + "' is not one of " + id + "'s");
    if (!seen.insert(j).second)
      return fail(ExecCode::INVALID_JOINTS, "joint '" + n + "' is named twice");
    idx.push_back(j);
  }
  if (idx.size() != arm_joints.size())
    return fail(ExecCode::INVALID_JOINTS, id + " has " + std::to_string(arm_joints.size()) + " joints, the trajectory names " +
                                              std::to_string(idx.size()));
  if (tr.t.empty())
    return fail(ExecCode::INVALID_GOAL, "the trajectory has no point");
  if (tr.q.size() != tr.t.size() || (!tr.v.empty() && tr.v.size() != tr.t.size()))
    return fail(ExecCode::INVALID_GOAL, "the trajectory has " + std::to_string(tr.t.size()) + " times, " +
                                            std::to_string(tr.q.size()) + " positions and " +
                                            std::to_string(tr.v.size()) + " velocities");
  const auto q_now = sim.jointPositions();
  double t_prev = -1.0;
  for (std::size_t p = 0; p < tr.t.size(); ++p)
  {
    const double t = tr.t[p];
    const auto& q = tr.q[p];
    const std::vector<double>* v = tr.v.empty() || tr.v[p].empty() ? nullptr : &tr.v[p];
    const std::string at = "point " + std::to_string(p);
    if (q.size() != idx.size())
      return fail(ExecCode::INVALID_GOAL, at + " has " + std::to_string(q.size()) + " positions for " +
                                              std::to_string(idx.size()) + " joints");
    if (v && v->size() != idx.size())
      return fail(ExecCode::INVALID_GOAL, at + " has " + std::to_string(v->size()) + " velocities for " +
                                              std::to_string(idx.size()) + " joints");
    if (!std::isfinite(t) || t < 0.0 || t <= t_prev)
      return fail(ExecCode::INVALID_GOAL, at + ": time " + std::to_string(t) +
                                              " is not finite, negative, or not after the last point's");
    for (std::size_t i = 0; i < idx.size(); ++i)
    {
      const auto& l = sim.jointLimits(idx[i]);
      if (!std::isfinite(q[i]) || (v && !std::isfinite((*v)[i])))
        return fail(ExecCode::INVALID_GOAL, at + ": " + tr.joint_names[i] + " is not finite");
      if (!l.continuous && (q[i] < l.lower - 1e-6 || q[i] > l.upper + 1e-6))
      {
        std::ostringstream s;
        s << at << ": " << tr.joint_names[i] << " = " << q[i] << " is outside its limits [" << l.lower << ", "
          << l.upper << "]";
        return fail(ExecCode::INVALID_GOAL, s.str());
      }
      // the move from the last point (or from where the joint is, for the first)
      const double from = p == 0 ? q_now[idx[i]] : tr.q[p - 1][i];
      const double dt = p == 0 ? t : t - t_prev;
      const double d = std::abs(q[i] - from);
      if (p == 0 && t == 0.0)
      {
        if (d > o.start_tolerance)
        {
          std::ostringstream s;
          s << "point 0 at t = 0: " << tr.joint_names[i] << " = " << q[i] << " is " << d
            << " from where the joint is (" << from << ")";
          return fail(ExecCode::INVALID_GOAL, s.str());
        }
      }
      else if (l.velocity > 0.0 && d > o.velocity_margin * l.velocity * dt + 1e-9)
      {
        std::ostringstream s;
        s << at << ": " << tr.joint_names[i] << " moves " << d << " in " << dt << " s, faster than its limit "
          << l.velocity;
        return fail(ExecCode::INVALID_GOAL, s.str());
      }
    }
    t_prev = t;
  }
  return {};
}

TrajectoryFollower::TrajectoryFollower(SimWorld& sim, std::size_t arm, const Trajectory& tr, const ExecOptions& o)
  : sim_(sim), arm_(arm), o_(o), t0_(sim.time())
{
  for (const auto& n : tr.joint_names)
    joints_.push_back(sim.jointIndex(n));
  if (tr.t.front() > 0.0)
    points_.push_back({0.0, actual(), std::vector<double>(joints_.size(), 0.0)});
  for (std::size_t p = 0; p < tr.t.size(); ++p)
    points_.push_back({tr.t[p], tr.q[p], tr.v.empty() ? std::vector<double>() : tr.v[p]});
  // velocities where none are given: zero at the ends, the mean of the two moves between
  for (std::size_t p = 0; p < points_.size(); ++p)
  {
    if (!points_[p].v.empty())
      continue;
    points_[p].v.assign(joints_.size(), 0.0);
    if (p == 0 || p + 1 == points_.size())
      continue;
    for (std::size_t i = 0; i < joints_.size(); ++i)
    {
      const double a = (points_[p].q[i] - points_[p - 1].q[i]) / (points_[p].t - points_[p - 1].t);
      const double b = (points_[p + 1].q[i] - points_[p].q[i]) / (points_[p + 1].t - points_[p].t);
      points_[p].v[i] = a * b > 0.0 ? 0.5 * (a + b) : 0.0;  // no overshoot at a turn
    }
  }
}

double TrajectoryFollower::elapsed() const { return sim_.time() - t0_; }

std::vector<double> TrajectoryFollower::desired(double t) const
{
  std::vector<double> q(joints_.size());
  if (t >= points_.back().t)
    return points_.back().q;
  const auto it = std::upper_bound(points_.begin(), points_.end(), t,
                                   [](double x, const Point& p) { return x < p.t; });
  const Point& b = *it;
  const Point& a = *(it - 1);
  const double h = b.t - a.t, s = (t - a.t) / h;
  // cubic Hermite between the two points
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  for (std::size_t i = 0; i < q.size(); ++i)
    q[i] = h00 * a.q[i] + h10 * h * a.v[i] + h01 * b.q[i] + h11 * h * b.v[i];
  return q;
}

std::vector<double> TrajectoryFollower::actual() const
{
  const auto q = sim_.jointPositions();
  std::vector<double> out;
  for (int j : joints_)
    out.push_back(q[j]);
  return out;
}

bool TrajectoryFollower::update()
{
  if (done_)
    return true;
  const double t = elapsed();
  const auto now = actual();
  const auto want = desired(t);
  const double t_end = points_.back().t;
  double worst = 0.0;
  std::size_t worst_i = 0;
  for (std::size_t i = 0; i < now.size(); ++i)
    if (std::abs(now[i] - want[i]) > worst)
    {
      worst = std::abs(now[i] - want[i]);
      worst_i = i;
    }
  auto finish = [&](ExecCode c, const std::string& m) {
    status_ = {c, m};
    done_ = true;
    for (std::size_t i = 0; i < joints_.size(); ++i)
      sim_.setJointTarget(joints_[i], c == ExecCode::SUCCESSFUL ? points_.back().q[i] : now[i]);
    return true;
  };
  // a collision first: it is why the arm strays from its path
  if (const auto c = sim_.collision(arm_, o_.collision_depth))
  {
    const bool mine_a = c->arm_a == static_cast<int>(arm_);
    return finish(ExecCode::COLLISION, (mine_a ? c->a : c->b) + " touches " + (mine_a ? c->b : c->a) + " (" +
                                           std::to_string(1e3 * c->depth) + " mm deep) at t = " + std::to_string(t) +
                                           " s");
  }
  if (t <= t_end && worst > o_.path_tolerance)
  {
    std::ostringstream s;
    s << sim_.jointNames()[joints_[worst_i]] << " is " << worst << " from the path at t = " << t << " s (tolerance "
      << o_.path_tolerance << ")";
    return finish(ExecCode::PATH_TOLERANCE_VIOLATED, s.str());
  }
  if (t >= t_end)
  {
    if (worst <= o_.goal_tolerance)
      return finish(ExecCode::SUCCESSFUL, "reached the last point");
    if (t > t_end + o_.goal_time)
    {
      std::ostringstream s;
      s << sim_.jointNames()[joints_[worst_i]] << " is " << worst << " from the last point " << o_.goal_time
        << " s after its time (tolerance " << o_.goal_tolerance << ")";
      return finish(ExecCode::GOAL_TOLERANCE_VIOLATED, s.str());
    }
  }
  // targets for the next step
  const double dt = sim_.options().step;
  const auto next = desired(t + dt);
  for (std::size_t i = 0; i < joints_.size(); ++i)
    sim_.setJointTarget(joints_[i], next[i], t + dt <= t_end ? (next[i] - want[i]) / dt : 0.0);
  return false;
}

void TrajectoryFollower::cancel(const std::string& why)
{
  if (done_)
    return;
  const auto now = actual();
  for (std::size_t i = 0; i < joints_.size(); ++i)
    sim_.setJointTarget(joints_[i], now[i]);
  status_ = {ExecCode::PREEMPTED, why};
  done_ = true;
}
}  // namespace ssg_sim
