# Poses of named bodies in the world frame (the simulator's ground truth of the objects,
# for tests only: never used by the pipeline).
std_msgs/Header header
string[] names
geometry_msgs/Pose[] poses
string[] held_by                # the arm ("<robot>/<arm>") holding each, or empty
