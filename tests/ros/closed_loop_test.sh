#!/usr/bin/env bash
# closed_loop_test.sh BIN_DIR WORLD OUT [MODE] [MIN_COVERAGE]: exploration through ROS alone. Starts
# a ROS master on a free local port with use_sim_time, the simulator as a node (rbpf_sim_node:
# /clock, /scan, /odom, tf, a minimal move_base) and the explorer (rbpf_explore_node, MODE slam,
# or map: on the /map and map -> odom of a second rbpf_explore_node that only maps, standing in
# for another SLAM system), waits for the explorer to end, stops the others and checks the
# outcome: `complete`, coverage >= MIN_COVERAGE (0.99) of the world, no collision. Exit 77
# (skipped) without roscore.
set -uo pipefail
bin=$1 world=$2 out=$3 mode=${4:-slam} min_coverage=${5:-0.99}
command -v roscore > /dev/null || { echo "roscore not installed: skipped"; exit 77; }
rm -rf "$out"
mkdir -p "$out/ros/log"
. "$(dirname "$0")/ros_env.sh"
ros_local_master "$out"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2> /dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null; done
  pkill -KILL -f "rosmaster --core -p $port" 2> /dev/null
}
trap cleanup EXIT
roscore -p "$port" > "$out/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam set /use_sim_time true 2> /dev/null && break; sleep 0.2; done
rosparam get /use_sim_time > /dev/null 2>&1 || { echo "the ROS master did not start"; cat "$out/roscore.log"; exit 1; }
"$bin/rbpf_sim_node" _world:="$world" _summary:="$out/sim.json" _real_time_factor:="${RBPF_ROS_RTF:-2}" \
  > "$out/sim.log" 2>&1 &
sim=$!
pids+=($sim)
if [ "$mode" = map ]; then
  "$bin/rbpf_explore_node" __name:=rbpf_slam _mode:=slam _explore:=false > "$out/slam.log" 2>&1 &
  pids+=($!)
fi
start=$(date +%s)
timeout 900 "$bin/rbpf_explore_node" _mode:="$mode" _summary:="$out/explore.json" \
  > "$out/explore.log" 2>&1
code=$?
kill -INT "$sim"
wait "$sim"
echo "explorer exit $code after $(($(date +%s) - start)) s wall"
tail -n 3 "$out/explore.log"
cat "$out/explore.json" "$out/sim.json" 2> /dev/null
python3 - "$out/explore.json" "$out/sim.json" "$min_coverage" << 'PY'
import json, sys
try:
    e, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
except (OSError, ValueError) as x:
    print("no summary:", x); sys.exit(1)
ok = e["termination"] == "complete" and s["coverage"] >= float(sys.argv[3]) and s["collisions"] == 0
print("%s: %s, coverage %.3f, %d collisions, %.1f s simulated, %d decisions (p50 %.1f ms)" % (
    "passed" if ok else "FAILED", e["termination"], s["coverage"], s["collisions"],
    s["sim_time_s"], e["decisions"], 1000 * e["decision_time_p50_s"]))
sys.exit(0 if ok else 1)
PY
