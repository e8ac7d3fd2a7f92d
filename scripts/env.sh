# Sourced by the scripts: Debian's python first (not pyenv's), the venv's xacro, and the
# catkin workspace's devel space.
SSG_TOP="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export SSG_TOP
export PATH="$SSG_TOP/.venv/bin:/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
export ROS_PYTHON_VERSION=3
if [ -f "$SSG_TOP/catkin_ws/devel/setup.bash" ]; then
  # setup.bash reads unset variables: source it with -u off, then restore the caller's flags.
  _ssg_flags="$-"
  set +u
  # shellcheck disable=SC1091
  source "$SSG_TOP/catkin_ws/devel/setup.bash"
  case "$_ssg_flags" in *u*) set -u ;; esac
  unset _ssg_flags
fi
