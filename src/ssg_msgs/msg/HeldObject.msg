# An object in an arm's gripper.

string arm                      # the holding arm's id, "<robot>/<arm>"
ssg_msgs/Obstacle object        # the object's id and shape; its pose in the arm's tip (gripper) frame [m]
