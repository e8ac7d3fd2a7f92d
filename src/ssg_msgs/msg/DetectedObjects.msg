# What perception found in a camera's cloud: the objects standing on supports (tables),
# each a cylinder or a box at its pose, with an id that stays with it from frame to frame.

std_msgs/Header header          # the cloud's stamp; frame_id: the world frame
ssg_msgs/Obstacle[] objects     # id "object_<n>", shape, pose (its centre) [m]
string[] models                 # per object: the scene object whose shape it has (an object to be
                                # manipulated; its pose then as the scene's model has its sides),
                                # empty for any other thing (an obstacle)
float64[] support_heights       # z of each support found [m]
bool stale                      # true: the last good result again, the newest cloud was unusable
string message                  # why it is stale (empty when not)
