#!/usr/bin/env bash
# Installs what is missing, builds the mapper's tools, runs rbpf-slam on the Intel Research Lab
# log (or FR079) and scores it against the reference relations.
#   scripts/slam.sh [LOG_NAME] [extra rbpf-slam flags...]     LOG_NAME: intel (default) | fr079
source "$(dirname "$0")/common.sh"
ensure_build rbpf-slam rbpf-eval
name=${1:-intel}
[ $# -gt 0 ] && shift
data="$(shared_dir)/datasets/slam_logs"
if [ ! -f "$data/$name.clf" ]; then
  known=$(cd "$data" 2>/dev/null && ls *.clf 2>/dev/null | sed 's/\.clf$//' | tr '\n' ' ' || true)
  if [ -n "$known" ]; then
    echo "slam.sh: no log '$name' in $data (logs: $known)" >&2
  else
    echo "slam.sh: $data not found (the shared datasets must sit beside the checkout)" >&2
  fi
  exit 2
fi
out="$ROOT/out/slam-$name"
"$BUILD_DIR/apps/rbpf-slam" --log "$data/$name.clf" --out "$out" "$@"
"$BUILD_DIR/apps/rbpf-eval" --relations "$data/$name.relations" --trajectory "$out/trajectory.txt"
echo "Pictures and logs: $out/map.png, $out/map.pgm, $out/trajectory.txt, $out/stats.json"
