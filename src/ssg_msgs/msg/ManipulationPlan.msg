# A manipulation plan: the arms that carry the object, where they hand it over, and
# each arm's motions in order. Legs do not overlap in time.

string object                   # name of the object
geometry_msgs/Pose object_start # where the plan takes it from, graph frame [m] (where perception
                                # found it, or the scene's pose; with a holder, in the gripper)
string[] arm_sequence           # arm ids, from the arm that picks to the arm that places
geometry_msgs/Point[] meet_points  # held object's centre at each handoff, graph frame [m]
ssg_msgs/ManipulationLeg[] legs
ssg_msgs/GraspEvent[] events     # in time order; a grasp and a release at one time: the grasp first
float64 planning_time           # [s]
