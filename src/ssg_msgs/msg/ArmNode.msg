# One arm of the shared space graph: a node of the D-SSG (thesis Def. 4.2.1).
# All positions are in the graph frame (SharedSpaceGraph.header.frame_id).

string id                       # unique arm id, "<robot>/<arm>"
string robot                    # robot name from the scene file
string arm                      # arm name within its robot
bool mobile                     # true when the robot's base can move

geometry_msgs/Pose base_pose    # pose of the arm's root link in the graph frame [m]

uint8 REACH_SPHERE = 0          # reach modelled by a sphere (the thesis's model)
uint8 REACH_VOLUME = 1          # reach modelled by sampled voxels the gripper reaches
uint8 reach_model               # which reach model built this node's edges
geometry_msgs/Point reach_center  # centre x_i of the reach sphere in the graph frame [m]
float64 reach_radius            # radius l_i of the reach sphere [m]
float64 reach_volume            # volume of the reach model (sphere or voxels) [m^3]
float64 voxel_size              # edge of a reach voxel [m]; 0 for the sphere model

uint32 obstacle_count           # obstacles whose centre lies in this arm's workspace (Def. 4.2.5)
float64 obstacle_volume         # volume of those obstacles [m^3]
