#!/usr/bin/env bash
# One-command setup of the workspace on Debian 12 (bookworm): Debian's ROS 1 packages,
# a venv with the pinned pip packages (system site packages, so rospy stays importable),
# and catkin_make with the venv's python (Debian's /usr/bin/python3 plus the pins, so that the nodes
# that need OpenCV find it under roslaunch). Idempotent: a second run takes seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

APT_PACKAGES=(
  ros-core python3-rospy python3-tf2-ros python3-roslaunch python3-rostest python3-rosbag
  python3-geometry-msgs python3-nav-msgs python3-sensor-msgs python3-visualization-msgs
  python3-std-msgs python3-std-srvs ros-std-srvs python3-rosgraph-msgs catkin
  ros-message-generation ros-message-runtime python3-genpy python3-genmsg python3-catkin
  rosbash python3-rosnode python3-rostopic python3-rosservice python3-rosparam
  ros-std-msgs ros-geometry-msgs ros-nav-msgs ros-sensor-msgs ros-visualization-msgs
  libstd-msgs-dev libgeometry-msgs-dev python3-yaml python3-numpy python3-matplotlib python3-tf2-msgs
  python3-diagnostic-msgs ros-diagnostic-msgs python3-rospkg
  rviz xvfb xauth imagemagick procps python3-pil
)

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  echo "setup: installing Debian packages: ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ ! -x .venv/bin/python ]; then
  /usr/bin/python3 -m venv --system-site-packages .venv
fi
# Reinstall only when the pins changed (stamp holds a copy of the requirements).
if ! cmp -s requirements.txt .venv/.requirements.stamp; then
  .venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt
  cp requirements.txt .venv/.requirements.stamp
fi

cd catkin_ws
# catkin_make is incremental; cmake is re-run only when its inputs change.
PATH=/usr/bin:$PATH catkin_make -DPYTHON_EXECUTABLE="$ROOT/.venv/bin/python" >"$ROOT/catkin_ws/build.log" 2>&1 \
  || { tail -40 "$ROOT/catkin_ws/build.log"; echo "setup: catkin_make failed (full log: catkin_ws/build.log)"; exit 1; }
echo "setup: done (source catkin_ws/devel/setup.bash; venv in .venv)"
