#!/usr/bin/env bash
# A study's shards with GNU parallel (Debian package `parallel`), here or on other hosts over ssh:
#   scripts/study-parallel.sh STUDY.yaml --out DIR [--tasks N] [--jobs J] [--sshlogin LOGIN]...
# Shard K of N runs as `rbpf-study run STUDY --shard K/N --jobs J --out DIR/shardK` (the folders
# `rbpf-study submit` writes on Slurm), one shard per host at a time, and a failing run never
# stops the others; then `rbpf-study report DIR --out DIR/report`. --sshlogin as GNU parallel
# takes it (`:` is this host, the default); every host needs the build, the study and DIR at the
# same paths (a shared file system). Rerun the same command to resume.
source "$(dirname "$0")/common.sh"
study="" out="" tasks=4 jobs="" logins=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --tasks) tasks=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --sshlogin) logins+=(--sshlogin "$2"); shift 2 ;;
    -*) echo "study-parallel.sh: unknown argument $1" >&2; exit 2 ;;
    *) study=$1; shift ;;
  esac
done
[ -n "$study" ] && [ -n "$out" ] || { echo "usage: $0 STUDY.yaml --out DIR [--tasks N] [--jobs J] [--sshlogin LOGIN]..." >&2; exit 2; }
[[ "$tasks" =~ ^[1-9][0-9]*$ ]] || { echo "study-parallel.sh: --tasks $tasks: must be a positive integer" >&2; exit 2; }
command -v parallel >/dev/null || { echo "study-parallel.sh: GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }
[ ${#logins[@]} -eq 0 ] && logins=(--sshlogin :)
tool="${RBPF_STUDY:-$BUILD_DIR/apps/rbpf-study}"
[ -x "$tool" ] || ensure_build rbpf-study rbpf-explore
study=$(realpath "$study")
mkdir -p "$out"
out=$(realpath "$out")
"$tool" list "$study" > /dev/null || exit 2  # a bad study file: its message, nothing run
job_args=()
[ -n "$jobs" ] && job_args=(--jobs "$jobs")
status=0
parallel --will-cite --halt never --line-buffer --tagstring 'shard {}' -j 1 "${logins[@]}" \
  "$tool" run "$study" --shard "{}/$tasks" "${job_args[@]}" --out "$out/shard{}" \
  ::: $(seq 1 "$tasks") || status=$?
"$tool" report "$out" --out "$out/report" || exit $?
[ "$status" != 0 ] && echo "study-parallel.sh: some shards had failed runs (logs in $out/shard*/failed/); rerun to retry them" >&2
exit "$status"
