#!/usr/bin/env bash
# Idempotent set-up for a fresh Debian 12 machine: Debian's ROS 1 packages (through
# sudo when not root, skipped when already installed) and a Python venv for the PyPI
# packages (xacro for ROS 1). Safe to run again and again.
set -euo pipefail
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
top="$(cd "$(dirname "$0")/.." && pwd)"

APT_PACKAGES=(
  build-essential cmake ros-base-dev catkin rosbash python3-rostest python3-pytest
  python3-yaml python3-numpy rviz libompl-dev libfcl-dev liborocos-kdl-dev
  libkdl-parser-dev liburdfdom-dev liburdf-dev liboctomap-dev libpcl-dev
  libpcl-conversions-dev libbullet-dev libtf2-ros-dev libactionlib-dev
  libnlopt-cxx-dev libyaml-cpp-dev libgtest-dev googletest ros-robot-state-publisher
  libeigen3-dev xvfb libnodeletlib-dev libnodeletlib-tools pluginlib-dev
  python3-std-msgs python3-geometry-msgs python3-shape-msgs python3-sensor-msgs
  python3-visualization-msgs python3-tf2-msgs python3-tf2-ros python3-actionlib-msgs
  python3-trajectory-msgs python3-rosgraph-msgs python3-matplotlib python3-actionlib
  python3-rosbag python3-pil python3-catkin-pkg python3-rosnode python3-rostopic
)

missing=()
for p in "${APT_PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing ${#missing[@]} Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "[setup] Debian packages: all ${#APT_PACKAGES[@]} present"
fi

venv="$top/.venv"
if [ ! -x "$venv/bin/python" ]; then
  echo "[setup] creating venv $venv"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
# xacro 1.13.3 is the ROS 1 release; 2.x is ROS 2's and cannot resolve $(find pkg).
# The venv is brought up to requirements.txt whenever that file changes (its hash is
# kept in the venv).
stamp="$venv/.requirements.sha256"
want="$(sha256sum "$top/requirements.txt" | cut -d' ' -f1)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ] \
   || ! "$venv/bin/python" -c "import xacro, unified_planning, up_tamer, up_lpg, up_fast_downward" 2>/dev/null; then
  echo "[setup] installing PyPI packages into the venv (requirements.txt)"
  "$venv/bin/pip" install -q --disable-pip-version-check -r "$top/requirements.txt"
  echo "$want" > "$stamp"
else
  echo "[setup] venv: requirements.txt installed"
fi
