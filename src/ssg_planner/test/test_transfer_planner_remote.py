#!/usr/bin/env python3
"""rostest: a transfer planner whose legs the arms' planner nodes plan gives the plan the
in-process planner gives (same seeds, same scene: the same legs between the same
configurations); without its arm planners a goal ends with a code and a message naming
the service."""
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from ssg_msgs.msg import ResultCode
from transfer_goals import check_plan, connect, transfer_goal, wait_done


def goal(seed):
    return transfer_goal("pringles", (0.4, -0.5, 0.90), seed=seed, time_limit=5.0)  # the scene's task


class TestRemoteArmPlanners(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_transfer_planner_remote")

    def run_goal(self, action, g, timeout=90.0):
        c = connect(self, action)
        c.send_goal(g)
        self.assertTrue(wait_done(c, timeout), "no result from " + action)
        return c.get_state(), c.get_result()

    def test_remote_legs_equal_local_legs(self):
        for seed in (1, 2):
            g = goal(seed)
            remote_state, remote = self.run_goal("plan_transfer", g)
            local_state, local = self.run_goal("local/plan_transfer", g)
            self.assertEqual(local_state, GoalStatus.SUCCEEDED, local.message)
            self.assertEqual(remote_state, GoalStatus.SUCCEEDED, remote.message)
            self.assertEqual(remote.result.val, ResultCode.SUCCESS)
            check_plan(self, remote.plan, g)
            check_plan(self, local.plan, g)
            self.assertEqual(remote.plan.arm_sequence, local.plan.arm_sequence)
            self.assertEqual(len(remote.plan.legs), len(local.plan.legs))
            # The same legs between the same configurations (grasps, meet points and place
            # come from the transfer planner; the paths between, from the arm planners, may
            # differ by round-off in the scene they were sent: an RRT that parts on one
            # takes another way, of about the same length).
            for r, l in zip(remote.plan.legs, local.plan.legs):
                self.assertEqual((r.arm, r.purpose), (l.arm, l.purpose))
                self.assertEqual(r.trajectory.joint_names, l.trajectory.joint_names)
                for end in (0, -1):
                    for x, y in zip(r.trajectory.points[end].positions, l.trajectory.points[end].positions):
                        self.assertAlmostEqual(x, y, places=6, msg=r.arm + " " + r.purpose)
                t_r = r.trajectory.points[-1].time_from_start.to_sec()
                t_l = l.trajectory.points[-1].time_from_start.to_sec()
                self.assertAlmostEqual(t_r, t_l, delta=0.1 * t_l, msg=r.arm + " " + r.purpose)

    def test_overlapped_legs_run_sooner(self):
        # With overlap the receiver comes while the giver carries: the arms move at once,
        # the plan (re-checked as received) ends sooner, the same legs in the same order.
        def plan_end(plan):
            return max(leg.start_time + leg.trajectory.points[-1].time_from_start.to_sec() for leg in plan.legs)

        g = goal(1)
        _, one_at_a_time = self.run_goal("plan_transfer", g)
        g_overlap = transfer_goal("pringles", (0.4, -0.5, 0.90), seed=1, time_limit=5.0, overlap=True)
        state, overlapped = self.run_goal("plan_transfer", g_overlap)
        self.assertEqual(state, GoalStatus.SUCCEEDED, overlapped.message)
        check_plan(self, overlapped.plan, g_overlap)
        self.assertEqual([(leg.arm, leg.purpose) for leg in overlapped.plan.legs],
                         [(leg.arm, leg.purpose) for leg in one_at_a_time.plan.legs])
        spans = [(leg.arm, leg.start_time, leg.start_time + leg.trajectory.points[-1].time_from_start.to_sec())
                 for leg in overlapped.plan.legs]
        self.assertTrue(any(a != b and s0 < e1 - 1e-6 and s1 < e0 - 1e-6
                            for a, s0, e0 in spans for b, s1, e1 in spans), "no two arms move at once")
        self.assertLess(plan_end(overlapped.plan), plan_end(one_at_a_time.plan) - 1.0)

    def test_missing_arm_planners_end_the_goal_with_a_code(self):
        state, result = self.run_goal("broken/plan_transfer", goal(1))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertNotEqual(result.result.val, ResultCode.SUCCESS)
        self.assertIn("/nowhere/movo/left/plan_arm_motion did not answer", result.message)


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_transfer_planner_remote", TestRemoteArmPlanners)
