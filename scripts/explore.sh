#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs one exploration of the default world
# (worlds/office) with the information-gain planner (map term, ig-map), printing progress and
# its figures; pictures and logs go to out/explore-office.
#   scripts/explore.sh [WORLD] [extra rbpf-explore flags...]   WORLD: a folder of worlds/ (office)
source "$(dirname "$0")/common.sh"
ensure_build rbpf-explore
name=${1:-office}
[ $# -gt 0 ] && shift
world="$ROOT/worlds/$name/world.yaml"
if [ ! -f "$world" ]; then
  echo "explore.sh: $world not found (worlds: $(ls "$ROOT/worlds" | tr '\n' ' '))" >&2
  exit 2
fi
out="$ROOT/out/explore-$name"
"$BUILD_DIR/apps/rbpf-explore" --world "$world" --strategy ig-map --seed 1 --out "$out" "$@"
echo "Pictures and logs: $out/final.png, $out/entropy.png, $out/map.pgm, $out/summary.json, $out/entropy.csv, $out/decisions.jsonl, $out/trajectory.tum, $out/truth.tum"
