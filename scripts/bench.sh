#!/usr/bin/env bash
# Benchmarks: the D-SSG core (full build and single-base update, N = 10 .. 10 000 arms).
set -euo pipefail
source "$(dirname "$0")/env.sh"
rosrun ssg_planner bench_graph "$@"
