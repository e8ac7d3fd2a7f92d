#!/usr/bin/env python3
"""rostest: the transfer planner's collision world takes perception's octree. A goal on
table2, in the camera's view, plans; a box that a disturbance puts there shows in the
octree, and the next plan to that goal is refused as inside its voxels
(GOAL_IN_COLLISION, naming the octree or perception's obstacle): the scene file knows
nothing of the box."""
import time
import unittest

import actionlib
import rospy
import rostest
from shape_msgs.msg import SolidPrimitive
from ssg_msgs.msg import Obstacle, OctomapBinary, PlanTransferAction, PlanTransferGoal, ResultCode
from ssg_msgs.srv import Disturb, DisturbRequest

GOAL = (0.8, 0.2, 0.80)  # on table2 (top 0.74), where the pringles' centre would be


class TestPerceptionPlanning(unittest.TestCase):
    def plan(self):
        g = PlanTransferGoal(object="pringles", seed=1, time_limit=1.0)
        g.goal.position.x, g.goal.position.y, g.goal.position.z = GOAL
        g.goal.orientation.w = 1.0
        self.client.send_goal(g)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120.0)))
        return self.client.get_result()

    def test_the_planner_sees_what_perception_sees(self):
        rospy.init_node("test_perception_planning")
        self.client = actionlib.SimpleActionClient("plan_transfer", PlanTransferAction)
        self.assertTrue(self.client.wait_for_server(rospy.Duration(60.0)))
        deadline = time.time() + 60
        while rospy.wait_for_message("/octomap", OctomapBinary, timeout=60.0).stale:
            self.assertLess(time.time(), deadline)
        rospy.sleep(1.0)
        before = self.plan()
        self.assertNotEqual(before.result.val, ResultCode.GOAL_IN_COLLISION, before.message)
        rospy.wait_for_service("/ssg_sim/disturb", timeout=30.0)
        body = Obstacle(id="new_box", shape=SolidPrimitive(type=SolidPrimitive.BOX, dimensions=[0.2, 0.2, 0.2]))
        # its face towards the camera through the goal (the octree holds the surfaces seen)
        body.pose.position.x, body.pose.position.y, body.pose.position.z = GOAL[0] + 0.1, GOAL[1], 0.84
        body.pose.orientation.w = 1.0
        self.assertTrue(rospy.ServiceProxy("/ssg_sim/disturb", Disturb)(
            DisturbRequest(action=DisturbRequest.ADD_OBSTACLE, body=body)).ok)
        rospy.sleep(3.0)  # a second or two for the octree, then the planner takes it
        after = self.plan()
        self.assertEqual(after.result.val, ResultCode.GOAL_IN_COLLISION, after.message)
        # (the octree's voxels, or the box as perception's obstacle: it stands on the table)
        self.assertTrue("octree" in after.message or "obstacle/seen_" in after.message, after.message)


if __name__ == "__main__":
    rostest.rosrun("ssg_perception", "perception_planning", TestPerceptionPlanning)
