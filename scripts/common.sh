# Shared helpers of the project scripts: install missing Debian packages, configure and build.
# Sourced, not run. Variables: BUILD_DIR (default build), BUILD_TYPE (default Release),
# CMAKE_EXTRA (extra cmake arguments).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
BUILD_TYPE=${BUILD_TYPE:-Release}
JOBS=${JOBS:-$(nproc)}

PACKAGES=(build-essential cmake ninja-build pkg-config
  libeigen3-dev libompl-dev liboctomap-dev libyaml-cpp-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libgtest-dev libgmock-dev libbenchmark-dev libpng-dev nlohmann-json3-dev libfmt-dev libcli11-dev gnuplot-nox
  librosbag-dev libsensor-msgs-dev libnav-msgs-dev libtf2-msgs-dev
  libroscpp-dev libactionlib-dev libmove-base-msgs-dev libtf2-ros-dev libvisualization-msgs-dev
  libros-rosgraph-msgs-dev)

# What the tests need beyond the build: a live single-node Slurm (the cluster tests start one),
# GNU parallel, and a ROS master (ros-core) for the closed-loop test through ROS. Debian's slurmd and slurmctld services start only with /etc/slurm/slurm.conf,
# so installing them starts nothing on a machine without one.
TEST_PACKAGES=(slurm-wlm munge parallel ros-core)

# ensure_deps [PACKAGE...]: installs those missing of the given packages (default: PACKAGES).
ensure_deps() {
  local wanted=("$@")
  [ ${#wanted[@]} -eq 0 ] && wanted=("${PACKAGES[@]}")
  local missing=()
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "Installing missing Debian packages: ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# ensure_build [TARGET...]: configures once, then builds the given targets (default: all).
ensure_build() {
  ensure_deps
  if [ ! -f "$BUILD_DIR/build.ninja" ]; then
    cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" ${CMAKE_EXTRA:-}
  fi
  if [ $# -gt 0 ]; then
    cmake --build "$BUILD_DIR" -j"$JOBS" --target "$@"
  else
    cmake --build "$BUILD_DIR" -j"$JOBS"
  fi
}

shared_dir() {
  # The shared datasets live beside the project checkout.
  echo "${RBPF_SHARED:-$ROOT/../shared}"
}
