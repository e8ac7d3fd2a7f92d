// Legs and tasks on one clock: ManipulationOptions::overlap (a plan's legs moved
// earlier where a certified space-time check shows it safe), planTasks (tasks in turn,
// each in the world the ones before it leave) and scheduleTasks (disjoint tasks at the
// same time, thesis Fig. 3.5, Scheme 2).
#include "ssg_core/manipulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

namespace ssg
{
namespace
{
/// One arm's legs on a plan's clock, in time order.
struct ArmTimeline
{
  int collision_arm = -1;
  std::vector<double> start_q;  ///< before its first leg
  std::vector<const Leg*> legs;
  std::vector<double> starts;   ///< [s], one per leg

  std::vector<double> at(double t) const
  {
    const auto k = static_cast<std::size_t>(std::upper_bound(starts.begin(), starts.end(), t) - starts.begin());
    return k == 0 ? start_q : legs[k - 1]->trajectory.at(t - starts[k - 1]);
  }
  bool movesIn(double t0, double t1) const
  {
    for (std::size_t k = 0; k < legs.size(); ++k)
      if (starts[k] < t1 - 1e-9 && starts[k] + legs[k]->trajectory.duration() > t0 + 1e-9)
        return true;
    return false;
  }
  /// How far each joint gets from @p q over [t0, t1]: the most of |q_j(s) - q_j|
  /// (the trajectories are linear between their points).
  std::vector<double> excursion(double t0, double t1, const std::vector<double>& q) const
  {
    std::vector<double> most(q.size(), 0.0);
    const auto widen = [&](const std::vector<double>& x) {
      for (std::size_t j = 0; j < q.size(); ++j)
        most[j] = std::max(most[j], std::abs(x[j] - q[j]));
    };
    widen(at(t0));
    widen(at(t1));
    for (std::size_t k = 0; k < legs.size(); ++k)
    {
      const Trajectory& tr = legs[k]->trajectory;
      if (starts[k] >= t1 || starts[k] + tr.duration() <= t0)
        continue;
      auto p = std::upper_bound(tr.t.begin(), tr.t.end(), t0 - starts[k]);
      for (; p != tr.t.end() && *p + starts[k] < t1; ++p)
        widen(tr.q[static_cast<std::size_t>(p - tr.t.begin())]);
    }
    return most;
  }
};

/// An arm in a certified space-time check: where its timeline has it, and how far its
/// parts may get from there (its world channels, with what it holds then).
struct Mover
{
  const ArmTimeline* tl = nullptr;
  int arm = -1;  ///< collision world
  std::vector<SweepChannel> channels;

  /// Per channel: how far its parts may get over [t0, t1] from where they are at @p q.
  std::vector<double> reach(double t0, double t1, const std::vector<double>& q) const
  {
    const std::vector<double> dq = tl->excursion(t0, t1, q);
    std::vector<double> out(channels.size(), 1e-6);  // (a touch is found at once)
    for (std::size_t c = 0; c < channels.size(); ++c)
      if (channels[c].world)  // (the parts' own)
        for (std::size_t j = 0; j < dq.size(); ++j)
          out[c] += channels[c].radii[j] * dq[j];
    return out;
  }
};

/// The certified space-time check over [t0, t1], with the world's objects and what the
/// arms hold as they are throughout: that no part of an arm of @p mine meets one of an
/// arm of @p theirs, nor the arm of each pair of @p loose its free object. Over a span,
/// every part of an arm stays within its channel's radii times the joints' excursions
/// from where they are at the middle (CollisionWorld::sweepChannels); two parts whose
/// distance there is more than that of both cannot meet in the span. Spans of at most
/// @p piece [s] are checked so; the pairs that are not cleared, again on each half of
/// the span, and so on; a pair not cleared on a span of 1 ms, or that touches, is a
/// clash. (On the MOVO handoff, spans of 0.1 s took a third of the work of spans from
/// event to event, whose first halvings clear almost no pair.) Leaves the movers where
/// they are at some time of the span.
bool clearOver(CollisionWorld& cw, const std::vector<Mover>& mine, const std::vector<Mover>& theirs,
               const std::vector<std::pair<const Mover*, std::string>>& loose, double t0, double t1, double piece)
{
  constexpr double MIN_SPAN = 1e-3;  // [s]
  std::vector<const Mover*> all;
  for (const auto* group : {&mine, &theirs})
    for (const Mover& m : *group)
      all.push_back(&m);
  const auto index = [&](const Mover* m) {
    return static_cast<std::size_t>(std::find(all.begin(), all.end(), m) - all.begin());
  };
  struct Pair
  {
    std::size_t a, b;           // movers; b == all.size(): a's loose object
    const std::string* object;  // (then)
    CollisionWorld::PartGap gap;
  };
  std::function<bool(double, double, const std::vector<Pair>*)> clear = [&](double s0, double s1,
                                                                            const std::vector<Pair>* pairs) {
    const double sm = 0.5 * (s0 + s1);
    std::vector<std::vector<double>> reach;
    for (const Mover* m : all)
    {
      const std::vector<double> q = m->tl->at(sm);
      cw.setConfiguration(m->arm, q);
      reach.push_back(m->reach(s0, s1, q));
    }
    std::vector<Pair> near;
    if (!pairs)
    {
      for (std::size_t a = 0; a < mine.size(); ++a)
        for (std::size_t b = mine.size(); b < all.size(); ++b)
          for (const auto& g : cw.nearParts(all[a]->arm, all[b]->arm, reach[a], reach[b]))
            near.push_back({a, b, nullptr, g});
      for (const auto& [m, object] : loose)
        for (const auto& g : cw.nearObject(m->arm, object, reach[index(m)]))
          near.push_back({index(m), all.size(), &object, g});
    }
    else
      for (Pair p : *pairs)
      {
        const auto ra = static_cast<std::size_t>(p.gap.channel_a);
        const bool object = p.b == all.size();
        const double cap = reach[p.a][ra] + (object ? 0.0 : reach[p.b][static_cast<std::size_t>(p.gap.channel_b)]);
        p.gap.distance = cw.partDistance(all[p.a]->arm, p.gap.part_a, object ? -1 : all[p.b]->arm, p.gap.part_b,
                                         object ? *p.object : std::string(), cap);
        if (p.gap.distance < cap)
          near.push_back(p);
      }
    for (const Pair& p : near)
      if (p.gap.distance <= 0.0)
        return false;
    if (near.empty())
      return true;
    if (s1 - s0 < MIN_SPAN)
      return false;
    return clear(s0, sm, &near) && clear(sm, s1, &near);
  };
  for (double s = t0; s < t1 - 1e-9; s += piece)
    if (!clear(s, std::min(s + piece, t1), nullptr))
      return false;
  return true;
}
}  // namespace

void ManipulationPlanner::overlapLegs(TaskPlan& tp)
{
  std::vector<Leg>& legs = tp.legs;
  const std::size_t n = legs.size();
  // The legs that only move an arm: the receiver's to where it approaches from, and an
  // arm's way home after it backed off the object (their grippers kept clear of it).
  std::vector<bool> free(n, false);
  for (std::size_t k = 0; k < n; ++k)
  {
    std::ptrdiff_t prev = -1, next = -1;
    for (std::size_t j = 0; j < n; ++j)
      if (legs[j].arm == legs[k].arm)
      {
        if (j < k)
          prev = static_cast<std::ptrdiff_t>(j);
        else if (j > k && next < 0)
          next = static_cast<std::ptrdiff_t>(j);
      }
    free[k] = (legs[k].purpose == "receive" && next >= 0 && legs[next].purpose == "approach") ||
              (legs[k].purpose == "retreat" && prev >= 0 && legs[prev].purpose == "back off");
  }
  // Each event comes at the end of a leg (the last that ends then); a grasp holds the
  // object as the arm's next transfer leg does.
  struct Event
  {
    GraspEvent::Kind kind;
    int arm;
    std::size_t after;  // leg
    Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  };
  std::vector<Event> events;
  for (const auto& ev : tp.events)
  {
    std::ptrdiff_t after = -1;
    for (std::size_t k = 0; k < n; ++k)
      if (std::abs(legs[k].end() - ev.time) < 1e-9)
        after = static_cast<std::ptrdiff_t>(k);
    if (after < 0)
      return;  // (not a plan of one arm at a time: left as it is)
    Event e{ev.kind, ev.arm, static_cast<std::size_t>(after)};
    for (std::size_t k = e.after + 1; k < n && ev.kind == GraspEvent::GRASP; ++k)
      if (legs[k].arm == ev.arm && legs[k].kind == Leg::TRANSFER)
      {
        e.grasp = legs[k].grasp;
        break;
      }
    events.push_back(e);
  }
  CollisionWorld& cw = *collision_;
  reset();
  const BodySpec* body = world_.scene().object(tp.object);
  const Eigen::Isometry3d& start_pose = tp.object_start;
  const Eigen::Isometry3d& put_down = tp.object_end;  // where the object rests after the last release

  std::map<int, ArmTimeline> arms;  // World arm -> its legs placed so far
  for (const auto& leg : legs)
    if (!arms.count(leg.arm))
    {
      ArmTimeline& a = arms[leg.arm];
      a.collision_arm = collision_arm_[static_cast<std::size_t>(leg.arm)];
      a.start_q = leg.trajectory.q.front();
    }
  std::vector<double> start(n, 0.0);
  std::vector<bool> placed(n, false);
  const auto placedEnd = [&](std::size_t k) { return start[k] + legs[k].trajectory.duration(); };
  // The object at time t, with the events of the legs placed: its holder (-1: none) and
  // grasp, or where it rests.
  const auto objectAt = [&](double t, Eigen::Isometry3d& pose) {
    int holder = -1;
    bool grasped = false;
    pose = start_pose;
    for (const auto& e : events)
    {
      if (!placed[e.after] || placedEnd(e.after) > t + 1e-9)
        break;  // (events keep their order)
      if (e.kind == GraspEvent::GRASP)
      {
        holder = e.arm;
        pose = e.grasp;
        grasped = true;
      }
      else if (e.arm == holder)
        holder = -1;
    }
    if (holder < 0 && grasped)
      pose = put_down;
    return holder;
  };
  // Leg k placed at start[k], before `until` (when the legs placed before it end): the
  // certified space-time check (clearOver) of its arm over [start[k], until] against the
  // arms that move then and, for a leg that only moves an arm, the object where it is
  // (held: its holder too), span by span between the events.
  const auto clash = [&](std::size_t k, double until) {
    const int mine = legs[k].arm;
    std::set<int> others;
    for (const auto& [a, tl] : arms)
      if (a != mine && tl.movesIn(start[k], until))
        others.insert(a);
    // The spans between the events, and whoever holds the object in each.
    std::vector<double> cuts{start[k]};
    for (const auto& e : events)
      if (placed[e.after] && placedEnd(e.after) > start[k] + 1e-9 && placedEnd(e.after) < until - 1e-9)
        cuts.push_back(placedEnd(e.after));
    cuts.push_back(until);
    Eigen::Isometry3d pose;
    if (free[k])
      for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
      {
        const int h = objectAt(cuts[s] + 1e-9, pose);
        if (h >= 0 && h != mine)
          others.insert(h);
      }
    if (others.empty() && !free[k])
      return false;
    std::vector<Mover> me{{&arms.at(mine), arms.at(mine).collision_arm, {}}}, them;
    for (int a : others)
      them.push_back({&arms.at(a), arms.at(a).collision_arm, {}});
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
    {
      // The object as it is in this span.
      const int holder = objectAt(cuts[s] + 1e-9, pose);
      for (const auto& [a, tl] : arms)
        if (cw.holding(tl.collision_arm))
          cw.detach(tl.collision_arm, false);
      cw.removeObject(tp.object);
      if (holder >= 0)
        cw.attach(arms.at(holder).collision_arm, tp.object, body->shape, pose);
      else
        cw.addObject({tp.object, body->shape, pose});
      for (auto* group : {&me, &them})
        for (Mover& m : *group)
          m.channels = cw.sweepChannels(m.arm);
      std::vector<std::pair<const Mover*, std::string>> loose;
      if (free[k] && holder < 0)
        loose.emplace_back(&me[0], tp.object);
      if (!clearOver(cw, me, them, loose, cuts[s], cuts[s + 1], 0.1))
        return true;
    }
    return false;
  };

  for (std::size_t k = 0; k < n; ++k)
  {
    ArmTimeline& tl = arms.at(legs[k].arm);
    double ready = tl.legs.empty() ? 0.0 : tl.starts.back() + tl.legs.back()->trajectory.duration();
    double after_all = 0.0, others_done = 0.0;  // the legs before, those that are not free
    for (std::size_t j = 0; j < k; ++j)
    {
      after_all = std::max(after_all, placedEnd(j));
      if (!free[j])
        others_done = std::max(others_done, placedEnd(j));
    }
    if (!free[k])
      ready = std::max(ready, others_done);
    else if (legs[k].purpose == "receive")
      // Just in time for its approach, which waits for those: no sooner, so that the
      // receiver is not in the way longer than it needs (and the check spans no more).
      ready = std::max(ready, others_done - legs[k].trajectory.duration());
    start[k] = ready;
    placed[k] = true;
    tl.legs.push_back(&legs[k]);
    tl.starts.push_back(ready);
    if (ready < after_all - 1e-9 && clash(k, after_all))
      start[k] = tl.starts.back() = after_all;
  }
  reset();
  for (std::size_t k = 0; k < n; ++k)
    legs[k].start_time = start[k];
  for (std::size_t e = 0; e < events.size(); ++e)
    tp.events[e].time = placedEnd(events[e].after);
}

namespace
{
/// The arm holding plan @p tp's object at time @p t and its grasp, or -1.
int holderAt(const TaskPlan& tp, double t, Eigen::Isometry3d& grasp)
{
  int holder = -1;
  for (const auto& ev : tp.events)
    if (ev.time <= t)
      holder = ev.kind == GraspEvent::GRASP ? ev.arm : (ev.arm == holder ? -1 : holder);
  for (const auto& leg : tp.legs)
    if (leg.arm == holder && leg.kind == Leg::TRANSFER && leg.start_time <= t + 1e-9)
      grasp = leg.grasp;
  return holder;
}
}  // namespace

std::vector<TaskPlan> planTasks(World& world, ManipulationPlanner& planner, const std::vector<TaskSpec>& tasks,
                                const ManipulationOptions& options)
{
  if (&planner.world() != &world)
    throw std::invalid_argument("planTasks: the planner plans another World");
  std::map<std::string, Eigen::Isometry3d> found;  // where the World had the objects moved
  const auto put = [&](const std::string& object, const Eigen::Isometry3d& pose) {
    DisturbanceSpec move;
    move.action = DisturbanceSpec::MOVE_OBJECT;
    move.target = object;
    move.pose = pose;
    world.apply(move);
  };
  // The World as it was, also when planning throws (a node goes on serving).
  const auto restore = [&] {
    for (const auto& [object, pose] : found)
      put(object, pose);
    if (!found.empty())
      planner.update();
  };
  std::vector<TaskPlan> plans;
  try
  {
    for (const TaskSpec& t : tasks)
    {
      if (options.progress)
        options.progress("task " + t.name);
      TaskPlan tp = planner.plan(t.object, t.goal, options);
      tp.task = t.name;
      if (tp.ok())
      {
        found.emplace(t.object, world.objectPose(t.object));  // (the first time only)
        put(t.object, tp.object_end);
        planner.update();
      }
      plans.push_back(std::move(tp));
    }
  }
  catch (...)
  {
    restore();
    throw;
  }
  restore();
  return plans;
}

Schedule scheduleTasks(ManipulationPlanner& planner, const std::vector<TaskPlan>& plans, double dt)
{
  Schedule sc;
  sc.offsets.assign(plans.size(), 0.0);
  sc.concurrent.assign(plans.size(), false);
  CollisionWorld& cw = planner.collisionWorld();
  const World& world = planner.world();
  std::vector<std::size_t> placed;
  auto arms_of = [&](const TaskPlan& tp) { return std::set<int>(tp.sequence.begin(), tp.sequence.end()); };
  // When each plan's object comes to rest at object_end: its last release (plan time;
  // infinity for a plan that never puts it down).
  std::vector<double> placed_at(plans.size(), std::numeric_limits<double>::infinity());
  for (std::size_t p = 0; p < plans.size(); ++p)
    for (const auto& ev : plans[p].events)
    {
      // A release after which nobody holds it (at a handoff, the receiver does).
      Eigen::Isometry3d after;
      if (ev.kind == GraspEvent::RELEASE && holderAt(plans[p], ev.time, after) < 0)
        placed_at[p] = ev.time;
    }
  // A certified space-time check (clearOver) of plan i against the plans `others`:
  // every arm where its plan has it (the others at home), each held object in its
  // gripper, each other object where it is then (where its plan found it, until taken;
  // where it was put down, after), span by span between the plans' grasps and
  // releases, in spans of at most dt first. Contacts within a plan were checked by its
  // planning.
  auto clash = [&](std::size_t i, const std::vector<std::size_t>& others) {
    std::vector<std::size_t> all(others);
    all.push_back(i);
    std::map<std::pair<std::size_t, int>, ArmTimeline> timelines;  // (plan, World arm), on one clock
    std::vector<double> cuts{0.0};
    double end = 0.0;
    for (std::size_t p : all)
    {
      end = std::max(end, sc.offsets[p] + plans[p].end());
      for (int a : plans[p].sequence)
      {
        ArmTimeline& tl = timelines[{p, a}];
        tl.collision_arm = planner.collisionArm(static_cast<std::size_t>(a));
        tl.start_q = planner.home(static_cast<std::size_t>(a));
        for (const auto& leg : plans[p].legs)
          if (leg.arm == a)
          {
            tl.legs.push_back(&leg);
            tl.starts.push_back(sc.offsets[p] + leg.start_time);
          }
      }
      for (const auto& ev : plans[p].events)
        cuts.push_back(sc.offsets[p] + ev.time);
    }
    cuts.push_back(end);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t a = 0; a < world.arms().size(); ++a)
    {
      const int c = planner.collisionArm(a);
      if (cw.holding(c))
        cw.detach(c, false);
      cw.setConfiguration(c, planner.home(a));
    }
    for (std::size_t s = 0; s + 1 < cuts.size(); ++s)
    {
      const double t = cuts[s];
      if (cuts[s + 1] - t < 1e-9 || t >= end)
        continue;
      // The objects as they are in this span (events within 1e-9 s count as come).
      for (const auto& [key, tl] : timelines)
        if (cw.holding(tl.collision_arm))
          cw.detach(tl.collision_arm, false);
      std::vector<Mover> mine, theirs;
      const auto placed = [&](std::size_t p) { return t - sc.offsets[p] + 1e-9 >= placed_at[p]; };
      std::vector<bool> held(plans.size(), false);
      for (std::size_t p : all)
      {
        const double local = t - sc.offsets[p];
        const BodySpec* body = world.scene().object(plans[p].object);
        cw.removeObject(plans[p].object);
        Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
        const int h = local >= 0.0 ? holderAt(plans[p], local + 1e-9, grasp) : -1;
        held[p] = h >= 0;
        if (held[p])
          cw.attach(planner.collisionArm(static_cast<std::size_t>(h)), plans[p].object, body->shape, grasp);
        else
          cw.addObject({plans[p].object, body->shape, placed(p) ? plans[p].object_end : plans[p].object_start});
      }
      for (std::size_t p : all)
        for (int a : plans[p].sequence)
        {
          const ArmTimeline& tl = timelines.at({p, a});
          (p == i ? mine : theirs).push_back({&tl, tl.collision_arm, cw.sweepChannels(tl.collision_arm)});
        }
      std::vector<std::pair<const Mover*, std::string>> loose;
      for (std::size_t p : others)
        if (!held[p])
          for (const Mover& m : mine)
            loose.emplace_back(&m, plans[p].object);
      if (!held[i])
        for (const Mover& m : theirs)
          loose.emplace_back(&m, plans[i].object);
      if (!clearOver(cw, mine, theirs, loose, t, cuts[s + 1], dt))
        return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < plans.size(); ++i)
  {
    if (!plans[i].ok())
      continue;
    // Disjoint robots (two arms of one robot share its body and torso: not run together).
    auto robots_of = [&](const TaskPlan& tp) {
      std::set<std::size_t> r;
      for (int a : arms_of(tp))
        r.insert(world.arms()[a].robot);
      return r;
    };
    // (and another object: a task that moves an object another moves waits for it)
    bool disjoint = true;
    for (std::size_t p : placed)
    {
      for (std::size_t r : robots_of(plans[i]))
        disjoint &= !robots_of(plans[p]).count(r);
      disjoint &= plans[p].object != plans[i].object;
    }
    sc.offsets[i] = 0.0;
    if (placed.empty() || (disjoint && !clash(i, placed)))
      sc.concurrent[i] = !placed.empty();
    else
    {
      double end = 0.0;
      for (std::size_t p : placed)
        end = std::max(end, sc.offsets[p] + plans[p].end());
      sc.offsets[i] = end;
    }
    placed.push_back(i);
  }
  planner.restore();
  return sc;
}
}  // namespace ssg
