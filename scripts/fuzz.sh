#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS] [TARGET...]: builds the libFuzzer targets (clang, ASan + UBSan) in
# build-fuzz, replays each target's seed corpus (tests/fuzz/corpus/TARGET), then fuzzes each for
# SECONDS (default 30) with at most 1 s and 512 MB per input. New inputs go to
# build-fuzz/corpus/TARGET, crashes to build-fuzz/artifacts/TARGET (copy one into the seed corpus
# and add a test when you fix it). Exits non-zero on the first crash, leak, time-out or OOM.
source "$(dirname "$0")/common.sh"
SECONDS_EACH=${1:-30}
shift || true
PACKAGES+=(clang libclang-rt-14-dev)
ensure_deps
FUZZ_DIR=${FUZZ_DIR:-$ROOT/build-fuzz}
if [ ! -f "$FUZZ_DIR/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$ROOT" -B "$FUZZ_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DRBPF_FUZZ=ON -DRBPF_BUILD_TESTS=OFF -DRBPF_BUILD_BENCHMARKS=OFF
fi
cmake --build "$FUZZ_DIR" -j"$JOBS"
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(carmen_log map_server world study relations config)
# A smaller quarantine than ASan's 256 MB, so that the 512 MB limit per input measures the input.
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1:quarantine_size_mb=64
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in "${targets[@]}"; do
  seeds=$ROOT/tests/fuzz/corpus/$t
  work=$FUZZ_DIR/corpus/$t
  artifacts=$FUZZ_DIR/artifacts/$t
  mkdir -p "$work" "$artifacts"
  dict=()
  case $t in
    carmen_log) dict=(-dict="$ROOT/tests/fuzz/carmen_log.dict") ;;
    *) dict=(-dict="$ROOT/tests/fuzz/yaml.dict") ;;
  esac
  limits=(-timeout=1 -rss_limit_mb=512 -malloc_limit_mb=512 -artifact_prefix="$artifacts/")
  echo "== $t: replaying $(ls "$seeds" | wc -l) seed inputs"
  "$FUZZ_DIR/tests/fuzz/${t}_fuzz" "${limits[@]}" -runs=0 "$seeds" 2>&1 | tail -2
  echo "== $t: fuzzing for ${SECONDS_EACH} s"
  start=$(date +%s)
  "$FUZZ_DIR/tests/fuzz/${t}_fuzz" "${limits[@]}" "${dict[@]}" -max_total_time="$SECONDS_EACH" \
    -print_final_stats=1 "$work" "$seeds" > "$FUZZ_DIR/$t.log" 2>&1 || {
    tail -40 "$FUZZ_DIR/$t.log"
    echo "fuzz: $t failed (log: $FUZZ_DIR/$t.log, inputs: $artifacts)"
    exit 1
  }
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$FUZZ_DIR/$t.log" | grep -o '[0-9]*$')
  cov=$(grep -o 'cov: [0-9]*' "$FUZZ_DIR/$t.log" | tail -1)
  rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$FUZZ_DIR/$t.log" | grep -o '[0-9]*$')
  slowest=$(grep -o 'stat::slowest_unit_time_sec: *[0-9]*' "$FUZZ_DIR/$t.log" | grep -o '[0-9]*$')
  secs=$(( $(date +%s) - start ))
  echo "$t: $execs executions in ${secs} s ($(( execs / (secs > 0 ? secs : 1) ))/s), $cov edges," \
    "peak RSS ${rss} MB, slowest input ${slowest} s, no crash"
done
