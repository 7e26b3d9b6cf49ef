#!/usr/bin/env bash
# `cmake --install` of the build into a fresh prefix, then a consumer project (tests/install/
# consumer) configured with find_package(rbpf_explore CONFIG) against it, built and run on a
# shipped world: it must find ranked goals.
#   install_test.sh BUILD_DIR SOURCE_DIR WORK [EXTRA_CXX_FLAGS]
set -uo pipefail
build=$1 src=$2 work=$3 flags=${4:-}
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.txt" 2>&1 ||
  { cat "$work/install.txt"; echo "FAIL: cmake --install"; exit 1; }
for f in lib/cmake/rbpf_explore/rbpf_exploreConfig.cmake \
  lib/cmake/rbpf_explore/rbpf_exploreConfigVersion.cmake include/exploration/suggest.h \
  include/mapper/occupancy_grid.h bin/rbpf-explore bin/rbpf-study; do
  [ -e "$work/prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
cmake -S "$src/tests/install/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$work/configure.txt" 2>&1 ||
  { cat "$work/configure.txt"; echo "FAIL: the consumer does not configure"; exit 1; }
cmake --build "$work/build" > "$work/build.txt" 2>&1 ||
  { tail -30 "$work/build.txt"; echo "FAIL: the consumer does not build"; exit 1; }
"$work/build/where_next" "$src/worlds/house/world.yaml" || { echo "FAIL: where_next"; exit 1; }
# A version the package does not claim to be compatible with is refused.
sed 's/find_package(rbpf_explore 0.1/find_package(rbpf_explore 1.0/' \
  "$src/tests/install/consumer/CMakeLists.txt" > "$work/v1.txt"
mkdir -p "$work/v1" && cp "$src/tests/install/consumer/where_next.cpp" "$work/v1/" &&
  cp "$work/v1.txt" "$work/v1/CMakeLists.txt"
if cmake -S "$work/v1" -B "$work/v1/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  > "$work/v1.log" 2>&1; then
  echo "FAIL: find_package(rbpf_explore 1.0) accepted version 0.1"; exit 1
fi
echo PASS
