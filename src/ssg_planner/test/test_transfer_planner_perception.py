#!/usr/bin/env python3
"""rostest: the transfer planner with objects_from_perception. A goal for an object
perception has not found ends OBJECT_NOT_SEEN; stale messages, messages whose models do
not go with their objects, and detections of no scene object change nothing; once the
pringles is found (here 7 cm from where the scene file has it), the plan takes it from
there, and ssg_check_plan replays it sound in the scene with the pringles moved so."""
import os
import subprocess
import tempfile
import json
import unittest

import rospy
import rostest
import yaml
from shape_msgs.msg import SolidPrimitive
from ssg_msgs.msg import DetectedObjects, Obstacle, ResultCode

from transfer_goals import connect, plan_file, pose_dict, transfer_goal, wait_done

TOP = os.environ["SSG_TOP"]
SCENE = os.path.join(TOP, "config", "scenes", "movo_two_tables.yaml")
FOUND = (0.85, 0.45, 0.80)  # on table2, 7 cm from the scene's (0.9, 0.5)


def detection(oid, xyz, shape=SolidPrimitive.CYLINDER, dims=(0.12, 0.035)):
    o = Obstacle(id=oid, shape=SolidPrimitive(type=shape, dimensions=list(dims)))
    o.pose.position.x, o.pose.position.y, o.pose.position.z = xyz
    o.pose.orientation.w = 1.0
    return o


class TestTransferPlannerPerception(unittest.TestCase):
    def plan(self):
        goal = transfer_goal("pringles", (0.4, -0.5, 0.90), seed=1)
        self.client.send_goal(goal)
        self.assertTrue(wait_done(self.client, 120.0))
        return goal, self.client.get_result()

    def publish(self, msg):
        msg.header.frame_id = "world"
        msg.header.stamp = rospy.Time.now()
        self.pub.publish(msg)
        rospy.sleep(0.5)

    def test_objects_where_perception_finds_them(self):
        rospy.init_node("test_transfer_planner_perception")
        self.pub = rospy.Publisher("/detected_objects", DetectedObjects, queue_size=1, latch=True)
        self.client = connect(self)
        _, r = self.plan()
        self.assertEqual(r.result.val, ResultCode.OBJECT_NOT_SEEN, r.message)
        self.assertIn("pringles", r.message)
        # what is no sighting of it
        self.publish(DetectedObjects(objects=[detection("object_0", FOUND)], models=["pringles"], stale=True))
        self.publish(DetectedObjects(objects=[detection("object_0", FOUND)], models=[]))
        self.publish(DetectedObjects(objects=[detection("object_0", FOUND)], models=["cornflakes"]))
        self.publish(DetectedObjects(objects=[detection("object_1", (0.8, 0.0, 0.8), SolidPrimitive.BOX, (0.1,) * 3)],
                                     models=[""]))
        _, r = self.plan()
        self.assertEqual(r.result.val, ResultCode.OBJECT_NOT_SEEN, r.message)
        # found, beside a box that is no object of the scene's
        self.publish(DetectedObjects(objects=[detection("object_1", (0.8, 0.0, 0.8), SolidPrimitive.BOX, (0.1,) * 3),
                                              detection("object_0", FOUND)], models=["", "pringles"]))
        goal, r = self.plan()
        self.assertEqual(r.result.val, ResultCode.SUCCESS, r.message)
        s = r.plan.object_start.position
        self.assertAlmostEqual(s.x, FOUND[0], places=6)
        self.assertAlmostEqual(s.y, FOUND[1], places=6)
        self.assertAlmostEqual(s.z, FOUND[2], places=6)
        with open(SCENE) as f:
            scene = yaml.safe_load(f)
        scene["objects"][0]["pose"] = pose_dict(r.plan.object_start)
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "scene.yaml"), "w") as f:
                yaml.safe_dump(scene, f)
            with open(os.path.join(d, "plan.json"), "w") as f:
                json.dump(plan_file(r.plan, goal), f)
            out = subprocess.run(["rosrun", "ssg_planner", "ssg_check_plan", "--scene", os.path.join(d, "scene.yaml"),
                                  "--plan", os.path.join(d, "plan.json"), "--robots-dir",
                                  os.path.join(TOP, "config", "robots")], capture_output=True, text=True, timeout=120)
        self.assertEqual(out.returncode, 0, out.stdout + out.stderr)


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "transfer_planner_perception", TestTransferPlannerPerception)
