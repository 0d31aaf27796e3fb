#!/usr/bin/env bash
# make bench: realtime factor of msisim (fixed engine: the firmware loop)
# on a 25-minute ride with video at 320x128 and at 1000x400, 30 fps,
# --decimate 2. The IMU is a 25 min LAD ride from ridegen (synthride if
# ridegen is not built); the video frames come from ffmpeg (the CC0
# photograph in tests/data, slowly rotating) through a FIFO, so that
# generating 45,000 frames does not dominate; the figure is msisim's own
# CPU time (user + sys), realtime factor = 1500 s / that time.
set -eu
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
if [ -x build/host/ridegen ]; then
    build/host/ridegen --condition LAD --minutes 25 --no-video --imu "$tmp/imu.csv" 2>/dev/null
    src="ridegen LAD"
else
    build/host/synthride --minutes 25 -o "$tmp/imu.csv"
    src="synthride"
fi
echo "bench_msisim: 25 min ride ($src IMU, 150000 samples), video 30 fps through a FIFO, --decimate 2"
for size in 320x128 1000x400; do
    mkfifo "$tmp/v.y4m"
    ffmpeg -loglevel error -loop 1 -i tests/data/camera_320x240.png -t 1500 -r 30 \
        -vf "scale=${size/x/:},rotate='0.2*sin(2*PI*t/7)':fillcolor=gray" \
        -f yuv4mpegpipe -pix_fmt gray - >"$tmp/v.y4m" &
    ff=$!
    /usr/bin/time -f "%U %S %e" -o "$tmp/time" build/host/msisim --imu "$tmp/imu.csv" \
        --video "$tmp/v.y4m" --decimate 2 --out "$tmp/out.csv" >/dev/null 2>"$tmp/err" || { cat "$tmp/err"; exit 1; }
    wait $ff || true
    rm -f "$tmp/v.y4m"
    read -r u s e <"$tmp/time"
    awk -v u="$u" -v s="$s" -v e="$e" -v sz="$size" 'BEGIN {
        cpu = u + s; printf "  %-9s msisim CPU %6.1f s (wall %6.1f s): realtime factor %.1f\n", sz, cpu, e, 1500 / cpu }'
done
