#!/usr/bin/env bash
# ridegen's realism options (issue 26; docs/scene.md "Head motion by
# condition", "IMU model"): --realism none is the ride before the options
# bit for bit (and the default); --realism paper is --head-motion paper
# --imu-model icm20948; the ICM-20948's readings are whole LSBs at +-4 g
# and +-500 dps; the paper WAD ride starts upright (no "from upright"
# warning from msisim) and reaches the tablet posture; --room and
# --room-clutter; bad words exit 2.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
RG=${TOOLS:-build/host}/ridegen
MS=${TOOLS:-build/host}/msisim
[ -x "$RG" ] && [ -x "$MS" ] || make -C . all >/dev/null 2>&1 || bad "make all failed"

expect 2 "--realism must be none or paper" -- "$RG" --condition LAD --imu "$tmp/x.csv" --realism full
expect 2 "--head-motion must be basic or paper" -- "$RG" --condition LAD --imu "$tmp/x.csv" --head-motion x
expect 2 "--imu-model must be basic" -- "$RG" --condition LAD --imu "$tmp/x.csv" --imu-model mpu
[ -e "$tmp/x.csv" ] && bad "a usage error wrote the IMU file" || ok

a=(--condition WAD --minutes 0.2 --seed 3 --participant 5 --no-video)
"$RG" "${a[@]}" --imu "$tmp/def.csv" 2>/dev/null && ok || bad "default ride"
"$RG" "${a[@]}" --realism none --imu "$tmp/none.csv" 2>/dev/null && ok || bad "--realism none"
"$RG" "${a[@]}" --head-motion basic --imu-model basic --imu "$tmp/basic.csv" 2>/dev/null && ok || bad "basic parts"
cmp -s "$tmp/def.csv" "$tmp/none.csv" && cmp -s "$tmp/def.csv" "$tmp/basic.csv" && ok ||
    bad "--realism none or the basic parts differ from the default"
# the same ride from ridegen before the options existed (commit fbce4f6)
[ "$(sha256sum <"$tmp/none.csv" | cut -c1-64)" = 077352ca63e0d9c7f5276a3fdb57856383c795ceb88e1495f59d39e2c90899de ] &&
    ok || bad "--realism none is not the ride of before the options"
# and with video: none = default, frames included
v=(--condition LAD --minutes 0.05 --seed 4 --width 48 --height 24)
"$RG" "${v[@]}" --imu "$tmp/v1.csv" --video "$tmp/v1.y4m" 2>/dev/null &&
    "$RG" "${v[@]}" --realism none --imu "$tmp/v2.csv" --video "$tmp/v2.y4m" 2>/dev/null && ok || bad "video rides"
cmp -s "$tmp/v1.y4m" "$tmp/v2.y4m" && cmp -s "$tmp/v1.csv" "$tmp/v2.csv" && ok || bad "--realism none video differs"

# --room (docs/scene.md "The perspective room"): flat is today's frames, paper
# the perspective room, part of --realism paper only (not of --content paper)
expect 2 "--room must be flat or paper" -- "$RG" --condition LAD --imu "$tmp/x.csv" --room 3d
"$RG" "${v[@]}" --room flat --imu "$tmp/v3.csv" --video "$tmp/v3.y4m" 2>/dev/null && ok || bad "--room flat"
cmp -s "$tmp/v1.y4m" "$tmp/v3.y4m" && ok || bad "--room flat is not the default's frames"
"$RG" "${v[@]}" --content paper --imu "$tmp/v4.csv" --video "$tmp/v4.y4m" 2>/dev/null &&
    "$RG" "${v[@]}" --content paper --room flat --imu "$tmp/v5.csv" --video "$tmp/v5.y4m" 2>/dev/null &&
    cmp -s "$tmp/v4.y4m" "$tmp/v5.y4m" && ok || bad "--content paper is not on the flat room"
for c in LAD WAD; do
    r=(--condition $c --minutes 0.05 --seed 4 --width 64 --height 32 --realism paper)
    "$RG" "${r[@]}" --imu "$tmp/r1.csv" --video "$tmp/r1.y4m" 2>/dev/null &&
        "$RG" "${r[@]}" --room paper --imu "$tmp/r2.csv" --video "$tmp/r2.y4m" 2>/dev/null &&
        "$RG" "${r[@]}" --room flat --imu "$tmp/r3.csv" --video "$tmp/r3.y4m" 2>/dev/null && ok ||
        bad "$c --realism paper with --room"
    cmp -s "$tmp/r1.y4m" "$tmp/r2.y4m" && ok || bad "$c: --realism paper is not on --room paper (or not deterministic)"
    cmp -s "$tmp/r1.y4m" "$tmp/r3.y4m" && bad "$c: --room flat changed nothing under --realism paper" || ok
    cmp -s "$tmp/r1.csv" "$tmp/r3.csv" && ok || bad "$c: --room changed the IMU"
    # --room-clutter (docs/scene.md "Clutter in the perspective room"): the
    # preset's value is PAPER_ROOM_CLUTTER (1), 0 is the bare perspective
    # room; the flat room has none; the IMU never changes
    "$RG" "${r[@]}" --room-clutter 1 --imu "$tmp/c2.csv" --video "$tmp/c2.y4m" 2>/dev/null &&
        "$RG" "${r[@]}" --room-clutter 0 --imu "$tmp/c0.csv" --video "$tmp/c0.y4m" 2>/dev/null &&
        "$RG" "${r[@]}" --room flat --room-clutter 4 --imu "$tmp/c4.csv" --video "$tmp/c4.y4m" 2>/dev/null &&
        ok || bad "$c --room-clutter rides"
    cmp -s "$tmp/r1.y4m" "$tmp/c2.y4m" && ok || bad "$c: --realism paper's clutter is not 1"
    cmp -s "$tmp/r1.y4m" "$tmp/c0.y4m" && bad "$c: --room-clutter 0 changed nothing" || ok
    cmp -s "$tmp/r3.y4m" "$tmp/c4.y4m" && ok || bad "$c: --room-clutter changed the flat room"
    cmp -s "$tmp/r1.csv" "$tmp/c0.csv" && cmp -s "$tmp/r1.csv" "$tmp/c4.csv" && ok ||
        bad "$c: --room-clutter changed the IMU"
done
expect 2 "bad --room-clutter \\(0\\.\\.4\\)" -- "$RG" --condition LAD --imu "$tmp/x.csv" --room-clutter 5

"$RG" "${a[@]}" --realism paper --imu "$tmp/paper.csv" 2>/dev/null && ok || bad "--realism paper"
"$RG" "${a[@]}" --head-motion paper --imu-model icm20948 --imu "$tmp/parts.csv" 2>/dev/null && ok || bad "paper parts"
cmp -s "$tmp/paper.csv" "$tmp/parts.csv" && ok || bad "--realism paper is not its parts"
cmp -s "$tmp/paper.csv" "$tmp/none.csv" && bad "--realism paper changed nothing" || ok
"$RG" "${a[@]}" --realism paper --imu-model basic --imu "$tmp/ovr.csv" 2>/dev/null && ok || bad "override"
cmp -s "$tmp/ovr.csv" "$tmp/paper.csv" && bad "--imu-model did not override the preset" || ok

# whole LSBs: ax..az in units of 9.80665/8192 m/s^2, wx..wz of (pi/180)/65.5
# rad/s (the CSV's 6 decimals are within 0.005 LSB of them)
awk -F, 'NR > 1 { for (i = 2; i <= 7; i++) { l = i <= 4 ? 9.80665 / 8192 : 3.14159265358979 / 180 / 65.5
                   c = $i / l; d = c - int(c + (c < 0 ? -0.5 : 0.5)); if (d < 0) d = -d; if (d > m) m = d } }
          END { exit !(NR > 100 && m < 0.005) }' "$tmp/paper.csv" && ok || bad "paper readings are not whole LSBs"
awk -F, 'NR > 1 { c = $2 / (9.80665 / 8192); d = c - int(c + (c < 0 ? -0.5 : 0.5)); if (d < 0) d = -d; if (d > m) m = d }
          END { exit !(m > 0.05) }' "$tmp/none.csv" && ok || bad "the basic ride is quantised too (test cannot tell)"

# the paper WAD ride starts upright and lowers the head to the tablet:
# angle of mean f from +y over 0..1 s and over 6..8 s
ang() { awk -F, -v a="$2" -v b="$3" 'NR > 1 && $1 >= a && $1 < b { x += $2; y += $3; z += $4; n++ }
        END { x /= n; y /= n; z /= n; printf "%.1f\n", atan2(sqrt(x * x + z * z), y) * 57.29578 }' "$1"; }
"$RG" --condition WAD --minutes 0.15 --seed 2 --realism paper --no-video --imu "$tmp/w.csv" 2>/dev/null && ok || bad "paper WAD"
a0=$(ang "$tmp/w.csv" 0 1); a1=$(ang "$tmp/w.csv" 6 8)
awk -v a="$a0" 'BEGIN { exit !(a < 8) }' && ok || bad "paper WAD does not start upright ($a0 deg)"
# the default rider's stand flexion (host_sim/sim/participant.h), +-7 deg
# for the own motion and the 6..8 s window's mean
fl=$(sed -n 's/^#define PART_STAND_FLEX_MEAN (\(-[0-9.]*\))$/\1/p' host_sim/sim/participant.h)
[ -n "$fl" ] && ok || bad "PART_STAND_FLEX_MEAN not found in participant.h"
awk -v a="$a1" -v f="${fl:-0}" 'BEGIN { exit !(a > -f - 7 && a < -f + 7) }' && ok || bad "paper WAD not at the tablet posture ($a1 deg, the stand flexion ${fl:-?})"
"$MS" --imu "$tmp/w.csv" --out "$tmp/w_msi.csv" >/dev/null 2>"$tmp/w.err" && ok || bad "msisim on paper WAD"
grep -q "from upright" "$tmp/w.err" && bad "msisim warns on the paper WAD ride: $(grep upright "$tmp/w.err")" || ok
"$RG" --condition WAD --minutes 0.15 --seed 2 --no-video --imu "$tmp/wb.csv" 2>/dev/null
"$MS" --imu "$tmp/wb.csv" --out "$tmp/wb_msi.csv" >/dev/null 2>"$tmp/wb.err"
grep -q "from upright" "$tmp/wb.err" && ok || bad "the basic WAD ride (pitched from t = 0) is not warned about"
finish test_realism
