"""The task layer's command line, as a user runs it (no master): plan_tasks on both
case studies writes a domain, a problem and a validated plan that packs every item
(through the base move each needs); bad scenes and arguments fail with what is wrong."""
import subprocess
import sys
from pathlib import Path

import pytest

TOP = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(TOP / "src" / "ssg_task" / "python"))
from ssg_task.plan_format import parse_plan  # noqa: E402

SCENES = TOP / "config" / "scenes"


def plan_tasks(*args, timeout=300):
    return subprocess.run(["rosrun", "ssg_task", "plan_tasks", "--robots-dir", str(TOP / "config" / "robots")]
                          + [str(a) for a in args], capture_output=True, text=True, timeout=timeout)


# (i): the right arm alone could carry every item, driving the base where needed; (ii):
# only fanuc_a reaches the shelf and only the MOVO the bag, so every item is handed over.
@pytest.mark.parametrize("scene,items,engine,handover", [
    ("grocery_movo_packing", ["pringles", "tea_box", "cereal", "soup_can"], "lpg", False),
    ("grocery_four_arms_packing", ["soup_can", "tea_box", "bean_can", "pasta_box", "juice_can"], "lpg", True),
    ("grocery_four_arms_packing", ["soup_can", "tea_box", "bean_can", "pasta_box", "juice_can"], "fast-downward",
     True),
])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_case_studies_plan_every_item_into_the_bag(tmp_path, scene, items, engine, handover, seed):
    r = plan_tasks("--scene", SCENES / (scene + ".yaml"), "--out", tmp_path, "--engine", engine, "--seed", seed)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "validated" in r.stdout
    for f in ("domain.pddl", "problem.pddl", "plan.pddl"):
        assert (tmp_path / f).stat().st_size > 0
    plan = parse_plan((tmp_path / "plan.pddl").read_text())
    # Where each item ends (LPG's search is randomised: a plan may put an item down on the
    # way, or take one out again; the validator has checked that the goals hold at the end).
    where = {}
    for a in sorted(plan, key=lambda a: a.end):
        if a.name == "place":
            where[a.args[2]] = a.args[3]
    assert where == {i: "bag" for i in items}, where
    assert any(a.name == "move_base" for a in plan)  # an item no arm reaches from where the base starts
    if handover:
        assert sum(a.name == "handover" for a in plan) >= len(items)


def test_one_seed_gives_one_plan(tmp_path):
    plans = []
    for k in range(2):
        out = tmp_path / str(k)
        r = plan_tasks("--scene", SCENES / "grocery_four_arms_packing.yaml", "--out", out, "--seed", 5)
        assert r.returncode == 0, r.stdout + r.stderr
        plans.append((out / "plan.pddl").read_text())
    assert plans[0] == plans[1]


def test_a_goal_no_arm_can_reach_has_no_plan(tmp_path):
    text = (SCENES / "grocery_movo_packing.yaml").read_text()
    # A bin on the far side of table2: no base pose puts an arm within reach of it.
    text = text.replace("locations:\n", "locations:\n  - {name: far_bin, kind: container, center: [3.0, 0.0, 0.74], "
                                        "size: [0.3, 0.3]}\n", 1)
    scene = tmp_path / "far.yaml"
    scene.write_text(text)
    r = plan_tasks("--scene", scene, "--out", tmp_path, "--goal", "(in soup_can far_bin)")
    assert r.returncode == 3, r.stdout + r.stderr
    assert "no plan (unsolvable)" in r.stdout


@pytest.mark.parametrize("change,why", [
    (("goals: [", 'goals: ["(in mug bag)", '), "unknown instance 'mug'"),
    (("goals: [", 'goals: ["(in soup_can)", '), "'in' takes 2 arguments, got 1"),
    (("goals: [", 'goals: ["in soup_can bag", '), "is not one fact"),
    (("kind: container", "kind: basket"), "locations[0].kind: 'basket'"),
    (("robot: movo, pose:", "robot: rover, pose:"), "base_poses[0].robot: unknown robot 'rover'"),
])
def test_a_bad_scene_names_what_is_wrong(tmp_path, change, why):
    text = (SCENES / "grocery_movo_packing.yaml").read_text()
    assert change[0] in text
    scene = tmp_path / "bad.yaml"
    scene.write_text(text.replace(change[0], change[1], 1))
    r = plan_tasks("--scene", scene, "--out", tmp_path)
    assert r.returncode == 1, r.stdout + r.stderr
    assert why in r.stderr


def test_bad_arguments_exit_2(tmp_path):
    r = plan_tasks("--scene", SCENES / "grocery_movo_packing.yaml", "--out", tmp_path, "--engine", "popf")
    assert r.returncode == 2 and "invalid choice: 'popf'" in r.stderr
    r = plan_tasks("--scene", SCENES / "grocery_movo_packing.yaml", "--out", tmp_path, "--time-limit", "0")
    assert r.returncode == 2 and "--time-limit must be > 0" in r.stderr


def test_a_planner_that_overruns_its_time_limit_is_stopped(tmp_path):
    # TAMER has no time limit of its own: the worker is killed and the call ends TIMED OUT.
    r = plan_tasks("--scene", SCENES / "grocery_four_arms_packing.yaml", "--out", tmp_path, "--engine", "tamer",
                   "--time-limit", "1")
    assert r.returncode == 3, r.stdout + r.stderr
    assert "no plan (timeout)" in r.stdout
