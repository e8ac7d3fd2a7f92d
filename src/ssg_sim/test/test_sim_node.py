#!/usr/bin/env python3
"""rostest of the simulator node: simulated time on /clock, every joint on
/joint_states under a unique name, tf for every link, the objects' ground truth, a
trajectory run to its end on an arm, bad trajectories refused with their codes while
the sim runs on, a grasp that touches nothing refused, and disturbances by hand."""
import math
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Pose
from rosgraph_msgs.msg import Clock
from sensor_msgs import point_cloud2
from sensor_msgs.msg import JointState, PointCloud2
from ssg_msgs.msg import (BodyStates, FollowJointTrajectoryAction, FollowJointTrajectoryGoal,
                          FollowJointTrajectoryResult, GripperAction, GripperGoal, GripperResult)
from ssg_msgs.srv import Disturb, DisturbRequest
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
import tf2_ros

LEFT = ["movo/left_%s_joint" % j for j in
        ("shoulder_pan", "shoulder_lift", "arm_half", "elbow", "wrist_spherical_1", "wrist_spherical_2", "wrist_3")]
HOME_LEFT = [1.5, 0.2, 0.15, 2.0, -2.0, 1.24, 1.1]


def wait_message(topic, cls, timeout=30.0):
    return rospy.wait_for_message(topic, cls, timeout=timeout)


class TestSimNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_node")
        cls.traj = actionlib.SimpleActionClient("/movo/left/follow_joint_trajectory", FollowJointTrajectoryAction)
        cls.grip = actionlib.SimpleActionClient("/movo/left/gripper", GripperAction)
        assert cls.traj.wait_for_server(rospy.Duration(60.0))
        assert cls.grip.wait_for_server(rospy.Duration(60.0))
        rospy.wait_for_service("/ssg_sim/disturb", timeout=60.0)
        cls.disturb = rospy.ServiceProxy("/ssg_sim/disturb", Disturb)

    def joints(self):
        js = wait_message("/joint_states", JointState)
        return dict(zip(js.name, js.position))

    def sim_time(self):
        return wait_message("/clock", Clock).clock.to_sec()

    def run_goal(self, points, names=LEFT):
        g = FollowJointTrajectoryGoal()
        g.trajectory = JointTrajectory(joint_names=names)
        for t, q in points:
            g.trajectory.points.append(JointTrajectoryPoint(positions=q, time_from_start=rospy.Duration(t)))
        self.traj.send_goal(g)
        self.assertTrue(self.traj.wait_for_result(rospy.Duration(60.0)))
        return self.traj.get_state(), self.traj.get_result()

    def test_clock_runs_and_joint_states_name_every_joint_once(self):
        t0 = self.sim_time()
        rospy.sleep(0.5)
        self.assertGreater(self.sim_time(), t0)
        js = wait_message("/joint_states", JointState)
        self.assertEqual(len(js.name), len(set(js.name)))
        for n in LEFT + ["movo/linear_joint", "movo/right_shoulder_pan_joint", "movo/left_gripper_finger1_joint"]:
            self.assertIn(n, js.name)
        q = dict(zip(js.name, js.position))
        self.assertAlmostEqual(q["movo/linear_joint"], 0.35, delta=0.005)

    def test_tf_gives_every_link_in_the_world(self):
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        t = buf.lookup_transform("world", "movo/base_link", rospy.Time(0), rospy.Duration(10.0))
        self.assertAlmostEqual(t.transform.translation.x, -0.30, places=6)
        self.assertAlmostEqual(t.transform.translation.y, 0.40, places=6)
        buf.lookup_transform("world", "movo/kinect_optical_frame", rospy.Time(0), rospy.Duration(10.0))
        buf.lookup_transform("world", "movo/left_gripper_finger2_finger_tip_link", rospy.Time(0), rospy.Duration(10.0))

    def test_the_head_camera_gives_an_organised_cloud_in_its_optical_frame(self):
        cloud = wait_message("/head_kinect/depth/points", PointCloud2)
        self.assertEqual((cloud.width, cloud.height), (640, 480))
        self.assertEqual(cloud.header.frame_id, "head_kinect_optical")
        self.assertFalse(cloud.is_dense)
        self.assertEqual([f.name for f in cloud.fields], ["x", "y", "z"])
        self.assertEqual(cloud.row_step, 12 * 640)
        pts = [p for p in point_cloud2.read_points(cloud, field_names=("x", "y", "z"), skip_nans=True)]
        self.assertGreater(len(pts), 1000)
        # the head tilted 0.5 rad down at table2 (the scene's): its top fills most of the
        # view, below the centre (y > 0 in the optical frame, z forward, y down), within the range
        self.assertTrue(all(0.4 <= z <= 4.0 + 0.01 for _, _, z in pts))
        self.assertGreater(sum(1 for _, y, _ in pts if y > 0) / len(pts), 0.6)
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        t = buf.lookup_transform("world", "head_kinect_optical", rospy.Time(0), rospy.Duration(10.0))
        self.assertAlmostEqual(t.transform.translation.z, 1.26, delta=0.05)
        # its optical axis (z) in the world: 0.5 rad below the horizontal
        q = t.transform.rotation
        axis_z = 1.0 - 2.0 * (q.x * q.x + q.y * q.y)  # (the world z of the rotated unit z)
        self.assertAlmostEqual(axis_z, -math.sin(0.5), delta=0.03)

    def test_ground_truth_has_the_object_on_its_table(self):
        gt = wait_message("/ssg_sim/ground_truth", BodyStates)
        self.assertIn("pringles", gt.names)
        p = gt.poses[gt.names.index("pringles")].position
        self.assertAlmostEqual(p.x, 0.9, delta=0.01)
        self.assertAlmostEqual(p.z, 0.80, delta=0.01)
        self.assertEqual(gt.held_by[gt.names.index("pringles")], "")

    def test_a_trajectory_runs_to_its_end(self):
        q0 = [self.joints()[n] for n in LEFT]
        target = [q + 0.2 for q in q0]
        mid = [q + 0.1 for q in q0]
        state, res = self.run_goal([(1.0, mid), (2.0, target)])
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.error_string)
        self.assertEqual(res.error_code, FollowJointTrajectoryResult.SUCCESSFUL)
        q = self.joints()
        for n, t in zip(LEFT, target):
            self.assertAlmostEqual(q[n], t, delta=0.02)
        # and back
        state, res = self.run_goal([(2.0, q0)])
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.error_string)

    def test_bad_trajectories_are_refused_with_their_code(self):
        q0 = [self.joints()[n] for n in LEFT]
        far = [q + 0.1 for q in q0]
        cases = [
            ("unknown joint", [(1.0, far)], ["movo/nope"] + LEFT[1:], FollowJointTrajectoryResult.INVALID_JOINTS),
            ("other arm's joint", [(1.0, far)], ["movo/right_shoulder_pan_joint"] + LEFT[1:],
             FollowJointTrajectoryResult.INVALID_JOINTS),
            ("empty", [], LEFT, FollowJointTrajectoryResult.INVALID_GOAL),
            ("NaN", [(1.0, [math.nan] + far[1:])], LEFT, FollowJointTrajectoryResult.INVALID_GOAL),
            ("jump", [(0.1, [q0[0] + 1.0] + q0[1:])], LEFT, FollowJointTrajectoryResult.INVALID_GOAL),
            ("short point", [(1.0, far[:3])], LEFT, FollowJointTrajectoryResult.INVALID_GOAL),
        ]
        for what, points, names, code in cases:
            t0 = self.sim_time()
            state, res = self.run_goal(points, names)
            self.assertEqual(state, GoalStatus.ABORTED, what)
            self.assertEqual(res.error_code, code, "%s: %s" % (what, res.error_string))
            self.assertTrue(res.error_string, what)
            self.assertGreater(self.sim_time(), t0, what)

    def test_a_new_trajectory_preempts_the_running_one(self):
        q0 = [self.joints()[n] for n in LEFT]
        g = FollowJointTrajectoryGoal()
        g.trajectory = JointTrajectory(joint_names=LEFT, points=[
            JointTrajectoryPoint(positions=[q + 0.3 for q in q0], time_from_start=rospy.Duration(3.0))])
        first = actionlib.SimpleActionClient("/movo/left/follow_joint_trajectory", FollowJointTrajectoryAction)
        self.assertTrue(first.wait_for_server(rospy.Duration(10.0)))
        first.send_goal(g)
        rospy.sleep(0.5)
        state, res = self.run_goal([(1.0, q0)])
        self.assertTrue(first.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(first.get_state(), GoalStatus.PREEMPTED)
        self.assertEqual(first.get_result().error_code, FollowJointTrajectoryResult.PREEMPTED)
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.error_string)

    def test_a_grasp_of_nothing_is_refused(self):
        self.grip.send_goal(GripperGoal(command=GripperGoal.GRASP))
        self.assertTrue(self.grip.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(self.grip.get_state(), GoalStatus.ABORTED)
        res = self.grip.get_result()
        self.assertEqual(res.error_code, GripperResult.NOTHING_TOUCHED, res.error_string)
        self.assertEqual(res.held, "")
        self.grip.send_goal(GripperGoal(command=7))
        self.assertTrue(self.grip.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(self.grip.get_result().error_code, GripperResult.INVALID_GOAL)
        self.grip.send_goal(GripperGoal(command=GripperGoal.RELEASE))
        self.assertTrue(self.grip.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(self.grip.get_state(), GoalStatus.SUCCEEDED)

    def test_disturbances_by_hand(self):
        pose = Pose()
        pose.position.x, pose.position.y, pose.position.z = 1.2, -0.3, 0.80
        pose.orientation.w = 1.0
        res = self.disturb(DisturbRequest(action=DisturbRequest.MOVE_OBJECT, target="pringles", pose=pose))
        self.assertTrue(res.ok, res.message)
        rospy.sleep(0.3)
        gt = wait_message("/ssg_sim/ground_truth", BodyStates)
        p = gt.poses[gt.names.index("pringles")].position
        self.assertAlmostEqual(p.x, 1.2, delta=0.01)
        self.assertAlmostEqual(p.y, -0.3, delta=0.01)
        # put back where it was
        pose.position.x, pose.position.y = 0.9, 0.5
        self.assertTrue(self.disturb(DisturbRequest(action=DisturbRequest.MOVE_OBJECT, target="pringles",
                                                    pose=pose)).ok)
        bad = self.disturb(DisturbRequest(action=DisturbRequest.MOVE_OBJECT, target="nothing", pose=pose))
        self.assertFalse(bad.ok)
        self.assertIn("nothing", bad.message)
        nan = Pose()
        nan.position.x = math.nan
        nan.orientation.w = 1.0
        bad = self.disturb(DisturbRequest(action=DisturbRequest.MOVE_BASE, target="movo", pose=nan))
        self.assertFalse(bad.ok)
        self.assertIn("pose", bad.message)
        bad = self.disturb(DisturbRequest(action=9))
        self.assertFalse(bad.ok)
        self.assertIn("unknown action", bad.message)
        bad = self.disturb(DisturbRequest(action=DisturbRequest.REMOVE_OBSTACLE, target="no_table"))
        self.assertFalse(bad.ok)
        self.assertGreater(self.sim_time(), 0.0)


if __name__ == "__main__":
    rostest.rosrun("ssg_sim", "sim_node", TestSimNode)
