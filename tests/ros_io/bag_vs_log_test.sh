#!/usr/bin/env bash
# bag_vs_log_test.sh BIN_DIR WORLD ROUTE OUT: one simulated run written as a CARMEN log and as a
# ROS bag (rbpf-sim --bag), mapped from each (rbpf-slam --log / --bag, the same seed); the two
# trajectory.txt must have the same stamps and agree within 1e-6 m and 1e-6 rad.
set -euo pipefail
bin=$1 world=$2 route=$3 out=$4
rm -rf "$out"
"$bin/rbpf-sim" --world "$world" --route "$route" --bag --out "$out/sim" > /dev/null
"$bin/rbpf-slam" --log "$out/sim/log.clf" --particles 10 --out "$out/from_log" > /dev/null
"$bin/rbpf-slam" --bag "$out/sim/log.bag" --particles 10 --out "$out/from_bag" > /dev/null
paste -d' ' <(grep -v '^#' "$out/from_log/trajectory.txt") \
  <(grep -v '^#' "$out/from_bag/trajectory.txt") | awk '
  function abs(v) { return v < 0 ? -v : v }
  NF != 8 || $1 != $5 { print "line " NR ": the stamps or the lines differ: " $0; bad = 1; exit }
  { dx = abs($2 - $6); dy = abs($3 - $7); d = $4 - $8; dt = abs(atan2(sin(d), cos(d)))
    if (dx > m) m = dx; if (dy > m) m = dy; if (dt > r) r = dt; n++ }
  END { if (bad) exit 1
        printf "%d poses; largest difference %.3g m, %.3g rad\n", n, m, r
        exit (n > 0 && m <= 1e-6 && r <= 1e-6) ? 0 : 1 }'
