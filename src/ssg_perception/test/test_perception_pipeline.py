#!/usr/bin/env python3
"""rostest: perception in the pipeline (launch/movo_two_tables.launch). The transfer
planner takes the pringles where perception found it; a box that a disturbance puts on
table2, in the way of the left arm's pick, shows in the octree, comes into the D-SSG as an
obstacle in the left arm's workspace (its obstacle count and its edge's weight change,
Def. 4.2.5), and the next plan goes around it: ssg_check_plan replays the first plan into
the box and the second one clear of it. Taken away, it clears from the octree and the
graph. The scene file knows nothing of the box."""
import math
import os
import subprocess
import sys
import tempfile
import time
import json
import unittest

import rospkg
import rospy
import rostest
import yaml
from shape_msgs.msg import SolidPrimitive
from ssg_msgs.msg import BodyStates, DetectedObjects, Obstacle, ResultCode, SharedSpaceGraph
from ssg_msgs.srv import Disturb, DisturbRequest
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("ssg_planner"), "test"))
from transfer_goals import connect, plan_file, pose_dict, transfer_goal, wait_done, wait_until  # noqa: E402

TOP = os.environ["SSG_TOP"]
SCENE = os.path.join(TOP, "config", "scenes", "movo_two_tables.yaml")
GOAL = (0.4, -0.5, 0.90)  # the scene's task
# a post on table2 (top 0.74 m), 17 cm on the robot's side of the pringles (0.9, 0.5):
# where the left gripper comes from to take it (the octree's 2 cm voxels make it up to
# 8 cm wide; nearer, no grasp is left)
BOX_CENTRE, BOX_SIZE = (0.73, 0.46, 0.82), (0.04, 0.04, 0.16)


class Latest:
    def __init__(self, topic, kind):
        self.msg = None
        self.sub = rospy.Subscriber(topic, kind, self.on)

    def on(self, m):
        self.msg = m


def node(graph, arm):
    return next(n for n in graph.nodes if n.id == arm)


def in_box(p, pad):
    return all(abs(c - m) <= s / 2 + pad for c, m, s in zip((p.x, p.y, p.z), BOX_CENTRE, BOX_SIZE))


class TestPerceptionPipeline(unittest.TestCase):
    def check(self, plan, goal, object_start, with_box):
        """ssg_check_plan's verdict on `plan` in the scene with the pringles at
        `object_start` (where the plan took it from), and with the box if `with_box`."""
        with open(SCENE) as f:
            scene = yaml.safe_load(f)
        scene["objects"][0]["pose"] = pose_dict(object_start)
        if with_box:
            scene["bodies"].append({"name": "box", "shape": "box", "dimensions": list(BOX_SIZE),
                                    "pose": {"xyz": list(BOX_CENTRE)}})
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "scene.yaml"), "w") as f:
                yaml.safe_dump(scene, f)
            with open(os.path.join(d, "plan.json"), "w") as f:
                json.dump(plan_file(plan, goal), f)
            r = subprocess.run(["rosrun", "ssg_planner", "ssg_check_plan", "--scene", os.path.join(d, "scene.yaml"),
                                "--plan", os.path.join(d, "plan.json"), "--robots-dir",
                                os.path.join(TOP, "config", "robots")], capture_output=True, text=True, timeout=120)
        return r.returncode, r.stdout + r.stderr

    def plan(self, client):
        goal = transfer_goal("pringles", GOAL, seed=1, time_limit=2.0)
        client.send_goal(goal)
        self.assertTrue(wait_done(client, 120.0))
        return goal, client.get_result()

    def test_a_box_in_the_left_arms_way(self):
        rospy.init_node("test_perception_pipeline")
        graph = Latest("/graph", SharedSpaceGraph)
        markers = Latest("/perception_markers", MarkerArray)
        client = connect(self)
        # the pringles found, where it stands
        seen = rospy.wait_for_message("/detected_objects", DetectedObjects, timeout=60.0)
        deadline = time.time() + 30.0
        while "pringles" not in seen.models:
            self.assertLess(time.time(), deadline, "perception does not find the pringles")
            seen = rospy.wait_for_message("/detected_objects", DetectedObjects, timeout=10.0)
        truth = rospy.wait_for_message("/ssg_sim/ground_truth", BodyStates, timeout=10.0)
        where = truth.poses[truth.names.index("pringles")].position
        self.assertTrue(wait_until(lambda: graph.msg is not None, 30.0))
        rospy.sleep(2.0)  # (ten views: the octree as the camera sees the scene)

        goal, first = self.plan(client)
        self.assertEqual(first.result.val, ResultCode.SUCCESS, first.message)
        s = first.plan.object_start.position
        off = math.dist((s.x, s.y, s.z), (where.x, where.y, where.z))
        self.assertLess(off, 0.015, "the plan takes the pringles %.1f mm from where it stands" % (1e3 * off))
        code, out = self.check(first.plan, goal, first.plan.object_start, with_box=False)
        self.assertEqual(code, 0, out)
        before = graph.msg
        left_before = node(before, "movo/left").obstacle_count
        weights_before = [e.weight for e in before.edges]

        def voxels_in_box(since, baseline=()):
            """The occupied voxels in the box (2 cm around it) of the first octree after
            `since`, less those of `baseline` (the table's edge); None before."""
            for m in (markers.msg.markers if markers.msg else []):
                if m.ns == "occupied_voxels" and m.header.stamp > since:
                    return {(round(p.x, 3), round(p.y, 3), round(p.z, 3)) for p in m.points
                            if in_box(p, 0.02)} - set(baseline)
            return None
        table_edge = voxels_in_box(rospy.Time(0))

        box = Obstacle(id="box", shape=SolidPrimitive(type=SolidPrimitive.BOX, dimensions=list(BOX_SIZE)))
        box.pose.position.x, box.pose.position.y, box.pose.position.z = BOX_CENTRE
        box.pose.orientation.w = 1.0
        rospy.wait_for_service("/ssg_sim/disturb", timeout=30.0)
        self.assertTrue(rospy.ServiceProxy("/ssg_sim/disturb", Disturb)(
            DisturbRequest(action=DisturbRequest.ADD_OBSTACLE, body=box)).ok)
        added = rospy.Time.now()

        # within a second in the octree, within two in the graph (perception counts an
        # obstacle seen in three frames, at the camera's 5 Hz)
        self.assertTrue(wait_until(lambda: len(voxels_in_box(added, table_edge) or ()) > 5, 1.0),
                        "the octree does not show the box within 1 s")
        rospy.loginfo("octree: %d voxels in the box %.2f s (sim) after it was added",
                      len(voxels_in_box(added, table_edge)), (rospy.Time.now() - added).to_sec())
        self.assertTrue(wait_until(lambda: graph.msg.version > before.version and
                                   node(graph.msg, "movo/left").obstacle_count == left_before + 1, 2.0),
                        "the D-SSG does not count the box in the left arm's workspace within 2 s")
        rospy.loginfo("graph: version %d -> %d, movo/left's obstacle count %d -> %d, %.2f s (sim) after it was added",
                      before.version, graph.msg.version, left_before, left_before + 1,
                      (rospy.Time.now() - added).to_sec())
        after = graph.msg
        self.assertNotEqual([e.weight for e in after.edges], weights_before,
                            "the edge's weight did not change with the obstacle count")
        rospy.sleep(1.0)  # (the planner applies the graph, the obstacles, the octree before the next plan)

        code, out = self.check(first.plan, goal, first.plan.object_start, with_box=True)
        self.assertNotEqual(code, 0, "the first plan would not have met the box: " + out)
        self.assertIn("contact", out)
        goal, second = self.plan(client)
        self.assertEqual(second.result.val, ResultCode.SUCCESS, second.message)
        code, out = self.check(second.plan, goal, second.plan.object_start, with_box=True)
        self.assertEqual(code, 0, "the next plan does not go around the box: " + out)

        # taken away: the octree clears (a miss counts 0.3 to a hit's 0.7), the graph's
        # count comes back (missed in five frames running)
        self.assertTrue(rospy.ServiceProxy("/ssg_sim/disturb", Disturb)(
            DisturbRequest(action=DisturbRequest.REMOVE_OBSTACLE, target="box")).ok)
        removed = rospy.Time.now()
        self.assertTrue(wait_until(lambda: voxels_in_box(removed, table_edge) == set(), 8.0),
                        "the box's voxels do not clear: %s" % sorted(voxels_in_box(removed, table_edge) or ()))
        rospy.loginfo("removed: the octree clears %.2f s (sim) after", (rospy.Time.now() - removed).to_sec())
        self.assertTrue(wait_until(lambda: node(graph.msg, "movo/left").obstacle_count == left_before, 5.0),
                        "the D-SSG still counts the box")
        rospy.loginfo("removed: the graph's count is back %.2f s (sim) after", (rospy.Time.now() - removed).to_sec())



if __name__ == "__main__":
    rostest.rosrun("ssg_perception", "perception_pipeline", TestPerceptionPipeline)
