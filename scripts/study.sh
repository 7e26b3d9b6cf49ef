#!/usr/bin/env bash
# Runs a study (default: studies/example.yaml) with rbpf-study and draws its report: installs
# what is missing, builds, runs (resumable: rerun to continue an interrupted study), reports.
#   scripts/study.sh [STUDY.yaml] [--jobs J] [--shard K/N] [--report-only]
# Runs go to out/study-<name>/, the report to docs/study/ for the example study (the tables
# and plots docs/studies.md shows) and to out/study-<name>-report/ for any other.
source "$(dirname "$0")/common.sh"
study="$ROOT/studies/example.yaml"
run_args=()
report_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs|--shard) run_args+=("$1" "$2"); shift 2 ;;
    --report-only) report_only=1; shift ;;
    -*) echo "study.sh: unknown argument $1" >&2; exit 2 ;;
    *) study=$1; shift ;;
  esac
done
ensure_build
name=$(basename "$study" .yaml)
out="$ROOT/out/study-$name"
report="$ROOT/out/study-$name-report"
[ "$name" = example ] && report="$ROOT/docs/study"
if [ "$report_only" = 0 ]; then
  status=0
  "$BUILD_DIR/apps/rbpf-study" run "$study" --out "$out" "${run_args[@]}" || status=$?
  [ "$status" = 2 ] && exit 2
  [ "$status" != 0 ] && echo "study.sh: some runs failed (logs in $out/failed/); reporting the rest" >&2
fi
"$BUILD_DIR/apps/rbpf-study" report "$out" --out "$report"
echo "Report: $report/summary.md, $report/runs.csv, $report/*.png"
