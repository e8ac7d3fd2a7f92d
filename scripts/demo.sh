#!/usr/bin/env bash
# The main job at this stage: the D-SSG of a thesis scene, its arm sequences and meet
# points, printed by ssg_graph (no ROS master needed).
set -euo pipefail
source "$(dirname "$0")/env.sh"
scene="${1:-config/scenes/planar_6arm.yaml}"
cd "$SSG_TOP"
echo "[demo] ssg_graph --scene $scene"
rosrun ssg_planner ssg_graph --scene "$scene"
