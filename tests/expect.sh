#!/usr/bin/env bash
# expect.sh CODE PATTERN CMD...: runs CMD; passes when it exits with CODE and its output
# (stdout and stderr) matches the extended regular expression PATTERN.
want=$1 pattern=$2
shift 2
out=$("$@" 2>&1)
got=$?
echo "$out"
[ "$got" = "$want" ] || { echo "exit code $got, expected $want"; exit 1; }
grep -Eq -- "$pattern" <<< "$out" || { echo "output does not match: $pattern"; exit 1; }
