#!/usr/bin/env bash
# Is the SVC's condition effect in make study a flaw of the seeding or a
# chance draw? (issue 26, docs/results.md). For each seed offset O given,
# 27 LAD rides (persons 1..27, make study's, seed O + i, ridegen --realism
# paper --no-video, 25 min, 20 driving) through msisim; the SVC's mean MSI
# per ride (the mean of msi_svc over the ride's steps). Then: each set's
# mean deviation from the person means (independent draws scatter by
# SD/sqrt(27)), and the paired F(1, 26) of every pair of sets (a null
# comparison: the rides differ only by their seeds).
#
#   host_sim/scripts/svc_seed_scan.sh [DIR] O1 O2 ...   (DIR default build/seed_scan)
#   e.g. host_sim/scripts/svc_seed_scan.sh build/seed_scan 100 200 300 400 500 600 700 800 \
#            1100 1200 1300 1400 1500 1600 1700 1800 1900 2000 900 1000
# About 25 s per set of 27 rides here (two at a time). Needs build/host/ridegen, msisim.
set -eu
D=build/seed_scan
case "${1:-}" in ''|*[!0-9]*) [ $# -gt 0 ] && { D=$1; shift; } ;; esac
[ $# -ge 2 ] || { echo "usage: svc_seed_scan.sh [DIR] O1 O2 ..." >&2; exit 2; }
mkdir -p "$D"
for O in "$@"; do
    [ -s "$D/set$O.txt" ] && continue
    for i in $(seq 1 27); do
        printf '%s\0' "build/host/ridegen --condition LAD --minutes 25 --drive-minutes 20 --seed $((O + i)) --participant $i --realism paper --no-video --imu $D/r$O.$i.csv 2>/dev/null && build/host/msisim --imu $D/r$O.$i.csv --out - 2>/dev/null | awk -F, 'NR > 1 { m += \$4; n++ } END { printf \"$O $i %.6f\\n\", m / n }' && rm -f $D/r$O.$i.csv"
    done | xargs -0 -P 2 -I{} sh -c '{}' >"$D/set$O.new"
    [ "$(wc -l <"$D/set$O.new")" -eq 27 ] || { echo "svc_seed_scan: set $O: a ride failed" >&2; exit 1; }
    mv "$D/set$O.new" "$D/set$O.txt"
done
cat $(for O in "$@"; do echo "$D/set$O.txt"; done) | /usr/bin/python3 -c '
import sys, itertools
import numpy as np
rows = [l.split() for l in sys.stdin if l.strip()]
sets = sorted({int(r[0]) for r in rows})
A = np.array([[float(r[2]) for r in sorted((r for r in rows if int(r[0]) == o), key=lambda r: int(r[1]))] for o in sets])
res = A - A.mean(0)
sd = res.std(ddof=1) * np.sqrt(len(sets) / (len(sets) - 1.0))
print("svc_seed_scan: %d sets of 27; one ride'"'"'s seed SD %.3f pp; a set mean'"'"'s expected SD %.4f pp" % (len(sets), sd, sd / np.sqrt(27)))
for o, d in zip(sets, res.mean(1)):
    print("  seeds %5d..%-5d mean SVC MSI %.4f %%, %+.4f pp from the sets'"'"' mean (%+.1f SD)" % (o + 1, o + 27, A[sets.index(o)].mean(), d, d / (sd / np.sqrt(27))))
F = []
for a, b in itertools.combinations(range(len(sets)), 2):
    dd = A[a] - A[b]
    t = dd.mean() / (dd.std(ddof=1) / np.sqrt(27))
    F.append((t * t, sets[a], sets[b]))
F.sort()
f = np.array([x[0] for x in F])
print("pairs %d: share with F > 4.23 (p < 0.05) %.3f (null 0.05), F > 7.72 (p < 0.01) %.3f (null 0.01); largest F %.1f (%d.. vs %d..)" % (len(f), (f > 4.23).mean(), (f > 7.72).mean(), F[-1][0], F[-1][1] + 1, F[-1][2] + 1))
'
