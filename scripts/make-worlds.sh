#!/usr/bin/env bash
# Regenerates the shipped worlds (worlds/<name>/: map.png, map.yaml, world.yaml, route.yaml)
# with rbpf-make-worlds, and their previews (the world with the route driven: true path blue,
# raw odometry red) with rbpf-sim.
source "$(dirname "$0")/common.sh"
ensure_build
"$BUILD_DIR/apps/rbpf-make-worlds" --out "$ROOT/worlds"
for w in "$ROOT"/worlds/*/; do
  name=$(basename "$w")
  tmp="$ROOT/out/preview/$name"
  "$BUILD_DIR/apps/rbpf-sim" --world "$w/world.yaml" --route "$w/route.yaml" --out "$tmp" > /dev/null
  cp "$tmp/world.png" "$w/preview.png"
  echo "$name: $(python3 -c "import json; s=json.load(open('$tmp/summary.json')); print(s['status'], round(s['distance_m'],1), 'm,', s['collisions'], 'collisions')")"
done
