#!/usr/bin/env bash
# The benchmark behind the mapper's figures (README, docs/benchmarks.md): rbpf-slam on the shared logs
# (Intel, FR079 with their relations; the Freiburg clinic log, which has none), one row per run
# (log, particles, error, relation NEES, wall, peak RSS, resamplings), the agreement between the
# seeds of each log, plus the micro-benchmarks.
#   scripts/bench.sh [--scale]     --scale adds 100 and 1000 particles on intel.clf
source "$(dirname "$0")/common.sh"
ensure_deps bzip2
ensure_build
data="$(shared_dir)/datasets/slam_logs"
out="$ROOT/out/bench"
mkdir -p "$out"
# The clinic log ships compressed (ROBOTLASER1 lines, an 81.9 m laser).
clinic="$out/fr-clinic_robotlaser.clf"
[ -s "$clinic" ] || bunzip2 -kc "$(shared_dir)/datasets/radish/fr-clinic_robotlaser.clf.bz2" > "$clinic"
row() {  # row NAME LOGFILE RELATIONS|- FLAGS...
  local name=$1 log=$2 rel=$3; shift 3
  local with=()
  [ "$rel" != - ] && with=(--relations "$rel")
  "$BUILD_DIR/apps/rbpf-slam" --log "$log" "${with[@]}" --out "$out/$name" "$@" > "$out/$name.log" 2>&1
  python3 - "$name" "$out/$name/stats.json" <<'PY'
import json, sys
name, s = sys.argv[1], json.load(open(sys.argv[2]))
f = lambda k, fmt: format(s[k], fmt) if s.get(k) is not None else "–"
err = (f"{s['relation_translation_m']:.4f} | {s['relation_rotation_deg']:.2f} | "
       f"{f('relation_nees_xy_median', '.3g')} / {f('relation_truth_in_95_xy', '.3f')}"
       if "relation_translation_m" in s else "– | – | –")
print(f"| {name} | {s['particles']} | {s['scans_processed']} | {err} | "
      f"{s['wall_s']:.2f} | {s['cpu_s']:.2f} | {s['peak_rss_mb_filter']:.1f} | "
      f"{s['peak_rss_mb']:.1f} | {s['resamples']} ({s['resamples'] / max(s['scans_processed'], 1):.2f}) | "
      f"{s['proposal_fallbacks']} |", flush=True)
PY
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo none)"
echo "| run | particles | updates | translational error [m] | rotational error [deg] | relation NEES x-y: median / inside 95 % | wall [s] | CPU [s] | peak RSS, filter [MB] | peak RSS, with exports [MB] | resamples (per update) | fallbacks |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for seed in 1 2 3 4 5; do
  row intel-30-seed$seed "$data/intel.clf" "$data/intel.relations" --seed $seed
  row fr079-30-seed$seed "$data/fr079.clf" "$data/fr079.relations" --seed $seed
  row clinic-30-seed$seed "$clinic" - --seed $seed
done
row intel-30-1thread "$data/intel.clf" "$data/intel.relations" --threads 1
# Agreement between the seeds: each seed's RMSE against their consensus (rbpf-eval --agreement).
for log in intel fr079 clinic; do
  worst=$("$BUILD_DIR/apps/rbpf-eval" --json --agreement "$out/$log"-30-seed{1,2,3,4,5}/trajectory.txt |
    python3 -c "import json,sys; j=json.load(sys.stdin); print(' '.join(f'{r:.3f}' for r in j['rmse_m']), f\"worst {j['worst_rmse_m']:.3f}\")")
  echo "seed agreement $log (seeds 1-5, RMSE against the consensus [m]): $worst"
done
if [ "${1:-}" = "--scale" ]; then
  row intel-100 "$data/intel.clf" "$data/intel.relations" --particles 100
  row intel-1000 "$data/intel.clf" "$data/intel.relations" --particles 1000
fi
"$BUILD_DIR/tests/mapper_bench" --benchmark_min_time=0.2 2>&1 | grep -E "^BM_|^Benchmark|WARNING" || true
