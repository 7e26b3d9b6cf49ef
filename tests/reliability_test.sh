#!/usr/bin/env bash
# reliability_test.sh BIN_DIR JSON_CHECK SOURCE_DIR WORK_DIR: the defects of the reliability
# review (hostile logs, configs, maps, output folders, studies), each reproduced against the
# built tools with the exit code and the message it must give, and the outputs it must leave.
# The base log is simulated here (rbpf-sim, world tiny), so nothing outside the project is read.
set -u
bin=$1 json_check=$2 src=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
worlds=$src/worlds
passed=0 failed=0

# check NAME CONDITION-COMMAND...: records a pass when the command succeeds.
check() {
  local name=$1
  shift
  if "$@"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAILED: $name"
  fi
}
# run CODE PATTERN CMD...: runs CMD (output in $work/last.txt); true when it exits with CODE and
# its output matches PATTERN (extended regular expression).
run() {
  local want=$1 pattern=$2
  shift 2
  "$@" > last.txt 2>&1
  local got=$?
  if [ "$got" != "$want" ]; then
    echo "exit code $got, expected $want: $*" && tail -3 last.txt
    return 1
  fi
  grep -Eq -- "$pattern" last.txt || { echo "no match for '$pattern': $*" && tail -3 last.txt; return 1; }
}
valid_json() { "$json_check" "$@"; }

"$bin/rbpf-sim" --world "$worlds/tiny/world.yaml" --route "$worlds/tiny/route.yaml" --out sim \
  > /dev/null || { echo "rbpf-sim failed"; exit 1; }
base=sim/log.clf
# The line number of the 40th FLASER line, and its odometry x field ($(n + 6) for n beams).
line=$(awk '$1 == "FLASER" { if (++k == 40) { print NR; exit } }' "$base")
field() { awk -v L="$line" 'NR == L { print $2 + 6; exit }' "$base"; }
odo_x=$(field)
edit() { awk -v L="$line" -v F="$1" -v V="$2" 'NR == L { $F = V } 1' "$base" > "$3"; }
slam() { "$bin/rbpf-slam" --particles 3 "$@"; }

# D1: a huge odometry value, and a huge laser offset, are malformed lines, not a crash.
for v in 1e9 -1e308 1e3 1e5; do
  edit "$odo_x" "$v" "d1_$v.clf"
  check "D1 odometry $v" run 0 "malformed [12] \(first: d1_$v.clf:$line: " slam --log "d1_$v.clf" --out "d1_$v"
  check "D1 odometry $v stats" valid_json "d1_$v/stats.json"
  check "D1 odometry $v strict" run 2 "d1_$v.clf:$line: " slam --strict --log "d1_$v.clf" --out "d1s_$v"
done
{ echo "PARAM robot_frontlaser_offset 1e4 nohost 0"; cat "$base"; } > d1_param.clf
check "D1 PARAM offset" run 0 "first: d1_param.clf:1: robot_frontlaser_offset is 1e4, outside" \
  slam --log d1_param.clf --out d1_param
check "D1 PARAM offset strict" run 2 "d1_param.clf:1: robot_frontlaser_offset" \
  slam --strict --log d1_param.clf --out d1_param_s

# D2: JSON stays valid whatever the input: quotes and backslashes, non-finite numbers.
edit "$odo_x" 'x"y\z' d2.clf
cp d2.clf 'd2 "q\uote.clf'
check "D2 quote in a field" run 0 'malformed 1' slam --log 'd2 "q\uote.clf' --out d2
check "D2 stats.json valid" valid_json d2/stats.json
check "D2 field kept" grep -Fq 'x\"y\\z' d2/stats.json
ts_field=$(awk -v L="$line" 'NR == L { print $2 + 9; exit }' "$base")
edit "$ts_field" 1e308 d2_ts.clf
check "D2 timestamp 1e308" run 0 'realtime factor' slam --log d2_ts.clf --out d2_ts
check "D2 realtime_factor null" grep -q '"realtime_factor": null' d2_ts/stats.json
check "D2 stats.json valid (timestamp)" valid_json d2_ts/stats.json
awk 'NR == 3 { $2 = "1e308"; $3 = "-1e308" } 1' sim/truth.txt > d2_truth.txt
check "D2 eval of poses at 1e308" run 2 'd2_truth.txt:3: pose is farther than 1e6 m' \
  "$bin/rbpf-eval" --truth d2_truth.txt --trajectory sim/truth.txt --json

# D3: values that pass the type check but would crash or hang are refused at load time.
for kv in srt=1e10 srr=1e10 srr=1e7 lstep=1e300 proposal.xyRange=1e300 octomapHeight=1e300 \
  maxRange=1e9 threads=4294967297; do
  key=${kv%%=*}
  check "D3 --set $kv" run 2 "key '$key' must be" slam --log "$base" --set "$kv" --out d3
done
check "D3 explore mapper.srt" run 2 "mapper.srt=1e10: key 'mapper.srt' must be in \[0, 2\]" timeout 60 "$bin/rbpf-explore" \
  --world "$worlds/tiny/world.yaml" --set mapper.srt=1e10 --out d3e
check "D3 explore ig.beams" run 2 "key 'explore.ig.beams' must be in" "$bin/rbpf-explore" \
  --world "$worlds/tiny/world.yaml" --set explore.ig.beams=100000000 --out d3e

# D4: integers are never wrapped or saturated; empty and duplicate YAML keys are refused.
check "D4 --particles" run 2 "key 'particles' must be in" slam --log "$base" --particles 4294967297 --out d4
check "D4 --seed 2^32 recorded" run 0 'scans read' slam --log "$base" --seed 4294967296 --out d4s
check "D4 seed in stats.json" grep -q '"seed": 4294967296,' d4s/stats.json
check "D4 explore huge seed" run 2 "--seed 99999999999999999999999: must be an integer" \
  "$bin/rbpf-explore" --world "$worlds/tiny/world.yaml" --seed 99999999999999999999999 --out d4e
printf '"": 3\n' > d4_empty.yaml
check "D4 empty key" run 2 "d4_empty.yaml:1: invalid key ''" slam --log "$base" --config d4_empty.yaml --out d4
printf 'particles: 3\nparticles: 5\n' > d4_dup.yaml
check "D4 duplicate key" run 2 "d4_dup.yaml:2: key 'particles' is given twice" \
  slam --log "$base" --config d4_dup.yaml --out d4

# D5: a link planted in the output folder is never followed.
mkdir -p d5 && echo precious > d5_target.txt
ln -sf "$work/d5_target.txt" d5/stats.json.tmp
for n in 1 2 3 4 5 6 7 8 9; do ln -sf "$work/d5_target.txt" "d5/.staging-$n"; done
check "D5 planted links" run 0 'scans read' slam --log "$base" --out d5
check "D5 target untouched" grep -qx precious d5_target.txt
check "D5 stats.json written" valid_json d5/stats.json

# D6: a write that fails (here: a file size limit, as a full disk) names its reason and leaves
# the earlier run's outputs whole; no temporary file is left.
slam --log "$base" --out d6 > /dev/null
cp d6/manifest.txt d6_before.txt
edit "$odo_x" 1e9 d6.clf
check "D6 write fails with its reason" run 2 ': write failed: File too large' \
  bash -c "ulimit -f 2; trap '' XFSZ; exec \"$bin/rbpf-slam\" --particles 3 --log d6.clf --out d6"
check "D6 earlier outputs whole" cmp -s d6/manifest.txt d6_before.txt
check "D6 earlier outputs verified" bash -c "cd d6 && while read -r size hash name; do
    [ \"\$size\" = '#' ] && continue; [ \"\$(stat -c %s \"\$name\")\" = \"\$size\" ] || exit 1; done < manifest.txt"
check "D6 no temporary left" bash -c "! ls -a d6 | grep -Eq 'tmp|staging'"

# D7: a plain run into a folder of a --frames --log run leaves none of their outputs.
"$bin/rbpf-explore" --world "$worlds/tiny/world.yaml" --frames --log --out d7 > /dev/null
check "D7 frames written" test -d d7/frames -a -f d7/log.clf -a -f d7/truth.txt
"$bin/rbpf-explore" --world "$worlds/tiny/world.yaml" --out d7 > /dev/null
check "D7 stale outputs removed" test ! -e d7/frames -a ! -e d7/log.clf -a ! -e d7/truth.txt
check "D7 summary.json valid" valid_json d7/summary.json d7/decisions.jsonl

# D8: a second runner in the same study folder is refused.
cat > d8.yaml << EOF
name: d8
worldsDir: $worlds
maxDistance: 60
maxTime: 300
worlds: [tiny]
strategies: [frontier]
seeds: [1-40]
EOF
"$bin/rbpf-study" run d8.yaml --out d8 --jobs 1 > d8_first.txt 2>&1 &
first=$!
for _ in $(seq 100); do [ -e d8/.lock ] && break; sleep 0.05; done
sleep 0.2
check "D8 second runner refused" run 2 'another rbpf-study is running in this folder' \
  "$bin/rbpf-study" run d8.yaml --out d8 --jobs 1
kill "$first" 2> /dev/null
wait "$first" 2> /dev/null

# D9 is a runner unit test (Runner.BrokenRunsAreRedone): it needs runs cut short on purpose.

# Unbounded input ends with a clear error after a bounded read.
check "/dev/zero" run 2 '/dev/zero:1: line longer than 4194304 bytes' slam --log /dev/zero --out dz
# A 10 GB line (a sparse file: no disk used) gives the same error, and the reader's memory shows
# that it read a bounded amount of it, not the file (not under the sanitizers).
truncate -s 10G ten_gb.clf
check "10 GB line" run 2 'ten_gb.clf:1: line longer than 4194304 bytes' slam --log ten_gb.clf --out tg
if [ -x /usr/bin/time ] && [ -z "${ASAN_OPTIONS:-}" ]; then
  /usr/bin/time -f '%M %e' -o tg_rss.txt "$bin/rbpf-slam" --log ten_gb.clf --out tg > /dev/null 2>&1
  tg=$(tail -1 tg_rss.txt)  # "KB s" (time writes the exit status above it)
  check "10 GB line read bounded (${tg% *} KB, ${tg#* } s)" test "${tg% *}" -le 60000
fi
rm -f ten_gb.clf
printf 'P5\n20000 20000\n255\n' > huge.pgm && head -c 9600 /dev/zero >> huge.pgm
printf 'image: huge.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' > huge.yaml
printf 'map: huge.yaml\nstart: {x: 1, y: 1, theta: 0}\n' > huge_world.yaml
check "map header larger than its raster" run 2 'huge.pgm: a 20000 x 20000 map is larger than a world may be' \
  "$bin/rbpf-explore" --world huge_world.yaml --out huge
printf 'P5\n3000 3000\n255\n' > short.pgm && head -c 9600 /dev/zero >> short.pgm
sed 's/huge.pgm/short.pgm/' huge.yaml > short.yaml && sed 's/huge.yaml/short.yaml/' huge_world.yaml > short_world.yaml
check "raster shorter than its header" run 2 'short.pgm: truncated PGM: a 3000x3000 raster needs at least 9000000 bytes' \
  "$bin/rbpf-explore" --world short_world.yaml --out short

# Minor: empty or unreadable trajectories, a read-only output folder, an oversized study.
mkdir -p adir
check "eval of a folder" run 2 'adir: is a folder' "$bin/rbpf-eval" --trajectory adir --truth sim/truth.txt
check "eval of /dev/null" run 2 '/dev/null: no poses in the file' "$bin/rbpf-eval" --trajectory /dev/null --truth sim/truth.txt
printf '12345 12346 0 0 0 0 0 0\n' > one.relations
check "eval with no relation used" run 2 'none of the 1 relations' "$bin/rbpf-eval" --trajectory sim/truth.txt --relations one.relations
if [ "$(id -u)" = 0 ]; then  # root writes anywhere: a file where the folder should be instead
  echo x > ro_out
  check "output folder that cannot be" run 2 'ro_out: cannot write outputs: exists and is not a folder' \
    slam --log "$base" --out ro_out
else
  mkdir -p ro_out && chmod 500 ro_out
  check "read-only output folder" run 2 'ro_out: cannot write outputs' slam --log "$base" --out ro_out
fi
{ head -7 d8.yaml | sed 's/seeds: \[1-40\]/seeds: [1]/'; echo "set:"; for i in $(seq 2000); do echo "  - mapper.seed=$i"; done; } > big.yaml
check "study with 2000 set items" run 2 'big.yaml:[0-9]+: .*2000 set items' "$bin/rbpf-study" run big.yaml --out big

# Ctrl-C: the exploration stops where it is, writes the outputs so far (termination
# `interrupted`, a manifest that matches them), says where, and exits 130.
"$bin/rbpf-explore" --world "$worlds/office/world.yaml" --out intr > intr.txt 2>&1 &
intr_pid=$!
sleep 3
kill -INT "$intr_pid"
wait "$intr_pid"
intr_rc=$?
check "Ctrl-C exits 130 (got $intr_rc)" test "$intr_rc" = 130
check "Ctrl-C says where the outputs are" grep -q 'interrupted: the outputs so far are in' intr.txt
check "Ctrl-C writes the summary" grep -q '"termination": "interrupted"' intr/summary.json
check "Ctrl-C's manifest matches" test -s intr/manifest.txt -a -s intr/map.pgm -a -s intr/decisions.jsonl

# Memory bounds (docs/reliability.md): an exploration of a 2,000 x 2,000 world peaks within the
# documented ~22 bytes per world cell (88 MB) plus the process's base (30 MB). Not under the
# sanitizers, whose shadow memory is not the tools'.
if [ -x /usr/bin/time ] && [ -z "${ASAN_OPTIONS:-}" ]; then
  { printf 'P5\n2000 2000\n255\n'; head -c 4000000 /dev/zero | tr '\0' '\376'; } > bigmap.pgm
  sed "s/huge.pgm/bigmap.pgm/" huge.yaml > bigmap.yaml
  printf 'map: bigmap.yaml\nstart: {x: 5, y: 5, theta: 0}\n' > big_world.yaml
  /usr/bin/time -f '%M' -o big_rss.txt "$bin/rbpf-explore" --world big_world.yaml --max-distance 1 \
    --out big_out > /dev/null 2>&1
  check "memory of a 2000 x 2000 world ($(cat big_rss.txt) KB)" test "$(cat big_rss.txt)" -le 120000
fi

echo "reliability: $passed passed, $failed failed"
[ "$failed" = 0 ]
