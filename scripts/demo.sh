#!/usr/bin/env bash
# The main job, headless: a scene's first task (the MOVO two-table handoff by default)
# planned on the D-SSG, executed in the Bullet simulator and monitored, with RViz under
# Xvfb. Writes into $OUT (out/demo): run.json (every plan and the result), run.bag (the
# run's topics), rviz.png (RViz after the run), launch.log; prints the summary (arm
# sequence, meet points, planning and execution times, the object's final error from
# the simulator's ground truth). Exits with run_task's code (0: the object reached its goal).
#   bash scripts/demo.sh [config/scenes/SCENE.yaml]     RTF=2 (simulated s per wall s)
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$SSG_TOP"
scene="${1:-config/scenes/movo_two_tables.yaml}"
name="$(basename "$scene" .yaml)"
out="${OUT:-out/demo}"
rtf="${RTF:-2}"
[ -f "launch/$name.launch" ] || { echo "[demo] no launch/$name.launch for scene $scene" >&2; exit 2; }
mkdir -p "$out"
rm -f "$out/run.json" "$out/run.bag" "$out/rviz.png"

# A master and a display of its own, so that it runs beside anything else.
export ROS_MASTER_URI="http://localhost:$((11400 + RANDOM % 400))"
disp=99
while [ -e "/tmp/.X${disp}-lock" ]; do disp=$((disp + 1)); done
export DISPLAY=":$disp"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 2
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

echo "[demo] $name: Xvfb $DISPLAY, master $ROS_MASTER_URI, $rtf x real time; log: $out/launch.log"
Xvfb "$DISPLAY" -screen 0 1280x960x24 -nolisten tcp > /dev/null 2>&1 &
pids+=($!)
roslaunch launch/demo.launch scene:="$name" gui:=true real_time_factor:="$rtf" > "$out/launch.log" 2>&1 &
pids+=($!)
# (grep reads all it is given: with grep -q and pipefail, the lister's broken pipe would fail the test)
has_node() { rosnode list 2>/dev/null | grep -x "$1" > /dev/null; }
has_topic() { rostopic list 2>/dev/null | grep -x "$1" > /dev/null; }
for _ in $(seq 1 120); do
  has_node /rviz && has_topic /execute_transfer/goal && break
  sleep 0.5
done
has_node /rviz || { echo "[demo] RViz did not start (see $out/launch.log)" >&2; exit 1; }

rosbag record -q -O "$out/run.bag" __name:=demo_bag /clock /tf /joint_states /graph /graph_markers /plan_markers \
  /obstacles /detected_objects /perception_markers /execute_transfer/goal /execute_transfer/feedback /execute_transfer/result /plan_transfer/result \
  /ssg_sim/ground_truth /ssg_sim/arm_contacts /ssg_sim/world_markers > /dev/null 2>&1 &
pids+=($!)
sleep 1

rc=0
rosrun ssg_planner run_task --scene "$scene" --json "$out/run.json" || rc=$?
sleep 2  # RViz draws the end of the run
python3 - "$DISPLAY" "$out/rviz.png" <<'PY'
import sys
from PIL import ImageGrab
ImageGrab.grab(xdisplay=sys.argv[1]).save(sys.argv[2])
PY
rosnode kill /demo_bag > /dev/null 2>&1 || true
sleep 1
echo "[demo] wrote $out/run.json, $out/run.bag, $out/rviz.png"
exit $rc
