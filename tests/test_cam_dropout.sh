#!/usr/bin/env bash
# No camera, no SVC-VV value (issue 15; docs/interfaces.md section 4,
# docs/can.md): a 30 s ride whose camera (an EuRoC image list at 10 fps)
# starts 0.5 s in and drops out for 3 s (no frame after 10.0 s until
# 13.0 s). The SVC-VV MSI must be not available exactly when no frame has
# arrived yet or the newest is more than 1 s old: empty in the CSV (both
# engines), raw 0xFFFF (VAL_ "not available") on CAN, decoded with
# canmatrix from docs/msi.dbc; every other column, the SVC's above all, is
# byte for byte the run with --no-camera-vv upright, whose SVC-VV values
# are the ones reported whenever they are available (the model never
# stops). pandas and numpy.genfromtxt read the empty field as missing.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
M=${TOOLS:-build/host}/msisim; S=${TOOLS:-build/host}/synthride

$S --minutes 0.5 --seed 5 -o "$tmp/r.csv" && ok || bad synthride
# 300 gray frames at 10 fps, rolling; the list keeps those from 0.5 s on,
# without (10.0, 13.0)
mkdir -p "$tmp/cam0/data"
ffmpeg -loglevel error -loop 1 -i tests/data/camera_320x240.png -t 30 -r 10 \
    -vf "scale=160:120,rotate='0.2*sin(2*PI*t/7)':fillcolor=gray,format=gray" -start_number 0 \
    "$tmp/cam0/data/%03d.png" && ok || bad "ffmpeg frames"
E=1403636580
{ echo "#timestamp [ns],filename"
  awk -v e=$E 'BEGIN {for (n = 5; n < 300; n++) if (n <= 100 || n >= 130)
      printf "%d%09d,%03d.png\n", e + int(n / 10), (n % 10) * 100000000, n}'
} >"$tmp/cam0/data.csv"
# frame times on the IMU clock (frame 5 at --video-t0 0.5)
awk -F, '!/^#/ {n = $2 + 0; print n / 10}' "$tmp/cam0/data.csv" >"$tmp/frames.txt"

V=(--video-frames "$tmp/cam0/data.csv" --video-t0 0.5 --decimate 1)
$M --imu "$tmp/r.csv" "${V[@]}" --out "$tmp/na.csv" --candump "$tmp/na.log" >"$tmp/sum" 2>"$tmp/err" \
    && ok || bad "msisim: $(cat "$tmp/err")"
$M --imu "$tmp/r.csv" "${V[@]}" --engine double --out "$tmp/na_d.csv" >/dev/null 2>"$tmp/err" \
    && ok || bad "msisim double: $(cat "$tmp/err")"
$M --imu "$tmp/r.csv" "${V[@]}" --no-camera-vv upright --out "$tmp/up.csv" >/dev/null 2>"$tmp/err" \
    && ok || bad "msisim upright: $(cat "$tmp/err")"

# the rule, row by row, from the frame times alone: not available before
# the first frame and while the newest frame is more than 1 s old
rule() { # CSV: prints "rows na_rows na_first_gap na_last_gap"; exit 1 on a mismatch
    awk -F, 'NR == FNR {ft[++nf] = $1; next}
        FNR == 1 {next}
        { t = $1 + 0; while (k < nf && ft[k + 1] <= t + 1e-9) k++
          want = (k == 0 || t - ft[k] > 1.0 + 1e-9); got = ($5 == "")
          if (want != got) { bad++; if (bad < 5) printf "t=%s: msi_svcvv \"%s\", want %s\n", $1, $5, want ? "empty" : "a value" > "/dev/stderr" }
          rows++; if (got) { na++; if (t > 5) { if (first == "") first = $1; last = $1 } } }
        END { printf "%d %d %s %s\n", rows, na, first, last; exit bad > 0 }' "$tmp/frames.txt" "$1"
}
r=$(rule "$tmp/na.csv") && ok || bad "fixed engine: SVC-VV availability does not follow the 1 s rule"
set -- $r
echo "  fixed: $1 rows, $2 without SVC-VV: the first 0.5 s and $3 .. $4 s (last frame 10.0 s, next 13.0 s)"
[ "$2" = 249 ] && [ "$3" = 11.010000 ] && [ "$4" = 12.990000 ] && ok || bad "not-available rows: $r"
rule "$tmp/na_d.csv" >/dev/null && ok || bad "double engine: SVC-VV availability does not follow the 1 s rule"
# the SVC column, and every other one, is never affected; the SVC-VV value is
# the running model's whenever it is available
cmp -s <(cut -d, -f1-4,6- "$tmp/na.csv") <(cut -d, -f1-4,6- "$tmp/up.csv") && ok || bad "a column other than msi_svcvv changed"
paste -d, <(cut -d, -f5 "$tmp/na.csv") <(cut -d, -f5 "$tmp/up.csv") | awk -F, 'NR > 1 && ($2 == "" || ($1 != "" && $1 != $2)) {exit 1}' \
    && ok || bad "available SVC-VV values differ from the running model's"
awk -F, 'NR > 1 && $1 > 14 && $5 > 0 {n++} END {exit !(n > 1000)}' "$tmp/na.csv" && ok || bad "SVC-VV not back after the dropout"
grep -q 'SVC-VV not available in 249 of 3000 steps' "$tmp/sum" && ok || bad "summary: $(cat "$tmp/sum")"

# the CSV's not-available field is what pandas and NumPy read as missing
# (docs/interfaces.md section 4): pandas NaN, numpy.genfromtxt NaN and masked
/usr/bin/python3 - "$tmp/na.csv" >"$tmp/py" 2>&1 <<'EOF' && ok || bad "pandas/numpy: $(cat "$tmp/py")"
import sys
import numpy as np
import pandas as pd
d = pd.read_csv(sys.argv[1])
g = np.genfromtxt(sys.argv[1], delimiter=",", names=True, usemask=True)
na_pd = int(d["msi_svcvv"].isna().sum())
na_np = int(np.ma.getmaskarray(g["msi_svcvv"]).sum())
na_svc = int(d["msi_svc"].isna().sum()) + int(np.ma.getmaskarray(g["msi_svc"]).sum())
print(f"  pandas {pd.__version__}: {na_pd} NaN; numpy {np.__version__} genfromtxt: {na_np} masked; msi_svc: {na_svc}")
sys.exit(0 if na_pd == 249 and na_np == 249 and na_svc == 0 else 1)
EOF
cat "$tmp/py"

# CAN: canmatrix decodes 0xFFFF with the DBC's VAL_ name exactly where the CSV is empty
/usr/bin/python3 tests/can_dbc_check.py docs/msi.dbc "$tmp/na.log" "$tmp/na.csv" --video >"$tmp/dbc" 2>&1 \
    && ok || bad "canmatrix decode: $(tail -n 8 "$tmp/dbc")"
grep -E 'decoded|can_dbc_check' "$tmp/dbc" | sed 's/^/  /'
# MSI frames at 0.0 .. 0.4 s and 11.1 .. 12.9 s (11.0 s is exactly 1 s after the last frame)
grep -q ' 24 with MSI_SVCVV not available' "$tmp/dbc" && ok || bad "not-available MSI frames: $(grep decoded "$tmp/dbc")"
finish test_cam_dropout
