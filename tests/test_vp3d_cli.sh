#!/usr/bin/env bash
# msisim --vvp-method (issue 22): paper is the default and its CSV is byte
# for byte the run without the option (14 columns); vp3d adds
# theta_vv_pitch, theta_g_pitch, vv_conf at the end (17 columns), vv_conf in
# 0..1, theta_g_pitch the head's pitch; bad values and --engine double or
# --vv-scale with vp3d exit 2; --camera-intrinsics (the default's values
# change nothing; bad values or without vp3d exit 2).
set -u
cd "$(dirname "$0")/.."
M=${TOOLS:-build/host}/msisim; S=${TOOLS:-build/host}/synthride
. tests/lib.sh

$S --minutes 0.05 --seed 5 -o "$tmp/imu.csv"
IMG=tests/data/camera_320x240.png
ffmpeg -loglevel error -loop 1 -i $IMG -t 3 -r 10 -f yuv4mpegpipe -pix_fmt gray "$tmp/v.y4m" && ok || bad "ffmpeg"

$M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --out "$tmp/default.csv" >/dev/null 2>&1 && ok || bad "default run"
$M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method paper --out "$tmp/paper.csv" >/dev/null 2>&1 && ok || bad "paper run"
cmp -s "$tmp/default.csv" "$tmp/paper.csv" && ok || bad "--vvp-method paper differs from the default"
head -1 "$tmp/paper.csv" | awk -F, '{exit NF != 14}' && ok || bad "paper: not 14 columns"

$M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --out "$tmp/vp3d.csv" >"$tmp/sum" 2>&1 && ok || bad "vp3d run: $(cat "$tmp/sum")"
[ "$(head -1 "$tmp/vp3d.csv")" = "t,theta_vv,theta_g,msi_svc,msi_svcvv,dv_svc,dv_svcvv,gx,gy,gz,flags,status,msdv_z,imu_flags,theta_vv_pitch,theta_g_pitch,vv_conf" ] &&
    ok || bad "vp3d header: $(head -1 "$tmp/vp3d.csv")"
awk -F, 'NR>1 && NF != 17 {exit 1}' "$tmp/vp3d.csv" && ok || bad "vp3d rows not 17 columns"
awk -F, 'NR>1 && ($17 < 0 || $17 > 1) {exit 1}' "$tmp/vp3d.csv" && ok || bad "vv_conf outside 0..1"
# theta_g_pitch is asin(gz / |g|) in degrees
awk -F, 'NR>1 {n = sqrt($8*$8 + $9*$9 + $10*$10); p = atan2($10 / n, sqrt(1 - ($10 / n)^2)) * 57.29577951;
         d = p - $16; if (d < 0) d = -d; if (d > 1e-3) exit 1}' "$tmp/vp3d.csv" && ok || bad "theta_g_pitch is not asin(gz / |g|)"
# the SVC column is the same model on the same IMU (only SVC-VV sees the camera)
cut -d, -f1,4 "$tmp/paper.csv" >"$tmp/a"; cut -d, -f1,4 "$tmp/vp3d.csv" >"$tmp/b"
cmp -s "$tmp/a" "$tmp/b" && ok || bad "SVC MSI differs between the methods"

expect 2 "not paper or vp3d" -- $M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method bogus --out "$tmp/x.csv"
expect 2 "needs --engine fixed" -- $M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --engine double --out "$tmp/x.csv"
expect 2 "vv-scale does not apply" -- $M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --vv-scale projected --out "$tmp/x.csv"
# the photograph (a man and a tripod on a lawn, buildings behind him, taken
# upright): an estimate near upright in every frame
grep -q "vp3d (3D), 30 of 30 frames with an estimate" "$tmp/sum" && ok || bad "summary: $(cat "$tmp/sum")"
awk -F, 'NR>1 { d = $2 - 90; if (d < 0) d = -d; p = $15; if (p < 0) p = -p;
         if (d > 2 || p > 3 || $5 == "") exit 1 }' "$tmp/vp3d.csv" && ok ||
    bad "photograph: theta_vv / pitch / msi_svcvv: $(sed -n 100p "$tmp/vp3d.csv")"
# horizontal stripes have no verticals: no estimate in any frame, said in
# the summary, SVC-VV n/a throughout
ffmpeg -loglevel error -y -f lavfi -i "nullsrc=s=320x240:r=10:d=3,format=gray,geq=lum='if(lt(mod(Y\,24)\,12)\,200\,50)'" \
    -f yuv4mpegpipe -pix_fmt gray "$tmp/h.y4m" && ok || bad "ffmpeg horizontal stripes"
$M --imu "$tmp/imu.csv" --video "$tmp/h.y4m" --vvp-method vp3d --out "$tmp/h.csv" >"$tmp/sumh" 2>&1 && ok || bad "stripes run"
grep -q "vp3d (3D), 0 of 30 frames with an estimate" "$tmp/sumh" && ok || bad "summary: $(cat "$tmp/sumh")"
grep -q "vp3d found no reliable verticals" "$tmp/sumh" && ok || bad "n/a reason: $(cat "$tmp/sumh")"
awk -F, 'NR>1 && ($5 != "" || $2 != 90) {exit 1}' "$tmp/h.csv" && ok || bad "msi_svcvv reported without an estimate"
# vertical stripes turned 0.2 rad clockwise by ffmpeg (the camera rolled
# 11.46 deg to its left: theta 78.54, pitch 0): an estimate in every frame
ffmpeg -loglevel error -y -f lavfi -i "nullsrc=s=400x300:r=10:d=3,format=gray,geq=lum='if(lt(mod(X\,40)\,20)\,200\,50)'" \
    -vf "rotate=0.2:fillcolor=gray,crop=320:240" -f yuv4mpegpipe -pix_fmt gray "$tmp/s.y4m" && ok || bad "ffmpeg stripes"
$M --imu "$tmp/imu.csv" --video "$tmp/s.y4m" --vvp-method vp3d --out "$tmp/s.csv" >"$tmp/sums" 2>&1 && ok || bad "stripes run"
grep -q "vp3d (3D), 30 of 30 frames with an estimate" "$tmp/sums" && ok || bad "stripes summary: $(cat "$tmp/sums")"
awk -F, 'NR>1 { d = $2 - 78.54; if (d < 0) d = -d; p = $15; if (p < 0) p = -p;
         if (d > 1.5 || p > 0.5 || $17 < 0.9 || $5 == "") exit 1 }' "$tmp/s.csv" && ok ||
    bad "stripes: theta_vv / pitch / conf / msi_svcvv: $(sed -n 100p "$tmp/s.csv")"
# --camera-intrinsics: the default's own values give the same output, and no
# field-of-view warning (which the run without them prints)
grep -q "60 deg horizontal field of view is assumed" "$tmp/sum" && ok || bad "no field-of-view note: $(cat "$tmp/sum")"
$M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --camera-intrinsics 277.128,277.128,160,120 \
    --out "$tmp/k.csv" >"$tmp/sumk" 2>&1 && ok || bad "intrinsics run: $(cat "$tmp/sumk")"
cmp -s "$tmp/vp3d.csv" "$tmp/k.csv" && ok || bad "default intrinsics differ from none"
grep -q "field of view is assumed" "$tmp/sumk" && bad "field-of-view note with intrinsics" || ok
$M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --camera-intrinsics 200,200,150,110 \
    --out "$tmp/k2.csv" >/dev/null 2>&1 && ok || bad "other intrinsics run"
expect 2 "not fx,fy,cx,cy" -- $M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --camera-intrinsics 200,200,150 --out "$tmp/x.csv"
expect 2 "feeds --vvp-method vp3d" -- $M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --camera-intrinsics 200,200,150,110 --out "$tmp/x.csv"
# --vp3d-decimate: the 320x240 frames' own k is 1, so 1 gives the default's
# bytes; 2 is said in the summary and changes the estimates; paper, 0, 9 and
# a frame too wide for k = 1 are refused
$M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --vp3d-decimate 1 --out "$tmp/d1.csv" \
    >"$tmp/sumd1" 2>&1 && ok || bad "--vp3d-decimate 1 run: $(cat "$tmp/sumd1")"
cmp -s "$tmp/vp3d.csv" "$tmp/d1.csv" && ok || bad "--vp3d-decimate 1 differs from auto at 320 x 240"
grep -q "frames with an estimate (k = 1," "$tmp/sumd1" && ok || bad "k = 1 not in the summary: $(cat "$tmp/sumd1")"
$M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --vp3d-decimate 2 --out "$tmp/d2.csv" \
    >"$tmp/sumd2" 2>&1 && ok || bad "--vp3d-decimate 2 run: $(cat "$tmp/sumd2")"
grep -q "frames with an estimate (k = 2," "$tmp/sumd2" && ok || bad "k = 2 not in the summary: $(cat "$tmp/sumd2")"
cmp -s <(cut -d, -f15 "$tmp/vp3d.csv") <(cut -d, -f15 "$tmp/d2.csv") && bad "--vp3d-decimate 2 changed no pitch" || ok
expect 2 "is vp3d's" -- $M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vp3d-decimate 1 --out "$tmp/x.csv"
expect 2 "not auto or a decimation 1..8" -- $M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --vp3d-decimate 0 --out "$tmp/x.csv"
expect 2 "not auto or a decimation 1..8" -- $M --imu "$tmp/imu.csv" --video "$tmp/v.y4m" --vvp-method vp3d --vp3d-decimate 9 --out "$tmp/x.csv"
ffmpeg -loglevel error -y -f lavfi -i "nullsrc=s=1100x40:r=10:d=1,format=gray" -f yuv4mpegpipe -pix_fmt gray \
    "$tmp/w.y4m" && ok || bad "ffmpeg 1100x40"
expect 3 "does not suit --vp3d-decimate 1" -- $M --imu "$tmp/imu.csv" --video "$tmp/w.y4m" --vvp-method vp3d --vp3d-decimate 1 --out "$tmp/x.csv"
finish test_vp3d_cli
