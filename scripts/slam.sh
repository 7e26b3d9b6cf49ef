#!/usr/bin/env bash
# The main job (until the exploration loop exists): installs what is missing, builds, runs
# rbpf-slam on the Intel Research Lab log and scores it against the reference relations.
#   scripts/slam.sh [LOG_NAME] [extra rbpf-slam flags...]     LOG_NAME: intel (default) | fr079
source "$(dirname "$0")/common.sh"
ensure_build
name=${1:-intel}
[ $# -gt 0 ] && shift
data="$(shared_dir)/datasets/slam_logs"
if [ ! -f "$data/$name.clf" ]; then
  echo "slam.sh: $data/$name.clf not found (the shared datasets must sit beside the checkout)" >&2
  exit 2
fi
out="$ROOT/out/slam-$name"
"$BUILD_DIR/apps/rbpf-slam" --log "$data/$name.clf" --out "$out" "$@"
"$BUILD_DIR/apps/rbpf-eval" --relations "$data/$name.relations" --trajectory "$out/trajectory.txt"
echo "Pictures and logs: $out/map.png, $out/map.pgm, $out/trajectory.txt, $out/stats.json"
