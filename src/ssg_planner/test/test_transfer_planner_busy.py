#!/usr/bin/env python3
"""rostest: while the transfer planner plans a long transfer, graphs and obstacles that
arrive do not hold up the action server: a goal sent meanwhile is queued and can be
canceled before the long plan ends; the long plan, canceled, stops with its own code;
and the next goal is planned on the latest graph."""
import copy
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from ssg_msgs.msg import ObstacleArray, PlanTransferAction, ResultCode, SharedSpaceGraph
from transfer_goals import transfer_goal

# The scene's cereal task, every motion by RRT*: RRT* runs for its whole time limit on the
# leg that must search (the pick in the cereal's clutter), so the plan takes over 30 s.
LONG = transfer_goal("cereal", (0.32, -0.6, 0.94), planner="rrtstar", seed=1, time_limit=30.0)
SHORT = transfer_goal("pringles", (0.4, -0.5, 0.90), seed=1, time_limit=5.0)


class TestBusyTransferPlanner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_transfer_planner_busy")

    def client(self):
        c = actionlib.SimpleActionClient("plan_transfer", PlanTransferAction)
        self.assertTrue(c.wait_for_server(rospy.Duration(60)), "no plan_transfer server")
        return c

    def wait_until_accepted(self, client, what):
        # (By the goal's status, which the server publishes again and again: a client can
        # miss the feedback and the transition of a goal accepted as soon as it is sent.)
        deadline = rospy.Time.now() + rospy.Duration(60)
        while client.get_state() == GoalStatus.PENDING and rospy.Time.now() < deadline:
            rospy.sleep(0.02)
        self.assertNotEqual(client.get_state(), GoalStatus.PENDING, what + " was never accepted")

    def publisher(self, topic, cls, listeners):
        pub = rospy.Publisher(topic, cls, queue_size=1)
        deadline = rospy.Time.now() + rospy.Duration(30)
        while pub.get_num_connections() < listeners and rospy.Time.now() < deadline:
            rospy.sleep(0.05)
        self.assertGreaterEqual(pub.get_num_connections(), listeners, "too few listen on " + topic)
        return pub

    def test_goals_are_served_while_a_long_plan_runs(self):
        graph = rospy.wait_for_message("graph", SharedSpaceGraph, rospy.Duration(60))
        obstacles = rospy.wait_for_message("obstacles", ObstacleArray, rospy.Duration(60))
        graph_pub = self.publisher("graph", SharedSpaceGraph, 1)  # the planner
        # The planner and the dssg node (the same obstacles: it publishes no new graph).
        obstacle_pub = self.publisher("obstacles", ObstacleArray, 2)

        long_client = self.client()
        long_client.send_goal(LONG)
        self.wait_until_accepted(long_client, "the long goal")
        rospy.sleep(0.5)  # (nothing else is queued: its plan starts at once)

        # A graph and obstacles arrive during the plan (the same scene; the graph under a
        # new version number, which the next plan must report).
        newer = copy.deepcopy(graph)
        newer.version = graph.version + 100
        graph_pub.publish(newer)
        obstacle_pub.publish(obstacles)
        rospy.sleep(0.5)

        # A goal sent now is queued behind the long one, and its cancel is answered, while
        # the long plan runs.
        queued = self.client()
        queued.send_goal(SHORT)
        self.wait_until_accepted(queued, "the second goal")
        self.assertEqual(long_client.get_state(), GoalStatus.ACTIVE,
                         "the second goal was queued only after the long plan ended")
        queued.cancel_goal()
        self.assertTrue(queued.wait_for_result(rospy.Duration(60)), "the canceled goal never ended")
        self.assertEqual(queued.get_state(), GoalStatus.PREEMPTED, queued.get_goal_status_text())
        self.assertEqual(queued.get_result().result.val, ResultCode.CANCELED, queued.get_result().message)
        self.assertEqual(long_client.get_state(), GoalStatus.ACTIVE,
                         "the cancel was answered only after the long plan ended")

        # The long goal, canceled, stops in its search.
        long_client.cancel_goal()
        self.assertTrue(long_client.wait_for_result(rospy.Duration(20)), "the canceled long goal did not stop")
        self.assertEqual(long_client.get_state(), GoalStatus.PREEMPTED, long_client.get_goal_status_text())
        self.assertEqual(long_client.get_result().result.val, ResultCode.CANCELED, long_client.get_result().message)

        # The next goal is planned on the graph that came during the long plan.
        last = self.client()
        last.send_goal(SHORT)
        self.assertTrue(last.wait_for_result(rospy.Duration(60)))
        result = last.get_result()
        self.assertEqual(result.result.val, ResultCode.SUCCESS, result.message)
        self.assertEqual(result.graph_version, newer.version)


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_transfer_planner_busy", TestBusyTransferPlanner)
