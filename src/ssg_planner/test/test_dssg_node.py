#!/usr/bin/env python3
"""rostest of dssg_node: the graph arrives latched; moving a base over tf makes a new
version with the right edges; no change publishes nothing; bad messages are refused
and the node keeps serving."""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point, TransformStamped
from shape_msgs.msg import SolidPrimitive
from ssg_msgs.msg import Obstacle, ObstacleArray, ResultCode, SharedSpaceGraph
from ssg_msgs.srv import GetArmSequence
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray


class TestDssgNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_dssg_node")
        cls.lock = threading.Lock()
        cls.graphs = []
        cls.markers = []
        cls.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        cls.obstacle_pub = rospy.Publisher("obstacles", ObstacleArray, queue_size=1, latch=True)
        rospy.Subscriber("graph", SharedSpaceGraph, cls.on_graph)
        rospy.Subscriber("graph_markers", MarkerArray, cls.on_markers)
        rospy.wait_for_service("get_arm_sequence", timeout=60.0)
        cls.get_sequence = rospy.ServiceProxy("get_arm_sequence", GetArmSequence)
        cls.r2_x = 2.0
        cls.tf_thread = threading.Thread(target=cls.tf_loop, daemon=True)
        cls.tf_thread.start()

    @classmethod
    def on_graph(cls, msg):
        with cls.lock:
            cls.graphs.append(msg)

    @classmethod
    def on_markers(cls, msg):
        with cls.lock:
            cls.markers.append(msg)

    @classmethod
    def tf_loop(cls):
        rate = rospy.Rate(30)
        while not rospy.is_shutdown():
            t = TransformStamped()
            t.header.stamp = rospy.Time.now()
            t.header.frame_id = "world"
            t.child_frame_id = "r2/base_link"
            t.transform.translation.x = cls.r2_x
            t.transform.rotation.w = 1.0
            cls.tf_pub.publish(TFMessage([t]))
            rate.sleep()

    def wait_for(self, predicate, timeout=10.0):
        end = time.time() + timeout
        while time.time() < end:
            with self.lock:
                if predicate():
                    return True
            time.sleep(0.05)
        return False

    def latest(self):
        with self.lock:
            return self.graphs[-1]

    @staticmethod
    def edge_names(g):
        return sorted(tuple(sorted((g.nodes[e.a].id, g.nodes[e.b].id))) for e in g.edges)

    def test_all(self):
        # Run in order: each step builds on the state the one before left.
        self.step1_latched_graph()
        self.step2_no_change_publishes_nothing()
        self.step3_moving_a_base_changes_edges()
        self.step4_bad_obstacles_are_refused()
        self.step5_obstacles_reweight()
        self.step6_service()

    def step1_latched_graph(self):
        self.assertTrue(self.wait_for(lambda: len(self.graphs) >= 1, 30.0), "no latched graph")
        g = self.latest()
        self.assertEqual(g.header.frame_id, "world")
        self.assertGreaterEqual(g.version, 1)
        self.assertEqual([n.id for n in g.nodes], ["r1/arm", "r2/arm", "r3/arm"])
        self.assertEqual(self.edge_names(g), [])  # r1 at 0, r2 at 2, r3 at 1: no d < 0.6
        self.assertTrue(g.nodes[1].mobile)
        self.assertAlmostEqual(g.nodes[1].reach_radius, 0.3, places=9)
        self.assertTrue(self.wait_for(lambda: len(self.markers) >= 1), "no markers")

    def step2_no_change_publishes_nothing(self):
        # tf says r2 is where the scene put it: nothing changes, nothing is published.
        with self.lock:
            count, version = len(self.graphs), self.graphs[-1].version
        time.sleep(1.5)
        with self.lock:
            self.assertEqual(len(self.graphs), count, "a graph was published with no change")
        self.assertEqual(self.latest().version, version)

    def step3_moving_a_base_changes_edges(self):
        v0 = self.latest().version
        type(self).r2_x = 1.5  # now 0.5 m from r3
        self.assertTrue(self.wait_for(lambda: self.graphs[-1].version > v0), "no new version after a base move")
        g = self.latest()
        self.assertEqual(g.version, v0 + 1)
        self.assertEqual(self.edge_names(g), [("r2/arm", "r3/arm")])
        self.assertEqual([self.edge_names_of(g, i) for i in g.edges_added], [("r2/arm", "r3/arm")])
        self.assertAlmostEqual(g.nodes[1].base_pose.position.x, 1.5, places=6)

        v1 = g.version
        type(self).r2_x = 0.5  # between r1 and r3: 0.5 m from each
        self.assertTrue(self.wait_for(lambda: self.graphs[-1].version > v1), "no new version after a second move")
        g = self.wait_settled()
        self.assertEqual(self.edge_names(g), [("r1/arm", "r2/arm"), ("r2/arm", "r3/arm")])

        type(self).r2_x = 2.5  # away from everyone: both edges go
        self.assertTrue(self.wait_for(lambda: self.edge_names(self.graphs[-1]) == []), "edges not removed")
        g = self.latest()
        removed = sorted(tuple(sorted((g.nodes[e.a].id, g.nodes[e.b].id))) for e in g.edges_removed)
        self.assertEqual(removed, [("r1/arm", "r2/arm"), ("r2/arm", "r3/arm")])
        type(self).r2_x = 0.5
        self.assertTrue(self.wait_for(lambda: len(self.graphs[-1].edges) == 2))
        self.wait_settled()

    def wait_settled(self, quiet=0.6):
        """The latest graph once no new one has come for `quiet` seconds."""
        while True:
            with self.lock:
                n = len(self.graphs)
            time.sleep(quiet)
            with self.lock:
                if len(self.graphs) == n:
                    return self.graphs[-1]

    @staticmethod
    def edge_names_of(g, i):
        e = g.edges[i]
        return tuple(sorted((g.nodes[e.a].id, g.nodes[e.b].id)))

    def obstacle(self, name, x, y, z=0.0):
        o = Obstacle()
        o.id = name
        o.shape.type = SolidPrimitive.BOX
        o.shape.dimensions = [0.05, 0.05, 0.05]
        o.pose.position.x, o.pose.position.y, o.pose.position.z = x, y, z
        o.pose.orientation.w = 1.0
        return o

    def step4_bad_obstacles_are_refused(self):
        with self.lock:
            count = len(self.graphs)
        bad = ObstacleArray()
        bad.header.frame_id = "world"
        nan = self.obstacle("nan_box", float("nan"), 0.0)
        wrong = self.obstacle("flat", 0.1, 0.0)
        wrong.shape.dimensions = [0.1]
        for o in (nan, wrong):
            bad.obstacles = [o]
            self.obstacle_pub.publish(bad)
            time.sleep(0.5)
        missing_frame = ObstacleArray()
        missing_frame.header.frame_id = "no_such_frame"
        missing_frame.obstacles = [self.obstacle("x", 0.1, 0.0)]
        self.obstacle_pub.publish(missing_frame)
        time.sleep(0.8)
        with self.lock:
            self.assertEqual(len(self.graphs), count, "a bad obstacle message changed the graph")
        # Still serving.
        res = self.get_sequence(Point(0.1, 0, 0), Point(0.9, 0, 0))
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)

    def step5_obstacles_reweight(self):
        v = self.latest().version
        msg = ObstacleArray()
        msg.header.frame_id = "world"
        msg.obstacles = [self.obstacle("crate", 0.1, 0.1), self.obstacle("bin", -0.1, 0.0)]
        self.obstacle_pub.publish(msg)
        self.assertTrue(self.wait_for(lambda: self.graphs[-1].version > v), "obstacles made no new version")
        g = self.latest()
        self.assertEqual(g.nodes[0].obstacle_count, 2)
        w = {self.edge_names_of(g, i): g.edges[i].weight for i in range(len(g.edges))}
        self.assertAlmostEqual(w[("r1/arm", "r2/arm")], 2.0)  # 1 + (2 + 0) / 2
        self.assertAlmostEqual(w[("r2/arm", "r3/arm")], 1.0)
        self.assertIn(("r1/arm", "r2/arm"), [self.edge_names_of(g, i) for i in g.edges_reweighted])

    def step6_service(self):
        res = self.get_sequence(Point(-0.2, 0, 0), Point(1.2, 0, 0))
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        self.assertEqual(list(res.sequence.arms), ["r1/arm", "r2/arm", "r3/arm"])
        self.assertEqual(res.sequence.hops, 2)
        self.assertEqual(len(res.meet_points), 2)
        self.assertAlmostEqual(res.meet_points[0].position.x, 0.25, places=6)
        self.assertEqual(res.graph_version, self.latest().version)
        res = self.get_sequence(Point(float("nan"), 0, 0), Point(1.2, 0, 0))
        self.assertEqual(res.result.val, ResultCode.INVALID_INPUT)
        self.assertIn("o_init", res.message)
        res = self.get_sequence(Point(5, 5, 5), Point(1.2, 0, 0))
        self.assertEqual(res.result.val, ResultCode.NO_INIT_ARM)
        res = self.get_sequence(Point(-0.2, 0, 0), Point(5, 5, 5))
        self.assertEqual(res.result.val, ResultCode.NO_GOAL_ARM)
        type(self).r2_x = 2.5
        self.assertTrue(self.wait_for(lambda: len(self.graphs[-1].edges) == 0))
        res = self.get_sequence(Point(-0.2, 0, 0), Point(1.2, 0, 0))
        self.assertEqual(res.result.val, ResultCode.DISCONNECTED)


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_dssg_node", TestDssgNode)
