# An OctoMap (octomap::OcTree) in its binary format, as octomap_msgs/Octomap carries it
# (Debian has no octomap_msgs): read it with octomap::OcTree::readBinaryData.

std_msgs/Header header          # stamp of the last cloud inserted; frame_id: the world frame
float64 resolution              # [m]
int8[] data                     # writeBinaryData's bytes
bool stale                      # true: the newest cloud was unusable, this is the map as it was
