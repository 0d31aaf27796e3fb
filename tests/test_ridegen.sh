#!/bin/bash
# ridegen: synthetic LAD / WAD rides (IMU CSV + Y4M video), 1 minute each.
cd "$(dirname "$0")/.." || exit 1
. tests/lib.sh
RG=${TOOLS:-build/host}/ridegen
MSISIM=${TOOLS:-build/host}/msisim
[ -x "$MSISIM" ] || make -C . all >/dev/null 2>&1 || bad "make all failed"

expect 2 "condition" -- "$RG" --imu "$tmp/x.csv"
expect 2 "LAD or WAD" -- "$RG" --condition XYZ --imu "$tmp/x.csv"
expect 2 "imu" -- "$RG" --condition LAD
# aspect ratio past 8:1 either way (the tablet's page layout grows with its
# square: 4000 x 8 took minutes a frame); 8:1 itself renders
expect 2 "aspect ratio" -- "$RG" --condition WAD --width 4000 --height 8 --imu "$tmp/x.csv" --video "$tmp/x.y4m"
expect 2 "aspect ratio" -- "$RG" --condition LAD --width 9 --height 80 --imu "$tmp/x.csv" --video "$tmp/x.y4m"
"$RG" --condition WAD --minutes 0.01 --width 128 --height 16 --imu "$tmp/a8.csv" --video "$tmp/a8.y4m" 2>/dev/null && ok || bad "8:1 (128 x 16) failed"

# frames: count the FRAME markers (each followed by W*H bytes)
frames() { LC_ALL=C grep -a -o 'FRAME' "$1" | wc -l; }

# pearson r of columns theta_vv and theta_g (found by name)
pearson() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "theta_vv") a = i; if ($i == "theta_g") b = i }; next }
    { x = $a; y = $b; n++; sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y }
    END { vx = sxx - sx * sx / n; vy = syy - sy * sy / n
          printf "%.4f\n", (vx > 0 && vy > 0) ? (sxy - sx * sy / n) / sqrt(vx * vy) : 0 }' "$1"
}

for c in LAD WAD; do
    o="$tmp/$c"
    args=(--condition "$c" --minutes 1 --width 160 --height 64 --seed 7)
    if "$RG" "${args[@]}" --imu "$o.csv" --video "$o.y4m" 2>"$o.err"; then ok; else bad "$c: ridegen failed: $(cat "$o.err")"; continue; fi
    [ -s "$o.csv" ] && [ -s "$o.y4m" ] && ok || bad "$c: output missing"
    [ "$(head -1 "$o.csv")" = "t,ax,ay,az,wx,wy,wz" ] && ok || bad "$c: CSV header"
    rows=$(($(wc -l <"$o.csv") - 1))
    [ "$rows" = 6000 ] && ok || bad "$c: $rows CSV rows, want 6000"
    hdr=$(head -1 "$o.y4m")
    [ "$hdr" = "YUV4MPEG2 W160 H64 F30:1 Ip A1:1 Cmono" ] && ok || bad "$c: Y4M header '$hdr'"
    nf=$(frames "$o.y4m")
    [ "$nf" = 1800 ] && ok || bad "$c: $nf frames, want 1800"
    size=$(stat -c %s "$o.y4m")
    [ "$size" = $((${#hdr} + 1 + 1800 * (6 + 160 * 64))) ] && ok || bad "$c: Y4M size $size"

    # determinism and seed dependence
    "$RG" "${args[@]}" --imu "$o.2.csv" --video "$o.2.y4m" 2>/dev/null
    cmp -s "$o.csv" "$o.2.csv" && cmp -s "$o.y4m" "$o.2.y4m" && ok || bad "$c: not deterministic"
    "$RG" --condition "$c" --minutes 1 --seed 8 --no-video --imu "$o.3.csv" 2>/dev/null
    cmp -s "$o.csv" "$o.3.csv" && bad "$c: seed has no effect" || ok

    # physics limits from the stderr summary
    sum=$(grep 'max speed' "$o.err")
    echo "$sum"
    echo "$sum" | awk '{
        for (i = 1; i <= NF; i++) {
            if ($i == "speed") v = $(i + 1)
            if ($i == "|a|") a = $(i + 1)
            if ($i == "left") l = $(i + 1)
            if ($i == "right") r = $(i + 1)
        }
        d = l - r; if (d < 0) d = -d
        bad = (v == "" || a == "" || l == "" || r == "" || v > 1.67 || v < 1.0 || a > 1.7 || d > 1 || l + r < 4)
        exit bad }' && ok || bad "$c: limits/turns violated: $sum"

    # visual vertical vs gravity through msisim
    if "$MSISIM" --imu "$o.csv" --video "$o.y4m" --out "$o.msi.csv" >/dev/null 2>"$o.msierr"; then ok; else bad "$c: msisim failed: $(head -c 300 "$o.msierr")"; fi
done

rl=$(pearson "$tmp/LAD.msi.csv"); rw=$(pearson "$tmp/WAD.msi.csv")
echo "r(theta_vv, theta_g): LAD $rl, WAD $rw"
awk -v l="$rl" -v w="$rw" 'BEGIN { exit !(l > 0.8 && l > w + 0.3) }' && ok || bad "LAD r $rl not clearly above WAD r $rw"

# scene content (docs/scene.md, "Scene content"): the defaults and
# --content none are today's bytes; --content paper is deterministic, seeded,
# and an explicit option overrides the preset; bad values are usage errors
sc=(--minutes 0.05 --width 96 --height 40 --seed 1001)
for c in LAD WAD; do
    o="$tmp/sc$c"
    "$RG" --condition $c "${sc[@]}" --imu "$o.0.csv" --video "$o.0.y4m" 2>/dev/null
    "$RG" --condition $c "${sc[@]}" --content none --imu "$o.n.csv" --video "$o.n.y4m" 2>/dev/null
    cmp -s "$o.0.y4m" "$o.n.y4m" && ok || bad "$c: --content none differs from the default"
    "$RG" --condition $c "${sc[@]}" --decor 0 --lap 0 --tablet head --room-pitch off --imu "$o.z.csv" --video "$o.z.y4m" 2>/dev/null
    cmp -s "$o.0.y4m" "$o.z.y4m" && ok || bad "$c: zero content options differ from the default"
    "$RG" --condition $c "${sc[@]}" --content paper --imu "$o.p.csv" --video "$o.p.y4m" 2>/dev/null && ok || bad "$c: --content paper failed"
    "$RG" --condition $c "${sc[@]}" --content paper --imu "$o.q.csv" --video "$o.q.y4m" 2>/dev/null
    cmp -s "$o.p.y4m" "$o.q.y4m" && ok || bad "$c: --content paper not deterministic"
    cmp -s "$o.p.y4m" "$o.0.y4m" && bad "$c: --content paper draws today's frames" || ok
    cmp -s "$o.p.csv" "$o.0.csv" && ok || bad "$c: --content changed the IMU CSV"
    "$RG" --condition $c --minutes 0.05 --width 96 --height 40 --seed 1002 --content paper --imu "$o.s.csv" --video "$o.s.y4m" 2>/dev/null
    cmp -s "$o.p.y4m" "$o.s.y4m" && bad "$c: --content paper ignores the seed" || ok
    "$RG" --condition $c "${sc[@]}" --content paper --decor 0 --lap 0 --tablet head --hands 0 --room-pitch off --imu "$o.o.csv" --video "$o.o.y4m" 2>/dev/null
    cmp -s "$o.o.y4m" "$o.0.y4m" && ok || bad "$c: explicit options do not override --content paper"
done
# the preset with the head-fixed page: no hands (they need the stand), no error
"$RG" --condition WAD "${sc[@]}" --content paper --tablet head --imu "$tmp/ph.csv" --video "$tmp/ph.y4m" 2>/dev/null && ok || bad "WAD --content paper --tablet head failed"
"$RG" --condition WAD "${sc[@]}" --decor 1 --imu "$tmp/pd.csv" --video "$tmp/pd.y4m" 2>/dev/null
cmp -s "$tmp/ph.y4m" "$tmp/pd.y4m" && ok || bad "WAD --content paper --tablet head is not --decor 1 on the head-fixed page"
# LAD ignores the tablet: --tablet stand changes nothing there
"$RG" --condition LAD "${sc[@]}" --tablet stand --imu "$tmp/ls.csv" --video "$tmp/ls.y4m" 2>/dev/null
cmp -s "$tmp/ls.y4m" "$tmp/scLAD.0.y4m" && ok || bad "LAD --tablet stand changed the frames"
expect 2 "decor" -- "$RG" --condition LAD --decor 5 --imu "$tmp/x.csv"
expect 2 "lap" -- "$RG" --condition LAD --lap -1 --imu "$tmp/x.csv"
expect 2 "tablet" -- "$RG" --condition WAD --tablet desk --imu "$tmp/x.csv"
expect 2 "content" -- "$RG" --condition WAD --content some --imu "$tmp/x.csv"
expect 2 "needs --tablet stand" -- "$RG" --condition WAD --hands 0.1 --imu "$tmp/x.csv"
expect 2 "follow" -- "$RG" --condition WAD --tablet-follow 2 --imu "$tmp/x.csv"
expect 2 "room-pitch" -- "$RG" --condition LAD --room-pitch up --imu "$tmp/x.csv"

finish test_ridegen
