#!/usr/bin/env bash
# expect_exit.sh CODE SLAM EVAL TESTNAME DATA BIN: runs the named bad-input case, checks the code.
want=$1 slam=$2 eval=$3 name=$4 data=$5 bin=$6
case "$name" in
  apps.slam_missing_log) "$slam" --log "$bin/no_such.clf" --out "$bin/o1" ;;
  apps.slam_unknown_key) "$slam" --log "$data/tiny.clf" --set nosuchkey=1 --out "$bin/o2" ;;
  apps.slam_strict_bad_line) "$slam" --strict --log "$data/tiny.clf" --out "$bin/o3" ;;
  apps.eval_missing_file) "$eval" --relations "$bin/none.relations" --trajectory "$bin/none.txt" ;;
esac
got=$?
[ "$got" = "$want" ] || { echo "exit code $got, expected $want"; exit 1; }
