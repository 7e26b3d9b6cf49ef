#!/usr/bin/env bash
# The filter's consistency on the scripted routes: per world and seed, rbpf-sim drives the route,
# then rbpf-slam --truth maps its log with the mapper's defaults and with rbpf-explore's profile
# (exploration/config/mapper.yaml) and scores the stated pose uncertainty (the particle cloud
# plus the drift covariance, and the cloud alone) against the truth (NEES, truth inside the 95 %
# region). Prints one row per run and a table of medians over the seeds per world and profile.
#   scripts/consistency-bench.sh [SEEDS...]      (default seeds 1-10)
#   SLAM_SETS="ogain=2 proposal.samples=50" scripts/consistency-bench.sh   (--set for both)
#   WORLDS="office cave" OUT=out/other scripts/consistency-bench.sh
source "$(dirname "$0")/common.sh"
ensure_build rbpf-sim rbpf-slam
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(1 2 3 4 5 6 7 8 9 10)
out="${OUT:-$ROOT/out/consistency-bench}"
worlds=${WORLDS:-"office corridor-loop hall-poles cave warehouse"}
mkdir -p "$out"
sets=()
for s in ${SLAM_SETS:-}; do sets+=(--set "$s"); done
echo "machine: $(nproc) cores, commit $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo none), sets: ${SLAM_SETS:-none}"
rows="$out/rows.jsonl"
: > "$rows"
for w in $worlds; do
  for seed in "${seeds[@]}"; do
    d="$out/$w-$seed"
    "$BUILD_DIR/apps/rbpf-sim" --world "$ROOT/worlds/$w/world.yaml" --route "$ROOT/worlds/$w/route.yaml" \
      --seed "$seed" --out "$d/sim" > /dev/null
    for profile in defaults exploration; do
      cfg=()
      [ "$profile" = exploration ] && cfg=(--config "$ROOT/exploration/config/mapper.yaml")
      "$BUILD_DIR/apps/rbpf-slam" --log "$d/sim/log.clf" --truth "$d/sim/truth.txt" --seed "$seed" \
        "${cfg[@]}" "${sets[@]}" --out "$d/$profile" > /dev/null 2>&1
      "$BUILD_DIR/apps/rbpf-eval" --truth "$d/sim/truth.txt" --trajectory "$d/$profile/trajectory.txt" \
        --json > "$d/$profile/eval.json"
      python3 - "$w" "$seed" "$profile" "$d/$profile" >> "$rows" <<'PY'
import json, sys
w, seed, profile, d = sys.argv[1:5]
st = json.load(open(f"{d}/stats.json")); e = json.load(open(f"{d}/eval.json"))
print(json.dumps({"world": w, "seed": int(seed), "profile": profile, "ate": e["ate_rmse_m"],
                  "nees_median": st["nees_median"], "nees_mean": st["nees_mean"],
                  "nees_p95": st["nees_p95"], "truth_in_95": st["truth_in_95"],
                  "nees_xy_median": st["nees_xy_median"], "truth_in_95_xy": st["truth_in_95_xy"],
                  "cloud_nees_median": st["cloud_nees_median"],
                  "cloud_truth_in_95": st["cloud_truth_in_95"],
                  "resamples": st["resamples"], "updates": st["scans_processed"]}))
PY
      tail -n1 "$rows"
    done
  done
done
python3 - "$rows" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("\n| world | mapper settings | runs | NEES median (3 DOF) | truth in 95 % | NEES x-y median | truth in 95 % (x-y) | cloud alone: NEES median | truth in 95 % | ATE [m] | resamplings per update |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
med = statistics.median
keys = []
for r in rows:
    if (r["world"], r["profile"]) not in keys: keys.append((r["world"], r["profile"]))
for w, p in keys + [("all", "defaults"), ("all", "exploration")]:
    rs = [r for r in rows if (w == "all" or r["world"] == w) and r["profile"] == p]
    if not rs: continue
    print(f"| {w} | {p} | {len(rs)} | {med(r['nees_median'] for r in rs):.3g} | "
          f"{med(r['truth_in_95'] for r in rs):.3f} | {med(r['nees_xy_median'] for r in rs):.3g} | "
          f"{med(r['truth_in_95_xy'] for r in rs):.3f} | {med(r['cloud_nees_median'] for r in rs):.3g} | "
          f"{med(r['cloud_truth_in_95'] for r in rs):.3f} | {med(r['ate'] for r in rs):.3f} | "
          f"{med(r['resamples'] / r['updates'] for r in rs):.3f} |")
PY
