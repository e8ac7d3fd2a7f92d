"""Top-level tests of what a user runs from the shell: the robot models expand with the
venv's xacro, ssg_graph (the demo's tool) answers every scene, bad scene files fail with
the file, the key path and the reason, and the benchmark runs."""
import json
import os
import re
import subprocess
from pathlib import Path

import pytest

TOP = Path(__file__).resolve().parents[1]
DEVEL = TOP / "catkin_ws" / "devel" / "lib" / "ssg_planner"
SCENES = sorted((TOP / "config" / "scenes").glob("*.yaml"))


def run(*args, timeout=300):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("model,args", [("planar_arm", ["links:=0.3 0.3 0.15"]), ("movo", []), ("lrmate200ic", [])])
def test_models_expand_with_the_ros1_xacro(model, args):
    r = run("xacro", TOP / "config" / "robots" / f"{model}.urdf.xacro", *args)
    assert r.returncode == 0, r.stderr
    assert "<robot" in r.stdout and "$(" not in r.stdout and "${" not in r.stdout


def test_every_thesis_scene_is_there():
    names = {p.stem for p in SCENES}
    assert {"planar_3arm", "planar_4arm", "planar_6arm", "planar_parallel", "planar3dof_1arm", "planar3dof_2arm",
            "movo_two_tables", "movo_three_tables", "grocery_four_arms"} <= names


@pytest.mark.parametrize("scene", SCENES, ids=[p.stem for p in SCENES])
def test_ssg_graph_answers_every_scene(scene):
    r = run(DEVEL / "ssg_graph", "--scene", scene)
    assert r.returncode == 0, r.stderr
    assert "D-SSG version 1:" in r.stdout
    assert r.stdout.count("arm sequence:") >= 1
    assert "none (" not in r.stdout, r.stdout  # every task of a shipped scene has a sequence


def test_six_arm_demo_output():
    r = run(DEVEL / "ssg_graph", "--scene", TOP / "config" / "scenes" / "planar_6arm.yaml")
    assert r.returncode == 0, r.stderr
    assert "6 arms, 6 edges" in r.stdout
    assert "arm sequence: r1/arm -> r6/arm -> r5/arm  (2 handoffs" in r.stdout
    assert len(re.findall(r"meet point r\d/arm -> r\d/arm at", r.stdout)) == 2


def test_query_from_the_command_line():
    r = run(DEVEL / "ssg_graph", "--scene", TOP / "config" / "scenes" / "planar_3arm.yaml",
            "--o-init", "-0.2", "0", "0", "--o-goal", "5", "5", "0")
    assert r.returncode == 0
    assert "none (NO_GOAL_ARM)" in r.stdout


def test_bad_scene_fails_with_file_key_and_reason(tmp_path):
    text = (TOP / "config" / "scenes" / "planar_3arm.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("xyz: [0.5, 0.0, 0.0]", "xyz: [0.5, .nan, 0.0]"))
    r = run(DEVEL / "ssg_graph", "--scene", bad, "--robots-dir", TOP / "config" / "robots")
    assert r.returncode == 1
    assert f"{bad}: robots[1].base_pose.xyz[1]: expected a finite number" in r.stderr


def test_bad_arguments_say_what_is_wrong_then_the_usage():
    scene = TOP / "config" / "scenes" / "planar_3arm.yaml"
    for args, why in [(["--scene"], "--scene needs a value"),
                      ([], "--scene is missing"),
                      (["--scene", scene, "--o-init", "0", "0"], "--o-init needs three finite numbers (x y z, m)"),
                      (["--scene", scene, "--o-init", "0", "x", "0", "--o-goal", "1", "1", "0"],
                       "--o-init needs three finite numbers (x y z, m)"),
                      (["--scene", scene, "--o-goal", "0", "0", "nan"], "--o-goal needs three finite numbers"),
                      (["--scene", scene, "--o-init", "0", "0", "0"], "--o-init needs --o-goal"),
                      (["--scene", scene, "--sene", "x"], "unknown option --sene"),
                      (["--scene", scene, "extra"], "unexpected argument 'extra'")]:
        r = run(DEVEL / "ssg_graph", *args)
        assert r.returncode == 2, (args, r.stderr)
        assert f"ssg_graph: {why}" in r.stderr and "usage:" in r.stderr, (args, r.stderr)


@pytest.mark.parametrize("tool", ["ssg_graph", "ssg_plan", "ssg_check_plan"])
def test_help_prints_the_usage_and_the_options(tool):
    for flag in ("--help", "-h"):
        r = run(DEVEL / tool, flag)
        assert r.returncode == 0 and r.stdout.startswith(f"usage: {tool} --scene FILE") and not r.stderr, r
        assert "Exit code:" in r.stdout and "--robots-dir" in r.stdout, r.stdout


def test_benchmark_runs_and_prints_its_table():
    r = run(DEVEL / "bench_graph", "--sizes", "10,100", "--updates", "50")
    assert r.returncode == 0, r.stderr
    rows = [l for l in r.stdout.splitlines() if re.match(r"\| (10|100) \|", l)]
    assert len(rows) == 2, r.stdout


def test_check_plan_passes_a_plan_and_names_what_is_wrong_with_a_broken_one(tmp_path):
    scene = TOP / "config" / "scenes" / "movo_two_tables.yaml"
    plan = tmp_path / "plan.json"
    r = run(DEVEL / "ssg_plan", "--scene", scene, "--json", plan)
    assert r.returncode == 0, r.stderr
    r = run(DEVEL / "ssg_check_plan", "--scene", scene, "--plan", plan)
    assert r.returncode == 0 and r.stdout.startswith("task handoff (pringles): sound (12 legs, "), r.stdout + r.stderr
    # The right arm's place put 2 cm lower (into the table), a retreat point past a limit.
    doc = json.loads(plan.read_text())
    legs = doc["tasks"][0]["legs"]
    place = next(k for k, l in enumerate(legs) if l["purpose"] == "place")
    retreat = next(k for k, l in enumerate(legs) if l["purpose"] == "retreat")
    legs[retreat]["points"][2]["q"][0] = 99.0
    doc["tasks"][0]["goal"]["xyz"][2] -= 0.02
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(doc))
    r = run(DEVEL / "ssg_check_plan", "--scene", scene, "--plan", broken)
    assert r.returncode == 3, r.stdout + r.stderr
    assert f"leg {retreat} (movo/left retreat): point 2 (t " in r.stdout and "outside the limits" in r.stdout, r.stdout
    assert "the object is put down 0.020 m from its goal" in r.stdout, r.stdout
    assert place  # (the place itself is sound: only the goal moved)
    # A file that is not a plan: the key that is wrong.
    del doc["tasks"][0]["legs"][1]["kind"]
    broken.write_text(json.dumps(doc))
    r = run(DEVEL / "ssg_check_plan", "--scene", scene, "--plan", broken)
    assert r.returncode == 1 and f"{broken}: tasks[0].legs[1].kind: missing" in r.stderr, r.stderr


def test_check_plan_replays_the_tasks_together_on_their_schedule(tmp_path):
    # The three tables: the cereal goes to table 1 after the pringles, in the world they
    # leave, and the replay of both on the file's start times is sound. Started at 0,
    # the cereal's legs would need the MOVO's arms while the pringles' legs have them.
    scene = TOP / "config" / "scenes" / "movo_three_tables.yaml"
    plan = tmp_path / "plan.json"
    r = run(DEVEL / "ssg_plan", "--scene", scene, "--json", plan)
    assert r.returncode == 0, r.stdout + r.stderr
    r = run(DEVEL / "ssg_check_plan", "--scene", scene, "--plan", plan)
    assert r.returncode == 0 and r.stdout.count(": sound (") == 2, r.stdout + r.stderr
    doc = json.loads(plan.read_text())
    assert doc["tasks"][1]["start_time"] > 0 and not doc["tasks"][1]["concurrent"]
    doc["tasks"][1]["start_time"] = 0
    at_once = tmp_path / "at_once.json"
    at_once.write_text(json.dumps(doc))
    r = run(DEVEL / "ssg_check_plan", "--scene", scene, "--plan", at_once)
    assert r.returncode == 3 and "starts before its arm's leg before it ends" in r.stdout, r.stdout + r.stderr


def test_check_plan_checks_arm_motions_alone(tmp_path):
    # A task without an object: its legs are one arm's motions, as a PlanArmMotion answer.
    scene = TOP / "config" / "scenes" / "planar_6arm.yaml"

    def check(points, names=("r1/joint_1",)):
        f = tmp_path / "motion.json"
        leg = {"arm": "r1/arm", "kind": "transit", "joint_names": list(names),
               "points": [{"t": t, "q": [q]} for t, q in points]}
        f.write_text(json.dumps({"tasks": [{"name": "m", "object": "", "result": "SUCCESS", "legs": [leg]}]}))
        return run(DEVEL / "ssg_check_plan", "--scene", scene, "--plan", f)

    r = check([(0.0, 0.0), (0.5, 0.4), (1.0, 0.8)], names=("joint_1",))
    assert r.returncode == 0 and "task m (): sound (1 legs, 3 points)" in r.stdout, r.stdout + r.stderr
    r = check([(0.0, 0.3), (1.0, 0.8)])
    assert r.returncode == 3 and "leg 0 (r1/arm ): starts 0.300000 rad from where its arm is" in r.stdout, r.stdout
    r = check([(0.0, 0.0), (0.1, 0.8)])
    assert r.returncode == 3 and "a joint is faster than its velocity limit before point 1" in r.stdout, r.stdout
    r = check([(0.0, 0.0), (1.0, 0.5)], names=("r2/joint_1",))
    assert r.returncode == 1 and "tasks[0].legs[0].joint_names: joint 'joint_1' of the arm is missing" in r.stderr
