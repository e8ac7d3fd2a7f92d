#include "ssg_core/plan_check.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ssg_core/geometry.h"
#include "yaml_reader.h"

namespace ssg
{
namespace
{
std::string fixed(double v, int digits = 3)
{
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

/// The legs' indices by start time (plan order among equal starts).
std::vector<std::size_t> byStart(const TaskPlan& plan)
{
  std::vector<std::size_t> order(plan.legs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return plan.legs[a].start_time < plan.legs[b].start_time; });
  return order;
}
}  // namespace

std::vector<GraspEvent> eventsFromLegs(const TaskPlan& plan)
{
  std::vector<GraspEvent> events;
  std::map<int, double> last_end;  // each arm's legs so far: where the last one ended
  int holder = -1;
  double let_go = 0.0;  // the end of the holder's last transfer leg
  for (std::size_t k : byStart(plan))
  {
    const Leg& leg = plan.legs[k];
    if (leg.kind == Leg::TRANSFER && leg.arm != holder)
    {
      const auto before = last_end.find(leg.arm);
      const double t = before != last_end.end() ? before->second : leg.start_time;
      events.push_back({GraspEvent::GRASP, leg.arm, t});
      if (holder >= 0)
        events.push_back({GraspEvent::RELEASE, holder, t});
      holder = leg.arm;
    }
    if (leg.kind == Leg::TRANSFER)
      let_go = leg.end();
    last_end[leg.arm] = leg.end();
  }
  if (holder >= 0)
    events.push_back({GraspEvent::RELEASE, holder, let_go});
  std::stable_sort(events.begin(), events.end(),
                   [](const GraspEvent& a, const GraspEvent& b) { return a.time < b.time; });
  return events;
}

std::vector<std::vector<std::string>> checkPlans(const World& world, const std::vector<TaskPlan>& plans,
                                                 const std::vector<Eigen::Isometry3d>& goals,
                                                 const std::vector<double>& starts, const PlanCheckOptions& o)
{
  const std::size_t n_plans = plans.size();
  if (goals.size() != n_plans || starts.size() != n_plans)
    throw std::invalid_argument("checkPlans: one goal and one start time per plan");
  std::vector<std::vector<std::string>> problems(n_plans);
  std::vector<const BodySpec*> body(n_plans);
  std::vector<std::string> owner(n_plans);
  for (std::size_t i = 0; i < n_plans; ++i)
  {
    body[i] = world.scene().object(plans[i].object);
    owner[i] = "object/" + plans[i].object;
    if (!body[i] && !plans[i].object.empty())
      problems[i].push_back("the scene has no object '" + plans[i].object + "'");
    if (!std::isfinite(starts[i]))
      problems[i].push_back("its start time is not finite");
  }
  const auto anyProblem = [&] {
    return std::any_of(problems.begin(), problems.end(), [](const auto& p) { return !p.empty(); });
  };
  if (anyProblem())
    return problems;
  ManipulationPlanner replay(world, 0.0);  // freshly built: arms home, objects where the scene has them, true shapes
  CollisionWorld& cw = replay.collisionWorld();
  if (o.prepare)
    o.prepare(cw);
  const std::size_t n_arms = world.arms().size();
  auto name = [&](std::size_t i, std::size_t k) {
    const Leg& leg = plans[i].legs[k];
    const std::string arm = leg.arm >= 0 && static_cast<std::size_t>(leg.arm) < n_arms
                                ? world.arms()[static_cast<std::size_t>(leg.arm)].id
                                : "arm " + std::to_string(leg.arm);
    return "leg " + std::to_string(k) + " (" + arm + " " + leg.purpose + ")";
  };

  // Each leg alone: its arm, its points, the limits.
  bool whole = true;  // every leg can be replayed
  for (std::size_t i = 0; i < n_plans; ++i)
  {
    const TaskPlan& plan = plans[i];
    for (std::size_t k = 0; k < plan.legs.size(); ++k)
    {
      const Leg& leg = plan.legs[k];
      if (leg.arm < 0 || static_cast<std::size_t>(leg.arm) >= n_arms)
      {
        problems[i].push_back(name(i, k) + ": no such arm");
        whole = false;
        continue;
      }
      const ArmModel& model = cw.armModel(replay.collisionArm(static_cast<std::size_t>(leg.arm)));
      const Trajectory& tr = leg.trajectory;
      bool sized = !tr.q.empty() && tr.q.size() == tr.t.size();
      for (const auto& q : tr.q)
        sized = sized && q.size() == model.dof();
      if (!sized)
      {
        problems[i].push_back(name(i, k) + ": no points, or points of the wrong size (" +
                              std::to_string(model.dof()) + " joints)");
        whole = false;
        continue;
      }
      if (std::abs(tr.t.front()) > 1e-9)
        problems[i].push_back(name(i, k) + ": its first point is not at its start");
      for (std::size_t p = 0; p < tr.q.size(); ++p)
      {
        const double t = leg.start_time + tr.t[p];
        bool finite = std::isfinite(tr.t[p]) && std::isfinite(leg.start_time);
        for (double v : tr.q[p])
          finite = finite && std::isfinite(v);
        if (!finite)
        {
          problems[i].push_back(name(i, k) + ": point " + std::to_string(p) + " is not finite");
          whole = false;
          break;
        }
        if (!model.withinLimits(tr.q[p], o.limit_tolerance))
        {
          problems[i].push_back(name(i, k) + ": point " + std::to_string(p) + " (t " + fixed(t) +
                                " s) is outside the limits");
          break;
        }
        if (p == 0)
          continue;
        const double dt = tr.t[p] - tr.t[p - 1];
        if (!(dt > 0.0))
        {
          problems[i].push_back(name(i, k) + ": its times do not rise at point " + std::to_string(p));
          whole = false;
          break;
        }
        bool slow = true;
        for (std::size_t j = 0; j < model.dof() && slow; ++j)
          slow = std::abs(tr.q[p][j] - tr.q[p - 1][j]) / dt <= model.limits()[j].velocity * (1 + o.velocity_tolerance);
        if (!slow)
        {
          problems[i].push_back(name(i, k) + ": a joint is faster than its velocity limit before point " +
                                std::to_string(p) + " (t " + fixed(t) + " s)");
          break;
        }
      }
    }
    for (std::size_t k = 0; k < plan.legs.size() && !body[i]; ++k)
      if (plan.legs[k].kind == Leg::TRANSFER)
      {
        problems[i].push_back(name(i, k) + ": a transfer leg in a plan without an object");
        whole = false;
      }
  }
  if (!whole)
    return problems;

  // The legs of all plans on one clock (times below are on it): plan i's from starts[i].
  struct Ref
  {
    std::size_t plan, leg;
    double start, end;
  };
  std::vector<Ref> legs;
  for (std::size_t i = 0; i < n_plans; ++i)
    for (std::size_t k : byStart(plans[i]))
      legs.push_back({i, k, starts[i] + plans[i].legs[k].start_time, starts[i] + plans[i].legs[k].end()});
  std::stable_sort(legs.begin(), legs.end(), [](const Ref& a, const Ref& b) { return a.start < b.start; });
  const auto legOf = [&](const Ref& r) -> const Leg& { return plans[r.plan].legs[r.leg]; };
  struct Event
  {
    std::size_t plan;
    GraspEvent ev;  // its time on the one clock
  };
  std::vector<Event> events;
  for (std::size_t i = 0; i < n_plans; ++i)
    for (GraspEvent ev : plans[i].events)
    {
      ev.time += starts[i];
      events.push_back({i, ev});
    }
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.ev.time < b.ev.time; });

  // Each arm starts each leg where it is, and moves in one leg at a time (else the replay
  // cannot say where it is, and stops here).
  {
    bool overlapping = false;
    std::vector<std::vector<double>> at(n_arms);
    std::vector<double> free_from(n_arms, 0.0);
    for (std::size_t a = 0; a < n_arms; ++a)
      at[a] = replay.home(a);
    for (const Ref& r : legs)
    {
      const Leg& leg = legOf(r);
      const auto a = static_cast<std::size_t>(leg.arm);
      double off = 0.0;
      for (std::size_t j = 0; j < at[a].size(); ++j)
        off = std::max(off, std::abs(leg.trajectory.q.front()[j] - at[a][j]));
      if (off > o.limit_tolerance)
        problems[r.plan].push_back(name(r.plan, r.leg) + ": starts " + fixed(off, 6) + " rad from where its arm is");
      if (r.start < free_from[a] - 1e-9)
      {
        problems[r.plan].push_back(name(r.plan, r.leg) + ": starts before its arm's leg before it ends");
        overlapping = true;
      }
      at[a] = leg.trajectory.q.back();
      free_from[a] = std::max(free_from[a], r.end);
    }
    if (overlapping)
      return problems;
  }

  // The replay in time: every moment where a leg has a point, a grasp or a release is a
  // knot; between two knots each moving arm goes straight in joint space, checked every
  // `resolution` rad with the others where they are then.
  std::vector<double> knots;
  for (const Ref& r : legs)
    for (double t : legOf(r).trajectory.t)
      knots.push_back(r.start + t);
  for (const Event& e : events)
    knots.push_back(e.ev.time);
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end(), [](double a, double b) { return b - a < 1e-9; }),
              knots.end());

  // Contact with an object is the grippers' job, but only while they take it, hold it
  // and let it go: an arm's gripper may touch it from the start of its last leg before
  // it grasps it (the approach, or the whole way when there is none) until the end of its
  // first leg after it lets it go (the back off, or the whole way home), and two grippers
  // each other only while both may touch the same object (at a handoff). A gripper
  // waiting elsewhere, on the way to where it approaches from, or on the way home after
  // it backed off keeps clear of it.
  using Windows = std::vector<std::pair<double, double>>;
  std::vector<std::vector<Windows>> touch(n_plans, std::vector<Windows>(n_arms));  // per plan and arm
  for (std::size_t i = 0; i < n_plans; ++i)
  {
    const TaskPlan& plan = plans[i];
    const std::vector<std::size_t> order = byStart(plan);
    for (const GraspEvent& ev : plan.events)
    {
      const auto a = static_cast<std::size_t>(ev.arm);
      if (ev.kind == GraspEvent::GRASP)
      {
        double from = ev.time;  // the start of its last leg before the grasp
        for (std::size_t k : order)
          if (plan.legs[k].arm == ev.arm && plan.legs[k].start_time < ev.time - 1e-9)
            from = plan.legs[k].start_time;
        double until = std::numeric_limits<double>::infinity();  // its release
        for (const GraspEvent& r : plan.events)
          if (r.kind == GraspEvent::RELEASE && r.arm == ev.arm && r.time >= ev.time - 1e-9)
          {
            until = r.time;
            break;
          }
        touch[i][a].emplace_back(starts[i] + from, starts[i] + until);
      }
      else
        for (std::size_t k : order)  // its first leg after the release
          if (plan.legs[k].arm == ev.arm && plan.legs[k].start_time >= ev.time - 1e-9)
          {
            touch[i][a].emplace_back(starts[i] + ev.time, starts[i] + plan.legs[k].end());
            break;
          }
    }
  }
  const auto touching = [&](std::size_t i, std::size_t a, double t) {
    return std::any_of(touch[i][a].begin(), touch[i][a].end(),
                       [&](const auto& w) { return w.first - 1e-9 <= t && t <= w.second + 1e-9; });
  };
  // Each plan's object: who holds it (-1: nobody), how, and how many handoffs so far.
  std::vector<int> holder(n_plans, -1);
  std::vector<Eigen::Isometry3d> held_in_tool(n_plans, Eigen::Isometry3d::Identity());
  std::vector<std::size_t> meet(n_plans, 0);
  std::map<std::string, Eigen::Isometry3d> resting;  // where each object lies while nobody holds it
  for (const auto& ob : world.scene().objects)
    resting[ob.name] = world.objectPose(ob.name);
  // The grippers' pairs for the stretch about time t (set again after each grasp and
  // release, which change the objects' pairs).
  auto grant = [&](double t) {
    std::vector<std::vector<bool>> now(n_plans, std::vector<bool>(n_arms));  // touching(i, a, t)
    for (std::size_t i = 0; i < n_plans; ++i)
      for (std::size_t a = 0; a < n_arms; ++a)
        now[i][a] = body[i] && touching(i, a, t);
    for (std::size_t a = 0; a < n_arms; ++a)
    {
      std::map<std::string, bool> may;  // per object (two plans may move one)
      for (std::size_t i = 0; i < n_plans; ++i)
        if (body[i])
          may[owner[i]] = may[owner[i]] || static_cast<int>(a) == holder[i] || now[i][a];
      std::vector<bool> both(n_arms, false);  // with b's gripper: both may touch one object
      for (std::size_t b = 0; b < n_arms; ++b)
        for (std::size_t i = 0; i < n_plans && b != a; ++i)
          both[b] = both[b] || (now[i][a] && now[i][b]);
      for (const auto& g : cw.gripperOwners(replay.collisionArm(a)))
      {
        for (const auto& [object, on] : may)
          cw.allow(g, object, on);
        for (std::size_t b = 0; b < n_arms; ++b)
          if (b != a)
            for (const auto& h : cw.gripperOwners(replay.collisionArm(b)))
              cw.allow(g, h, both[b]);
      }
    }
  };
  std::vector<std::string> supports;  // what lifting off and putting down touch
  for (const auto& ob : world.graph().obstacles())
    supports.push_back("obstacle/" + ob.id);
  supports.push_back("octree");

  std::size_t next_event = 0;
  std::set<std::pair<std::size_t, std::size_t>> started, failed;  // (plan, leg)
  // False when the replay cannot go on: an arm takes an object while it holds another.
  auto apply = [&](const Event& e) {
    const std::size_t i = e.plan;
    const TaskPlan& plan = plans[i];
    const GraspEvent& ev = e.ev;
    const int ca = replay.collisionArm(static_cast<std::size_t>(ev.arm));
    if (ev.kind == GraspEvent::GRASP)
    {
      Obstacle held;
      if (cw.heldObject(ca, held))
      {
        problems[i].push_back(world.arms()[static_cast<std::size_t>(ev.arm)].id + " takes " + plan.object +
                              " at t " + fixed(ev.time) + " s while it holds " + held.id);
        return false;
      }
      const Eigen::Isometry3d object_pose =
          holder[i] >= 0 ? cw.toolPose(replay.collisionArm(static_cast<std::size_t>(holder[i])),
                                       cw.configuration(replay.collisionArm(static_cast<std::size_t>(holder[i])))) *
                               held_in_tool[i]
                         : resting.at(plan.object);
      if (holder[i] >= 0)
      {
        // A handoff: the object is where the plan says the meet point is.
        if (meet[i] >= plan.meet_points.size())
          problems[i].push_back("a handoff at t " + fixed(ev.time) + " s that the plan's meet points do not list");
        else if ((object_pose.translation() - plan.meet_points[meet[i]]).norm() > o.object_tolerance)
          problems[i].push_back("at the handoff at t " + fixed(ev.time) + " s the object is " +
                                fixed((object_pose.translation() - plan.meet_points[meet[i]]).norm()) +
                                " m from meet point " + std::to_string(meet[i]));
        ++meet[i];
        cw.detach(replay.collisionArm(static_cast<std::size_t>(holder[i])), false);
      }
      const Eigen::Isometry3d tool = cw.toolPose(ca, cw.configuration(ca));
      const double off = Obstacle{plan.object, body[i]->shape, object_pose}.distance(tool.translation());
      if (off > o.grasp_reach)
        problems[i].push_back(world.arms()[static_cast<std::size_t>(ev.arm)].id + " takes the object at t " +
                              fixed(ev.time) + " s with its tool point " + fixed(off) + " m from it");
      held_in_tool[i] = tool.inverse() * object_pose;
      cw.removeObject(plan.object);
      cw.attach(ca, plan.object, body[i]->shape, held_in_tool[i]);
      holder[i] = ev.arm;
    }
    else if (ev.arm == holder[i])
    {
      const Eigen::Isometry3d put = cw.detach(ca, true);
      resting[plan.object] = put;
      if ((put.translation() - goals[i].translation()).norm() > o.object_tolerance)
        problems[i].push_back("the object is put down " + fixed((put.translation() - goals[i].translation()).norm()) +
                              " m from its goal (t " + fixed(ev.time) + " s)");
      holder[i] = -1;
    }
    return true;
  };
  for (std::size_t n = 0; n < knots.size(); ++n)
  {
    const double t0 = knots[n];
    while (next_event < events.size() && events[next_event].ev.time <= t0 + 1e-9)
      if (!apply(events[next_event++]))
        return problems;
    if (n + 1 == knots.size())
      break;
    const double t1 = knots[n + 1];
    // The legs that move over [t0, t1], where their arms are at each end.
    std::vector<const Ref*> moving;
    std::vector<std::vector<double>> q0, q1;
    double step = 0.0;
    for (const Ref& r : legs)
    {
      if (r.start > t0 + 1e-9 || r.end < t1 - 1e-9)
        continue;
      const Leg& leg = legOf(r);
      if (started.insert({r.plan, r.leg}).second && leg.kind == Leg::TRANSFER)
      {
        if (holder[r.plan] != leg.arm)
          problems[r.plan].push_back(name(r.plan, r.leg) + ": a transfer leg by an arm that does not hold the object");
        else if (!leg.grasp.isApprox(held_in_tool[r.plan], 1e-6))
          problems[r.plan].push_back(name(r.plan, r.leg) + ": its grasp is not where the gripper took the object");
      }
      moving.push_back(&r);
      q0.push_back(leg.trajectory.at(t0 - r.start));
      q1.push_back(leg.trajectory.at(t1 - r.start));
      for (std::size_t j = 0; j < q0.back().size(); ++j)
        step = std::max(step, std::abs(q1.back()[j] - q0.back()[j]));
    }
    // The grippers' pairs as they are over [t0, t1]; lifting off and putting down touch
    // the support.
    grant(0.5 * (t0 + t1));
    std::vector<std::pair<std::string, std::string>> granted;
    for (const Ref* r : moving)
    {
      const Leg& leg = legOf(*r);
      if (leg.purpose == "lift" || leg.purpose == "place")
        for (const auto& s : supports)
          if (!cw.allowed(owner[r->plan], s))
          {
            cw.allow(owner[r->plan], s);
            granted.emplace_back(owner[r->plan], s);
          }
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(step / o.resolution)));
    for (int s = 1; s <= steps && !moving.empty(); ++s)
    {
      std::vector<std::vector<double>> q(moving.size());
      for (std::size_t m = 0; m < moving.size(); ++m)
      {
        q[m].resize(q0[m].size());
        for (std::size_t j = 0; j < q[m].size(); ++j)
          q[m][j] = q0[m][j] + (q1[m][j] - q0[m][j]) * s / steps;
        cw.setConfiguration(replay.collisionArm(static_cast<std::size_t>(legOf(*moving[m]).arm)), q[m]);
      }
      for (std::size_t m = 0; m < moving.size(); ++m)
      {
        const Ref& r = *moving[m];
        if (failed.count({r.plan, r.leg}))
          continue;
        const auto c = cw.contacts(replay.collisionArm(static_cast<std::size_t>(legOf(r).arm)), q[m]);
        if (!c.empty())
        {
          failed.insert({r.plan, r.leg});
          problems[r.plan].push_back(name(r.plan, r.leg) + ": contact " + c.front().first + " - " + c.front().second +
                                     " at t " + fixed(t0 + (t1 - t0) * s / steps) + " s");
        }
      }
    }
    for (const auto& [x, y] : granted)
      cw.allow(x, y, false);
  }
  while (next_event < events.size())
    if (!apply(events[next_event++]))
      return problems;
  for (std::size_t i = 0; i < n_plans; ++i)
  {
    if (holder[i] >= 0)
      problems[i].push_back("the object is never put down");
    if (meet[i] != plans[i].meet_points.size())
      problems[i].push_back("the plan lists " + std::to_string(plans[i].meet_points.size()) +
                            " meet points but hands over " + std::to_string(meet[i]) + " times");
  }
  return problems;
}

std::vector<std::string> checkPlan(const World& world, const TaskPlan& plan, const Eigen::Isometry3d& goal,
                                   const PlanCheckOptions& o)
{
  return checkPlans(world, {plan}, {goal}, {0.0}, o).front();
}

namespace
{
/// A plan file's reader: YamlReader's values, keys that must be there (the plan file
/// holds more than a check reads), and strings that may be empty.
class PlanReader : public YamlReader<std::runtime_error>
{
public:
  using YamlReader::YamlReader;

  YAML::Node need(const YAML::Node& n, const std::string& key, const std::string& path) const
  {
    if (!n.IsMap())
      fail(path, "expected a mapping, got " + kindOf(n));
    if (!n[key])
      fail(join(path, key), "missing required key");
    return n[key];
  }
  std::string text(const YAML::Node& n, const std::string& path) const
  {
    if (!n.IsScalar())
      fail(path, "expected a string, got " + kindOf(n));
    return n.Scalar();
  }
  /// {"xyz", "rpy"}, both given.
  Eigen::Isometry3d fullPose(const YAML::Node& n, const std::string& path) const
  {
    need(n, "rpy", path);
    return pose(n, path);
  }
};
}  // namespace

std::vector<PlanFileTask> readPlanFile(const World& world, const std::string& file)
{
  const PlanReader r(file);
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(file);
  }
  catch (const YAML::Exception& e)
  {
    throw std::runtime_error(file + ": cannot read it: " + e.what());
  }
  const YAML::Node tasks = r.need(root, "tasks", "");
  if (!tasks.IsSequence())
    r.fail("tasks", "expected a list");
  auto armIndex = [&](const std::string& id, const std::string& path) {
    for (std::size_t a = 0; a < world.arms().size(); ++a)
      if (world.arms()[a].id == id)
        return static_cast<int>(a);
    r.fail(path, "no arm '" + id + "' in the scene");
  };
  std::vector<PlanFileTask> out;
  for (std::size_t i = 0; i < tasks.size(); ++i)
  {
    const std::string p = "tasks[" + std::to_string(i) + "]";
    const YAML::Node t = tasks[i];
    PlanFileTask ft;
    TaskPlan& tp = ft.plan;
    tp.task = t["name"] ? r.text(t["name"], p + ".name") : std::to_string(i);
    if (t["start_time"])
    {
      ft.start_time = r.num(t["start_time"], p + ".start_time");
      if (!std::isfinite(ft.start_time) || ft.start_time < 0.0)
        r.fail(p + ".start_time", "expected a time >= 0 [s]");
    }
    tp.object = r.text(r.need(t, "object", p), p + ".object");
    if (!tp.object.empty() && !world.scene().object(tp.object))
      r.fail(p + ".object", "no object '" + tp.object + "' in the scene");
    if (!tp.object.empty() || t["goal"])
      ft.goal = r.fullPose(r.need(t, "goal", p), p + ".goal");
    const std::string result = r.text(r.need(t, "result", p), p + ".result");
    bool known = false;
    for (int c = 0; c <= static_cast<int>(TaskCode::CANCELED) && !known; ++c)
      if (result == taskCodeName(static_cast<TaskCode>(c)))
      {
        tp.code = static_cast<TaskCode>(c);
        known = true;
      }
    if (!known)
      r.fail(p + ".result", "not a result code: '" + result + "'");
    if (t["arm_sequence"])
    {
      const YAML::Node s = t["arm_sequence"];
      if (!s.IsSequence())
        r.fail(p + ".arm_sequence", "expected a list of arm names");
      for (std::size_t k = 0; k < s.size(); ++k)
      {
        const std::string q = p + ".arm_sequence[" + std::to_string(k) + "]";
        tp.sequence.push_back(armIndex(r.text(s[k], q), q));
      }
    }
    const YAML::Node mps = t["meet_points"] ? t["meet_points"] : YAML::Node(YAML::NodeType::Sequence);
    if (!mps.IsSequence())
      r.fail(p + ".meet_points", "expected a list of points");
    for (std::size_t k = 0; k < mps.size(); ++k)
    {
      const auto v = r.numbers(mps[k], p + ".meet_points[" + std::to_string(k) + "]", 3);
      tp.meet_points.emplace_back(v[0], v[1], v[2]);
    }
    const YAML::Node legs = r.need(t, "legs", p);
    if (!legs.IsSequence())
      r.fail(p + ".legs", "expected a list");
    for (std::size_t k = 0; k < legs.size(); ++k)
    {
      const std::string q = p + ".legs[" + std::to_string(k) + "]";
      const YAML::Node l = legs[k];
      Leg leg;
      leg.arm = armIndex(r.text(r.need(l, "arm", q), q + ".arm"), q + ".arm");
      const std::string kind = r.text(r.need(l, "kind", q), q + ".kind");
      if (kind != "transit" && kind != "transfer")
        r.fail(q + ".kind", "expected transit or transfer, not '" + kind + "'");
      leg.kind = kind == "transit" ? Leg::TRANSIT : Leg::TRANSFER;
      leg.purpose = l["purpose"] ? r.text(l["purpose"], q + ".purpose") : "";
      if (leg.kind == Leg::TRANSFER)
        leg.grasp = r.fullPose(r.need(l, "grasp", q), q + ".grasp");
      const WorldArm& wa = world.arms()[static_cast<std::size_t>(leg.arm)];
      const auto& names = wa.chain->jointNames();
      const std::string robot = world.scene().robots[wa.robot].name + "/";
      // Where each of the arm's joints is among the points' values.
      std::vector<std::size_t> slot(names.size());
      std::iota(slot.begin(), slot.end(), 0);
      if (l["joint_names"])
      {
        const YAML::Node jn = l["joint_names"];
        if (!jn.IsSequence() || jn.size() != names.size())
          r.fail(q + ".joint_names", "expected the arm's " + std::to_string(names.size()) + " joint names");
        for (std::size_t j = 0; j < names.size(); ++j)
        {
          std::size_t at = jn.size();
          for (std::size_t m = 0; m < jn.size(); ++m)
          {
            const std::string n = r.text(jn[m], q + ".joint_names[" + std::to_string(m) + "]");
            if (n == names[j] || n == robot + names[j])
              at = m;
          }
          if (at == jn.size())
            r.fail(q + ".joint_names", "joint '" + names[j] + "' of the arm is missing");
          slot[j] = at;
        }
      }
      const YAML::Node points = r.need(l, "points", q);
      if (!points.IsSequence() || points.size() == 0)
        r.fail(q + ".points", "expected a list of points");
      leg.trajectory.joint_names = names;
      for (std::size_t m = 0; m < points.size(); ++m)
      {
        const std::string pp = q + ".points[" + std::to_string(m) + "]";
        const double time = r.num(r.need(points[m], "t", pp), pp + ".t");
        const auto values = r.numbers(r.need(points[m], "q", pp), pp + ".q", names.size());
        if (m == 0)
          leg.start_time = time;
        leg.trajectory.t.push_back(time - leg.start_time);
        std::vector<double> v(names.size());
        for (std::size_t j = 0; j < names.size(); ++j)
          v[j] = values[slot[j]];
        leg.trajectory.q.push_back(std::move(v));
      }
      tp.legs.push_back(std::move(leg));
    }
    tp.events = eventsFromLegs(tp);
    out.push_back(std::move(ft));
  }
  return out;
}
}  // namespace ssg
