# One arm's motion in a manipulation plan.

uint8 TRANSIT = 0               # the gripper is empty
uint8 TRANSFER = 1              # the gripper holds the object
string arm                      # arm id, "<robot>/<arm>"
uint8 kind                      # TRANSIT or TRANSFER
string purpose                  # "pick", "approach", "lift", "to meet point", "receive", "back off",
                                # "retreat", "to goal", "place"
geometry_msgs/Pose grasp        # TRANSFER: the held object's pose in the arm's tip (gripper) frame [m]
float64 start_time              # from the start of the plan [s]
trajectory_msgs/JointTrajectory trajectory  # joint names "<robot>/<joint>" (as PlanArmMotion's); time_from_start
                                            # from start_time [s], positions [rad]
