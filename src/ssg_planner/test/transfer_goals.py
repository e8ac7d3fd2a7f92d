"""PlanTransfer goals for the rostests, a client for them, waits, and a re-check of the
plans they get."""
import math

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Pose
from ssg_msgs.msg import PlanTransferAction, PlanTransferGoal

TERMINAL = (GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.PREEMPTED, GoalStatus.RECALLED,
            GoalStatus.REJECTED)


def transfer_goal(obj, xyz, planner="", seed=0, time_limit=2.0):
    """A goal carrying object `obj` to position `xyz` (graph frame, upright)."""
    g = PlanTransferGoal()
    g.object = obj
    g.goal = Pose()
    g.goal.position.x, g.goal.position.y, g.goal.position.z = xyz
    g.goal.orientation.w = 1.0
    g.planner = planner
    g.seed = seed
    g.time_limit = time_limit
    return g


def connect(test, action="plan_transfer"):
    """A SimpleActionClient of the PlanTransfer server `action`, once that is there."""
    client = actionlib.SimpleActionClient(action, PlanTransferAction)
    test.assertTrue(client.wait_for_server(rospy.Duration(60)), "no server " + action)
    return client


def wait_until(condition, timeout):
    """Polls `condition` until it holds (True) or `timeout` s have passed (False)."""
    deadline = rospy.Time.now() + rospy.Duration(timeout)
    while not rospy.is_shutdown() and rospy.Time.now() < deadline:
        if condition():
            return True
        rospy.sleep(0.01)
    return bool(condition())


def wait_done(client, timeout):
    """Waits up to `timeout` s for the goal of a SimpleActionClient to end, by its status
    and result. (Its wait_for_result can wait forever for a goal that ends very soon: a
    transition that comes before send_goal has returned is dropped, the end with it.)"""
    return wait_until(lambda: client.get_state() in TERMINAL and client.get_result() is not None, timeout)


def check_plan(test, plan):
    """Re-checks a plan as received: each leg's times rise from 0 and its values are
    finite, legs follow each other without overlap, and each arm starts each leg where its
    previous leg ended."""
    test.assertTrue(plan.legs, "a plan without legs")
    end, last = 0.0, {}
    for k, leg in enumerate(plan.legs):
        what = f"leg {k} ({leg.arm} {leg.purpose})"
        points = leg.trajectory.points
        test.assertTrue(points, what + " has no points")
        times = [p.time_from_start.to_sec() for p in points]
        test.assertAlmostEqual(times[0], 0.0, places=9, msg=what)
        test.assertTrue(all(b > a for a, b in zip(times, times[1:])), what + ": times do not rise")
        for p in points:
            test.assertEqual(len(p.positions), len(leg.trajectory.joint_names), what)
            test.assertTrue(all(math.isfinite(x) for x in p.positions), what)
        test.assertGreaterEqual(leg.start_time, end - 1e-9, what + " starts before the leg before it ends")
        end = leg.start_time + times[-1]
        if leg.arm in last:
            for x, y in zip(points[0].positions, last[leg.arm]):
                test.assertAlmostEqual(x, y, places=6, msg=what + " starts where its arm is not")
        last[leg.arm] = points[-1].positions
