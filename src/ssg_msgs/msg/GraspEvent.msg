# When an arm of a manipulation plan closes its gripper on the object or opens it.

uint8 GRASP = 0
uint8 RELEASE = 1
string arm                      # arm id, "<robot>/<arm>"
uint8 kind                      # GRASP or RELEASE
float64 time                    # from the start of the plan [s]; between its legs
