"""The steps of a manipulation plan in the order they run, and who holds the object
after each. No ROS here: a plan's legs and events are read by attribute, as
ssg_msgs/ManipulationPlan has them (legs: arm, kind, purpose, grasp, start_time,
trajectory; events: arm, kind, time)."""

GRASP, RELEASE = 0, 1   # ssg_msgs/GraspEvent kinds
TRANSIT, TRANSFER = 0, 1  # ssg_msgs/ManipulationLeg kinds
_EPS = 1e-6  # [s]


class Step:
    """One thing to do: run leg `index` of the plan, or grasp or release with `arm`."""

    def __init__(self, kind, arm, time, index=-1, grasp=None):
        self.kind = kind      # "leg", "grasp" or "release"
        self.arm = arm        # arm id
        self.time = time      # when it starts in the plan [s]
        self.index = index    # the leg's index in plan.legs ("leg"), else -1
        self.grasp = grasp    # "grasp": the object in the arm's tip frame, as its next transfer leg has it

    def __repr__(self):
        return "Step(%s, %s, t=%.3f, leg=%d)" % (self.kind, self.arm, self.time, self.index)


def steps(plan):
    """The plan's legs in start-time order with its grasps and releases between them: an
    event at time t runs after every leg that starts before t and before every leg that
    starts at t or later (a grasp before a release at the same time: at a handoff the
    receiver closes before the giver opens). Raises ValueError when legs overlap in time
    (the monitor runs one at a time) or an event names an arm that never moves."""
    order = sorted(range(len(plan.legs)), key=lambda i: (plan.legs[i].start_time, i))
    end = None
    for i in order:
        leg = plan.legs[i]
        if end is not None and leg.start_time < end - _EPS:
            raise ValueError("leg %d (%s %s) starts at %.3f s, before the leg before it ends (%.3f s)"
                             % (i, leg.arm, leg.purpose, leg.start_time, end))
        end = leg.start_time + duration(leg)
    arms = {leg.arm for leg in plan.legs}
    events = sorted(plan.events, key=lambda e: (e.time, 0 if e.kind == GRASP else 1))
    out, k = [], 0
    for i in order:
        leg = plan.legs[i]
        while k < len(events) and events[k].time <= leg.start_time + _EPS:
            out.append(_event_step(plan, events[k], arms))
            k += 1
        out.append(Step("leg", leg.arm, leg.start_time, index=i))
    out.extend(_event_step(plan, e, arms) for e in events[k:])
    return out


def duration(leg):
    pts = leg.trajectory.points
    return pts[-1].time_from_start.to_sec() if pts else 0.0


def _event_step(plan, ev, arms):
    if ev.arm not in arms:
        raise ValueError("a %s by %s, an arm with no leg in the plan"
                         % ("grasp" if ev.kind == GRASP else "release", ev.arm))
    if ev.kind == GRASP:
        after = [leg for leg in plan.legs
                 if leg.arm == ev.arm and leg.kind == TRANSFER and leg.start_time >= ev.time - _EPS]
        grasp = min(after, key=lambda leg: leg.start_time).grasp if after else None
        return Step("grasp", ev.arm, ev.time, grasp=grasp)
    return Step("release", ev.arm, ev.time)


class Holding:
    """Who holds the object and how, as the grasps and releases that succeeded say."""

    def __init__(self):
        self.arm = ""     # arm id, or "" for nobody
        self.grasp = None

    def grasped(self, step):
        self.arm, self.grasp = step.arm, step.grasp

    def released(self, arm):
        if arm == self.arm:
            self.arm, self.grasp = "", None
