"""Problem generation from a fixture knowledge base, against golden files."""
import os

import pytest
from conftest import RESOURCES, fixture_kb, fixture_world

from ssg_task.problem import generate_problem


@pytest.mark.parametrize("temporal,golden", [(True, "two_robots_temporal.pddl"), (False, "two_robots.pddl")])
def test_the_generated_problem_matches_its_golden_file(temporal, golden):
    kb = fixture_kb(temporal)
    text = generate_problem(kb.domain, kb.snapshot(), name="fixture")
    with open(os.path.join(RESOURCES, golden)) as f:
        assert text == f.read()


def test_the_problem_does_not_depend_on_the_order_knowledge_came_in():
    a = fixture_kb()
    b = fixture_kb()
    for f in sorted(b.facts):
        b.remove_fact(f)
    for f in sorted(a.facts, reverse=True):
        b.add_fact(f)
    assert generate_problem(a.domain, a.snapshot()) == generate_problem(b.domain, b.snapshot())


def test_no_goal_is_an_error():
    kb = fixture_kb()
    kb.clear_goals()
    with pytest.raises(ValueError, match="no goals"):
        generate_problem(kb.domain, kb.snapshot())


def test_reach_and_handover_follow_the_geometry():
    w = fixture_world()
    facts = w.facts()
    assert ("reaches", "fixed_arm", "shelf", "fixed_base") in facts
    assert ("reaches", "rover_arm", "bin", "rover_by_bin") in facts
    assert ("reaches", "rover_arm", "bin", "rover_start") not in facts
    assert ("can_handover", "fixed_arm", "fixed_base", "rover_arm", "rover_start") in facts
    assert not any(f[0] == "can_handover" and "rover_by_bin" in f for f in facts)
    assert ("base_at", "rover_start") in facts and ("in", "cup", "at_cup") in facts


def test_a_pushed_base_changes_the_reach_of_the_pose_it_is_at():
    from ssg_task.task_world import BasePose
    w = fixture_world()
    w.set_base("rover", BasePose(1.5, 0.6, 0.0, 0.0))  # near no named pose: still rover_start, displaced
    facts = w.facts()
    assert ("base_at", "rover_start") in facts
    assert ("can_handover", "fixed_arm", "fixed_base", "rover_arm", "rover_start") not in facts
    w.set_base("rover", BasePose(1.8, 0.0, 0.0, 0.0))
    assert ("base_at", "rover_by_bin") in w.facts()


def test_refresh_after_a_base_moved_sets_the_geometric_facts_again():
    from ssg_task.task_world import BasePose
    kb = fixture_kb()
    w = fixture_world()
    w.set_base("rover", BasePose(1.5, 0.6, 0.0, 0.0))  # pushed off its start
    w.refresh(kb)
    assert kb.query("(base_at ?b)") == [("base_at", "fixed_base"), ("base_at", "rover_start")]
    assert not kb.holds("(can_handover fixed_arm fixed_base rover_arm rover_start)")
    w.set_base("rover", BasePose(1.8, 0.0, 0.0, 0.0))  # driven to the bin
    w.refresh(kb)
    assert kb.query("(base_at ?b)") == [("base_at", "fixed_base"), ("base_at", "rover_by_bin")]
    assert kb.holds("(can_handover fixed_arm fixed_base rover_arm rover_start)")  # (nominal again)
    assert kb.holds("(reaches rover_arm bin rover_by_bin)")
    assert kb.holds("(free fixed_arm)")  # (what the geometry does not decide is left alone)
