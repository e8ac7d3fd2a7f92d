#!/usr/bin/env python3
"""rostest: random and malformed inputs (fixed seed) to every node of a running system:
PlanTransfer and PlanTransfers goals, obstacle sets, arm-sequence requests and arm
motion requests, with NaN, infinities, huge values, zero and unnormalised quaternions,
unknown and odd names, empty and repeated tasks, bad planners and time limits. Every
goal must end with a terminal status and a result code, every service call must be
answered (with a code where the service has one), and every node must still be up and
still plan a good goal afterwards."""
import math
import random
import unittest

import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Pose
from sensor_msgs.msg import JointState
from ssg_msgs.msg import Obstacle, ObstacleArray, PlanTransfersAction, PlanTransfersGoal, ResultCode, TransferTask
from ssg_msgs.srv import GetArmSequence, GetArmSequenceRequest, PlanArmMotion, PlanArmMotionRequest
from transfer_goals import connect, transfer_goal, wait_done

GOAL = (-0.691947, -0.3995, 0.0)  # the scene's task goal, by r5
WEIRD = [math.nan, math.inf, -math.inf, 1e300, -1e300, 0.0, 1e-300, 5.0, -5.0]
CODES = {v for k, v in vars(ResultCode).items() if k.isupper() and isinstance(v, int)}
NODES = ["/transfer_planner", "/dssg", "/r1/arm/arm_planner"]


class TestBadInputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_bad_inputs")
        cls.rng = random.Random(7)

    def num(self, lo=-1.0, hi=1.0):
        return self.rng.choice(WEIRD) if self.rng.random() < 0.25 else self.rng.uniform(lo, hi)

    def pose(self):
        p = Pose()
        p.position.x, p.position.y, p.position.z = self.num(), self.num(), self.num(0.0, 0.5)
        r = self.rng.random()
        if r < 0.5:
            p.orientation.w = 1.0
        elif r > 0.6:  # (else the zero quaternion)
            p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = [self.num() for _ in range(4)]
        return p

    def name(self):
        return self.rng.choice(["puck", "puck", "", "mug", "puck\x00", "\u00fc" * 3, "x" * 1000, "object/puck"])

    def transfer(self):
        g = transfer_goal(self.name(), GOAL, seed=self.rng.choice([0, 1, 2**64 - 1]))
        g.goal = self.pose()
        g.planner = self.rng.choice(["", "rrtconnect", "rrtstar", "RRTConnect", "prm", "\n"])
        g.time_limit = self.rng.choice([0.0, 0.3, -1.0, math.nan, math.inf, 1e-9])
        g.overlap = self.rng.random() < 0.3
        return g

    def transfers(self):
        g = PlanTransfersGoal()
        for _ in range(self.rng.choice([0, 1, 2, 3])):
            g.tasks.append(TransferTask(name=self.rng.choice(["", "a", "a", "b"]), object=self.name(), goal=self.pose()))
        g.planner = self.rng.choice(["", "rrtstar", "bad"])
        g.time_limit = self.rng.choice([0.0, 0.3, -1.0, math.nan])
        g.overlap = self.rng.random() < 0.3
        return g

    def obstacles(self):
        m = ObstacleArray()
        m.header.frame_id = self.rng.choice(["world", "", "nowhere"])
        for _ in range(self.rng.choice([0, 1, 3])):
            o = Obstacle(id=self.rng.choice(["", "box", "box", "\u00fc"]), pose=self.pose())
            o.shape.type = self.rng.choice([0, 1, 2, 3, 4, 99])
            o.shape.dimensions = [self.num(0.0, 0.3) for _ in range(self.rng.choice([0, 1, 2, 3, 5]))]
            m.obstacles.append(o)
        return m

    def motion(self):
        r = PlanArmMotionRequest()
        r.start = [self.num(-3, 3) for _ in range(self.rng.choice([0, 1, 1, 2]))]
        r.goal = [self.num(-3, 3) for _ in range(self.rng.choice([0, 1, 1, 2]))]
        names = [self.rng.choice(["r2/joint_1", "r1/joint_1", "nope", ""]) for _ in range(self.rng.choice([0, 1, 2]))]
        r.others = JointState(name=names, position=[self.num(-3, 3) for _ in range(self.rng.choice([0, len(names)]))])
        r.planner = self.rng.choice(["", "rrtstar", "prm"])
        r.time_limit = self.rng.choice([0.0, 0.2, -1.0, math.nan])
        r.allowed_a = [self.rng.choice(["r1/link_1", "object/puck", "nope"])] * self.rng.choice([0, 1])
        r.allowed_b = [self.rng.choice(["object/puck", "obstacle/x"])] * self.rng.choice([0, 1])
        return r

    def test_every_input_is_answered_and_every_node_stays_up(self):
        one = connect(self)
        many = connect(self, "plan_transfers", PlanTransfersAction)
        obstacles = rospy.Publisher("obstacles", ObstacleArray, queue_size=10)
        rospy.wait_for_service("get_arm_sequence", timeout=60.0)
        rospy.wait_for_service("/r1/arm/plan_arm_motion", timeout=60.0)
        sequence = rospy.ServiceProxy("get_arm_sequence", GetArmSequence)
        motion = rospy.ServiceProxy("/r1/arm/plan_arm_motion", PlanArmMotion)
        ended = 0
        for i in range(120):
            kind = self.rng.random()
            with self.subTest(input=i):
                if kind < 0.35:
                    client, goal = (one, self.transfer()) if kind < 0.25 else (many, self.transfers())
                    client.send_goal(goal)
                    self.assertTrue(wait_done(client, 60), "goal %d did not end: %s" % (i, goal))
                    self.assertIn(client.get_result().result.val, CODES)
                    ended += 1
                elif kind < 0.55:
                    obstacles.publish(self.obstacles())
                    rospy.sleep(0.02)
                elif kind < 0.75:
                    r = GetArmSequenceRequest()
                    for p in (r.o_init, r.o_goal):
                        p.x, p.y, p.z = self.num(), self.num(), self.num()
                    self.assertIn(sequence(r).result.val, CODES)
                else:
                    self.assertIn(motion(self.motion()).result.val, CODES)
        self.assertGreater(ended, 20)
        for node in NODES:
            self.assertTrue(rosnode.rosnode_ping(node, max_count=1), node + " is down")
        # Still planning: the scene's obstacles back (none: the ring has no bodies), then its task.
        obstacles.publish(ObstacleArray())
        rospy.sleep(0.5)
        one.send_goal(transfer_goal("puck", GOAL, seed=3))
        self.assertTrue(wait_done(one, 60))
        self.assertEqual(one.get_state(), GoalStatus.SUCCEEDED, one.get_goal_status_text())


if __name__ == "__main__":
    rostest.rosrun("ssg_planner", "test_bad_inputs", TestBadInputs)
