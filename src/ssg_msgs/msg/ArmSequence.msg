# The arms that carry an object from o_init to o_goal, in order (thesis Def. 4.2.4, 4.2.7).

string[] arms                   # arm ids, "<robot>/<arm>", from an init arm to a goal arm
float64 cost                    # sum of the edge weights along the sequence [1]
uint32 hops                     # number of handoffs (len(arms) - 1)
