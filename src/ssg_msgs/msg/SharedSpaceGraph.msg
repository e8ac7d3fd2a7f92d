# The dynamic shared space graph D-SSG at one time step (thesis chapter 4).
# Published latched, and only when something changed; every change makes a new version.

std_msgs/Header header          # stamp of the change; frame_id is the graph frame (the scene's world frame)
uint64 version                  # grows by one with every change of nodes, edges or weights

uint8 WEIGHT_HOPS = 0           # every edge costs 1 (BFS, Def. 4.2.4)
uint8 WEIGHT_OBSTACLE_COUNT = 1 # 1 + (n_a + n_b) / 2, n = obstacle count of each arm (Defs. 4.2.5, 4.2.7)
uint8 WEIGHT_OBSTACLE_VOLUME = 2  # 1 + gain * (f_a + f_b) / 2, f = obstacle volume / workspace volume
uint8 weight_mode

ArmNode[] nodes
SharedSpaceEdge[] edges

uint32[] edges_added            # indices into edges that are new in this version
SharedSpaceEdge[] edges_removed # edges of the previous version that are gone
uint32[] edges_reweighted       # indices into edges whose weight changed in this version
