#!/usr/bin/env python3
"""rostest of the per-arm planner nodes: each serves plan_arm_motion in its arm's
namespace; the other arms are obstacles where the request puts them; bad requests get
their own code and the node goes on."""
import math
import unittest

import rospy
import rostest
from sensor_msgs.msg import JointState
from ssg_msgs.msg import ResultCode
from ssg_msgs.srv import PlanArmMotion, PlanArmMotionRequest
from transfer_goals import check_motion


def request(goal, start=None, others=None, planner=""):
    r = PlanArmMotionRequest()
    r.start = start or []
    r.goal = goal
    r.others = JointState(name=list((others or {}).keys()), position=list((others or {}).values()))
    r.planner = planner
    return r


class TestArmPlannerNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_arm_planner_node")
        for ns in ("/r1/arm", "/r6/arm"):
            rospy.wait_for_service(ns + "/plan_arm_motion", timeout=60.0)
        cls.r1 = rospy.ServiceProxy("/r1/arm/plan_arm_motion", PlanArmMotion)
        cls.r6 = rospy.ServiceProxy("/r6/arm/plan_arm_motion", PlanArmMotion)

    def test_plans_in_its_namespace(self):
        res = self.r1(request([1.0], start=[0.0]))
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        self.assertEqual(list(res.trajectory.joint_names), ["r1/joint_1"])
        pts = res.trajectory.points
        self.assertAlmostEqual(pts[0].positions[0], 0.0)
        self.assertAlmostEqual(pts[-1].positions[0], 1.0)
        times = [p.time_from_start.to_sec() for p in pts]
        self.assertEqual(times, sorted(times))
        # 1 rad at no more than the URDF's 1 rad/s.
        self.assertGreaterEqual(times[-1], 1.0 - 1e-6)
        scene = rospy.get_param("/r1/arm/arm_planner/scene")
        check_motion(self, "r1/arm", res.trajectory, scene)
        res = self.r6(request([0.5], start=[0.0]))
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        self.assertEqual(list(res.trajectory.joint_names), ["r6/joint_1"])
        check_motion(self, "r6/arm", res.trajectory, scene)

    def test_other_arms_are_obstacles_where_the_request_puts_them(self):
        # r1 turns towards r2 (their shared region); with r2 at home that is free...
        res = self.r1(request([-0.52], start=[0.0]))
        self.assertEqual(res.result.val, ResultCode.SUCCESS, res.message)
        check_motion(self, "r1/arm", res.trajectory, rospy.get_param("/r1/arm/arm_planner/scene"))
        # ... with r2 turned towards r1 the two links lie on one line and overlap.
        res = self.r1(request([-0.52], start=[0.0], others={"r2/joint_1": 2.618}))
        self.assertEqual(res.result.val, ResultCode.GOAL_IN_COLLISION, res.message)
        self.assertIn("r2/link_1", res.message)
        # The scene's puck, by r1, is an obstacle too: r1 cannot swing through it.
        res = self.r1(request([3.1], start=[0.0]))
        self.assertEqual(res.result.val, ResultCode.TIMED_OUT, res.message)

    def test_bad_requests(self):
        self.assertEqual(self.r1(request([0.1, 0.2], start=[0.0])).result.val, ResultCode.INVALID_INPUT)
        self.assertEqual(self.r1(request([math.nan], start=[0.0])).result.val, ResultCode.INVALID_INPUT)
        self.assertEqual(self.r1(request([0.5], start=[0.0], planner="prm")).result.val, ResultCode.INVALID_INPUT)
        self.assertEqual(self.r1(request([4.0], start=[0.0])).result.val, ResultCode.INVALID_INPUT)
        self.assertEqual(self.r1(request([0.5], start=[0.0])).result.val, ResultCode.SUCCESS)


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_arm_planner_node", TestArmPlannerNode)
