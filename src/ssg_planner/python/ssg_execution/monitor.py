"""The execution monitor: an ExecuteTransfer action server that has a transfer planned
(plan_transfer), runs the plan step by step on the arms' follow_joint_trajectory and
gripper servers, and when the D-SSG changes under it, or a leg or a gripper command
fails, stops the arms, waits for the graph to settle, replans from where the arms are
(and from the arm that holds the object) and goes on. Every goal ends with a status and
an ssg_msgs/ResultCode.

Parameters (private): ~plan_action ("plan_transfer"), ~arms_ns ("/": servers at
<arms_ns><robot>/<arm>/follow_joint_trajectory and .../gripper), ~max_replans (3),
~settle_time (0.5 s: how long the graph must stay unchanged before a replan),
~server_timeout (10 s), ~leg_margin (5 s beyond a leg's duration before it is given
up). Subscribes: joint_states (sensor_msgs/JointState), graph (ssg_msgs/SharedSpaceGraph).
Times are on the ROS clock (simulated time under use_sim_time)."""
import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from sensor_msgs.msg import JointState
from ssg_msgs.msg import (ExecuteTransferAction, ExecuteTransferFeedback, ExecuteTransferResult,
                          FollowJointTrajectoryAction, FollowJointTrajectoryGoal, FollowJointTrajectoryResult,
                          GripperAction, GripperGoal, GripperResult, PlanTransferAction, PlanTransferGoal,
                          ResultCode, SharedSpaceGraph)

from ssg_execution.steps import Holding, duration, steps


class Stop(Exception):
    """The run stops: `code` (ssg_msgs/ResultCode) and why."""

    def __init__(self, code, message):
        Exception.__init__(self, message)
        self.code = code


class Replan(Exception):
    """The run goes on from a new plan, for the reason given."""


class ExecutionMonitor:
    def __init__(self):
        self.plan_action = rospy.get_param("~plan_action", "plan_transfer")
        self.arms_ns = rospy.get_param("~arms_ns", "/")
        if not self.arms_ns.endswith("/"):
            self.arms_ns += "/"
        self.default_replans = int(rospy.get_param("~max_replans", 3))
        self.settle_time = float(rospy.get_param("~settle_time", 0.5))
        self.server_timeout = float(rospy.get_param("~server_timeout", 10.0))
        self.leg_margin = float(rospy.get_param("~leg_margin", 5.0))
        self.lock = threading.Lock()
        self.joints = {}            # latest position by joint name
        self.graph_version = None   # latest D-SSG version seen
        self.graph_changed_at = rospy.Time(0)
        self.trajectory_clients, self.gripper_clients = {}, {}
        self.planner = actionlib.SimpleActionClient(self.plan_action, PlanTransferAction)
        rospy.Subscriber("joint_states", JointState, self.on_joints, queue_size=10)
        rospy.Subscriber("graph", SharedSpaceGraph, self.on_graph, queue_size=10)
        self.server = actionlib.SimpleActionServer("execute_transfer", ExecuteTransferAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.server.start()
        rospy.loginfo("execution_monitor: ready (planner %s, arms under %s)", self.plan_action, self.arms_ns)

    # ---- inputs ----------------------------------------------------------------------
    def on_joints(self, msg):
        if len(msg.name) != len(msg.position):
            rospy.logwarn_throttle(10.0, "execution_monitor: joint_states with %d names and %d positions; ignored",
                                   len(msg.name), len(msg.position))
            return
        with self.lock:
            self.joints.update(zip(msg.name, msg.position))

    def on_graph(self, msg):
        with self.lock:
            if self.graph_version is None or msg.version != self.graph_version:
                self.graph_version = msg.version
                self.graph_changed_at = rospy.Time.now()

    def latest_version(self):
        with self.lock:
            return self.graph_version

    # ---- the goal ----------------------------------------------------------------------
    def execute(self, goal):
        res = ExecuteTransferResult()
        run = _Run(self, goal, res)
        try:
            run.go()
            res.result.val = ResultCode.SUCCESS
            res.message = run.account("done")
            self.server.set_succeeded(res, res.message)
        except Stop as s:
            res.result.val = s.code
            res.message = run.account(str(s))
            if s.code == ResultCode.CANCELED:
                self.server.set_preempted(res, res.message)
            else:
                self.server.set_aborted(res, res.message)
        except Exception as e:  # never lose a goal
            res.result.val = ResultCode.FAILURE
            res.message = run.account("unexpected failure: %s" % e)
            rospy.logerr("execution_monitor: %s", res.message)
            self.server.set_aborted(res, res.message)
        rospy.loginfo("execution_monitor: %s", res.message)

    def client(self, arm, kind):
        clients = self.trajectory_clients if kind == "trajectory" else self.gripper_clients
        if arm not in clients:
            name = self.arms_ns + arm + ("/follow_joint_trajectory" if kind == "trajectory" else "/gripper")
            c = actionlib.SimpleActionClient(name, FollowJointTrajectoryAction if kind == "trajectory"
                                             else GripperAction)
            if not c.wait_for_server(rospy.Duration(self.server_timeout)):
                raise Stop(ResultCode.EXECUTION_FAILED, "no action server %s" % name)
            clients[arm] = c
        return clients[arm]


class _Run:
    """One ExecuteTransfer goal: its plans, its replans, what it did."""

    def __init__(self, monitor, goal, res):
        self.m, self.goal, self.res = monitor, goal, res
        self.max_replans = monitor.default_replans if goal.max_replans == 0 else max(0, goal.max_replans)
        self.holding = Holding()
        self.log = []
        self.started = None  # when the first leg started (ROS time)

    def account(self, last):
        if self.started is not None:
            self.res.execution_time = (rospy.Time.now() - self.started).to_sec()
        return "; ".join(self.log + [last])

    def feedback(self, leg, arm, state):
        fb = ExecuteTransferFeedback(plan=len(self.res.plans) - 1 if self.res.plans else 0, leg=leg, arm=arm,
                                     state=state)
        self.m.server.publish_feedback(fb)

    def check_cancel(self):
        if self.m.server.is_preempt_requested():
            raise Stop(ResultCode.CANCELED, "canceled")

    def go(self):
        if not self.m.planner.wait_for_server(rospy.Duration(self.m.server_timeout)):
            raise Stop(ResultCode.EXECUTION_FAILED, "no planner action server %s" % self.m.plan_action)
        why = None
        while True:
            plan, version = self.plan(why)
            try:
                self.run(plan, version)
                return
            except Replan as r:
                why = str(r)
                if self.res.replans >= self.max_replans:
                    raise Stop(ResultCode.EXECUTION_FAILED, "%s, after %d replans" % (why, self.res.replans))
                self.res.replans += 1
                self.log.append("replan %d: %s" % (self.res.replans, why))
                rospy.loginfo("execution_monitor: replanning (%s)", why)
                self.settle()

    def settle(self):
        """Waits until the graph has not changed for ~settle_time."""
        deadline = rospy.Time.now() + rospy.Duration(30.0)
        while not rospy.is_shutdown():
            self.check_cancel()
            with self.m.lock:
                quiet = (rospy.Time.now() - self.m.graph_changed_at).to_sec()
            if quiet >= self.m.settle_time or rospy.Time.now() > deadline:
                return
            rospy.sleep(0.05)

    def plan(self, why):
        """A plan from where the arms are, on the latest graph (asked again, up to 5 times,
        while the planner has an older graph than the one seen)."""
        self.feedback(-1, "", "planning" if why is None else "replanning: " + why)
        for _ in range(5):
            seen = self.m.latest_version()
            g = PlanTransferGoal(object=self.goal.object, goal=self.goal.goal, planner=self.goal.planner,
                                 time_limit=self.goal.time_limit, seed=self.goal.seed)
            with self.m.lock:  # from where the arms are (the joints of other kinds are left out by the planner)
                g.start = JointState(name=list(self.m.joints.keys()), position=list(self.m.joints.values()))
            g.holder = self.holding.arm
            if self.holding.grasp is not None:
                g.grasp = self.holding.grasp
            self.m.planner.send_goal(g)
            while not self.m.planner.wait_for_result(rospy.Duration(0.1)):
                if self.m.server.is_preempt_requested():
                    self.m.planner.cancel_goal()
                    self.m.planner.wait_for_result(rospy.Duration(10.0))
                    raise Stop(ResultCode.CANCELED, "canceled while planning")
            r = self.m.planner.get_result()
            if r is None:
                raise Stop(ResultCode.FAILURE, "the planner ended its goal with no result (%s)"
                           % GoalStatus.to_string(self.m.planner.get_state()))
            if r.result.val != ResultCode.SUCCESS:
                raise Stop(r.result.val, "planning failed: " + r.message)
            if seen is None or r.graph_version >= seen:
                break
            rospy.sleep(0.2)
        self.res.plans.append(r.plan)
        self.res.planning_time += r.plan.planning_time
        self.log.append("plan %d: %s (%.1f ms, graph version %d)"
                        % (len(self.res.plans) - 1, " -> ".join(r.plan.arm_sequence), 1e3 * r.plan.planning_time,
                           r.graph_version))
        return r.plan, r.graph_version

    def run(self, plan, version):
        try:
            todo = steps(plan)
        except ValueError as e:
            raise Stop(ResultCode.EXECUTION_FAILED, "the plan cannot be run: %s" % e)
        for s in todo:
            self.check_cancel()
            self.check_graph(version)
            if s.kind == "leg":
                self.run_leg(plan, s.index, version)
            else:
                self.grip(s)

    def check_graph(self, version):
        now = self.m.latest_version()
        if now is not None and version is not None and now > version:
            raise Replan("the D-SSG changed (version %d -> %d)" % (version, now))

    def run_leg(self, plan, i, version):
        leg = plan.legs[i]
        self.feedback(i, leg.arm, "leg " + leg.purpose)
        c = self.m.client(leg.arm, "trajectory")
        if self.started is None:
            self.started = rospy.Time.now()
        c.send_goal(FollowJointTrajectoryGoal(trajectory=leg.trajectory))
        deadline = rospy.Time.now() + rospy.Duration(duration(leg) + self.m.leg_margin)
        while not c.wait_for_result(rospy.Duration(0.02)):
            why = None
            if self.m.server.is_preempt_requested():
                why = "canceled"
            else:
                try:
                    self.check_graph(version)
                except Replan as r:
                    why = str(r)
                if rospy.Time.now() > deadline:
                    why = "%s %s did not end in time" % (leg.arm, leg.purpose)
            if why is not None:
                c.cancel_goal()
                c.wait_for_result(rospy.Duration(5.0))
                if why == "canceled":
                    raise Stop(ResultCode.CANCELED, "canceled during %s %s" % (leg.arm, leg.purpose))
                raise Replan("%s, during %s %s" % (why, leg.arm, leg.purpose))
        r = c.get_result()
        if r is None or r.error_code != FollowJointTrajectoryResult.SUCCESSFUL:
            raise Replan("%s %s failed: %s" % (leg.arm, leg.purpose,
                                              r.error_string if r is not None else "no result"))

    def grip(self, s):
        grasp = s.kind == "grasp"
        self.feedback(-1, s.arm, s.kind)
        c = self.m.client(s.arm, "gripper")
        c.send_goal(GripperGoal(command=GripperGoal.GRASP if grasp else GripperGoal.RELEASE,
                                object=self.goal.object if grasp else ""))
        if not c.wait_for_result(rospy.Duration(self.m.server_timeout)):
            c.cancel_goal()
            raise Replan("%s's %s did not end" % (s.arm, s.kind))
        r = c.get_result()
        if r is None or r.error_code != GripperResult.SUCCESSFUL:
            if grasp:
                raise Stop(ResultCode.EXECUTION_FAILED, "%s could not grasp %s: %s"
                           % (s.arm, self.goal.object, r.error_string if r is not None else "no result"))
            raise Replan("%s could not release: %s" % (s.arm, r.error_string if r is not None else "no result"))
        if grasp:
            self.holding.grasped(s)
        else:
            self.holding.released(s.arm)
