# A handoff position in the shared workspace of two successive arms of a sequence.

string giver                    # id of the arm that hands the object over, "<robot>/<arm>"
string receiver                 # id of the arm that takes it
geometry_msgs/Point position    # position of the meet point in the graph frame [m]
float64 clearance               # distance from the meet point to the nearest obstacle [m];
                                # +inf when there is no obstacle
