#!/usr/bin/env bash
# The simulator's route figures (docs/experiments/2026-12-14-simulated-routes.md): per world and seed, the route driven by rbpf-sim, then
# rbpf-slam on its log (default parameters; with odometryCorrection.surfaceGap 0.25; and with
# rbpf-explore's mapper profile, exploration/config/mapper.yaml); ATE of raw odometry and of the
# mapper against the ground truth; then the simulator micro-benchmarks.
#   scripts/sim-bench.sh [SEEDS...]     (default seeds 1 2 3 4 5)
source "$(dirname "$0")/common.sh"
ensure_build
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(1 2 3 4 5)
out="$ROOT/out/sim-bench"
mkdir -p "$out"
echo "| world | seed | route [m] | scans | odometry ATE [m] | rbpf-slam ATE [m] | ratio | with surfaceGap 0.25: ATE [m] | ratio | exploration profile: ATE [m] | ratio | rbpf-slam wall [s] |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for w in office corridor-loop cave hall-poles; do
  for seed in "${seeds[@]}"; do
    d="$out/$w-$seed"
    "$BUILD_DIR/apps/rbpf-sim" --world "$ROOT/worlds/$w/world.yaml" --route "$ROOT/worlds/$w/route.yaml" \
      --seed "$seed" --out "$d/sim" > /dev/null
    "$BUILD_DIR/apps/rbpf-slam" --log "$d/sim/log.clf" --seed "$seed" --out "$d/slam" > /dev/null 2>&1
    "$BUILD_DIR/apps/rbpf-eval" --truth "$d/sim/truth.txt" --trajectory "$d/slam/trajectory.txt" --json > "$d/eval.json"
    "$BUILD_DIR/apps/rbpf-slam" --log "$d/sim/log.clf" --seed "$seed" --set odometryCorrection.surfaceGap=0.25 \
      --out "$d/slam-surface" > /dev/null 2>&1
    "$BUILD_DIR/apps/rbpf-eval" --truth "$d/sim/truth.txt" --trajectory "$d/slam-surface/trajectory.txt" --json > "$d/eval-surface.json"
    "$BUILD_DIR/apps/rbpf-slam" --log "$d/sim/log.clf" --seed "$seed" --config "$ROOT/exploration/config/mapper.yaml" \
      --out "$d/slam-profile" > /dev/null 2>&1
    "$BUILD_DIR/apps/rbpf-eval" --truth "$d/sim/truth.txt" --trajectory "$d/slam-profile/trajectory.txt" --json > "$d/eval-profile.json"
    python3 - "$w" "$seed" "$d" <<'PY'
import json, sys
w, seed, d = sys.argv[1:4]
s = json.load(open(f"{d}/sim/summary.json")); e = json.load(open(f"{d}/eval.json"))
st = json.load(open(f"{d}/slam/stats.json"))
g = json.load(open(f"{d}/eval-surface.json"))["ate_rmse_m"]
p = json.load(open(f"{d}/eval-profile.json"))["ate_rmse_m"]
o = s["odometry_ate_rmse_m"]; m = e["ate_rmse_m"]
print(f"| {w} | {seed} | {s['distance_m']:.1f} | {s['scans']} | {o:.3f} | {m:.3f} | {m / o:.3f} | {g:.3f} | {g / o:.3f} | {p:.3f} | {p / o:.3f} | {st['wall_s']:.2f} |", flush=True)
PY
  done
done
"$BUILD_DIR/tests/sim_bench" --benchmark_min_time=0.2 2>&1 | grep -E "^BM_|^Benchmark" || true
