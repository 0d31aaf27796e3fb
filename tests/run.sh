#!/usr/bin/env bash
# Runs every test program and script given on the command line, then prints
# the grand total as "total: N passed, N failed". Each program prints its
# own "name: N passed, N failed" line; a program that exits non-zero without
# reporting a failure, or prints no such line (a crash), counts as one more
# failure.
set -u
pass=0; fail=0; broken=""
log=$(mktemp); trap 'rm -f "$log"' EXIT
for t in "$@"; do
    echo "== $t"
    t0=$(date +%s)
    "$t" >"$log" 2>&1; rc=$?
    cat "$log"
    echo "-- $t: $(( $(date +%s) - t0 )) s"
    line=$(grep -E '^[A-Za-z0-9_.-]+: [0-9]+ passed, [0-9]+ failed' "$log" | tail -n 1)
    if [ -z "$line" ]; then
        fail=$((fail + 1)); broken="$broken $t(rc=$rc)"
        continue
    fi
    p=$(printf '%s' "$line" | sed -E 's/.*: ([0-9]+) passed.*/\1/')
    f=$(printf '%s' "$line" | sed -E 's/.* ([0-9]+) failed.*/\1/')
    pass=$((pass + p)); fail=$((fail + f))
    if [ "$rc" != 0 ] && [ "$f" = 0 ]; then fail=$((fail + 1)); broken="$broken $t(rc=$rc)"; fi
done
[ -n "$broken" ] && echo "broken (crashed, or non-zero exit without a reported failure):$broken"
echo "total: $pass passed, $fail failed"
[ "$fail" = 0 ]
