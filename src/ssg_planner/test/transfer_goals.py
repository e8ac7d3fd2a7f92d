"""PlanTransfer goals for the rostests, a client for them, waits, and a re-check of the
plans they get."""
import json
import math
import subprocess
import tempfile

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Pose
from ssg_msgs.msg import ManipulationLeg, PlanTransferAction, PlanTransferGoal

TERMINAL = (GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.PREEMPTED, GoalStatus.RECALLED,
            GoalStatus.REJECTED)


def transfer_goal(obj, xyz, planner="", seed=0, time_limit=2.0, overlap=False):
    """A goal carrying object `obj` to position `xyz` (graph frame, upright)."""
    g = PlanTransferGoal()
    g.object = obj
    g.goal = Pose()
    g.goal.position.x, g.goal.position.y, g.goal.position.z = xyz
    g.goal.orientation.w = 1.0
    g.planner = planner
    g.seed = seed
    g.time_limit = time_limit
    g.overlap = overlap
    return g


def connect(test, action="plan_transfer", action_type=PlanTransferAction):
    """A SimpleActionClient of the server `action` (of `action_type`), once that is there."""
    client = actionlib.SimpleActionClient(action, action_type)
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


def pose_dict(pose):
    """A geometry_msgs/Pose as the plan file's {"xyz", "rpy"} (URDF roll, pitch, yaw)."""
    q = pose.orientation
    roll = math.atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (q.w * q.y - q.z * q.x))))
    yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
    return {"xyz": [pose.position.x, pose.position.y, pose.position.z], "rpy": [roll, pitch, yaw]}


def plan_file(plan, goal):
    """A received plan (ssg_msgs/ManipulationPlan) for the PlanTransfer goal `goal`, as the
    JSON of ssg_plan --json (the fields ssg_check_plan reads)."""
    legs = []
    for leg in plan.legs:
        d = {"arm": leg.arm, "kind": "transfer" if leg.kind == ManipulationLeg.TRANSFER else "transit",
             "purpose": leg.purpose, "joint_names": list(leg.trajectory.joint_names),
             "points": [{"t": leg.start_time + p.time_from_start.to_sec(), "q": list(p.positions)}
                        for p in leg.trajectory.points]}
        if leg.kind == ManipulationLeg.TRANSFER:
            d["grasp"] = pose_dict(leg.grasp)
        legs.append(d)
    return {"tasks": [{"name": "received", "object": plan.object, "goal": pose_dict(goal.goal), "result": "SUCCESS",
                       "arm_sequence": list(plan.arm_sequence),
                       "meet_points": [[p.x, p.y, p.z] for p in plan.meet_points], "legs": legs}]}


def check_file(test, doc, scene):
    """Runs ssg_check_plan on the plan file `doc` (a dict) against `scene`; every task sound."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", prefix="received_plan_") as f:
        json.dump(doc, f)
        f.flush()
        r = subprocess.run(["rosrun", "ssg_planner", "ssg_check_plan", "--scene", scene, "--plan", f.name],
                           capture_output=True, text=True, timeout=120)
    test.assertEqual(r.returncode, 0, "ssg_check_plan: " + r.stdout + r.stderr)
    test.assertIn("sound", r.stdout)


def check_motion(test, arm, trajectory, scene):
    """Re-checks one arm's motion as received (a trajectory_msgs/JointTrajectory from its
    start, the other arms at home) with ssg_check_plan: within the limits, free of
    contact at fine interpolation, starting where the arm is (home)."""
    leg = {"arm": arm, "kind": "transit", "purpose": "motion", "joint_names": list(trajectory.joint_names),
           "points": [{"t": p.time_from_start.to_sec(), "q": list(p.positions)} for p in trajectory.points]}
    check_file(test, {"tasks": [{"name": arm, "object": "", "result": "SUCCESS", "legs": [leg]}]}, scene)


def check_plan(test, plan, goal, scene=None):
    """Re-checks a plan as received: each leg's times rise from 0 and its values are
    finite, and each arm's legs follow each other without overlap, each starting where the
    arm's previous leg ended; then ssg_check_plan replays it in the scene the transfer planner
    loaded (`scene`, else its parameter): within the joint and velocity limits, free of
    contact at fine interpolation, the object at each meet point and at the goal `goal`
    (the PlanTransfer goal sent)."""
    test.assertTrue(plan.legs, "a plan without legs")
    end, last = {}, {}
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
        test.assertGreaterEqual(leg.start_time, end.get(leg.arm, 0.0) - 1e-9,
                                what + " starts before its arm's leg before it ends")
        end[leg.arm] = leg.start_time + times[-1]
        if leg.arm in last:
            for x, y in zip(points[0].positions, last[leg.arm]):
                test.assertAlmostEqual(x, y, places=6, msg=what + " starts where its arm is not")
        last[leg.arm] = points[-1].positions
    check_file(test, plan_file(plan, goal), scene or rospy.get_param("/transfer_planner/scene"))
