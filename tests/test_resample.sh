#!/usr/bin/env bash
# msisim's IMU stream (docs/msisim.md, "Resampling" and "Messy streams"):
# the issue's acceptance figures, printed: the lab's vertical test (In1,
# tests/test_in1.c: f_y = 9.81 + 9.81 sqrt(2) 0.234 sin(2 pi 0.2 t), w = 0,
# gyro-only gravity) recorded at 200, 400 and 1000 Hz and at 100 Hz with
# +-3 ms jitter gives the 100 Hz MSI at 600 s within 0.05 pp, at 50 Hz
# within 0.2 pp; a ride split into a 59.4 Hz accelerometer file and a
# 100 Hz gyroscope file starting 20 ms later gives the single-file MSI
# within 1 % of its peak; duplicates, out-of-order rows and gaps are
# dropped, filled, flagged and counted.
set -u
cd "$(dirname "$0")/.."
M=${TOOLS:-build/host}/msisim; S=${TOOLS:-build/host}/synthride
. tests/lib.sh

# vertical RATE JITTER_S > file: 600.5 s
vertical() {
    awk -v r="$1" -v j="$2" 'BEGIN { srand(7); pi = 3.14159265358979323846; print "t,ax,ay,az,wx,wy,wz"
        n = int(600.5 * r); for (k = 0; k <= n; k++) { t = k / r; if (k > 0) t += j * (2 * rand() - 1)
        printf "%.6f,0,%.9f,0,0,0,0\n", t, 9.81 + 9.81 * sqrt(2) * 0.234 * sin(2 * pi * 0.2 * t) } }'
}
# msi_svc at t = 600 s of the run of FILE
msi600() {
    $M --imu "$1" --gravity gyro-only --out "$tmp/v.csv" >/dev/null 2>"$tmp/v.err" || { echo "run failed: $(cat "$tmp/v.err")" >&2; echo nan; return; }
    awk -F, '$1 == "600.000000" { print $4 }' "$tmp/v.csv"
}
vertical 100 0 >"$tmp/v100.csv"; ref=$(msi600 "$tmp/v100.csv")
echo "  vertical test, MSI_SVC at 600 s: 100 Hz on the grid $ref %"
for c in "200 0 0.05" "400 0 0.05" "1000 0 0.05" "100 0.003 0.05" "50 0 0.2"; do
    set -- $c
    vertical "$1" "$2" >"$tmp/vr.csv"; m=$(msi600 "$tmp/vr.csv")
    awk -v a="$m" -v b="$ref" -v tol="$3" -v r="$1" -v j="$2" 'BEGIN { d = a - b
        printf "  %5s Hz%s: %s %% (diff %+.6f pp, tolerance %s pp)\n", r, (j > 0 ? " +-" j * 1000 " ms" : ""), a, d, tol
        if (d < 0) d = -d; exit !(a != "" && d <= tol) }' && ok || bad "vertical test at $1 Hz (jitter $2 s)"
done

# split streams: accelerometer at 59.4 Hz (linear interpolation of the
# 100 Hz ride), gyroscope at 100 Hz from 20 ms on
$S --minutes 5 --drive-minutes 5 --seed 5 -o "$tmp/ride.csv"
awk -F, 'NR > 1 { n++; t[n] = $1; x[n] = $2; y[n] = $3; z[n] = $4 }
    END { print "t,ax,ay,az"; i = 1
          for (k = 0; ; k++) { tt = k / 59.4; if (tt > t[n]) break; while (t[i + 1] < tt) i++
              u = (tt - t[i]) / (t[i + 1] - t[i])
              printf "%.6f,%.9f,%.9f,%.9f\n", tt, x[i] + u * (x[i+1] - x[i]), y[i] + u * (y[i+1] - y[i]), z[i] + u * (z[i+1] - z[i]) } }' \
    "$tmp/ride.csv" >"$tmp/acc.csv"
awk -F, 'NR == 1 { print "t,wx,wy,wz"; next } NR > 3 { print $1 "," $5 "," $6 "," $7 }' "$tmp/ride.csv" >"$tmp/gyro.csv"
# (SVC-VV against the upright room: no camera here)
$M --imu "$tmp/ride.csv" --no-camera-vv upright --out "$tmp/one.csv" >/dev/null 2>&1 && ok || bad "single-file run"
"$M" --acc "$tmp/acc.csv" --gyro "$tmp/gyro.csv" --no-camera-vv upright --out "$tmp/two.csv" >"$tmp/sum" 2>"$tmp/err" && ok || bad "split run: $(cat "$tmp/err")"
grep -q 'IMU acc: .*acc.csv: .* 59.40 Hz .*linear interpolation' "$tmp/sum" && grep -q 'cut 0.020 s at the start' "$tmp/sum" && ok || bad "split summary: $(cat "$tmp/sum")"
awk -F, 'NR == FNR { if (FNR > 1) { a[$1] = $4; b[$1] = $5; if ($5 > p) p = $5; if ($4 > p) p = $4 } next }
    FNR > 1 && ($1 in a) { n++; d = $4 - a[$1]; if (d < 0) d = -d; if (d > m) m = d; d = $5 - b[$1]; if (d < 0) d = -d; if (d > m) m = d }
    END { printf "  split streams (acc 59.4 Hz, gyro 100 Hz from +20 ms): %d common steps, max |dMSI| %.4f pp = %.3f %% of the peak %.3f %%\n", n, m, 100 * m / p, p
          exit !(n > 29000 && m <= 0.01 * p) }' "$tmp/one.csv" "$tmp/two.csv" && ok || bad "split streams vs one file"

# messy stream: a duplicate, a repeated time, 7 rows going back, a 40 ms and a 300 ms gap
awk -F, 'NR == 101 { print; print; next } NR == 201 { print; print $1 ",0,9.81,0,0,0,0"; next }
    NR >= 301 && NR <= 307 { print; print $1 - 0.5 "," $2 "," $3 "," $4 "," $5 "," $6 "," $7; next }
    (NR >= 402 && NR <= 404) || (NR >= 602 && NR <= 630) { next } { print }' "$tmp/ride.csv" >"$tmp/messy.csv"
expect 0 'messy.csv:203: time .* repeats, with other values' -- $M --imu "$tmp/messy.csv" --out "$tmp/m.csv"
grep -q '3 more rows out of time order dropped (8 in all)' "$tmp/err" && ok || bad "messy: count of the rest: $(cat "$tmp/err")"
[ "$(grep -c 'row dropped' "$tmp/err")" = 5 ] && ok || bad "messy: want the first 5 warned one by one: $(cat "$tmp/err")"
grep -q 'dropped 1 exact duplicate rows, 8 rows out of time order; 2 gaps' "$tmp/out" && ok || bad "messy summary: $(cat "$tmp/out")"
grep -q 'IMU steps: 3 interpolated .*, 29 held' "$tmp/out" && ok || bad "messy steps: $(cat "$tmp/out")"
head -n 1 "$tmp/m.csv" | grep -q ',msdv_z,imu_flags$' && ok || bad "imu_flags column: $(head -n 1 "$tmp/m.csv")"
[ "$(awk -F, '$14 == 1' "$tmp/m.csv" | wc -l)" = 3 ] && [ "$(awk -F, '$14 == 2' "$tmp/m.csv" | wc -l)" = 29 ] && ok || bad "imu_flags counts"
[ "$(wc -l <"$tmp/m.csv")" = "$(wc -l <"$tmp/ride.csv")" ] && ok || bad "messy: one row per grid step of the ride"
expect 3 'messy.csv:102: time not increasing' -- $M --imu "$tmp/messy.csv" --strict --engine double
# a file on the grid passes untouched: --resample off gives the same bytes
$M --imu "$tmp/ride.csv" --resample off --no-camera-vv upright --out "$tmp/off.csv" >/dev/null 2>&1 && cmp -s "$tmp/off.csv" "$tmp/one.csv" && ok || bad "on the grid: auto and off differ"

finish test_resample
