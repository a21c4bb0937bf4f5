#!/bin/sh
# roslaunch <machine env-loader=...> for the computers a roster names: sets up this checkout's
# workspace (built with `make setup` on that computer too), then runs the node roslaunch asks for.
. "$(cd "$(dirname "$0")/.." && pwd)/catkin_ws/devel/setup.sh"
exec "$@"
