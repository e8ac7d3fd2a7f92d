#!/usr/bin/env bash
# Benchmarks: the D-SSG core (full build and single-base update, N = 10 .. 10 000 arms),
# then the handoff planner on the thesis scenes, on rows of 2 to 8 planar arms and on
# fenced rows of 2 to 8 FANUC arms, SSG and the centralised baseline (certified and,
# but on the fenced rows, discrete motion checks and as OMPL sets it up by default:
# centralized-plain; and with the handoffs drawn, not the graph's: centralized-sampled)
# side by side, and SSG with legs at the same time where
# that is safe (ssg-overlap); the scenes again with their
# obstacles as 2 cm octree voxels; the fenced rows again at 0.5 s and 0.1 s per motion
# (success when planning time is short, as for replanning), at 0.1 s with the plain
# baseline too.
# Then the simulator: physics steps per second on the thesis scenes.
# Writes out/bench_graph.md, out/bench_plan.md, out/bench_plan.csv,
# out/bench_plan.png, out/bench_sim.md, out/bench_perception.md and out/bench_task.md (.json).  SEEDS (50) and CHAIN_SEEDS (10) set the runs.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$SSG_TOP"
mkdir -p out
seeds="${SEEDS:-50}"
chain_seeds="${CHAIN_SEEDS:-10}"
echo "## D-SSG"
rosrun ssg_planner bench_graph | tee out/bench_graph.md
echo
echo "## Handoff planning ($seeds seeds per scene, $chain_seeds per chain, one planning thread)"
rosrun ssg_planner bench_plan --seeds "$seeds" --chains 8 --fenced-rows 8 --chain-seeds "$chain_seeds" \
  --discrete --plain --sampled 1 --overlap --voxels 0.02 --fenced-time-limits 0.5,0.1 --fenced-plain 0.1 --robots-dir "$SSG_TOP/config/robots" --csv out/bench_plan.csv \
  config/scenes/movo_two_tables.yaml config/scenes/movo_three_tables.yaml config/scenes/planar_3arm.yaml \
  config/scenes/planar_4arm.yaml config/scenes/planar_6arm.yaml config/scenes/planar_parallel.yaml \
  config/scenes/grocery_four_arms.yaml \
  | tee out/bench_plan.md
/usr/bin/python3 scripts/plot_bench.py out/bench_plan.csv out/bench_plan.png
echo
echo "## Simulator"
rosrun ssg_sim bench_sim config/scenes/movo_two_tables.yaml config/scenes/movo_three_tables.yaml \
  config/scenes/grocery_four_arms.yaml | tee out/bench_sim.md
echo
echo "## Perception (segmentation; the MOVO head turned to the tables)"
rosrun ssg_perception bench_perception config/scenes/movo_two_tables.yaml:0.3:0.5 \
  config/scenes/movo_three_tables.yaml:0.8:0.5 config/scenes/movo_three_tables.yaml:1.2:0.5 | tee out/bench_perception.md
echo
echo "## Task planning (problem generation plus planning, each engine; the case studies' whole plans)"
rosrun ssg_task bench_task --repeats 3 --time-limit 10 --json out/bench_task.json \
  --scenes config/scenes/grocery_four_arms_packing.yaml,config/scenes/grocery_movo_packing.yaml \
  | tee out/bench_task.md
