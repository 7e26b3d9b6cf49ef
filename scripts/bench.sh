#!/usr/bin/env bash
# The benchmark behind the mapper's figures (README, docs/benchmarks.md): rbpf-slam on the shared logs, one row per run
# (log, particles, threads, error, wall, peak RSS), plus the micro-benchmarks.
#   scripts/bench.sh [--scale]     --scale adds 1000 particles on intel.clf
source "$(dirname "$0")/common.sh"
ensure_build
data="$(shared_dir)/datasets/slam_logs"
out="$ROOT/out/bench"
mkdir -p "$out"
row() {  # row NAME LOG FLAGS...
  local name=$1 log=$2; shift 2
  "$BUILD_DIR/apps/rbpf-slam" --log "$data/$log.clf" --out "$out/$name" "$@" > "$out/$name.log"
  local err
  err=$("$BUILD_DIR/apps/rbpf-eval" --relations "$data/$log.relations" --trajectory "$out/$name/trajectory.txt" --json)
  python3 - "$name" "$log" "$out/$name/stats.json" "$err" <<'PY'
import json, sys
name, log, stats, err = sys.argv[1], sys.argv[2], json.load(open(sys.argv[3])), json.loads(sys.argv[4])
t = err["translation_m"]; r = err["rotation_deg"]
print(f"| {name} | {stats['particles']} | {stats['scans_processed']} | "
      f"{t['mean']:.4f} ± {t['std']:.4f} (max {t['max']:.3f}) | {r['mean']:.2f} ± {r['std']:.2f} | "
      f"{stats['wall_s']:.2f} | {stats['cpu_s']:.2f} | {stats['peak_rss_mb_filter']:.1f} | "
      f"{stats['peak_rss_mb']:.1f} | {stats['resamples']} | {stats['proposal_fallbacks']} |", flush=True)
PY
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo none)"
echo "| run | particles | updates | translational error [m] | rotational error [deg] | wall [s] | CPU [s] | peak RSS, filter [MB] | peak RSS, with exports [MB] | resamples | fallbacks |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for seed in 1 2 3 4 5; do
  row intel-30-seed$seed intel --seed $seed
  row fr079-30-seed$seed fr079 --seed $seed
done
row intel-30-1thread intel --threads 1
if [ "${1:-}" = "--scale" ]; then
  row intel-100 intel --particles 100
  row intel-1000 intel --particles 1000
fi
"$BUILD_DIR/tests/mapper_bench" --benchmark_min_time=0.2 2>&1 | grep -E "^BM_|^Benchmark|WARNING" || true
