"""Plan text, the filter of a hand-worked plan, and validation (the library's validator)."""
import pytest
from conftest import fixture_kb

from ssg_task.plan_format import PlanAction, parse_plan, write_plan
from ssg_task.planning import handle
from ssg_task.problem import generate_problem
from ssg_task.task_filter import construct_filter, violated

# Hand-worked: the fixed arm picks the cup where it stands and hands it to the rover
# while the rover stands at its start; the rover drives to the bin and puts the cup in.
# The durations are the knowledge base's estimates (the validator checks them).
PLAN = """; a comment
0.000: (pick fixed_arm fixed_base cup at_cup) [8.600]
8.601: (handover fixed_arm fixed_base rover_arm rover_start cup) [14.000]
22.602: (move_base rover rover_start rover_by_bin) [5.000]
27.603: (place rover_arm rover_by_bin cup bin) [15.600]
"""


def test_plan_text_round_trips():
    plan = parse_plan(PLAN)
    assert [a.name for a in plan] == ["pick", "handover", "move_base", "place"]
    assert plan[1].args == ("fixed_arm", "fixed_base", "rover_arm", "rover_start", "cup")
    assert plan[3].start == pytest.approx(27.603) and plan[3].duration == pytest.approx(15.6)
    assert parse_plan(write_plan(plan)) == plan


@pytest.mark.parametrize("line", ["0.0: pick a b", "(pick a b) [1]", "x: (pick a) [1]", "0: (pick a/b) [1]",
                                  "0: (pick (a)) [1]"])
def test_a_line_that_does_not_parse_is_named(line):
    with pytest.raises(ValueError, match="plan line 2"):
        parse_plan("0: (pick a b) [1]\n" + line)


def test_the_filter_of_a_hand_worked_plan():
    kb = fixture_kb()
    flt = construct_filter(kb.domain, kb.static_facts(), parse_plan(PLAN))
    # The static facts its preconditions need (base_at, free, in and holding change with
    # the actions: not in the filter), with the actions that need each.
    assert flt == {
        ("reaches", "fixed_arm", "at_cup", "fixed_base"): [0],
        ("can_handover", "fixed_arm", "fixed_base", "rover_arm", "rover_start"): [1],
        ("pose_of", "rover_start", "rover"): [2],
        ("pose_of", "rover_by_bin", "rover"): [2],
        ("mobile", "rover"): [2],
        ("reaches", "rover_arm", "bin", "rover_by_bin"): [3],
    }
    facts = set(kb.facts)
    facts.discard(("can_handover", "fixed_arm", "fixed_base", "rover_arm", "rover_start"))
    assert violated(flt, facts) == {("can_handover", "fixed_arm", "fixed_base", "rover_arm", "rover_start"): [1]}


def _validate(kb, plan):
    kb.clear_goals()
    kb.add_goal("(in cup bin)")
    problem = generate_problem(kb.domain, kb.snapshot())
    return handle({"op": "validate", "domain": kb.domain.text, "problem": problem, "plan": plan, "temporal": True})


def test_the_validator_accepts_the_hand_worked_plan():
    r = _validate(fixture_kb(), parse_plan(PLAN))
    assert r.status == "solved", r.message


@pytest.mark.parametrize("corrupt", [
    lambda p: p[:2] + p[3:],                                            # the base never drives to the bin
    lambda p: [p[1], p[0]] + p[2:],                                     # handed over before it is picked
    lambda p: p[:3] + [PlanAction(27.603, "place", ["rover_arm", "rover_by_bin", "box", "bin"], 15.6)],  # not held
    lambda p: p[:3] + [PlanAction(27.603, "place", ["rover_arm", "rover_by_bin", "cup", "bin"], 3.0)],   # too short
])
def test_the_validator_rejects_a_corrupted_plan(corrupt):
    plan = parse_plan(PLAN)
    bad = corrupt(plan)
    if bad[0].name == "handover":  # keep the times increasing
        bad[0].start, bad[1].start = 0.0, 14.001
    r = _validate(fixture_kb(), bad)
    assert r.status == "invalid"


@pytest.mark.parametrize("engine", ["lpg", "tamer", "fast-downward"])
def test_each_engine_plans_the_fixture_and_its_plan_validates(engine):
    temporal = engine != "fast-downward"
    kb = fixture_kb(temporal)
    problem = generate_problem(kb.domain, kb.snapshot())
    r = handle({"op": "plan", "domain": kb.domain.text, "problem": problem, "engine": engine, "timeout": 20.0,
                "temporal": temporal})
    assert r.status == "solved", r.message
    assert r.validated
    names = [a.name for a in r.actions]
    assert names.count("place") >= 2 and "move_base" in names
