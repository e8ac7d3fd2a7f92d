# An edge of the D-SSG: two arms whose workspaces intersect (thesis Def. 4.2.1).
# Positions are in the graph frame (SharedSpaceGraph.header.frame_id).

uint32 a                        # index of the first arm in SharedSpaceGraph.nodes (a < b)
uint32 b                        # index of the second arm in SharedSpaceGraph.nodes
float64 weight                  # edge cost for the arm sequence search [1]; see SharedSpaceGraph.weight_mode
float64 distance                # distance between the two reach centres [m]
geometry_msgs/Point shared_center  # centre of the shared region: the sphere-sphere intersection
                                   # centre, or the centroid of the shared voxels [m]
float64 shared_radius           # radius of the intersection circle of the two spheres [m]
float64 shared_volume           # volume of the shared region (lens or shared voxels) [m^3]
