#!/usr/bin/env bash
# libsvcvv against msisim (issue 14; docs/interfaces.md section 7): the
# shared library, driven through its exported C API by tests/svcvv_drive.c,
# gives every output column of `msisim --out --out-format exact` byte for
# byte, on the third-party x-io Fusion recording (99.8 Hz with jitter: the
# resampler's path) and on a ridegen ride with video, with each engine and
# with each model and VVP option; streaming steps equal msisim's
# --resample off; copied frames equal frames kept in place; --vvp-method vp3d
# with its three columns more.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
B=${TOOLS:-build/host}
M=$B/msisim; D=$B/tests/svcvv_drive

same() { # NAME, then the msisim arguments, --, then the driver's
    local name=$1; shift
    local m=() d=()
    while [ "$1" != -- ]; do m+=("$1"); shift; done; shift
    d=("$@")
    if ! $M "${m[@]}" --out "$tmp/m.csv" --out-format exact >/dev/null 2>"$tmp/merr"; then
        bad "$name: msisim failed: $(head -c 300 "$tmp/merr")"; return
    fi
    if ! $D "${d[@]}" >"$tmp/l.csv" 2>"$tmp/lerr"; then
        bad "$name: svcvv_drive failed: $(head -c 300 "$tmp/lerr")"; return
    fi
    if cmp -s "$tmp/m.csv" "$tmp/l.csv"; then
        ok
    else
        bad "$name: differs from msisim: $(diff "$tmp/m.csv" "$tmp/l.csv" | head -3)"
    fi
}

F=tests/data/fusion_sensor_data_slice.csv
FO=(--imu-col 't=Time (s)' --imu-col 'ax=Accelerometer X (g)' --imu-col 'ay=Accelerometer Y (g)'
    --imu-col 'az=Accelerometer Z (g)' --imu-col 'wx=Gyroscope X (deg/s)'
    --imu-col 'wy=Gyroscope Y (deg/s)' --imu-col 'wz=Gyroscope Z (deg/s)'
    --acc-unit g --gyro-unit dps --axis-remap x=x,y=z,z=-y)
FD=(); for ((i = 0; i < ${#FO[@]}; i += 2)); do FD+=(--imu-opt "${FO[i]#--}=${FO[i+1]}"); done
for e in fixed double; do
    same "fusion $e" --imu $F "${FO[@]}" --engine $e -- "${FD[@]}" $F engine=$e
    same "fusion $e upright" --imu $F "${FO[@]}" --engine $e --no-camera-vv upright -- \
        "${FD[@]}" $F engine=$e no-camera-vv=upright
    same "fusion $e streaming" --imu $F "${FO[@]}" --engine $e --resample off -- \
        --step "${FD[@]}" $F engine=$e
done
[ "$(wc -l <"$tmp/l.csv")" = 6001 ] && ok || bad "fusion streaming: $(wc -l <"$tmp/l.csv") lines"

$B/ridegen --condition LAD --minutes 0.3 --seed 3 --width 160 --height 64 --imu "$tmp/r.csv" \
    --video "$tmp/r.y4m" >/dev/null 2>&1 && ok || bad ridegen
R=(--imu "$tmp/r.csv" --video "$tmp/r.y4m")
for e in fixed double; do
    same "ride $e" "${R[@]}" --engine $e -- "$tmp/r.csv" "$tmp/r.y4m" engine=$e
    same "ride $e copied frames" "${R[@]}" --engine $e -- --copy "$tmp/r.csv" "$tmp/r.y4m" engine=$e
    same "ride $e streaming" "${R[@]}" --engine $e --resample off -- --step "$tmp/r.csv" "$tmp/r.y4m" engine=$e
    same "ride $e decimate 1 reflect101" "${R[@]}" --engine $e --decimate 1 --vvp-border reflect101 -- \
        "$tmp/r.csv" "$tmp/r.y4m" engine=$e decimate=1 vvp-border=reflect101
    same "ride $e model options" "${R[@]}" --engine $e --hill-n 1 --cf-gain 0.05 --vv-scale projected -- \
        "$tmp/r.csv" "$tmp/r.y4m" engine=$e hill-n=1 cf-gain=0.05 vv-scale=projected
    same "ride $e k-vc k-vvc" "${R[@]}" --engine $e --k-vc 1.5 --k-vvc 3.5 -- \
        "$tmp/r.csv" "$tmp/r.y4m" engine=$e k-vc=1.5 k-vvc=3.5
    same "ride $e gyro-only" "${R[@]}" --engine $e --gravity gyro-only -- \
        "$tmp/r.csv" "$tmp/r.y4m" engine=$e gravity=gyro-only
    same "ride $e scharr floor" "${R[@]}" --engine $e --vvp-kernel scharr --vvp-bins floor -- \
        "$tmp/r.csv" "$tmp/r.y4m" engine=$e vvp-kernel=scharr vvp-bins=floor
    same "ride $e scharr k=4" "${R[@]}" --engine $e --vvp-kernel scharr --decimate 4 -- \
        "$tmp/r.csv" "$tmp/r.y4m" engine=$e vvp-kernel=scharr decimate=4
done
# the ride has a camera, so SVC-VV is available after the first frame: the
# comparison above covered numbers, not only empty fields
awk -F, 'NR > 2 && $5 != "" {n++} END {exit !(n > 1000)}' "$tmp/l.csv" && ok || bad "ride: SVC-VV values missing"

# --vvp-method vp3d (issue 22): the 14 columns and the three more
# (theta_vv_pitch, theta_g_pitch, vv_conf: svcvv_xrows, svcvv_step_x), batch,
# copied frames, streaming, and with camera intrinsics, on a ride whose
# 320x240 frames give vp3d estimates
$B/ridegen --condition LAD --minutes 0.2 --seed 3 --width 320 --height 240 --imu "$tmp/p.csv" \
    --video "$tmp/p.y4m" >/dev/null 2>&1 && ok || bad "ridegen 320x240"
P=(--imu "$tmp/p.csv" --video "$tmp/p.y4m")
same "vp3d" "${P[@]}" --vvp-method vp3d -- "$tmp/p.csv" "$tmp/p.y4m" vvp-method=vp3d
head -1 "$tmp/l.csv" | awk -F, '{exit !(NF == 17 && $15 == "theta_vv_pitch" && $17 == "vv_conf")}' &&
    ok || bad "vp3d: header $(head -1 "$tmp/l.csv")"
# the three columns carry values (an estimate in most rows), not zeros
awk -F, 'NR > 1 && $17 > 0.1 && $15 != 0 {n++} END {exit !(n > NR / 2)}' "$tmp/l.csv" &&
    ok || bad "vp3d: vv_conf / theta_vv_pitch empty"
same "vp3d copied frames" "${P[@]}" --vvp-method vp3d -- --copy "$tmp/p.csv" "$tmp/p.y4m" vvp-method=vp3d
same "vp3d streaming" "${P[@]}" --vvp-method vp3d --resample off -- \
    --step "$tmp/p.csv" "$tmp/p.y4m" vvp-method=vp3d
same "vp3d intrinsics" "${P[@]}" --vvp-method vp3d --camera-intrinsics 300.5,310.25,161,118.75 -- \
    "$tmp/p.csv" "$tmp/p.y4m" vvp-method=vp3d camera-intrinsics=300.5,310.25,161,118.75
cp "$tmp/l.csv" "$tmp/lk.csv"
same "vp3d decimate 2" "${P[@]}" --vvp-method vp3d --vp3d-decimate 2 -- \
    "$tmp/p.csv" "$tmp/p.y4m" vvp-method=vp3d vp3d-decimate=2
same "vp3d model options" "${P[@]}" --vvp-method vp3d --hill-n 1 --cf-gain 0.05 -- \
    "$tmp/p.csv" "$tmp/p.y4m" vvp-method=vp3d hill-n=1 cf-gain=0.05
# the intrinsics reach vp3d (another focal length, another pitch)
cmp -s <(cut -d, -f15 "$tmp/lk.csv") <(cut -d, -f15 "$tmp/l.csv") && bad "camera-intrinsics changed nothing" || ok
same "paper method" "${P[@]}" --vvp-method paper -- "$tmp/p.csv" "$tmp/p.y4m" vvp-method=paper
head -1 "$tmp/l.csv" | awk -F, '{exit NF != 14}' && ok || bad "paper: not 14 columns"
# msisim's refusals, as run errors
for bad_opts in "engine=double" "vv-scale=projected"; do
    if $D "$tmp/p.csv" "$tmp/p.y4m" vvp-method=vp3d $bad_opts >/dev/null 2>"$tmp/e"; then
        bad "vp3d with $bad_opts accepted"
    else
        grep -q "vvp-method vp3d" "$tmp/e" && ok || bad "vp3d with $bad_opts: $(cat "$tmp/e")"
    fi
done
if $D "$tmp/p.csv" "$tmp/p.y4m" vp3d-decimate=1 >/dev/null 2>"$tmp/e"; then
    bad "vp3d-decimate without vp3d accepted"
else
    grep -q "vp3d-decimate is vp3d's" "$tmp/e" && ok || bad "vp3d-decimate alone: $(cat "$tmp/e")"
fi
if $D "$tmp/p.csv" "$tmp/p.y4m" camera-intrinsics=300,300,160,120 >/dev/null 2>"$tmp/e"; then
    bad "camera-intrinsics without vp3d accepted"
else
    grep -q "feeds vvp-method vp3d" "$tmp/e" && ok || bad "camera-intrinsics alone: $(cat "$tmp/e")"
fi
if $D "$tmp/p.csv" "$tmp/p.y4m" camera-intrinsics=0,1,2,3 >/dev/null 2>"$tmp/e"; then
    bad "camera-intrinsics 0,1,2,3 accepted"
else
    grep -q "camera-intrinsics: .0,1,2,3. is not fx,fy,cx,cy" "$tmp/e" && ok || bad "camera-intrinsics 0,1,2,3: $(cat "$tmp/e")"
fi

# the library exports its API and nothing else
nm -D --defined-only $B/libsvcvv.so | awk '$2 == "T" && $3 !~ /^svcvv_/ {print; bad=1} END {exit bad}' \
    && ok || bad "libsvcvv.so exports symbols outside svcvv_*"
finish test_svcvv
