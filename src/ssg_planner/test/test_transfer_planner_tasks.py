#!/usr/bin/env python3
"""rostest of the PlanTransfers action: several tasks planned together, each in the world
the ones before it leave, and scheduled: the two pairs of the parallel scene carry their
objects at the same time; a task that moves an object again waits, and takes it where the
first put it. The plans are replayed together on their start times by ssg_check_plan. Bad
goals get their own code, a failed task's plans of the others are kept, and the server goes
on serving."""
import math
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from ssg_msgs.msg import (PlanTransfersAction, PlanTransfersActionFeedback, PlanTransfersGoal, ResultCode,
                          TransferTask)
from transfer_goals import check_file, connect, plan_file, transfer_goal, wait_done, wait_until

O1_START, O1_GOAL = (-0.2, 0.8, 0.0), (0.6, 0.8, 0.0)  # the scene's o1, and its task's goal
O2_GOAL = (0.6, -0.15, 0.0)


def task(name, obj, xyz):
    t = TransferTask()
    t.name, t.object = name, obj
    t.goal = transfer_goal(obj, xyz).goal
    return t


def tasks_goal(tasks, seed=1):
    g = PlanTransfersGoal()
    g.tasks = tasks
    g.seed = seed
    g.time_limit = 2.0
    return g


class TestTransferPlannerTasks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_transfer_planner_tasks")

    def run_goal(self, g, timeout=90.0):
        c = connect(self, "plan_transfers", PlanTransfersAction)
        c.send_goal(g)
        self.assertTrue(wait_done(c, timeout), "no result")
        return c.get_state(), c.get_result()

    def check_together(self, g, res):
        """ssg_check_plan replays the received plans together, each from its start time."""
        doc = {"tasks": []}
        for t, plan, start in zip(g.tasks, res.plans, res.start_times):
            one = plan_file(plan, t)["tasks"][0]
            one["name"], one["start_time"] = t.name, start
            doc["tasks"].append(one)
        check_file(self, doc, rospy.get_param("/transfer_planner/scene"))

    def test_disjoint_pairs_run_together(self):
        g = tasks_goal([task("carry_o1", "o1", O1_GOAL), task("carry_o2", "o2", O2_GOAL)])
        state, res = self.run_goal(g)
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        self.assertEqual([r.val for r in res.results], [ResultCode.SUCCESS] * 2)
        self.assertEqual([list(p.arm_sequence) for p in res.plans], [["r1/arm", "r2/arm"], ["r3/arm", "r4/arm"]])
        self.assertEqual(list(res.concurrent), [False, True])
        self.assertEqual(list(res.start_times), [0.0, 0.0])
        self.assertGreaterEqual(res.graph_version, 1)
        self.check_together(g, res)

    def test_feedback_names_each_task(self):
        # (From the feedback topic itself, as test_transfer_planner does: the client drops
        # feedback that comes after the result.)
        stages = []
        rospy.Subscriber("plan_transfers/feedback", PlanTransfersActionFeedback, lambda m: stages.append(m))
        rospy.sleep(0.5)
        c = connect(self, "plan_transfers", PlanTransfersAction)
        ours = []
        deadline = rospy.Time.now() + rospy.Duration(30)
        while not ours and rospy.Time.now() < deadline:  # until the subscription is connected
            c.send_goal(tasks_goal([task("carry_o1", "o1", O1_GOAL), task("carry_o2", "o2", O2_GOAL)], seed=2))
            self.assertTrue(wait_done(c, 90), "no result")
            goal_id = c.gh.comm_state_machine.action_goal.goal_id.id
            wait_until(lambda: any(m.feedback.stage == "task carry_o2" for m in stages
                                   if m.status.goal_id.id == goal_id), 5)
            ours = [m.feedback.stage for m in stages if m.status.goal_id.id == goal_id]
        self.assertEqual(ours[:3], ["queued", "planning", "task carry_o1"], ours)
        self.assertIn("pick by r1/arm", ours)
        self.assertLess(ours.index("task carry_o1"), ours.index("task carry_o2"))
        self.assertIn("pick by r3/arm", ours[ours.index("task carry_o2"):])

    def test_an_object_moved_again_waits_and_is_taken_where_it_was_put(self):
        g = tasks_goal([task("there", "o1", O1_GOAL), task("back", "o1", O1_START)])
        state, res = self.run_goal(g)
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)
        self.assertFalse(res.concurrent[1])
        first = res.plans[0]
        end = max(l.start_time + l.trajectory.points[-1].time_from_start.to_sec() for l in first.legs)
        self.assertAlmostEqual(res.start_times[1], end, places=6)
        self.assertEqual(list(res.plans[1].arm_sequence), ["r2/arm", "r1/arm"])  # from where o1 now is
        self.check_together(g, res)

    def test_bad_goals_and_failed_tasks(self):
        state, res = self.run_goal(tasks_goal([]))
        self.assertEqual((state, res.result.val), (GoalStatus.ABORTED, ResultCode.INVALID_INPUT))
        self.assertIn("no task", res.message)
        state, res = self.run_goal(tasks_goal([task("a", "o1", O1_GOAL), task("b", "o2", (math.nan, 0.0, 0.0))]))
        self.assertEqual((state, res.result.val), (GoalStatus.ABORTED, ResultCode.INVALID_INPUT))
        self.assertIn("tasks[1].goal", res.message)
        # One task of an object the scene does not have: the other's plan is kept.
        g = tasks_goal([task("a", "o1", O1_GOAL), task("mug", "mug", O2_GOAL)])
        state, res = self.run_goal(g)
        self.assertEqual((state, res.result.val), (GoalStatus.ABORTED, ResultCode.UNKNOWN_OBJECT))
        self.assertEqual([r.val for r in res.results], [ResultCode.SUCCESS, ResultCode.UNKNOWN_OBJECT])
        self.assertIn("task mug: UNKNOWN_OBJECT", res.message)
        self.assertTrue(res.plans[0].legs)
        self.assertFalse(res.plans[1].legs)
        # Still serving.
        state, res = self.run_goal(tasks_goal([task("a", "o2", O2_GOAL)], seed=3))
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.message)


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_transfer_planner_tasks", TestTransferPlannerTasks)
