#!/usr/bin/env bash
# msisim --video: Y4M from ffmpeg (a real photograph, tests/data, CC0) read
# from a file and from a pipe give the same output; the 30 Hz theta_vv is
# held from each frame's time stamp until the next (ZOH); bad and oversized
# videos are rejected with the frame named and exit status 3.
set -u
cd "$(dirname "$0")/.."
M=${TOOLS:-build/host}/msisim; S=${TOOLS:-build/host}/synthride
. tests/lib.sh

$S --minutes 0.1 --seed 3 -o "$tmp/imu.csv"     # 6 s of IMU at 100 Hz
IMG=tests/data/camera_320x240.png
# a 2 s, 30 fps video of the photograph, 4:2:0 (full range, so its luma
# equals the gray bytes) and mono
ffmpeg -loglevel error -loop 1 -i $IMG -t 2 -r 30 -f yuv4mpegpipe -pix_fmt yuvj420p "$tmp/v420.y4m" && ok || bad "ffmpeg 420"
ffmpeg -loglevel error -loop 1 -i $IMG -t 2 -r 30 -f yuv4mpegpipe -pix_fmt gray "$tmp/vgray.y4m" && ok || bad "ffmpeg gray"

$M --imu "$tmp/imu.csv" --video "$tmp/v420.y4m" --decimate 2 --out "$tmp/file.csv" >"$tmp/sum" 2>&1 && ok || bad "file run: $(cat "$tmp/sum")"
grep -q '60 frames of 320 x 240 at 30.000 fps' "$tmp/sum" && ok || bad "summary: $(cat "$tmp/sum")"
ffmpeg -loglevel error -loop 1 -i $IMG -t 2 -r 30 -f yuv4mpegpipe -pix_fmt yuvj420p - |
    $M --imu "$tmp/imu.csv" --video - --decimate 2 --out "$tmp/pipe.csv" >/dev/null 2>&1 && ok || bad "pipe run"
cmp -s "$tmp/file.csv" "$tmp/pipe.csv" && ok || bad "pipe and file outputs differ"
$M --imu "$tmp/imu.csv" --video "$tmp/vgray.y4m" --decimate 2 --out "$tmp/gray.csv" >/dev/null 2>&1
cmp -s "$tmp/file.csv" "$tmp/gray.csv" && ok || bad "mono and 4:2:0 luma give different theta_vv"
# the photograph has edges: theta_vv leaves 90 and stays within the 30..150 window
awk -F, 'NR>1 && ($2<30 || $2>150) {exit 1}' "$tmp/file.csv" && ok || bad "theta_vv outside 30..150"
awk -F, 'NR>1 && $2!=90 {n++} END {exit !(n>100)}' "$tmp/file.csv" && ok || bad "theta_vv never left 90"
# the video ends at 2 s: later rows hold the last value, with a warning
grep -q 'video ended' "$tmp/sum" && ok || bad "no warning about the short video"
awk -F, 'NR>1 && $1>=2.0 {if (v=="") v=$2; else if ($2!=v) exit 1} END {exit v==""}' "$tmp/file.csv" && ok || bad "theta_vv not held after the video"

# zero-order hold: frames alternate between the photo and its mirror image,
# so every frame changes theta_vv; changes must happen exactly at the first
# IMU row with t >= i/30: t = 0.04, 0.07, 0.10, 0.14, ...
ffmpeg -loglevel error -loop 1 -i $IMG -t 0.5 -r 30 -vf "hflip=enable='mod(n,2)'" -f yuv4mpegpipe -pix_fmt gray "$tmp/alt.y4m"
$M --imu "$tmp/imu.csv" --video "$tmp/alt.y4m" --decimate 1 --out "$tmp/alt.csv" >/dev/null 2>&1
awk -F, 'NR>2 && $2!=p {printf "%.2f\n", $1} {p=$2}' "$tmp/alt.csv" | head -n 6 | tr '\n' ' ' >"$tmp/changes"
[ "$(cat "$tmp/changes")" = "0.04 0.07 0.10 0.14 0.17 0.20 " ] && ok || bad "ZOH change times: $(cat "$tmp/changes")"
# --video-t0 shifts the frames: frame 1 at 0.5 + 1/30
$M --imu "$tmp/imu.csv" --video "$tmp/alt.y4m" --decimate 1 --video-t0 0.5 --out "$tmp/alt0.csv" >/dev/null 2>&1
awk -F, 'NR>1 && $1<0.5 && $2!=90 {exit 1}' "$tmp/alt0.csv" && ok || bad "theta_vv before the first frame is not 90"
awk -F, 'NR>2 && $2!=p {printf "%.2f\n", $1} {p=$2}' "$tmp/alt0.csv" | head -n 2 | tr '\n' ' ' >"$tmp/changes"
[ "$(cat "$tmp/changes")" = "0.50 0.54 " ] && ok || bad "t0 change times: $(cat "$tmp/changes")"

# the double engine uses the double VVP: same theta_vv within 0.05 deg
$M --imu "$tmp/imu.csv" --video "$tmp/v420.y4m" --decimate 2 --engine double --out "$tmp/dbl.csv" >/dev/null 2>&1
paste -d, "$tmp/file.csv" "$tmp/dbl.csv" | awk -F, -v o="$(head -n 1 "$tmp/file.csv" | awk -F, '{print NF}')" 'NR>1 {d=$2-$(o+2); if(d<0)d=-d; if(d>m)m=d} END {exit !(m<=0.05)}' && ok || bad "fixed vs double theta_vv"

# bad videos: exit 3, frame named, no output left
head -c $(( $(stat -c %s "$tmp/vgray.y4m") - 5000 )) "$tmp/vgray.y4m" >"$tmp/trunc.y4m"
expect 3 'frame 5[0-9]: truncated' -- $M --imu "$tmp/imu.csv" --video "$tmp/trunc.y4m" --out "$tmp/t.csv"
[ ! -e "$tmp/t.csv" ] && [ ! -e "$tmp/t.csv.partial" ] && ok || bad "output left after a truncated video"
cat "$tmp/trunc.y4m" | { $M --imu "$tmp/imu.csv" --video - >/dev/null 2>"$tmp/err"; echo $? >"$tmp/rc"; }
[ "$(cat "$tmp/rc")" = 3 ] && grep -q '<stdin>: frame' "$tmp/err" && ok || bad "truncated stdin: rc $(cat "$tmp/rc") $(cat "$tmp/err")"
{ head -c 100 "$tmp/vgray.y4m" | head -n 1; printf 'FRAMX\n'; } >"$tmp/marker.y4m"
expect 3 'frame 0: expected FRAME' -- $M --imu "$tmp/imu.csv" --video "$tmp/marker.y4m"
printf 'YUV4MPEG2 W320 H240 F30:0 Cmono\n' >"$tmp/rate.y4m"
expect 3 'frame rate' -- $M --imu "$tmp/imu.csv" --video "$tmp/rate.y4m"
printf 'YUV4MPEG2 W320 H240 F30:1 C420p10\n' >"$tmp/deep.y4m"
expect 3 'unsupported colour space' -- $M --imu "$tmp/imu.csv" --video "$tmp/deep.y4m"
printf 'YUV4MPEG2 W4000 H240 F30:1 Cmono\n' >"$tmp/wide.y4m"
expect 3 'exceeds the maximum' -- $M --imu "$tmp/imu.csv" --video "$tmp/wide.y4m"
printf 'YUV4MPEG2 W20 H20 F30:1 Cmono\n' >"$tmp/tiny.y4m"
expect 3 'too small for --decimate 8' -- $M --imu "$tmp/imu.csv" --video "$tmp/tiny.y4m" --decimate 8
expect 3 'cannot open' -- $M --imu "$tmp/imu.csv" --video "$tmp/none.y4m"
expect 2 'decimate' -- $M --imu "$tmp/imu.csv" --video "$tmp/v420.y4m" --decimate 9
expect 2 'vvp-border' -- $M --imu "$tmp/imu.csv" --video "$tmp/v420.y4m" --vvp-border wrap

finish test_video_cli
