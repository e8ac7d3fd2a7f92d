"""The demo as CI runs it: scripts/demo.sh on the MOVO handoff, headless (RViz under
Xvfb). The can reaches its goal (by the simulator's ground truth), the run's files are
written, the bag holds the run, and the screenshot taken after the run shows the D-SSG's
colours (its edges green, the arm sequence magenta) and each arm's planned tool path in
its colour (cyan and yellow): counted by hue, not compared pixel for pixel."""
import colorsys
import json
import os
import subprocess
from collections import Counter
from pathlib import Path

import pytest

TOP = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    env = dict(os.environ, OUT=str(out), RTF="3")
    r = subprocess.run(["bash", str(TOP / "scripts" / "demo.sh")], cwd=TOP, env=env, capture_output=True, text=True,
                       timeout=600)
    return r, out


def hues(png):
    from PIL import Image
    counts = Counter()
    for r, g, b in Image.open(png).convert("RGB").getdata():
        h, s, v = colorsys.rgb_to_hsv(r / 255, g / 255, b / 255)
        if s > 0.6 and v > 0.5:
            counts[int(h * 360)] += 1
    return counts


def within(counts, lo, hi):
    return sum(n for h, n in counts.items() if lo <= h <= hi)


def test_the_can_reaches_its_goal(demo):
    r, out = demo
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    run = json.loads((out / "run.json").read_text())
    assert run["result"] == "SUCCESS", run["message"]
    assert run["final_error"] is not None and run["final_error"] < 0.02
    assert run["plans"][0]["arm_sequence"] == ["movo/left", "movo/right"]
    assert len(run["plans"][0]["meet_points"]) == 1
    assert "object's final position error" in r.stdout and "arm sequence: movo/left -> movo/right" in r.stdout


def test_the_bag_holds_the_run(demo):
    import rosbag
    _, out = demo
    with rosbag.Bag(str(out / "run.bag")) as bag:
        topics = bag.get_type_and_topic_info().topics
    for t in ("/joint_states", "/tf", "/graph", "/plan_markers", "/execute_transfer/result", "/ssg_sim/ground_truth"):
        assert t in topics and topics[t].message_count > 0, t


def test_the_screenshot_shows_the_graph_and_the_paths(demo):
    _, out = demo
    counts = hues(out / "rviz.png")
    assert within(counts, 275, 305) > 300, "no arm sequence (magenta)"
    assert within(counts, 110, 140) > 50, "no graph edge (green)"
    assert within(counts, 175, 205) > 300, "no movo/right path (cyan)"
    assert within(counts, 50, 75) > 200, "no movo/left path (yellow)"
