# One of several transfers planned together (PlanTransfers): an object of the scene and
# where it goes.

string name                     # how the results name it; empty: its index in the goal
string object                   # name of an object of the scene
geometry_msgs/Pose goal         # goal pose of the object in the graph frame [m]; only its position and vertical axis count
