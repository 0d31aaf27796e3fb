#!/bin/bash
# A ride streamed from ridegen into msisim (ridegen --video - | msisim
# --video -, no video file) gives the same MSI CSV and CAN log as the same
# ride through files; ridegen has the IMU file in place before its first
# frame, and msisim opens a piped video before the IMU (docs/study.md).
cd "$(dirname "$0")/.." || exit 1
. tests/lib.sh
RG=${TOOLS:-build/host}/ridegen
MSISIM=${TOOLS:-build/host}/msisim
[ -x "$MSISIM" ] && [ -x "$RG" ] || make -C . all >/dev/null 2>&1 || bad "make all failed"

for c in LAD WAD; do
    args=(--condition "$c" --minutes 1.5 --drive-minutes 1 --width 160 --height 64 --seed 5)
    f="$tmp/file_$c" s="$tmp/stream_$c"
    "$RG" "${args[@]}" --imu "$f.csv" --video "$f.y4m" 2>/dev/null && ok || bad "$c: ridegen to files"
    "$MSISIM" --imu "$f.csv" --video "$f.y4m" --decimate 1 --out "$f.msi.csv" --candump "$f.can" \
        >/dev/null 2>&1 && ok || bad "$c: msisim on files"
    "$RG" "${args[@]}" --imu "$s.csv" --video - 2>/dev/null |
        "$MSISIM" --imu "$s.csv" --video - --decimate 1 --out "$s.msi.csv" --candump "$s.can" >/dev/null 2>&1
    st=("${PIPESTATUS[@]}")
    [ "${st[0]}" = 0 ] && [ "${st[1]}" = 0 ] && ok || bad "$c: streamed run exit status ${st[*]}"
    [ ! -e "$s.y4m" ] && ok || bad "$c: a video file was written"
    cmp -s "$f.csv" "$s.csv" && ok || bad "$c: IMU CSVs differ"
    cmp -s "$f.msi.csv" "$s.msi.csv" && ok || bad "$c: MSI CSVs differ (streamed vs files)"
    cmp -s "$f.can" "$s.can" && ok || bad "$c: CAN logs differ (streamed vs files)"
    [ "$(wc -l <"$s.msi.csv")" -gt 9000 ] && ok || bad "$c: MSI CSV too short"
done
finish test_stream
