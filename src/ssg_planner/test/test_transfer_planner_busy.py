#!/usr/bin/env python3
"""rostest: while the transfer planner plans a long transfer, graphs and obstacles that
arrive do not hold up the action server: a goal sent meanwhile is queued and can be
canceled before the long plan ends; the long plan, canceled, stops with its own code;
and the next goals are planned on the latest graph and obstacles: a malformed obstacle
message does not take the place of good ones, nor a graph message with malformed nodes
undo the good poses before it."""
import copy
import math
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from shape_msgs.msg import SolidPrimitive
from ssg_msgs.msg import Obstacle, ObstacleArray, ResultCode, SharedSpaceGraph
from transfer_goals import connect, transfer_goal, wait_done, wait_until

# The scene's cereal task, every motion by RRT*: RRT* runs for its whole time limit on the
# leg that must search (the pick in the cereal's clutter), so the plan takes over 30 s.
LONG = transfer_goal("cereal", (0.32, -0.6, 0.94), planner="rrtstar", seed=1, time_limit=30.0)
PRINGLES_GOAL = (0.4, -0.5, 0.90)
SHORT = transfer_goal("pringles", PRINGLES_GOAL, seed=1, time_limit=5.0)
CEREAL = transfer_goal("cereal", (0.32, -0.6, 0.94), seed=1, time_limit=5.0)


def box(name, xyz, size):
    o = Obstacle()
    o.id = name
    o.shape.type = SolidPrimitive.BOX
    o.shape.dimensions = [size] * 3
    o.pose.position.x, o.pose.position.y, o.pose.position.z = xyz
    o.pose.orientation.w = 1.0
    return o


class TestBusyTransferPlanner(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_transfer_planner_busy")

    def client(self):
        return connect(self)

    def wait_until_accepted(self, client, what):
        # (By the goal's status, which the server publishes again and again: a client can
        # miss the feedback and the transition of a goal accepted as soon as it is sent.)
        self.wait_for(lambda: client.get_state() != GoalStatus.PENDING, what + " was never accepted")

    def wait_for(self, condition, what):
        self.assertTrue(wait_until(condition, 30), what)

    def expect_canceled(self, client, timeout, what):
        self.assertTrue(wait_done(client, timeout), what)
        self.assertEqual(client.get_state(), GoalStatus.PREEMPTED, client.get_goal_status_text())
        self.assertEqual(client.get_result().result.val, ResultCode.CANCELED, client.get_result().message)

    def publisher(self, topic, cls, listeners):
        pub = rospy.Publisher(topic, cls, queue_size=1)
        self.wait_for(lambda: pub.get_num_connections() >= listeners, "too few listen on " + topic)
        return pub

    def test_goals_are_served_while_a_long_plan_runs(self):
        graphs = []
        rospy.Subscriber("graph", SharedSpaceGraph, graphs.append)
        obstacles = rospy.wait_for_message("obstacles", ObstacleArray, rospy.Duration(60))
        obstacle_pub = self.publisher("obstacles", ObstacleArray, 2)  # the planner and the dssg node
        graph_pub = self.publisher("graph", SharedSpaceGraph, 2)  # the planner and this test
        self.wait_for(lambda: graphs, "no graph")

        long_client = self.client()
        long_client.send_goal(LONG)
        self.wait_until_accepted(long_client, "the long goal")
        rospy.sleep(0.5)  # (nothing else is queued: its plan starts at once)

        # During the plan: obstacles, the scene's and a crate where the pringles go, and
        # with them a new graph (the dssg node counts the crate); a malformed obstacle
        # message, which must not take their place; a graph that moves the MOVO 10 m
        # away, then one whose nodes' poses are malformed, which must not undo the move.
        before = graphs[-1].version
        blocked = copy.deepcopy(obstacles)
        blocked.obstacles.append(box("crate", PRINGLES_GOAL, 0.08))
        obstacle_pub.publish(blocked)
        self.wait_for(lambda: graphs[-1].version > before, "no new graph for the crate")
        malformed = copy.deepcopy(obstacles)
        malformed.obstacles.append(box("nan_box", (math.nan, 0.0, 1.0), 0.1))
        obstacle_pub.publish(malformed)
        moved = copy.deepcopy(graphs[-1])
        moved.version += 100
        for node in moved.nodes:
            node.base_pose.position.x += 10.0
        graph_pub.publish(moved)
        rospy.sleep(0.3)
        malformed_graph = copy.deepcopy(moved)
        malformed_graph.version += 1
        for node in malformed_graph.nodes:
            node.base_pose.position.x = math.nan
        graph_pub.publish(malformed_graph)
        rospy.sleep(0.5)

        # A goal sent now is queued behind the long one, and its cancel is answered, while
        # the long plan runs.
        queued = self.client()
        queued.send_goal(SHORT)
        self.wait_until_accepted(queued, "the second goal")
        self.assertEqual(long_client.get_state(), GoalStatus.ACTIVE,
                         "the second goal was queued only after the long plan ended")
        queued.cancel_goal()
        self.expect_canceled(queued, 60, "the canceled goal never ended")
        self.assertEqual(long_client.get_state(), GoalStatus.ACTIVE,
                         "the cancel was answered only after the long plan ended")

        # The long goal, canceled, stops in its search.
        long_client.cancel_goal()
        self.expect_canceled(long_client, 20, "the canceled long goal did not stop")

        # The next goals are planned on what came during the long plan: the crate stands
        # where the pringles go, and the MOVO is out of the cereal's reach.
        self.assertEqual(self.run_goal(SHORT, malformed_graph.version), ResultCode.GOAL_IN_COLLISION)
        self.assertEqual(self.run_goal(CEREAL, malformed_graph.version), ResultCode.NO_INIT_ARM)

    def run_goal(self, goal, graph_version):
        c = self.client()
        c.send_goal(goal)
        self.assertTrue(wait_done(c, 60), "no result")
        result = c.get_result()
        self.assertEqual(result.graph_version, graph_version)
        if result.result.val == ResultCode.GOAL_IN_COLLISION:
            self.assertIn("crate", result.message)
        return result.result.val


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_transfer_planner_busy", TestBusyTransferPlanner)
