"""The knowledge base: updates checked against the domain, queries, the version."""
import pytest
from conftest import fixture_kb

from ssg_task.knowledge_base import KnowledgeError


def test_updates_are_checked_against_the_domain():
    kb = fixture_kb()
    with pytest.raises(KnowledgeError, match="no predicate 'inside'"):
        kb.add_fact("(inside cup bin)")
    with pytest.raises(KnowledgeError, match="takes 2 arguments, got 1"):
        kb.add_goal("(in cup)")
    with pytest.raises(KnowledgeError, match="unknown instance 'mug'"):
        kb.add_goal("(in mug bin)")
    with pytest.raises(KnowledgeError, match="'bin' is a location, not a item"):
        kb.add_goal("(in bin cup)")
    with pytest.raises(KnowledgeError, match="not one fact"):
        kb.add_goal("in cup bin")
    with pytest.raises(KnowledgeError, match="unbalanced"):
        kb.add_goal("(in cup bin")
    with pytest.raises(KnowledgeError, match="no type 'object'|no type"):
        kb.add_instance("thing", "object")
    with pytest.raises(KnowledgeError, match="not finite"):
        kb.set_function("pick_time", ["fixed_arm", "bin"], float("nan"))


def test_changes_grow_the_version_and_reach_the_listeners():
    kb = fixture_kb()
    seen = []
    kb.listeners.append(lambda op, kind, item: seen.append((op, kind, item)))
    v = kb.version
    assert kb.add_fact("(holding fixed_arm cup)")
    assert not kb.add_fact("(holding fixed_arm cup)")  # already there: no change
    assert kb.remove_fact("(in cup at_cup)")
    assert kb.version == v + 2
    assert seen == [("add", "fact", ("holding", "fixed_arm", "cup")), ("remove", "fact", ("in", "cup", "at_cup"))]


def test_query_with_variables():
    kb = fixture_kb()
    assert kb.query("(in ?i ?l)") == [("in", "box", "at_box"), ("in", "cup", "at_cup")]
    assert kb.query("(in cup ?l)") == [("in", "cup", "at_cup")]
    assert kb.query("(reaches rover_arm bin ?b)") == [("reaches", "rover_arm", "bin", "rover_by_bin")]


def test_removing_an_instance_removes_what_names_it():
    kb = fixture_kb()
    kb.remove_instance("cup")
    assert not any("cup" in f for f in kb.facts) and not any("cup" in g for g in kb.goals)


def test_restore_puts_the_knowledge_back_as_it_was():
    kb = fixture_kb()
    before = kb.snapshot()
    kb.add_instance("mug", "item")
    kb.add_fact("(holding fixed_arm mug)")
    kb.remove_fact("(free fixed_arm)")
    kb.remove_goal("(in cup bin)")
    kb.set_function("pick_time", ["fixed_arm", "bin"], 1.0)
    kb.restore(before)
    after = kb.snapshot()
    for key in ("instances", "facts", "functions", "goals"):
        assert after[key] == before[key], key
