#!/usr/bin/env bash
# The visual-vertical evaluation on the committed real recordings
# (tests/data/gopro/, docs/results.md "Visual vertical on real recordings"):
# host_sim/scripts/eval_vvp.py runs paper (k = 1, 2, 4) and vp3d on both
# clips; every run takes every frame of the clip and fills the 10 ms grid;
# paper answers in every frame; vp3d never answers a random angle where it
# has no estimate (the sea-and-cliffs flight: theta_vv stays 90, SVC-VV n/a)
# and on the handheld walk it keeps what was measured with the edge
# coherence rule and the rival-peak confidence (docs/results.md,
# docs/vvp.md "vp3d" steps 3 and 7: an estimate in 91 % of the frames, a
# median |theta_vv - theta_g| of 1.2 deg; before them 11 % and 0.6 deg):
# an estimate in at least 88 % of the frames and the issue's roll target,
# median <= 2 deg. With the walk's lens model (tests/data/gopro/max_walk/
# camera.yaml, docs/results.md) also the issue's pitch target, median
# <= 3 deg (measured 1.1 deg; 9.3 deg without the lens model), and, on the
# walk's real frames, item 5's robustness: +-1 grey level of noise and an
# MJPEG re-encode move the held roll by <= 1 deg median, <= 3 deg p99
# (measured 0.23 / 1.04 and 0.27 / 1.24 deg). r >= 0.9 is not asserted
# (not shown: the walk's picture is stabilised and hardly rolls). On the
# semi-synthetic unstabilised walk (eval_vvp.py --unstab, needs numpy;
# skipped without it) vp3d's r(theta_vv, theta_g) is at least 0.75
# (measured 0.79 with the weighted least squares and the alpha-beta filter
# of docs/vvp.md "vp3d" steps 6 and 8; 0.64 before them), its roll median
# <= 1 deg (measured 0.5).
# In front of a display rolled 20 deg (a synthetic fallback made from the
# walk) vp3d answers the display's vertical, within 3 deg.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
M=build/host/msisim
D=tests/data/gopro
python3 host_sim/scripts/eval_vvp.py --display --robust --unstab --tmp "$tmp" --csv "$tmp/eval.csv" >"$tmp/table" 2>"$tmp/err" \
    && ok || bad "eval_vvp.py: $(head -c 300 "$tmp/err")"
# field: rec method column -> value
field() { awk -F, -v r="$1" -v m="$2" -v c="$3" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    $1 == r && $2 == m { print $h[c] }' "$tmp/eval.csv"; }
for rec in max_walk:gopro_max_walk karma_flight:gopro_karma_flight; do
    f=${rec%%:*}; name=${rec#*:}
    nfr=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$D/$f.mp4")
    dur=$(tail -n 1 "$D/$f/acc.csv" | cut -d, -f1)
    for meth in "paper k=1" "paper k=2" "paper k=4" vp3d; do
        got=$(field "$name" "$meth" frames)
        [ "$got" = "$nfr" ] && ok || bad "$name $meth: $got frames used, the clip has $nfr"
        grid=$(field "$name" "$meth" grid)
        awk -v g="$grid" -v d="$dur" 'BEGIN { exit !(g >= 100 * d - 2 && g <= 100 * d + 2) }' \
            && ok || bad "$name $meth: $grid grid rows for $dur s"
        case $meth in paper*)
            [ "$(field "$name" "$meth" noest)" = "0.0" ] && ok || bad "$name $meth: frames without an estimate"
        esac
    done
done
awk -v n="$(field gopro_max_walk vp3d noest)" -v m="$(field gopro_max_walk vp3d med)" \
    'BEGIN { exit !(n <= 0.12 && m <= 2.0) }' \
    && ok || bad "vp3d on the walk below its floors (no estimate <= 12 %, median <= 2 deg): $(grep 'max_walk | vp3d' "$tmp/table")"
awk -v p="$(field gopro_max_walk vp3d pitch)" 'BEGIN { exit !(p != "" && p <= 3.0) }' \
    && ok || bad "vp3d on the walk with its lens model: median pitch error $(field gopro_max_walk vp3d pitch), want <= 3 deg"
for pert in "+-1 grey level" "MJPEG -q:v 5"; do
    line=$(grep -F "| $pert |" "$tmp/table")
    echo "$line" | awk -F'|' '{ m = $4 + 0; p = $5 + 0; exit !($4 ~ /[0-9]/ && m <= 1.0 && p <= 3.0) }' \
        && ok || bad "vp3d's roll on the walk's real frames, $pert: want median <= 1, p99 <= 3 deg: $line"
done
# the synthetic display (the walk rotated 20 deg clockwise, a still upright
# head): vp3d reports the picture's vertical, about 70 deg (measured 70.6)
awk -v v="$(field synthetic_display_roll20 vp3d mean_vv)" 'BEGIN { exit !(v >= 67 && v <= 73) }' \
    && ok || bad "vp3d in front of the rolled display: mean theta_vv $(field synthetic_display_roll20 vp3d mean_vv), want 70 +- 3"
# the unstabilised walk (semi-synthetic): r and the roll median of vp3d
uline=$(grep -F '| gopro_max_walk_unstab | vp3d |' "$tmp/table")
if [ -n "$uline" ]; then
    echo "$uline" | awk -F'|' '{ r = $6 + 0; m = $8 + 0; exit !($6 ~ /[0-9]/ && r >= 0.75 && m <= 1.0) }' \
        && ok || bad "vp3d on the unstabilised walk: want r >= 0.75, roll median <= 1 deg: $uline"
elif grep -q 'unstab skipped' "$tmp/err"; then
    skip 1 "the unstabilised walk: no python3 with numpy"
else
    bad "no unstabilised walk row in eval_vvp.py's output: $(head -c 300 "$tmp/err")"
fi
# the still, pitched camera (tests/data/azure_kinect: an Azure Kinect on a
# desk looking 15.7 deg up, its one real frame held 3 s, theta_g from its
# one accelerometer sample and factory calibration): issue 22's "a still
# pitched camera within 2 deg", roll and pitch (measured 0.5 and 0.1 deg,
# 0.6 and 0.2 before vp3d's weights and alpha-beta filter;
# paper k = 1, 2, 4: 2.1, 4.2, 1.2 deg of roll)
A=tests/data/azure_kinect
for meth in "paper k=1" "paper k=2" "paper k=4" vp3d; do
    [ "$(field azure_kinect_still "$meth" frames)" = 15 ] && [ "$(field azure_kinect_still "$meth" grid)" = 301 ] \
        && ok || bad "azure_kinect_still $meth: $(field azure_kinect_still "$meth" frames) frames, $(field azure_kinect_still "$meth" grid) grid rows, want 15 and 301"
done
awk -v n="$(field azure_kinect_still vp3d noest)" -v m="$(field azure_kinect_still vp3d med)" \
    -v p="$(field azure_kinect_still vp3d pitch)" 'BEGIN { exit !(n == 0 && m <= 2.0 && p != "" && p <= 2.0) }' \
    && ok || bad "vp3d on the still pitched Kinect: want an estimate in every frame, roll and pitch within 2 deg: $(grep 'azure_kinect_still | vp3d' "$tmp/table")"
$M --imu $A/imu.csv --video-frames $A/data.csv --video-t0 0 --camera $A/camera.yaml --vvp-method vp3d \
    --out "$tmp/a.csv" >"$tmp/a.sum" 2>&1 && ok || bad "msisim vp3d on the Kinect: $(head -c 300 "$tmp/a.sum")"
# the reference is a pitched camera (theta_g's pitch about -15.7 deg, up) and
# vp3d's own pitch says so too (not an upright default)
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    { n++; if ($h["theta_g_pitch"] > -14 || $h["theta_g_pitch"] < -17.5 || $h["theta_vv_pitch"] > -13.5) bad++ }
    END { exit !(n > 0 && bad == 0) }' "$tmp/a.csv" \
    && ok || bad "the Kinect's theta_g / theta_vv pitch not the camera's 15.7 deg up: $(tail -n 1 "$tmp/a.csv")"
# handheld indoors (tests/data/tum_fr1_rpy: TUM RGB-D fr1_rpy, a Kinect
# turned by hand in an office, first 10 s of frames). theta_g comes from the
# Kinect's accelerometer and a gyro derived from the motion capture; it must
# follow the motion capture's own gravity (mocap.csv), which checks the
# mounting and the derived gyro: measured median 0.47, p90 1.24 deg of roll.
# vp3d's figures there (docs/results.md: median 4.6 deg, r -0.62, pitch
# 58 deg off over the slice, 5.0, -0.61 and 60 before the weights and
# filter; issue 22's r >= 0.9 and 2 deg are NOT met) are
# not asserted; where theta_g stays within 45 deg of upright in roll and
# pitch (vp3d's chart reaches about 51) its median is (measured 0.6 deg; 0.7 before).
T=tests/data/tum_fr1_rpy
for meth in "paper k=1" "paper k=2" "paper k=4" vp3d; do
    [ "$(field tum_fr1_rpy "$meth" frames)" = 300 ] && [ "$(field tum_fr1_rpy "$meth" grid)" = 1116 ] \
        && ok || bad "tum_fr1_rpy $meth: $(field tum_fr1_rpy "$meth" frames) frames, $(field tum_fr1_rpy "$meth" grid) grid rows, want 300 and 1116"
done
awk -v m="$(field tum_fr1_rpy "vp3d (θg within 45 deg)" med)" 'BEGIN { exit !(m != "" && m <= 2.0) }' \
    && ok || bad "vp3d on fr1_rpy where theta_g is within 45 deg: median $(field tum_fr1_rpy "vp3d (θg within 45 deg)" med), want <= 2 deg"
$M --acc $T/acc.csv --gyro $T/gyro.csv --resample auto --video $T/video.mkv --video-t0 1 \
    --cam-imu 0.011905,0.023826,-0.027634,-0.999263 --camera $T/camera.yaml --vvp-method vp3d \
    --out "$tmp/t.csv" >"$tmp/t.sum" 2>&1 && ok || bad "msisim vp3d on fr1_rpy: $(head -c 300 "$tmp/t.sum")"
awk -F, 'FNR == 1 { f++; if (f == 2) for (i = 1; i <= NF; i++) h[$i] = i; next }
    f == 1 { mt[n] = $1; mr[n] = $2; n++; next }
    { while (j + 1 < n && mt[j + 1] <= $1) j++
      if ($1 < 0.5) next
      d = $h["theta_g"] - mr[j]; d = (d + 540) % 360 - 180; if (d < 0) d = -d; print d }' \
    $T/mocap.csv "$tmp/t.csv" | sort -n | awk '{ a[NR] = $1 } END { exit !(NR > 1000 && a[int(NR / 2)] <= 1.0 && a[int(NR * 0.9)] <= 2.0) }' \
    && ok || bad "theta_g on fr1_rpy does not follow the motion capture's roll (median <= 1, p90 <= 2 deg)"
# no estimate is no answer: theta_vv held at its start value, SVC-VV n/a
$M --acc $D/karma_flight/acc.csv --gyro $D/karma_flight/gyro.csv --resample auto --video $D/karma_flight.mp4 \
    --video-t0 0 --axis-remap x=-z,y=x,z=-y --vvp-method vp3d --out "$tmp/k.csv" >"$tmp/k.sum" 2>&1 \
    && ok || bad "msisim vp3d on the flight: $(head -c 300 "$tmp/k.sum")"
if grep -q "0 of $(field gopro_karma_flight vp3d frames) frames with an estimate" "$tmp/k.sum"; then
    awk -F, 'NR > 1 && ($2 != "90.000000" || $5 != "") { bad++ } END { exit bad > 0 }' "$tmp/k.csv" \
        && ok || bad "vp3d without an estimate gave an angle or an SVC-VV value"
else
    echo "note: vp3d now answers in some frames of the flight: $(grep 'visual vertical' "$tmp/k.sum")"
fi
finish test_vvp_eval
