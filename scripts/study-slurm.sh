#!/usr/bin/env bash
# A Slurm job array over the shards of a study: task K of N runs shard K/N into its own folder.
#   sbatch --array=1-8 scripts/study-slurm.sh [STUDY.yaml]
# (build first: scripts/test.sh or cmake; every node needs the checkout and the build), then
#   build/apps/rbpf-study report out/study-<name>-shard* --out out/study-<name>-report
#SBATCH --job-name=rbpf-study
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --output=out/slurm-%A_%a.log
set -euo pipefail
ROOT=${SLURM_SUBMIT_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
study=${1:-$ROOT/studies/example.yaml}
k=${SLURM_ARRAY_TASK_ID:?run through sbatch --array=1-N}
n=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}
name=$(basename "$study" .yaml)
exec "$ROOT/build/apps/rbpf-study" run "$study" --shard "$k/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$ROOT/out/study-$name-shard$k"
