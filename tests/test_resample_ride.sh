#!/usr/bin/env bash
# msisim's resampling (docs/msisim.md, "Resampling"), the issue's second
# acceptance figure: "the same for a roll-rich ridegen ride, within 1 % of
# peak MSI". A 3 min LAD ride (head roll from the slalom), 100 Hz on the
# 10 ms grid, is turned into 200, 400 and 1000 Hz files (Catmull-Rom cubic
# interpolation between the 100 Hz samples), a 100 Hz file with +-3 ms
# jitter (the same cubic at the jittered times) and a 50 Hz file (every
# other row, exact). msisim (--resample auto) runs each; over the ride,
# max |msi_svc - ref| and max |msi_svcvv - ref| must be within 1 % of the
# original's peak MSI (the larger of the two models' peaks).
set -u
cd "$(dirname "$0")/.."
M=${TOOLS:-build/host}/msisim; RG=${TOOLS:-build/host}/ridegen
. tests/lib.sh

"$RG" --condition LAD --minutes 3 --no-video --seed 4 --imu "$tmp/ride.csv" 2>"$tmp/rg.err" && ok || bad "ridegen: $(cat "$tmp/rg.err")"
[ "$(wc -l <"$tmp/ride.csv")" = 18001 ] && ok || bad "ride: want 18000 rows"
# roll-rich: the roll rate wz (head z = forward) reaches at least 0.5 rad/s
awk -F, 'NR > 1 { w = $7 < 0 ? -$7 : $7; if (w > m) m = w } END { exit !(m >= 0.5) }' "$tmp/ride.csv" && ok || bad "ride has little roll"

# resample RATE JITTER_S < ride.csv > file
resample() {
    python3 - "$1" "$2" "$tmp/ride.csv" <<'EOF'
import random, sys
rate, jit, path = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
with open(path) as f:
    head = f.readline().strip()
    rows = [[float(v) for v in line.split(",")] for line in f]
n = len(rows)
out = [head]
def fmt(t, vals):
    return "%.6f," % t + ",".join("%.9f" % v for v in vals)
if rate == 50:                      # every other row: exact
    for r in rows[::2]:
        out.append(fmt(r[0], r[1:]))
else:
    t0, T = rows[0][0], rows[-1][0]
    h = 0.01
    def cubic(t):                   # Catmull-Rom through the 100 Hz rows
        x = (t - t0) / h
        i = min(max(int(x), 0), n - 2)
        u = x - i
        p0, p1, p2, p3 = rows[max(i - 1, 0)], rows[i], rows[i + 1], rows[min(i + 2, n - 1)]
        a = -0.5 * u ** 3 + u ** 2 - 0.5 * u
        b = 1.5 * u ** 3 - 2.5 * u ** 2 + 1
        c = -1.5 * u ** 3 + 2 * u ** 2 + 0.5 * u
        d = 0.5 * u ** 3 - 0.5 * u ** 2
        return [a * p0[j] + b * p1[j] + c * p2[j] + d * p3[j] for j in range(1, 7)]
    random.seed(7)
    m = int(round((T - t0) * rate))
    for k in range(m + 1):
        t = t0 + k / rate
        if k > 0 and jit > 0:
            t = min(t + jit * (2 * random.random() - 1), T)
        out.append(fmt(t, cubic(t)))
sys.stdout.write("\n".join(out) + "\n")
EOF
}

# no camera: SVC-VV computed against the upright room (--no-camera-vv upright)
$M --imu "$tmp/ride.csv" --no-camera-vv upright --out "$tmp/ref.csv" >"$tmp/ref.sum" 2>&1 && ok || bad "100 Hz run: $(cat "$tmp/ref.sum")"
peak=$(awk -F, 'NR > 1 { if ($4 > p) p = $4; if ($5 > p) p = $5 } END { printf "%.6f", p }' "$tmp/ref.csv")
echo "  LAD ride, 3 min, seed 4: 100 Hz on the grid, peak MSI $peak % (bound: 1 % of it)"
for c in "200 0" "400 0" "1000 0" "100 0.003" "50 0"; do
    set -- $c
    label="$1 Hz$(awk -v j="$2" 'BEGIN { if (j > 0) printf " +-%g ms", j * 1000 }')"
    resample "$1" "$2" >"$tmp/r.csv" || { bad "$label: resampling script failed"; continue; }
    $M --imu "$tmp/r.csv" --no-camera-vv upright --out "$tmp/r_msi.csv" >"$tmp/r.sum" 2>"$tmp/r.err" || { bad "$label: msisim failed: $(cat "$tmp/r.err")"; continue; }
    # 50 Hz rows lie on the grid: they pass through, the steps between are interpolated
    [ "$1" = 50 ] || ! grep -q "passed through" "$tmp/r.sum" && ok || bad "$label: passed through, not resampled: $(cat "$tmp/r.sum")"
    grep "IMU:" "$tmp/r.sum" | sed "s|$tmp/||"
    awk -F, -v label="$label" -v p="$peak" '
        NR == FNR { if (FNR > 1) { a[$1] = $4; b[$1] = $5 } next }
        FNR > 1 && ($1 in a) { n++; d = $4 - a[$1]; if (d < 0) d = -d; if (d > ms) ms = d
                               d = $5 - b[$1]; if (d < 0) d = -d; if (d > mv) mv = d }
        END { m = ms > mv ? ms : mv
              printf "  %-14s %5d steps: max |dMSI| %.6f pp = %.4f %% of peak (SVC %.6f, SVC-VV %.6f pp)\n", label ":", n, m, 100 * m / p, ms, mv
              exit !(n >= 17990 && m <= 0.01 * p) }' "$tmp/ref.csv" "$tmp/r_msi.csv" && ok || bad "$label: ride MSI off by more than 1 % of peak"
done

finish test_resample_ride
