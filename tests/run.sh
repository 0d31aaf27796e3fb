#!/usr/bin/env bash
# Runs every test program and script given on the command line, then prints
# the grand total as "total: N passed, N failed". Each program prints its
# own "name: N passed, N failed" line; a program that crashes or prints no
# such line counts as one failure.
set -u
pass=0; fail=0; broken=""
for t in "$@"; do
    echo "== $t"
    out=$( { "$t"; echo "rc=$?"; } 2>&1 | tee /dev/stderr )
    rc=$(printf '%s\n' "$out" | sed -n 's/^rc=//p' | tail -n 1)
    line=$(printf '%s\n' "$out" | grep -E '^[A-Za-z0-9_.-]+: [0-9]+ passed, [0-9]+ failed' | tail -n 1)
    if [ -z "$line" ]; then
        fail=$((fail + 1)); broken="$broken $t"
        continue
    fi
    p=$(printf '%s' "$line" | sed -E 's/.*: ([0-9]+) passed.*/\1/')
    f=$(printf '%s' "$line" | sed -E 's/.* ([0-9]+) failed.*/\1/')
    pass=$((pass + p)); fail=$((fail + f))
    if [ "$rc" != 0 ] && [ "$f" = 0 ]; then fail=$((fail + 1)); broken="$broken $t"; fi
done
[ -n "$broken" ] && echo "broken (crashed or no result line):$broken"
echo "total: $pass passed, $fail failed"
[ "$fail" = 0 ]
