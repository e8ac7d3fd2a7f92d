"""The SSG task layer (thesis chapter 5): a PDDL knowledge base, problem generation,
task planning through unified-planning, the filter, and dispatch with recovery. The
modules here import no ROS; the nodes in scripts/ wrap them."""
