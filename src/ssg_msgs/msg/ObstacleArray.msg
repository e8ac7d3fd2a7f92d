# The obstacles known at one time; each message replaces the previous set.

std_msgs/Header header          # frame_id: the frame of every obstacle pose
Obstacle[] obstacles
