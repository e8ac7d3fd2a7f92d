# Result of a request to the planning layers. Every request ends with one of these.

int32 SUCCESS = 1
int32 FAILURE = 99999           # unexpected failure; the message says what
int32 INVALID_INPUT = -1        # a field is malformed (NaN, infinite, wrong size); the message names it
int32 NO_INIT_ARM = -2          # no arm reaches o_init
int32 NO_GOAL_ARM = -3          # no arm reaches o_goal
int32 DISCONNECTED = -4         # no path in the graph from an init arm to a goal arm
int32 UNKNOWN_OBJECT = -5       # the named object is not in the scene
int32 UNKNOWN_ARM = -6          # the named arm is not in the scene
int32 NO_GRAPH = -7             # no graph has been built yet
int32 START_IN_COLLISION = -10  # the start state collides
int32 GOAL_IN_COLLISION = -11   # the goal state collides
int32 NO_IK_SOLUTION = -12      # no joint configuration reaches the requested pose
int32 TIMED_OUT = -13           # the planner ran out of time
int32 NO_MEET_POINT = -14       # no feasible meet point for a pair of successive arms
int32 CANCELED = -15            # the request was canceled while it was planned (or run)
int32 EXECUTION_FAILED = -16    # a leg or a gripper command failed on the arms, replans used up
int32 OBJECT_NOT_SEEN = -17     # the planner takes objects from perception, and it has not found this one

int32 val
