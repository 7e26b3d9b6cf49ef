#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest, 2 jobs). The tests labelled
# `slurm` start a single-node Slurm (as root; skipped otherwise): `scripts/test.sh -LE slurm`
# leaves them out.
source "$(dirname "$0")/common.sh"
ensure_deps "${TEST_PACKAGES[@]}"
ensure_build
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS" "$@"
