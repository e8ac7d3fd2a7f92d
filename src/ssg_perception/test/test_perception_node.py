#!/usr/bin/env python3
"""rostest of the perception node on the simulator's head Kinect: the pringles found as
a cylinder where the ground truth has it, with its id kept from frame to frame; the
octree published; a box added by a disturbance shows in the occupied voxels within a
second or two, and clears when removed; bad clouds (empty, unorganised, all NaN, a frame
with no tf) get stale outputs that say why, and the node goes on."""
import math
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose
from sensor_msgs import point_cloud2
from sensor_msgs.msg import PointCloud2, PointField
from shape_msgs.msg import SolidPrimitive
from ssg_msgs.msg import BodyStates, DetectedObjects, Obstacle, OctomapBinary
from ssg_msgs.srv import Disturb, DisturbRequest
from std_msgs.msg import Header
from visualization_msgs.msg import MarkerArray


def fresh(topic, cls, ok=lambda m: True, timeout=60.0):
    """The first message on @p topic that @p ok accepts."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        m = rospy.wait_for_message(topic, cls, timeout=timeout)
        if ok(m):
            return m
    raise AssertionError("no such message on %s" % topic)


def voxels_near(markers, p, radius=0.06):
    for m in markers.markers:
        if m.ns == "occupied_voxels":
            return sum(1 for q in m.points if math.dist((q.x, q.y, q.z), p) < radius)
    return 0


class TestPerceptionNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_perception_node")
        cls.bad = rospy.Publisher("/bad_cloud", PointCloud2, queue_size=1, latch=True)

    def test_1_the_pringles_is_found_and_keeps_its_id(self):
        seen = fresh("/detected_objects", DetectedObjects, lambda m: not m.stale and m.objects)
        truth = rospy.wait_for_message("/ssg_sim/ground_truth", BodyStates, timeout=10.0)
        t = truth.poses[truth.names.index("pringles")].position
        self.assertEqual(len(seen.objects), 1, [o.id for o in seen.objects])
        o = seen.objects[0]
        self.assertEqual(o.shape.type, SolidPrimitive.CYLINDER)
        p = o.pose.position
        self.assertLess(math.dist((p.x, p.y, p.z), (t.x, t.y, t.z)), 0.015)
        height, radius = o.shape.dimensions[0], o.shape.dimensions[1]
        self.assertAlmostEqual(radius, 0.035, delta=0.01)
        self.assertAlmostEqual(height, 0.12, delta=0.01)
        self.assertEqual(len(seen.support_heights), 1)
        self.assertAlmostEqual(seen.support_heights[0], 0.74, delta=0.01)
        for _ in range(3):
            again = fresh("/detected_objects", DetectedObjects, lambda m: not m.stale and m.header.stamp > seen.header.stamp)
            self.assertEqual([x.id for x in again.objects], [o.id])
        tree = fresh("/octomap", OctomapBinary, lambda m: not m.stale)
        self.assertAlmostEqual(tree.resolution, 0.02)
        self.assertGreater(len(tree.data), 100)

    def test_2_an_obstacle_added_shows_and_one_removed_clears(self):
        rospy.wait_for_service("/ssg_sim/disturb", timeout=30.0)
        disturb = rospy.ServiceProxy("/ssg_sim/disturb", Disturb)
        at = (0.8, 0.2, 0.84)  # on table2, in the camera's view and the arms' workspace
        body = Obstacle(id="new_box", shape=SolidPrimitive(type=SolidPrimitive.BOX, dimensions=[0.2, 0.2, 0.2]))
        body.pose.position.x, body.pose.position.y, body.pose.position.z = at
        body.pose.orientation.w = 1.0
        before = voxels_near(fresh("/perception_markers", MarkerArray), (at[0], at[1], at[2] + 0.1))
        self.assertTrue(disturb(DisturbRequest(action=DisturbRequest.ADD_OBSTACLE, body=body)).ok)
        t0 = rospy.Time.now()
        m = fresh("/perception_markers", MarkerArray,
                  lambda m: voxels_near(m, (at[0], at[1], at[2] + 0.1)) > before + 5, timeout=30.0)
        self.assertLess((m.markers[0].header.stamp - t0).to_sec(), 1.5, "seen later than 1.5 s")
        self.assertTrue(disturb(DisturbRequest(action=DisturbRequest.REMOVE_OBSTACLE, target="new_box")).ok)
        t1 = rospy.Time.now()
        m = fresh("/perception_markers", MarkerArray,
                  lambda m: voxels_near(m, (at[0], at[1], at[2] + 0.1)) <= before, timeout=30.0)
        self.assertLess((m.markers[0].header.stamp - t1).to_sec(), 2.5, "cleared later than 2.5 s")

    def bad_cloud(self, cloud, says):
        cloud.header.stamp = rospy.Time.now()
        self.bad.publish(cloud)
        m = fresh("/bad/detected_objects", DetectedObjects, lambda m: m.stale and says in m.message, timeout=20.0)
        self.assertTrue(m.stale)
        self.assertTrue(fresh("/bad/octomap", OctomapBinary, lambda m: m.stale, timeout=20.0).stale)

    def test_3_bad_clouds_give_stale_outputs(self):
        xyz = [PointField("x", 0, PointField.FLOAT32, 1), PointField("y", 4, PointField.FLOAT32, 1),
               PointField("z", 8, PointField.FLOAT32, 1)]
        self.bad_cloud(PointCloud2(header=Header(frame_id="world"), height=0, width=0, fields=xyz, point_step=12),
                       "empty cloud")
        flat = point_cloud2.create_cloud(Header(frame_id="world"), xyz, [(1.0, 0.0, 1.0)] * 10)
        self.bad_cloud(flat, "unorganised")
        nan = point_cloud2.create_cloud(Header(frame_id="world"), xyz, [(math.nan,) * 3] * 16)
        nan.height, nan.width, nan.row_step = 4, 4, 48
        self.bad_cloud(nan, "all NaN")
        lost = point_cloud2.create_cloud(Header(frame_id="nowhere"), xyz, [(1.0, 0.0, 1.0)] * 16)
        lost.height, lost.width, lost.row_step = 4, 4, 48
        self.bad_cloud(lost, "no tf")
        # and it goes on: the good node still sees the pringles
        self.assertTrue(fresh("/detected_objects", DetectedObjects, lambda m: not m.stale and m.objects).objects)


if __name__ == "__main__":
    rostest.rosrun("ssg_perception", "perception_node", TestPerceptionNode)
