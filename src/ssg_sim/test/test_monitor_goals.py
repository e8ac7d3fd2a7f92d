#!/usr/bin/env python3
"""rostest of the execution monitor's goals on the MOVO scene: a bad goal ends at once
with its code; a goal canceled while an arm moves ends CANCELED with the arm stopped; the
next goal plans from where the arms stopped (not from home) and carries the can to its
goal."""
import math
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Pose
from sensor_msgs.msg import JointState
from ssg_msgs.msg import BodyStates, ExecuteTransferAction, ExecuteTransferGoal, ResultCode


def goal_pose(x, y, z):
    p = Pose()
    p.position.x, p.position.y, p.position.z = x, y, z
    p.orientation.w = 1.0
    return p


class TestMonitorGoals(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_monitor_goals")
        cls.client = actionlib.SimpleActionClient("execute_transfer", ExecuteTransferAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0))

    def run_goal(self, goal, timeout=200.0):
        self.client.send_goal(goal)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)))
        return self.client.get_state(), self.client.get_result()

    def test_1_bad_goals_end_with_their_codes(self):
        state, res = self.run_goal(ExecuteTransferGoal(object="no_such_can", goal=goal_pose(0.4, -0.5, 0.9)))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(res.result.val, ResultCode.UNKNOWN_OBJECT, res.message)
        self.assertIn("no_such_can", res.message)
        bad = goal_pose(math.nan, -0.5, 0.9)
        state, res = self.run_goal(ExecuteTransferGoal(object="pringles", goal=bad))
        self.assertEqual(res.result.val, ResultCode.INVALID_INPUT, res.message)
        state, res = self.run_goal(ExecuteTransferGoal(object="pringles", goal=goal_pose(0.4, -0.5, 0.9),
                                                       planner="prm"))
        self.assertEqual(res.result.val, ResultCode.INVALID_INPUT, res.message)
        self.assertIn("prm", res.message)

    def test_2_a_canceled_run_stops_and_the_next_goes_on_from_there(self):
        started = []

        def on_feedback(fb):
            if fb.state == "leg pick":
                started.append(rospy.Time.now())

        goal = ExecuteTransferGoal(object="pringles", goal=goal_pose(0.4, -0.5, 0.9))
        self.client.send_goal(goal, feedback_cb=on_feedback)
        deadline = rospy.Time.now() + rospy.Duration(60.0)
        while not started and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertTrue(started, "no leg started")
        # (the arm well on its way: a second of simulated time is not always that, with the
        # camera and perception sharing the two cores with the simulator)
        home_left = [1.5, 0.2, 0.15, 2.0, -2.0, 1.24, 1.1]
        names = ["movo/left_%s_joint" % j for j in ("shoulder_pan", "shoulder_lift", "arm_half",
                                                     "elbow", "wrist_spherical_1", "wrist_spherical_2", "wrist_3")]

        def moved():
            js = rospy.wait_for_message("/joint_states", JointState, timeout=10.0)
            q = dict(zip(js.name, js.position))
            return max(abs(q[n] - h) for n, h in zip(names, home_left)) > 0.05
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while not moved() and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        rospy.sleep(1.0)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        res = self.client.get_result()
        self.assertEqual(res.result.val, ResultCode.CANCELED, res.message)
        self.assertIn("canceled during movo/left pick", res.message)

        state, res = self.run_goal(goal)
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        first = res.plans[0].legs[0]
        self.assertEqual(first.purpose, "pick")
        # it starts where the canceled pick stopped, not at home
        self.assertGreater(max(abs(a - b) for a, b in zip(first.trajectory.points[0].positions, home_left)), 0.01)
        rospy.sleep(1.0)
        truth = rospy.wait_for_message("/ssg_sim/ground_truth", BodyStates, timeout=10.0)
        p = truth.poses[truth.names.index("pringles")].position
        self.assertLess(math.sqrt((p.x - 0.4) ** 2 + (p.y + 0.5) ** 2 + (p.z - 0.9) ** 2), 0.02)


if __name__ == "__main__":
    rostest.rosrun("ssg_sim", "monitor_goals", TestMonitorGoals)
