"""The execution monitor's step order (ssg_execution.steps, no ROS): a plan's legs in
time order with its grasps and releases between them, the grasp each arm takes, who
holds the object after each, and plans that cannot be run one leg at a time refused."""
import sys
from pathlib import Path
from types import SimpleNamespace as NS

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src" / "ssg_planner" / "python"))
from ssg_execution.steps import GRASP, RELEASE, TRANSFER, TRANSIT, Holding, steps  # noqa: E402


def leg(arm, kind, purpose, start, duration, grasp=None):
    pts = [NS(time_from_start=NS(to_sec=lambda: 0.0)), NS(time_from_start=NS(to_sec=lambda d=duration: d))]
    return NS(arm=arm, kind=kind, purpose=purpose, start_time=start, trajectory=NS(points=pts), grasp=grasp)


def handoff_plan():
    # a picks (0-3), approaches (3-4), grasps at 4, lifts and carries (4-6); b receives
    # (6-8); at 8 b grasps and a releases; a backs off (8-9); b carries and places (9-11)
    legs = [leg("a", TRANSIT, "pick", 0, 3), leg("a", TRANSIT, "approach", 3, 1),
            leg("a", TRANSFER, "lift", 4, 1, "grasp_a"), leg("a", TRANSFER, "to meet point", 5, 1, "grasp_a"),
            leg("b", TRANSIT, "receive", 6, 2), leg("a", TRANSIT, "back off", 8, 1),
            leg("b", TRANSFER, "to goal", 9, 1, "grasp_b"), leg("b", TRANSFER, "place", 10, 1, "grasp_b"),
            leg("b", TRANSIT, "retreat", 11, 1)]
    events = [NS(arm="a", kind=RELEASE, time=8.0), NS(arm="b", kind=GRASP, time=8.0), NS(arm="a", kind=GRASP, time=4.0),
              NS(arm="b", kind=RELEASE, time=11.0)]
    return NS(legs=legs, events=events)


def test_events_run_between_the_legs_a_grasp_before_a_release():
    order = [(s.kind, s.arm, s.index) for s in steps(handoff_plan())]
    assert order == [("leg", "a", 0), ("leg", "a", 1), ("grasp", "a", -1), ("leg", "a", 2), ("leg", "a", 3),
                     ("leg", "b", 4), ("grasp", "b", -1), ("release", "a", -1), ("leg", "a", 5), ("leg", "b", 6),
                     ("leg", "b", 7), ("release", "b", -1), ("leg", "b", 8)]


def test_a_grasp_carries_the_grasp_of_its_arms_next_transfer_leg():
    grasps = {s.arm: s.grasp for s in steps(handoff_plan()) if s.kind == "grasp"}
    assert grasps == {"a": "grasp_a", "b": "grasp_b"}


def test_holding_follows_the_grasps_and_releases():
    h = Holding()
    for s in steps(handoff_plan()):
        if s.kind == "grasp":
            h.grasped(s)
        elif s.kind == "release":
            h.released(s.arm)
        if s.kind == "leg" and s.index == 5:  # a backs off: b holds
            assert (h.arm, h.grasp) == ("b", "grasp_b")
    assert h.arm == "" and h.grasp is None
    h.arm = "b"
    h.released("a")  # another arm letting go changes nothing
    assert h.arm == "b"


def test_overlapping_legs_and_events_of_idle_arms_are_refused():
    p = handoff_plan()
    p.legs[4].start_time = 5.5  # b comes while a carries
    with pytest.raises(ValueError, match="starts at 5.500 s, before the leg before it ends"):
        steps(p)
    p = handoff_plan()
    p.events.append(NS(arm="c", kind=GRASP, time=2.0))
    with pytest.raises(ValueError, match="a grasp by c, an arm with no leg"):
        steps(p)
