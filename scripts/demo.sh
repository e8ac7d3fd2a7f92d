#!/usr/bin/env bash
# The main job at this stage, with no ROS master: the D-SSG of a thesis scene with its
# arm sequences and meet points (ssg_graph), then the MOVO two-table handoff planned
# end to end (ssg_plan), its plan written to out/movo_two_tables_plan.json.
set -euo pipefail
source "$(dirname "$0")/env.sh"
scene="${1:-config/scenes/planar_6arm.yaml}"
cd "$SSG_TOP"
mkdir -p out
echo "[demo] ssg_graph --scene $scene"
rosrun ssg_planner ssg_graph --scene "$scene"
echo
echo "[demo] ssg_plan --scene config/scenes/movo_two_tables.yaml --json out/movo_two_tables_plan.json"
rosrun ssg_planner ssg_plan --scene config/scenes/movo_two_tables.yaml --json out/movo_two_tables_plan.json
