#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest, 2 jobs).
source "$(dirname "$0")/common.sh"
ensure_build
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS" "$@"
