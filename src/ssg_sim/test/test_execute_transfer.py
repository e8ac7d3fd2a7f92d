#!/usr/bin/env python3
"""rostest, end to end: a scene's task planned, executed in the simulator and monitored
(execute_transfer). Checked from the simulator (ground truth and contacts, which the
pipeline never reads): the object ends within ~tolerance of its goal, no arm touches
another arm, a robot's body or a static body while it runs, and the object, once taken,
is held without a break until it is put down.

With ~disturb_base (a robot's name) and ~disturb_offset ([dx, dy] m), that robot's base
is driven by that much (the simulator's disturb service) as the first transfer leg
starts; the graph must change, the monitor replan, and the object still reach its goal.
With ~disturb_obstacle ([x, y, z, size x, size y, size z] m), a box is added there (a
static body the scene file knows nothing of) as the first plan is made: perception must
see it, the graph change, the monitor replan, and the arms still touch nothing.

Parameters: ~scene (path), ~task (name; empty: the first), ~tolerance (0.02 m),
~timeout (wall s)."""
import math
import threading
import time
import unittest

import actionlib
import rospy
import rostest
import tf2_ros
import yaml
from geometry_msgs.msg import Pose
from shape_msgs.msg import SolidPrimitive
from ssg_msgs.msg import BodyStates, Contacts, ExecuteTransferAction, ExecuteTransferGoal, Obstacle, ResultCode
from ssg_msgs.srv import Disturb, DisturbRequest


def scene_task(path, name):
    with open(path) as f:
        tasks = yaml.safe_load(f)["tasks"]
    task = next(t for t in tasks if t["name"] == name) if name else tasks[0]
    goal = Pose()
    goal.position.x, goal.position.y, goal.position.z = (float(v) for v in task["goal"]["xyz"])
    goal.orientation.w = 1.0
    return task["object"], goal


class TestExecuteTransfer(unittest.TestCase):
    def test_task_runs_to_its_goal(self):
        rospy.init_node("test_execute_transfer")
        scene = rospy.get_param("~scene")
        obj, goal = scene_task(scene, rospy.get_param("~task", ""))
        tolerance = rospy.get_param("~tolerance", 0.02)
        timeout = rospy.get_param("~timeout", 240.0)
        disturb_base = rospy.get_param("~disturb_base", "")
        offset = rospy.get_param("~disturb_offset", [0.0, 0.0])
        obstacle = rospy.get_param("~disturb_obstacle", [])

        lock = threading.Lock()
        holders, contacts, last = [], [], {}

        def on_truth(msg):
            if obj not in msg.names:
                return
            i = msg.names.index(obj)
            with lock:
                last["pose"] = msg.poses[i]
                if not holders or holders[-1] != msg.held_by[i]:
                    holders.append(msg.held_by[i])

        def on_contacts(msg):
            with lock:
                contacts.extend("%s - %s (%.1f mm)" % (a, b, 1e3 * d) for a, b, d in zip(msg.a, msg.b, msg.depth))

        rospy.Subscriber("/ssg_sim/ground_truth", BodyStates, on_truth)
        client = actionlib.SimpleActionClient("execute_transfer", ExecuteTransferAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60.0)), "no execute_transfer server")
        rospy.wait_for_message("/ssg_sim/ground_truth", BodyStates, timeout=30.0)
        rospy.Subscriber("/ssg_sim/arm_contacts", Contacts, on_contacts)

        disturbed = []
        if disturb_base or obstacle:
            rospy.wait_for_service("/ssg_sim/disturb", timeout=30.0)
            disturb = rospy.ServiceProxy("/ssg_sim/disturb", Disturb)
            buf = tf2_ros.Buffer()
            listener = tf2_ros.TransformListener(buf)  # noqa: F841 (kept while the test runs)

        def on_feedback(fb):
            if disturb_base and not disturbed and fb.state.startswith("leg ") and fb.plan == 0 and \
                    fb.state != "leg pick" and fb.state != "leg approach":
                t = buf.lookup_transform("world", disturb_base + "/base_link", rospy.Time(0), rospy.Duration(5.0))
                pose = Pose()
                pose.position.x = t.transform.translation.x + offset[0]
                pose.position.y = t.transform.translation.y + offset[1]
                pose.position.z = t.transform.translation.z
                pose.orientation = t.transform.rotation
                res = disturb(DisturbRequest(action=DisturbRequest.MOVE_BASE, target=disturb_base, pose=pose))
                disturbed.append((fb.state, res.ok, res.message))
            if obstacle and not disturbed and fb.plan == 0:  # (at once: before the arm is in front of it)
                body = Obstacle(id="new_post", shape=SolidPrimitive(type=SolidPrimitive.BOX,
                                                                      dimensions=list(obstacle[3:6])))
                body.pose.position.x, body.pose.position.y, body.pose.position.z = obstacle[0:3]
                body.pose.orientation.w = 1.0
                res = disturb(DisturbRequest(action=DisturbRequest.ADD_OBSTACLE, body=body))
                disturbed.append((fb.state, res.ok, res.message))

        # (a box put down is grown once or twice as the arm uncovers more of it, each a
        # change of the graph and so a replan: five allowed)
        client.send_goal(ExecuteTransferGoal(object=obj, goal=goal, seed=1, max_replans=5 if obstacle else 0),
                         feedback_cb=on_feedback)
        deadline = time.time() + timeout
        while not client.wait_for_result(rospy.Duration(0.5)):
            self.assertLess(time.time(), deadline, "no result within %.0f s" % timeout)
        res = client.get_result()
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        rospy.sleep(1.0)  # the object settles where it was put down
        with lock:
            p = last["pose"].position
            error = math.sqrt((p.x - goal.position.x) ** 2 + (p.y - goal.position.y) ** 2 +
                              (p.z - goal.position.z) ** 2)
            rospy.loginfo("final error %.1f mm, holders %s, replans %d, %s", 1e3 * error, holders, res.replans,
                          res.message)
            self.assertLess(error, tolerance, "the object is %.1f mm from its goal" % (1e3 * error))
            self.assertEqual(contacts, [], "arms touched: %s" % contacts[:5])
            self.assertGreaterEqual(len(holders), 3, "never held: %s" % holders)
            self.assertEqual(holders[0], "")
            self.assertEqual(holders[-1], "")
            self.assertNotIn("", holders[1:-1], "dropped between handoffs: %s" % holders)
        if disturb_base or obstacle:
            self.assertEqual(len(disturbed), 1, "the base was not moved, or the box not added")
            self.assertTrue(disturbed[0][1], disturbed[0][2])
            self.assertGreaterEqual(res.replans, 1, res.message)
            self.assertIn("the D-SSG changed", res.message)
            self.assertGreaterEqual(len(res.plans), 2)


if __name__ == "__main__":
    rostest.rosrun("ssg_sim", "execute_transfer", TestExecuteTransfer)
