"""PlanTransfer goals for the rostests."""
from geometry_msgs.msg import Pose
from ssg_msgs.msg import PlanTransferGoal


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
