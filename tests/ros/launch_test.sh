#!/usr/bin/env bash
# launch_test.sh BUILD_DIR OUT: installs the build into OUT/prefix and starts the installed
# explore.launch with roslaunch (ROS_PACKAGE_PATH=OUT/prefix/share, its own master on a free
# port): passes when the explorer node comes up and waits for move_base. Exit 77 without
# roslaunch.
set -uo pipefail
build=$1 out=$2
command -v roslaunch > /dev/null || { echo "roslaunch not installed: skipped"; exit 77; }
rm -rf "$out"
mkdir -p "$out"
cmake --install "$build" --prefix "$out/prefix" > "$out/install.log" 2>&1 || { cat "$out/install.log"; exit 1; }
. "$(dirname "$0")/ros_env.sh"
ros_local_master "$out"
export ROS_PACKAGE_PATH=$out/prefix/share
timeout -s INT 20 roslaunch -p "$port" rbpf_explore explore.launch mode:=map > "$out/launch.log" 2>&1
pkill -KILL -f "rosmaster --core -p $port" 2> /dev/null
grep -q "rbpf_explore: waiting for move_base" "$out/launch.log" || { cat "$out/launch.log"; exit 1; }
grep -q "/rbpf_explore/mode: map" "$out/launch.log" || { cat "$out/launch.log"; exit 1; }
echo "the installed launch file started rbpf_explore_node (mode map)"
