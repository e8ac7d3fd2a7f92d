#!/usr/bin/env python3
"""rostest of knowledge_base_node: the scene's knowledge at start; queries; an update
that does not fit the domain is refused whole with the reason, and the node serves the
next; every change on knowledge/changes; the MOVO's base driven (tf -> D-SSG -> the
knowledge base) changes where the base is and what its arms reach; detections move an
item."""
import math
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import TransformStamped
from ssg_msgs.msg import DetectedObjects, KnowledgeChange, Obstacle
from ssg_msgs.srv import QueryKnowledge, UpdateKnowledge, UpdateKnowledgeRequest
from tf2_msgs.msg import TFMessage


class TestKnowledgeBaseNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_knowledge_base_node")
        cls.lock = threading.Lock()
        cls.changes = []
        changes = rospy.Subscriber("knowledge/changes", KnowledgeChange, cls.on_change)
        rospy.wait_for_service("knowledge/query", timeout=60.0)
        # (changes are not latched: one published before the connection is made is not heard)
        end = time.time() + 30.0
        while changes.get_num_connections() == 0 and time.time() < end:
            time.sleep(0.05)
        cls.query = rospy.ServiceProxy("knowledge/query", QueryKnowledge)
        cls.update = rospy.ServiceProxy("knowledge/update", UpdateKnowledge)
        cls.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        cls.det_pub = rospy.Publisher("detected_objects", DetectedObjects, queue_size=1)
        cls.base = (-0.30, 0.40, -0.3)  # the scene's
        threading.Thread(target=cls.tf_loop, daemon=True).start()

    @classmethod
    def on_change(cls, msg):
        with cls.lock:
            cls.changes.append(msg)

    @classmethod
    def tf_loop(cls):
        rate = rospy.Rate(30)
        while not rospy.is_shutdown():
            x, y, yaw = cls.base
            t = TransformStamped()
            t.header.stamp = rospy.Time.now()
            t.header.frame_id = "world"
            t.child_frame_id = "movo/base_link"
            t.transform.translation.x, t.transform.translation.y = x, y
            t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            cls.tf_pub.publish(TFMessage([t]))
            rate.sleep()

    def wait_for(self, q, wanted, timeout=15.0):
        end = time.time() + timeout
        while time.time() < end:
            r = self.query(q)
            if wanted(r.results):
                return r.results
            time.sleep(0.1)
        self.fail("%s: %s after %.0f s" % (q, self.query(q).results, timeout))

    def test_all(self):
        # The scene's knowledge.
        r = self.query("instances item")
        self.assertTrue(r.ok, r.message)
        self.assertEqual(r.results, ["cereal - item", "pringles - item", "soup_can - item", "tea_box - item"])
        self.assertEqual(len(self.query("goals").results), 4)
        self.assertEqual(self.query("(base_at ?b)").results, ["(base_at movo_start)"])
        self.assertIn("(reaches movo_right bag movo_start)", self.query("(reaches movo_right ?l ?b)").results)
        self.assertNotIn("(reaches movo_left at_soup_can movo_start)", self.query("(reaches ?a ?l ?b)").results)
        self.assertIn("(:goal (and", self.query("problem").results[0])
        # A bad query, then a bad update: refused with the reason, nothing changed.
        r = self.query("(in ?i")
        self.assertFalse(r.ok)
        self.assertIn("unbalanced", r.message)
        r = self.query("instances gadget")
        self.assertFalse(r.ok)
        self.assertIn("no type 'gadget'", r.message)
        before = self.query("(holding ?a ?i)").results
        r = self.update(UpdateKnowledgeRequest(op=UpdateKnowledgeRequest.ADD,
                                               facts=["(holding movo_left cereal)", "(in mug bag)"]))
        self.assertFalse(r.ok)
        self.assertIn("unknown instance 'mug'", r.message)
        self.assertEqual(self.query("(holding ?a ?i)").results, before)
        r = self.update(UpdateKnowledgeRequest(op=7))
        self.assertFalse(r.ok)
        # A good update: the goal, and its change on the topic.
        with self.lock:
            n = len(self.changes)
        r = self.update(UpdateKnowledgeRequest(op=UpdateKnowledgeRequest.REMOVE, goals=["(in cereal bag)"]))
        self.assertTrue(r.ok, r.message)
        self.assertEqual(len(self.query("goals").results), 3)
        end = time.time() + 5
        while time.time() < end:
            with self.lock:
                if any(c.item == "(in cereal bag)" and c.op == "remove" and c.kind == "goal" for c in self.changes[n:]):
                    break
            time.sleep(0.05)
        else:
            self.fail("no change message for the goal removed")
        # The base driven to movo_at_table3: the D-SSG changes, the knowledge follows.
        type(self).base = (0.2, 0.5, math.pi / 2)
        self.wait_for("(base_at ?b)", lambda rs: rs == ["(base_at movo_at_table3)"])
        self.assertIn("(reaches movo_left at_soup_can movo_at_table3)", self.query("(reaches ?a ?l ?b)").results)
        # Pushed off it a little: still there, but its reach follows the base.
        type(self).base = (0.2, -0.1, math.pi / 2)
        self.wait_for("(reaches movo_right at_soup_can ?b)", lambda rs: rs == [])
        self.assertEqual(self.query("(base_at ?b)").results, ["(base_at movo_at_table3)"])
        # Perception sees the tea box moved into the bag.
        det = DetectedObjects(models=["tea_box"], objects=[Obstacle(id="object_1")])
        det.header.frame_id = "world"
        det.objects[0].pose.position.x, det.objects[0].pose.position.y, det.objects[0].pose.position.z = 0.3, -0.6, 0.91
        det.objects[0].pose.orientation.w = 1.0
        end = time.time() + 10
        while time.time() < end and "(in tea_box bag)" not in self.query("(in tea_box ?l)").results:
            self.det_pub.publish(det)
            time.sleep(0.2)
        self.assertEqual(self.query("(in tea_box ?l)").results, ["(in tea_box bag)"])


if __name__ == "__main__":
    rostest.rosrun("ssg_task", "knowledge_base_test", TestKnowledgeBaseNode)
