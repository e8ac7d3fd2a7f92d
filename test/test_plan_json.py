"""ssg_plan's JSON is enough to recompute every gripper path: forward kinematics here,
from the URDF (expanded with the venv's xacro) and the joint values alone, puts the
held object of the last transfer leg at the task's goal and each handoff at its meet
point."""
import json
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

TOP = Path(__file__).resolve().parents[1]
PLAN = TOP / "catkin_ws" / "devel" / "lib" / "ssg_planner" / "ssg_plan"


def rot(rpy):
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


def frame(xyz, rpy):
    t = np.eye(4)
    t[:3, :3] = rot(rpy)
    t[:3, 3] = xyz
    return t


def axis_angle(axis, a):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    t = np.eye(4)
    t[:3, :3] = np.eye(3) + np.sin(a) * k + (1 - np.cos(a)) * k @ k
    return t


class Chain:
    """The joints from root_link to tip_link of a URDF, for forward kinematics."""

    def __init__(self, urdf_xml, root, tip):
        joints = {j.find("child").get("link"): j for j in ET.fromstring(urdf_xml).findall("joint")}
        self.steps = []
        link = tip
        while link != root:
            j = joints[link]
            o = j.find("origin")
            xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
            rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            ax = j.find("axis")
            axis = [float(v) for v in (ax.get("xyz") if ax is not None else "1 0 0").split()]
            self.steps.append((j.get("name"), j.get("type"), frame(xyz, rpy), axis))
            link = j.find("parent").get("link")
        self.steps.reverse()

    def forward(self, names, q):
        values = dict(zip(names, q))
        t = np.eye(4)
        for name, kind, origin, axis in self.steps:
            t = t @ origin
            if kind in ("revolute", "continuous"):
                t = t @ axis_angle(axis, values[name])
        return t


def pose(p):
    return frame(p["xyz"], p["rpy"])


@pytest.mark.parametrize("scene", ["movo_two_tables", "planar_6arm", "grocery_four_arms"])
def test_json_recomputes_the_object_path(tmp_path, scene):
    out = tmp_path / "plan.json"
    r = subprocess.run([str(PLAN), "--scene", str(TOP / "config" / "scenes" / f"{scene}.yaml"), "--task", "0",
                        "--seed", "3", "--json", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "arm sequence:" in r.stdout and "times [ms]:" in r.stdout
    plan = json.loads(out.read_text())
    assert set(plan) >= {"scene", "arms", "bodies", "tasks", "timing_ms"}
    assert set(plan["timing_ms"]) == {"graph", "sequence", "meet_points", "motion", "total"}
    arms = {}
    for a in plan["arms"]:
        args = [f"{k}:={v}" for k, v in a["xacro_args"].items()]
        urdf = subprocess.run(["xacro", a["urdf"], *args], capture_output=True, text=True, check=True).stdout
        arms[a["name"]] = (Chain(urdf, a["root_link"], a["gripper_link"]), a)
        assert len(a["start_q"]) == len(a["joint_names"])
    task = plan["tasks"][0]
    assert task["result"] == "SUCCESS", task["message"]
    assert len(task["meet_points"]) == len(task["arm_sequence"]) - 1
    last_t = -1.0

    def tool(arm, q):
        chain, a = arms[arm]
        return pose(a["base_pose"]) @ chain.forward(a["joint_names"], q)

    transfers = []
    for leg in task["legs"]:
        assert leg["kind"] in ("transit", "transfer")
        ts = [p["t"] for p in leg["points"]]
        assert ts == sorted(ts) and ts[0] >= last_t - 1e-9
        last_t = ts[-1]
        if leg["kind"] == "transfer":
            transfers.append(leg)
    # The held object at the end of the last transfer is at the goal...
    leg = transfers[-1]
    obj = tool(leg["arm"], leg["points"][-1]["q"]) @ pose(leg["grasp"])
    assert np.linalg.norm(obj[:3, 3] - np.array(task["goal"]["xyz"])) < 0.01
    # ... and each giver's last transfer ends with it at a meet point.
    ends = [tool(l["arm"], l["points"][-1]["q"]) @ pose(l["grasp"]) for l in transfers if l["purpose"] == "to meet point"]
    assert len(ends) == len(task["meet_points"])
    for e, mp in zip(ends, task["meet_points"]):
        assert np.linalg.norm(e[:3, 3] - np.array(mp)) < 0.01


SCENES = sorted((TOP / "config" / "scenes").glob("*.yaml"))


@pytest.mark.parametrize("scene", SCENES, ids=[p.stem for p in SCENES])
def test_every_scene_plans(scene):
    r = subprocess.run([str(PLAN), "--scene", str(scene), "--seed", "1"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.count(": SUCCESS:") == r.stdout.count("\ntask ") + r.stdout.startswith("task ")


def test_centralized_baseline_from_the_cli(tmp_path):
    out = tmp_path / "baseline.json"
    r = subprocess.run([str(PLAN), "--scene", str(TOP / "config" / "scenes" / "planar_3arm.yaml"), "--baseline",
                        "centralized", "--json", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert json.loads(out.read_text())["tasks"][0]["result"] == "SUCCESS"


def test_bad_arguments_and_tasks():
    scene = str(TOP / "config" / "scenes" / "planar_3arm.yaml")
    # Each bad argument: exit 2, what is wrong, then the usage.
    for args, why in [(["--scene"], "--scene needs a value"),
                      ([], "--scene is missing"),
                      (["--scene", scene, "--baseline", "x"], "--baseline: 'x' is not centralized"),
                      (["--scene", scene, "--planner", "prm"], "--planner: 'prm' is neither rrtconnect nor rrtstar"),
                      (["--scene", scene, "--seed", "-3"], "--seed: '-3' is not a whole number >= 0"),
                      (["--scene", scene, "--seed", "1x"], "--seed: '1x' is not a whole number >= 0"),
                      (["--scene", scene, "--time-limit", "nan"], "--time-limit: 'nan' is not a time > 0 [s]"),
                      (["--scene", scene, "--time-limit", "0"], "--time-limit: '0' is not a time > 0 [s]"),
                      (["--scene", scene, "--time-limit", "abc"], "--time-limit: 'abc' is not a number"),
                      (["--scene", scene, "--tsak", "0"], "unknown option --tsak"),
                      (["--scene", scene, "extra"], "unexpected argument 'extra'")]:
        r = subprocess.run([str(PLAN), *args], capture_output=True, text=True)
        assert r.returncode == 2, (args, r.stderr)
        assert f"ssg_plan: {why}\n" in r.stderr and "usage:" in r.stderr, (args, r.stderr)
    # A task that the scene does not have: exit 1, and the tasks it has.
    r = subprocess.run([str(PLAN), "--scene", scene, "--task", "7"], capture_output=True, text=True)
    assert r.returncode == 1 and "--task 7 does not exist; the scene's tasks: 0 " in r.stderr, r.stderr
    # A task by its name.
    r = subprocess.run([str(PLAN), "--scene", str(TOP / "config" / "scenes" / "grocery_four_arms.yaml"), "--task",
                        "pack_tea"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.startswith("task pack_tea (tea_box): SUCCESS") and "task pack_soup" not in r.stdout
