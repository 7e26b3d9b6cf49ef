#!/usr/bin/env bash
# Exploration runs per world and strategy (docs/experiments/2026-12-14-exploration-bench-*): rbpf-explore per world, strategy and
# seed (default noise and parameters), one row per run from its summary.json.
#   scripts/explore-bench.sh [--worlds "a b"] [--strategies "s t"] [--seeds "1 2"] [--max-distance M]
source "$(dirname "$0")/common.sh"
worlds="tiny house unreachable office corridor-loop cave hall-poles warehouse"
strategies="frontier explore-lite"
seeds="1 2 3"
maxd=600
while [ $# -gt 0 ]; do
  case "$1" in
    --worlds) worlds=$2; shift 2 ;;
    --strategies) strategies=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --max-distance) maxd=$2; shift 2 ;;
    *) echo "explore-bench.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
ensure_build
out="$ROOT/out/explore-bench"
mkdir -p "$out"
echo "| world | strategy | seed | termination | coverage | distance [m] | to 90 % [m] | to 95 % [m] | to 99 % [m] | time [s] | collisions | ATE [m] | map accuracy | NEES median | truth in 95 % | decision p50 / p95 [ms] | wall [s] |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for w in $worlds; do
  for s in $strategies; do
    for seed in $seeds; do
      d="$out/$w-$s-$seed"
      "$BUILD_DIR/apps/rbpf-explore" --world "$ROOT/worlds/$w/world.yaml" --strategy "$s" --seed "$seed" \
        --max-distance "$maxd" --out "$d" > "$d.log" 2>&1 || { echo "| $w | $s | $seed | failed: $(tail -1 "$d.log") |"; continue; }
      python3 - "$w" "$s" "$seed" "$d/summary.json" <<'PY'
import json, sys
w, s, seed, f = sys.argv[1:5]
j = json.load(open(f))
m = lambda k: "–" if j[k] is None else f"{j[k]:.0f}"
print(f"| {w} | {s} | {seed} | {j['termination']} | {j['coverage']:.3f} | {j['distance_m']:.0f} | {m('distance_to_90_m')} | "
      f"{m('distance_to_95_m')} | {m('distance_to_99_m')} | {j['time_s']:.0f} | {j['collisions']} | {j['ate_rmse_m']:.3f} | "
      f"{j['map_accuracy']:.3f} | {j['nees_median']:.3g} | {j['truth_in_95']:.3f} | {1e3*j['decision_time_p50_s']:.0f} / {1e3*j['decision_time_p95_s']:.0f} | {j['wall_s']:.1f} |", flush=True)
PY
    done
  done
done
