#!/usr/bin/env python3
"""rostest: the perception nodelet, loaded into a manager, finds the pringles (named by its
model, within 1.5 cm of where it stands) and publishes the octree."""
import math
import time
import unittest

import rospy
import rostest
from ssg_msgs.msg import BodyStates, DetectedObjects, OctomapBinary


class TestPerceptionNodelet(unittest.TestCase):
    def test_the_nodelet_finds_the_pringles(self):
        rospy.init_node("test_perception_nodelet")
        deadline = time.time() + 60.0
        seen = rospy.wait_for_message("/detected_objects", DetectedObjects, timeout=60.0)
        while seen.stale or "pringles" not in seen.models:
            self.assertLess(time.time(), deadline, "the nodelet does not find the pringles")
            seen = rospy.wait_for_message("/detected_objects", DetectedObjects, timeout=10.0)
        truth = rospy.wait_for_message("/ssg_sim/ground_truth", BodyStates, timeout=10.0)
        t = truth.poses[truth.names.index("pringles")].position
        p = seen.objects[seen.models.index("pringles")].pose.position
        self.assertLess(math.dist((p.x, p.y, p.z), (t.x, t.y, t.z)), 0.015)
        tree = rospy.wait_for_message("/octomap", OctomapBinary, timeout=10.0)
        self.assertFalse(tree.stale)
        self.assertGreater(len(tree.data), 100)


if __name__ == "__main__":
    rostest.rosrun("ssg_perception", "perception_nodelet", TestPerceptionNodelet)
