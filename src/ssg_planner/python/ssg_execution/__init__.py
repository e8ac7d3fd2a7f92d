"""Running manipulation plans on arms: the order of a plan's steps and who holds the
object after each (steps, no ROS), and the execution monitor (monitor, rospy)."""
