#!/usr/bin/env python3
"""rostest of the PlanTransfer action: goals sent together are all planned (queued, none
dropped); each ends with a status and a result code; bad goals get their own code and
the server goes on serving."""
import math
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from ssg_msgs.msg import PlanTransferActionFeedback, ResultCode
from transfer_goals import check_plan, connect, transfer_goal, wait_done, wait_until

GOAL = (-0.691947, -0.3995, 0.0)  # the scene's task goal, by r5


def goal(obj="puck", xyz=GOAL, planner="", seed=0):
    return transfer_goal(obj, xyz, planner, seed)


class TestTransferPlanner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_transfer_planner")

    def client(self):
        return connect(self)

    def run_goal(self, g, timeout=60.0):
        c = self.client()
        c.send_goal(g)
        self.assertTrue(wait_done(c, timeout), "no result")
        return c.get_state(), c.get_result()

    def test_goals_sent_together_are_all_planned(self):
        clients = [self.client() for _ in range(3)]
        goals = [goal(seed=i + 1) for i in range(3)]
        for c, g in zip(clients, goals):
            c.send_goal(g)
        for c, g in zip(clients, goals):
            self.assertTrue(wait_done(c, 90), "no result")
            self.assertEqual(c.get_state(), GoalStatus.SUCCEEDED, c.get_goal_status_text())
            res = c.get_result()
            self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
            self.assertEqual(list(res.plan.arm_sequence), ["r1/arm", "r6/arm", "r5/arm"])
            self.assertEqual(len(res.plan.meet_points), 2)
            self.assertGreater(len(res.plan.legs), 3)
            self.assertGreaterEqual(res.graph_version, 1)
            for leg in res.plan.legs:
                # "<robot>/<joint>", as the arm planners name them (r1 to r6 each have a joint_1).
                self.assertEqual(list(leg.trajectory.joint_names), [leg.arm.split("/")[0] + "/joint_1"])
                self.assertGreaterEqual(len(leg.trajectory.points), 1)
            check_plan(self, res.plan, g)

    def test_feedback_names_each_stage(self):
        # (Read from the feedback topic itself: a client drops feedback that it gets after
        # the result, which comes on its own topic, and this plan takes a millisecond.)
        stages = []
        rospy.Subscriber("plan_transfer/feedback", PlanTransferActionFeedback, lambda m: stages.append(m))
        c = self.client()
        deadline = rospy.Time.now() + rospy.Duration(30)
        while not stages and rospy.Time.now() < deadline:  # the feedback of a first goal shows the connection
            c.send_goal(goal(seed=6))
            wait_done(c, 60)
        self.assertTrue(stages, "no feedback")
        c.send_goal(goal(seed=5))
        goal_id = c.gh.comm_state_machine.action_goal.goal_id.id
        self.assertTrue(wait_done(c, 60), "no result")
        self.assertEqual(c.get_state(), GoalStatus.SUCCEEDED, c.get_goal_status_text())
        expected = ["queued", "planning", "arm sequence", "pick by r1/arm", "handoff r1/arm -> r6/arm",
                    "handoff r6/arm -> r5/arm", "place by r5/arm"]

        def ours():
            return [m.feedback.stage for m in stages if m.status.goal_id.id == goal_id]

        wait_until(lambda: len(ours()) >= len(expected), 10)
        self.assertEqual(ours(), expected)

    def test_bad_goals_have_their_own_codes(self):
        state, res = self.run_goal(goal(obj="mug"))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(res.result.val, ResultCode.UNKNOWN_OBJECT)
        state, res = self.run_goal(goal(xyz=(math.nan, 0.0, 0.0)))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(res.result.val, ResultCode.INVALID_INPUT)
        self.assertIn("goal", res.message)
        state, res = self.run_goal(goal(planner="astar"))
        self.assertEqual(res.result.val, ResultCode.INVALID_INPUT)
        state, res = self.run_goal(goal(xyz=(5.0, 5.0, 0.0)))
        self.assertEqual(res.result.val, ResultCode.NO_GOAL_ARM)
        # Still serving.
        state, res = self.run_goal(goal(planner="rrtstar", seed=4))
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_transfer_planner", TestTransferPlanner)
