#!/usr/bin/env python3
"""rostest through launch/dssg.launch on the grocery scene: the scene's bodies arrive as
obstacles and weight the graph; the MOVO's base driven over tf changes the D-SSG and
the arm sequence as ssg_graph predicts (fanuc_a -> fanuc_b -> movo, then fanuc_a -> movo)."""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point, TransformStamped
from ssg_msgs.msg import ResultCode, SharedSpaceGraph
from ssg_msgs.srv import GetArmSequence
from tf2_msgs.msg import TFMessage

SOUP = Point(-2.55, 0.0, 0.50)
SOUP_GOAL = Point(-0.05, 0.9, 0.75)


class TestDssgLaunch(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_dssg_launch", anonymous=True)
        self.lock = threading.Lock()
        self.graphs = []
        self.base = (0.6, 0.0)
        rospy.Subscriber("graph", SharedSpaceGraph, self.on_graph)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        rospy.wait_for_service("get_arm_sequence", timeout=60.0)
        self.get_sequence = rospy.ServiceProxy("get_arm_sequence", GetArmSequence)
        threading.Thread(target=self.tf_loop, daemon=True).start()

    def on_graph(self, msg):
        with self.lock:
            self.graphs.append(msg)

    def tf_loop(self):
        rate = rospy.Rate(30)
        while not rospy.is_shutdown():
            t = TransformStamped()
            t.header.stamp = rospy.Time.now()
            t.header.frame_id = "world"
            t.child_frame_id = "movo/base_link"
            t.transform.translation.x, t.transform.translation.y = self.base
            t.transform.rotation.z, t.transform.rotation.w = math.sin(math.pi / 2), math.cos(math.pi / 2)
            self.tf_pub.publish(TFMessage([t]))
            rate.sleep()

    def wait_for(self, predicate, timeout=20.0):
        end = time.time() + timeout
        while time.time() < end:
            with self.lock:
                if self.graphs and predicate(self.graphs[-1]):
                    return self.graphs[-1]
            time.sleep(0.05)
        return None

    def test_graph_follows_obstacles_and_the_base(self):
        # The scene's bodies (pedestals, tables) land in the fanucs' workspaces.
        g = self.wait_for(lambda g: g.nodes[0].obstacle_count > 0)
        self.assertIsNotNone(g, "the scene's obstacles never weighted the graph")
        self.assertEqual([n.id for n in g.nodes], ["fanuc_a/arm", "fanuc_b/arm", "movo/right", "movo/left"])
        res = self.get_sequence(SOUP, SOUP_GOAL)
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        self.assertEqual(list(res.sequence.arms), ["fanuc_a/arm", "fanuc_b/arm", "movo/right"])

        v = g.version
        self.base = (-0.3, 0.5)  # the scene's t = 8 s disturbance
        g = self.wait_for(lambda g: g.version > v)
        self.assertIsNotNone(g, "moving the MOVO made no new version")
        names = sorted(tuple(sorted((g.nodes[e.a].id, g.nodes[e.b].id))) for e in g.edges)
        self.assertIn(("fanuc_a/arm", "movo/left"), names)
        self.assertIn(("fanuc_a/arm", "movo/right"), names)
        res = self.get_sequence(SOUP, SOUP_GOAL)
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        self.assertEqual(len(res.sequence.arms), 2)
        self.assertEqual(res.sequence.arms[0], "fanuc_a/arm")
        self.assertEqual(len(res.meet_points), 1)


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_dssg_launch", TestDssgLaunch)
