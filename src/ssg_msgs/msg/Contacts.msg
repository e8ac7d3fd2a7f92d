# Contacts in the simulator between an arm's link and anything but a scene object (another
# arm, a robot's body, a static body), deeper than the simulator's ~contact_depth, seen
# since the last message (every physics step is checked). For tests and monitoring.

std_msgs/Header header
string[] a                      # "<robot>/<link>" or a body's name
string[] b
float64[] depth                 # the deepest penetration of the pair meanwhile [m]
