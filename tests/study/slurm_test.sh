#!/usr/bin/env bash
# A study on a live single-node Slurm (tests/study/slurm_fixture.sh), end to end:
#   slurm_test.sh submit APPS SRC WORK CSVDIFF FIXTURE   8 runs on `tiny` as 4 array tasks:
#       status reports 8 done, the merged runs.csv (report job and `report DIR`) equals a local
#       `rbpf-study run` of the same study, timing and machine columns aside; then `cancel` of a
#       throttled submission leaves its shards unfinished, not queued and resumable.
#   slurm_test.sh resume ...   cancels one task while a run of it is in progress, checks that
#       the run is neither kept nor counted failed, resumes that shard alone at once (the other
#       tasks may still run: the new report job waits for them), and the end result equals the
#       local run.
# Exit code 77 (ctest: skipped) where the fixture could not start Slurm here.
set -uo pipefail
mode=$1 apps=$2 src=$3 work=$4 csvdiff=$5 fixture=$6
study_tool="$apps/rbpf-study"
if [ -f "$fixture/skip" ]; then
  echo "skipped: $(cat "$fixture/skip")"
  exit 77
fi
# shellcheck disable=SC1091
source "$fixture/env" || { echo "FAIL: no Slurm fixture in $fixture"; exit 1; }
ignore=wall_s,run_wall_s,decision_time_p50_s,decision_time_p95_s,machine,version

fail() {
  echo "FAIL: $*"
  for f in "$work"/cluster/logs/*.log; do [ -f "$f" ] && { echo "== $f"; tail -5 "$f"; }; done
  squeue -t all 2>&1 | head -20
  exit 1
}

# wait_for SECONDS CMD...: polls CMD every 0.5 s until it succeeds; fails after SECONDS.
wait_for() {
  local limit=$1
  shift
  local t0=$SECONDS
  until "$@"; do
    [ $((SECONDS - t0)) -ge "$limit" ] && fail "timed out after ${limit} s waiting for: $*"
    sleep 0.5
  done
}

# The first array job id in DIR/submit.json (a plain string field: grep is enough).
job_of() { grep -o '"array_job": "[0-9]*"' "$1/submit.json" | head -1 | grep -o '[0-9][0-9]*'; }
no_active_jobs() { [ -z "$(squeue -h -o %i 2>/dev/null)" ]; }
report_written() { [ -f "$1/report/runs.csv" ] && no_active_jobs; }

rm -rf "$work"
mkdir -p "$work"
case "$mode" in
  submit) study="$src/studies/slurm-smoke.yaml" ;;
  resume) study="$src/tests/data/studies/slurm_resume.yaml" ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac

# The local reference.
t0=$(date +%s.%N)
"$study_tool" run "$study" --out "$work/local" --jobs 2 > "$work/local.txt" 2>&1 ||
  fail "local run: $(tail -3 "$work/local.txt")"
t1=$(date +%s.%N)
"$study_tool" report "$work/local" --out "$work/local-report" > /dev/null || fail "local report"

if [ "$mode" = submit ]; then
  t2=$(date +%s.%N)
  "$study_tool" submit "$study" --out "$work/cluster" --tasks 4 --cpus 1 --time 10 \
    > "$work/submit.txt" 2>&1 || fail "submit: $(cat "$work/submit.txt")"
  cat "$work/submit.txt"
  wait_for 300 report_written "$work/cluster"
  t3=$(date +%s.%N)
  "$study_tool" status "$work/cluster" > "$work/status.txt" || fail "status"
  cat "$work/status.txt"
  grep -Eq '^total +8 +0 +0 +0$' "$work/status.txt" || fail "status does not report 8 done"
  grep -q "all 8 runs done" "$work/status.txt" || fail "status: no 'all 8 runs done'"
  [ "$(grep -c ' COMPLETED ' "$work/status.txt")" = 4 ] || fail "status: not 4 COMPLETED tasks"
  "$csvdiff" "$work/local-report/runs.csv" "$work/cluster/report/runs.csv" --ignore "$ignore" ||
    fail "the report job's runs.csv differs from the local run's"
  "$study_tool" submit "$study" --out "$work/cluster" > "$work/again.txt" 2>&1
  [ $? = 2 ] && grep -q "submitted into it already" "$work/again.txt" ||
    fail "a second submit into the same folder: $(cat "$work/again.txt")"
  "$study_tool" report "$work/cluster" --out "$work/cluster-report" > /dev/null || fail "report DIR"
  "$csvdiff" "$work/local-report/runs.csv" "$work/cluster-report/runs.csv" --ignore "$ignore" ||
    fail "report DIR's runs.csv differs from the local run's"
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" 'BEGIN { printf "wall time: local rbpf-study \
run --jobs 2 %.1f s; Slurm, 4 tasks x 1 CPU on 2 CPUs, submit to report written %.1f s\n", b - a, d - c }'

  # cancel: one task at a time, cancelled at once; the shards not run are resumable.
  "$study_tool" submit "$study" --out "$work/cancelled" --tasks 4 --cpus 1 --throttle 1 \
    --no-report > /dev/null || fail "throttled submit"
  "$study_tool" cancel "$work/cancelled" > "$work/cancel.txt" || fail "cancel"
  cat "$work/cancel.txt"
  grep -q "cancelled Slurm job" "$work/cancel.txt" || fail "cancel cancelled nothing"
  wait_for 60 no_active_jobs
  "$study_tool" status "$work/cancelled" > "$work/status2.txt" || fail "status after cancel"
  cat "$work/status2.txt"
  grep -q "CANCELLED" "$work/status2.txt" || fail "status shows no CANCELLED task"
  grep -q "submit --resume" "$work/status2.txt" || fail "status does not say how to resume"
  [ -z "$(find "$work/cancelled" -name '.tmp.*')" ] || fail "a cancelled run left its folder"
  "$study_tool" cancel "$work/cancelled" | grep -q "no job of it is in Slurm's queue" ||
    fail "a second cancel does not say there is nothing to cancel"
  echo "PASS"
  exit 0
fi

# resume: cancel the task of shard 1 while one of its runs is in progress.
"$study_tool" submit "$study" --out "$work/cluster" --tasks 4 --cpus 1 --time 10 \
  > "$work/submit.txt" 2>&1 || fail "submit: $(cat "$work/submit.txt")"
job=$(job_of "$work/cluster")
[ -n "$job" ] || fail "no job id in submit.json"
run_in_progress() { [ -n "$(find "$work/cluster/shard1/runs" -maxdepth 1 -name '.tmp.*' 2>/dev/null)" ]; }
wait_for 120 run_in_progress
scancel "${job}_1" || fail "scancel ${job}_1"
echo "cancelled task ${job}_1 with a run in progress"
task1_ended() { [ "$(squeue -h -t all -j "${job}_1" -o %T 2>/dev/null)" = CANCELLED ]; }
wait_for 120 task1_ended
# Resumed at once, while the other tasks may still be queued or running: the new report job
# must wait for them too.
"$study_tool" status "$work/cluster" > "$work/status.txt" || fail "status"
cat "$work/status.txt"
grep -Eq '^ +1 +CANCELLED ' "$work/status.txt" || fail "shard 1 is not shown CANCELLED"
grep -q "shard 1 unfinished and not queued" "$work/status.txt" || fail "no resume hint for shard 1"
[ -z "$(find "$work/cluster/shard1" -name '.tmp.*')" ] || fail "the cancelled run left its folder"
[ -z "$(ls -A "$work/cluster/shard1/failed" 2>/dev/null)" ] || fail "the cancelled run counted as failed"
"$study_tool" submit --resume "$work/cluster" > "$work/resume.txt" || fail "resume"
cat "$work/resume.txt"
grep -q "resubmitted shard 1 of 4" "$work/resume.txt" || fail "resume did not resubmit shard 1 alone"
wait_for 300 report_written "$work/cluster"
"$study_tool" status "$work/cluster" > "$work/status2.txt" || fail "status after resume"
cat "$work/status2.txt"
grep -Eq '^total +8 +0 +0 +0$' "$work/status2.txt" || fail "status does not report 8 done"
"$csvdiff" "$work/local-report/runs.csv" "$work/cluster/report/runs.csv" --ignore "$ignore" ||
  fail "the resumed study's runs.csv differs from the local run's"
"$study_tool" submit --resume "$work/cluster" | grep -q "nothing to resume" ||
  fail "a finished study resumes again"
echo "PASS"
