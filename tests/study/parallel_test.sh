#!/usr/bin/env bash
# scripts/study-parallel.sh on this host (`--sshlogin :`): 4 shards of studies/slurm-smoke.yaml,
# merged, give the runs.csv of one local `rbpf-study run`, timing and machine columns aside.
# Exit code 77 (ctest: skipped) where GNU parallel is not installed.
set -uo pipefail
apps=$1 src=$2 work=$3 csvdiff=$4
command -v parallel > /dev/null || { echo "skipped: GNU parallel is not installed (scripts/test.sh installs it)"; exit 77; }
ignore=wall_s,run_wall_s,decision_time_p50_s,decision_time_p95_s,machine,version
study="$src/studies/slurm-smoke.yaml"
rm -rf "$work" && mkdir -p "$work"
"$apps/rbpf-study" run "$study" --out "$work/local" --jobs 2 > "$work/local.txt" 2>&1 || { echo "FAIL: local run"; exit 1; }
"$apps/rbpf-study" report "$work/local" --out "$work/local-report" > /dev/null || { echo "FAIL: local report"; exit 1; }
RBPF_STUDY="$apps/rbpf-study" bash "$src/scripts/study-parallel.sh" "$study" --out "$work/shards" \
  --tasks 4 --jobs 1 --sshlogin : > "$work/parallel.txt" 2>&1 || { cat "$work/parallel.txt"; echo "FAIL: study-parallel.sh"; exit 1; }
tail -3 "$work/parallel.txt"
[ "$(ls -d "$work"/shards/shard* | wc -l)" = 4 ] || { echo "FAIL: not 4 shard folders"; exit 1; }
"$csvdiff" "$work/local-report/runs.csv" "$work/shards/report/runs.csv" --ignore "$ignore" || { echo "FAIL: runs.csv differs"; exit 1; }
echo PASS
