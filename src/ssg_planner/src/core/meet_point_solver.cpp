#include "ssg_core/meet_point_solver.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace ssg
{
namespace
{
struct Problem
{
  const CollisionWorld* world;
  int giver, receiver;
  std::size_t na, nb;
  Eigen::Vector3d target;
  std::vector<double> x0;
  HandoffOptions o;

  void split(const double* x, std::vector<double>& qa, std::vector<double>& qb) const
  {
    qa.assign(x, x + na);
    qb.assign(x + na, x + na + nb);
  }
  void tools(const double* x, Eigen::Isometry3d& ta, Eigen::Isometry3d& tb) const
  {
    std::vector<double> qa, qb;
    split(x, qa, qb);
    ta = world->toolPose(giver, qa);
    tb = world->toolPose(receiver, qb);
  }
  /// The handoff's equality residual: the receiver's tool point where the relative
  /// transform puts it (3 values).
  Eigen::Vector3d residual(const double* x) const
  {
    Eigen::Isometry3d ta, tb;
    tools(x, ta, tb);
    return tb.translation() - (ta * o.receiver_in_giver).translation();
  }
};

/// Each arm's tool pose and Jacobian in the world frame at x.
struct Kinematics
{
  Eigen::Isometry3d ta, tb;
  Eigen::Matrix<double, 6, Eigen::Dynamic> ja, jb;
  Kinematics(const Problem& p, const double* x)
  {
    std::vector<double> qa, qb;
    p.split(x, qa, qb);
    one(*p.world, p.giver, qa, ta, ja);
    one(*p.world, p.receiver, qb, tb, jb);
  }
  static void one(const CollisionWorld& w, int arm, const std::vector<double>& q, Eigen::Isometry3d& t,
                  Eigen::Matrix<double, 6, Eigen::Dynamic>& j)
  {
    w.armModel(arm).jacobian(q, t, j);
    const Eigen::Isometry3d& base = w.armBase(arm);
    t = base * t;
    j.topRows<3>() = base.linear() * j.topRows<3>();
    j.bottomRows<3>() = base.linear() * j.bottomRows<3>();
  }
};

/// The objective: the grippers' midpoint at the target, the grippers face to face (with
/// orientation), near the start; and its gradient, from the arms' Jacobians.
double objectiveCb(unsigned n, const double* x, double* grad, void* data)
{
  const auto* p = static_cast<const Problem*>(data);
  const Kinematics k(*p, x);
  const Eigen::Vector3d mid = 0.5 * (k.ta.translation() + k.tb.translation());
  const Eigen::Vector3d e = mid - p->target;
  const Eigen::Matrix3d rel = p->o.receiver_in_giver.linear();
  const Eigen::Matrix3d D = k.tb.linear() - k.ta.linear() * rel;  // orientation residual
  double f = e.squaredNorm() + (p->o.orientation ? 0.1 * D.squaredNorm() : 0.0);
  auto skew = [](const Eigen::Vector3d& w) {
    Eigen::Matrix3d m;
    m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    return m;
  };
  for (std::size_t i = 0; i < p->x0.size(); ++i)
    f += 1e-4 * (x[i] - p->x0[i]) * (x[i] - p->x0[i]);
  for (unsigned i = 0; i < n && grad; ++i)
  {
    const bool giver = i < p->na;
    const auto col = giver ? k.ja.col(i) : k.jb.col(i - p->na);
    // d mid = 0.5 v; a rotation w turns R into [w]x R.
    double g = 2.0 * e.dot(0.5 * col.head<3>());
    if (p->o.orientation)
    {
      const Eigen::Matrix3d dR = giver ? Eigen::Matrix3d(-skew(col.tail<3>()) * k.ta.linear() * rel)
                                       : Eigen::Matrix3d(skew(col.tail<3>()) * k.tb.linear());
      g += 0.1 * 2.0 * (D.array() * dR.array()).sum();
    }
    grad[i] = g + 2e-4 * (x[i] - p->x0[i]);
  }
  return f;
}

/// Problem::residual and its Jacobian: r = p_b - (p_a + R_a d).
void constraintCb(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data)
{
  const auto* p = static_cast<const Problem*>(data);
  const Kinematics k(*p, x);
  const Eigen::Vector3d arm = k.ta.linear() * p->o.receiver_in_giver.translation();  // R_a d
  const Eigen::Vector3d r = k.tb.translation() - (k.ta.translation() + arm);
  for (unsigned c = 0; c < m; ++c)
    result[c] = r[c];
  if (grad)
    for (unsigned i = 0; i < n; ++i)
    {
      Eigen::Vector3d d;
      if (i < p->na)
        d = -(k.ja.col(i).head<3>() + k.ja.col(i).tail<3>().cross(arm));
      else
        d = k.jb.col(i - p->na).head<3>();
      for (unsigned c = 0; c < m; ++c)
        grad[c * n + i] = d[c];
    }
}
/// Allows the two grippers to touch for the life of the guard (while a handoff is solved).
struct GrippersAllowed
{
  CollisionWorld& w;
  std::vector<std::pair<std::string, std::string>> pairs;
  GrippersAllowed(CollisionWorld& world, int a, int b) : w(world), pairs(world.allowGrippers(a, b)) {}
  ~GrippersAllowed() { w.revokeAllowed(pairs); }
  GrippersAllowed(const GrippersAllowed&) = delete;
  GrippersAllowed& operator=(const GrippersAllowed&) = delete;
};

/// Both arms' joint travel from where they are [rad].
double travel(const std::vector<double>& qa, const std::vector<double>& qa0, const std::vector<double>& qb,
              const std::vector<double>& qb0)
{
  double t = 0.0;
  for (std::size_t j = 0; j < qa.size(); ++j)
    t += std::abs(qa[j] - qa0[j]);
  for (std::size_t j = 0; j < qb.size(); ++j)
    t += std::abs(qb[j] - qb0[j]);
  return t;
}
}  // namespace

std::string Handoff::why() const
{
  return std::to_string(tried) + (drawn ? " draws: " : " candidates: ") + std::to_string(no_giver_ik) +
         " out of the giver's reach, " +
         std::to_string(no_receiver_ik) + " out of the receiver's, " + std::to_string(missed) + " missed, " +
         std::to_string(colliding) + " in collision, " + std::to_string(tight) + " too tight";
}

std::vector<Eigen::Vector3d> meetPointCandidates(const CollisionWorld& world, const Eigen::Vector3d& ca, double ra,
                                                 const Eigen::Vector3d& cb, double rb, int count, bool in_plane,
                                                 const Eigen::Vector3d* toward, double centre_weight)
{
  const Eigen::Vector3d delta = cb - ca;
  const double d = delta.norm();
  std::vector<Eigen::Vector3d> points;
  if (d < 1e-9 || d >= ra + rb)
    return points;
  const Eigen::Vector3d u = delta / d;
  const double a = std::clamp((d * d + ra * ra - rb * rb) / (2 * d), d - rb, ra);
  const Eigen::Vector3d c = ca + a * u;
  const double rho = std::sqrt(std::max(0.0, ra * ra - a * a));
  // The disc's axes: one horizontal (in the plane of planar arms), one as vertical as can be.
  Eigen::Vector3d v2 = Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(u) * u;
  if (v2.norm() < 1e-6)
    v2 = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(u) * u;
  v2.normalize();
  const Eigen::Vector3d v1 = u.cross(v2).normalized();
  points.push_back(c);
  for (double f : {0.2, 0.4, 0.6, 0.8, 0.95, 0.999})
    for (int k = 0; k < 24; k += in_plane ? 12 : 1)
    {
      const double t = 2 * M_PI * k / 24;
      points.push_back(c + f * rho * (std::cos(t) * v1 + std::sin(t) * v2));
    }
  constexpr double CAP = 0.15;  // beyond this, clearance is not worth a longer reach
  std::vector<std::pair<double, double>> score;
  for (const auto& p : points)
    score.emplace_back(std::round(world.pointClearance(p, CAP) * 100.0) / 100.0,
                       centre_weight * (p - c).norm() + (toward ? (p - *toward).norm() : 0.0));
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return score[x].first > score[y].first || (score[x].first == score[y].first && score[x].second < score[y].second);
  });
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < order.size() && static_cast<int>(out.size()) < count; ++i)
    out.push_back(points[order[i]]);
  return out;
}

Handoff solveHandoff(CollisionWorld& world, int giver, int receiver, const std::vector<Eigen::Vector3d>& candidates,
                     const HandoffOptions& o, const std::function<bool(const HandoffSolution&)>& prefer)
{
  Handoff h;
  const GrippersAllowed hands(world, giver, receiver);  // they meet at a handoff
  const ArmPlanner pa(world, giver), pb(world, receiver);
  const std::vector<double> qa0 = world.configuration(giver), qb0 = world.configuration(receiver);
  const Eigen::Vector3d axis_line =
      (world.toolPose(receiver, qb0).translation() - world.toolPose(giver, qa0).translation()).normalized();
  const auto reaches = [&](const ReachSphere& s, const Eigen::Isometry3d& tool) {
    const double d = (tool.translation() - s.center).norm();
    return s.radius <= 0.0 || (d <= s.radius + o.position_tolerance && d >= s.inner - o.position_tolerance);
  };
  int found = 0;
  for (const auto& p : candidates)
  {
    ++h.tried;
    // Start: each arm alone, by IK: the giver approaching towards the receiver's base with
    // its lateral axis vertical, the receiver where the relative transform puts it, the
    // midpoint of the tool points at the candidate.
    Eigen::Vector3d a = world.armBase(receiver).translation() - world.armBase(giver).translation();
    a.z() = 0.0;
    a = a.norm() > 1e-6 ? a.normalized() : axis_line;
    Eigen::Isometry3d ta = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d tool_axes, world_axes;
    const Eigen::Vector3d up = std::abs(a.z()) > 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d lateral = (up - up.dot(a) * a).normalized();
    tool_axes << o.giver_approach, o.giver_lateral, o.giver_approach.cross(o.giver_lateral);
    world_axes << a, lateral, a.cross(lateral);
    ta.linear() = world_axes * tool_axes.inverse();
    const Eigen::Vector3d rel = ta.linear() * o.receiver_in_giver.translation();
    ta.translation() = p - 0.5 * rel;
    const Eigen::Isometry3d tb = ta * o.receiver_in_giver;
    IkOptions ik;
    ik.orientation = o.orientation;
    ik.free_roll = false;
    ik.position_tolerance = o.position_tolerance;
    ik.angle_tolerance = o.angle_tolerance;
    ik.restarts = o.ik_restarts;
    ik.seed = o.seed + static_cast<std::uint64_t>(h.tried);
    IkOptions giver_ik = ik;
    giver_ik.then = o.giver_home;
    std::vector<double> qa, qb;
    if (!reaches(o.giver_reach, ta) || !pa.ik(ta, qa0, giver_ik, qa))
    {
      ++h.no_giver_ik;
      continue;
    }
    if (!reaches(o.receiver_reach, tb) || !pb.ik(tb, qb0, ik, qb))
    {
      ++h.no_receiver_ik;
      continue;
    }

    // Both arms together: SLSQP keeps the handoff constraint and brings the midpoint to
    // the candidate, the grippers face to face, near the start.
    Problem prob{&world, giver, receiver, qa.size(), qb.size(), p, {}, o};
    std::vector<double> x(qa);
    x.insert(x.end(), qb.begin(), qb.end());
    prob.x0 = x;
    std::vector<double> lo, hi;
    for (int arm : {giver, receiver})
      for (const auto& l : world.armModel(arm).limits())
      {
        lo.push_back(l.continuous ? -2 * M_PI : l.lower);
        hi.push_back(l.continuous ? 2 * M_PI : l.upper);
      }
    try
    {
      nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(x.size()));
      opt.set_lower_bounds(lo);
      opt.set_upper_bounds(hi);
      opt.set_min_objective(objectiveCb, &prob);
      opt.add_equality_mconstraint(constraintCb, &prob, std::vector<double>(3, 1e-6));
      opt.set_xtol_rel(1e-6);
      opt.set_maxeval(100);
      double f = 0.0;
      opt.optimize(x, f);
    }
    catch (const std::exception&)
    {
      // A failed polish leaves the IK start, which already meets the constraint.
      x = prob.x0;
    }
    prob.split(x.data(), qa, qb);
    if (prob.residual(x.data()).norm() > o.position_tolerance)
    {
      ++h.missed;
      continue;
    }
    if (o.orientation)
    {
      Eigen::Isometry3d fa, fb;
      prob.tools(x.data(), fa, fb);
      const Eigen::Matrix3d err = (fa.linear() * o.receiver_in_giver.linear()).transpose() * fb.linear();
      if (Eigen::AngleAxisd(err).angle() > o.angle_tolerance)
      {
        ++h.missed;
        continue;
      }
    }
    // Collision-free, each with the other there, and with room to spare.
    world.setConfiguration(receiver, qb);
    const bool a_free = !world.inCollision(giver, qa);
    const double ca = a_free ? world.clearance(giver, qa) : 0.0;
    world.setConfiguration(giver, qa);
    const bool b_free = !world.inCollision(receiver, qb);
    const double cb = b_free ? world.clearance(receiver, qb) : 0.0;
    world.setConfiguration(giver, qa0);
    world.setConfiguration(receiver, qb0);
    if (!a_free || !b_free)
    {
      ++h.colliding;
      continue;
    }
    if (std::min(ca, cb) < o.min_clearance)
    {
      ++h.tight;
      continue;
    }
    ++found;
    HandoffSolution sol;
    sol.giver_q = qa;
    sol.receiver_q = qb;
    Eigen::Isometry3d fa, fb;
    prob.tools(x.data(), fa, fb);
    sol.position = 0.5 * (fa.translation() + fb.translation());
    sol.clearance = std::min(ca, cb);
    sol.travel = travel(qa, qa0, qb, qb0);
    sol.preferred = prefer && prefer(sol);
    h.solutions.push_back(std::move(sol));
    h.ok = true;
    if (h.solutions.back().preferred)
    {
      std::rotate(h.solutions.begin(), h.solutions.end() - 1, h.solutions.end());
      break;
    }
    if (found >= (prefer ? std::max(o.feasible, o.prefer_tries) : o.feasible))
      break;
  }
  auto rank = [](const HandoffSolution& s) { return std::make_pair(-std::round(s.clearance * 100.0), s.travel); };
  std::stable_sort(h.solutions.begin() + (h.ok && h.solutions.front().preferred ? 1 : 0), h.solutions.end(),
                   [&](const HandoffSolution& x, const HandoffSolution& y) { return rank(x) < rank(y); });
  return h;
}

Handoff sampleHandoff(CollisionWorld& world, int giver, int receiver, const HandoffOptions& o, int wanted, int draws)
{
  Handoff h;
  h.drawn = true;
  const GrippersAllowed hands(world, giver, receiver);
  const ArmPlanner pb(world, receiver);
  const std::vector<double> qa0 = world.configuration(giver), qb0 = world.configuration(receiver);
  const ReachSphere& s = o.receiver_reach;
  std::mt19937_64 rng(o.seed);
  IkOptions ik;
  ik.orientation = o.orientation;
  ik.position_tolerance = o.position_tolerance;
  ik.angle_tolerance = o.angle_tolerance;
  ik.restarts = o.ik_restarts;
  while (h.tried < draws && static_cast<int>(h.solutions.size()) < wanted)
  {
    ++h.tried;
    const std::vector<double> qa = world.armModel(giver).randomConfiguration(rng);
    if (world.inCollision(giver, qa))
    {
      ++h.colliding;
      continue;
    }
    const Eigen::Isometry3d tb = world.toolPose(giver, qa) * o.receiver_in_giver;
    const double d = (tb.translation() - s.center).norm();
    if (s.radius > 0.0 && (d > s.radius + o.position_tolerance || d < s.inner - o.position_tolerance))
    {
      ++h.no_receiver_ik;
      continue;
    }
    world.setConfiguration(giver, qa);
    ik.seed = o.seed + static_cast<std::uint64_t>(h.tried);
    std::vector<double> qb;
    const bool reached = pb.ik(tb, qb0, ik, qb);
    double ca = 0.0, cb = 0.0;
    bool free = false;
    if (reached)
    {
      cb = world.clearance(receiver, qb);
      world.setConfiguration(giver, qa0);
      world.setConfiguration(receiver, qb);
      free = !world.inCollision(giver, qa) && (o.giver_home.empty() || !world.inCollision(giver, o.giver_home));
      ca = free ? world.clearance(giver, qa) : 0.0;
    }
    world.setConfiguration(giver, qa0);
    world.setConfiguration(receiver, qb0);
    if (!reached)
    {
      ++h.no_receiver_ik;
      continue;
    }
    if (!free)
    {
      ++h.colliding;
      continue;
    }
    if (std::min(ca, cb) < o.min_clearance)
    {
      ++h.tight;
      continue;
    }
    HandoffSolution sol;
    sol.giver_q = qa;
    sol.receiver_q = qb;
    sol.position = 0.5 * (world.toolPose(giver, qa).translation() + tb.translation());
    sol.clearance = std::min(ca, cb);
    sol.travel = travel(qa, qa0, qb, qb0);
    h.solutions.push_back(std::move(sol));
    h.ok = true;
  }
  std::stable_sort(h.solutions.begin(), h.solutions.end(),
                   [](const HandoffSolution& x, const HandoffSolution& y) { return x.travel < y.travel; });
  return h;
}
}  // namespace ssg
