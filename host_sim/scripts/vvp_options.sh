#!/usr/bin/env bash
# The measurements of docs/vvp.md, "Kernel and bin options" (issue 12):
#   1. accuracy of theta_raw on the rendered rooms and on area-sampled step
#      edges at k = 1, 2, 4, 8 for each kernel and bin rule (the figures
#      test_vvp_parity prints; it also asserts parity with the reference);
#   2. the demo's LAD and WAD rides (make demo: ridegen, 2.5 min, seed 1,
#      160 x 64 camera at 30 fps, --decimate 1) under each combination:
#      theta_vv against theta_g and the SVC-VV MSI (mean, max, at the end);
#   3. with --m4: the Cortex-M4's instructions per VVP frame (qemu -icount,
#      the 3 s ride and 160 x 120 video of tests/qemu/test_qemu_bitexact.sh)
#      at k = 1, 2 for each combination, the options as FW_DEFS.
#   host_sim/scripts/vvp_options.sh [--m4] [OUTDIR]   (default build/vvp_options)
# Needs make all (and for --m4 make firmware BOARD=qemu-netduinoplus2,
# qemu-system-arm, ffmpeg).
set -eu
cd "$(dirname "$0")/../.."
M4=0
[ "${1:-}" = --m4 ] && { M4=1; shift; }
D=${1:-build/vvp_options}
B=build/host
mkdir -p "$D"
COMBOS="sobel,round scharr,round sobel,floor scharr,floor"

echo "1. theta_raw against the true angle (build/host/tests/test_vvp_parity)"
make -s build/host/tests/test_vvp_parity
build/host/tests/test_vvp_parity >"$D/parity.txt"
grep -E 'interior   max|step edges 40' "$D/parity.txt" | sed 's/ (criterion 1 deg)//'
grep -q 'test_vvp_parity: [0-9]* passed, 0 failed' "$D/parity.txt" && echo "  (parity with the double reference: all passed)"

echo
echo "2. demo rides (ridegen --minutes 2.5 --drive-minutes 2 --seed 1, 160 x 64 at 30 fps, --decimate 1)"
printf '  %-4s %-13s %12s %12s %12s %12s %12s\n' cond "kernel,bins" "r(vv,g)" "mean vv-g" "SVC-VV mean" "SVC-VV max" "SVC-VV end"
for c in LAD WAD; do
    l=$(echo $c | tr A-Z a-z)
    [ -s "$D/${l}.y4m" ] || $B/ridegen --condition $c --minutes 2.5 --drive-minutes 2 --seed 1 --width 160 --height 64 \
        --imu "$D/${l}_imu.csv" --video "$D/${l}.y4m" 2>"$D/${l}_ridegen.txt"
    for kb in $COMBOS; do
        k=${kb%,*} b=${kb#*,}
        $B/msisim --imu "$D/${l}_imu.csv" --video "$D/${l}.y4m" --decimate 1 --vvp-kernel "$k" --vvp-bins "$b" \
            --out "$D/${l}_${k}_$b.csv" >"$D/${l}_${k}_$b.txt" 2>&1
        awk -F, -v c=$c -v kb="$kb" 'NR > 1 {
                if ($5 != "") { n2++; s2 += $5; if ($5 > m2) m2 = $5; e = $5 }
                n++; x = $3; y = $2; sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y; d += y - x }
            END { r = (n * sxy - sx * sy) / sqrt((n * sxx - sx * sx) * (n * syy - sy * sy))
                printf "  %-4s %-13s %12.3f %11.3f  %11.4f%% %11.4f%% %11.4f%%\n", c, kb, r, d / n, s2 / n2, m2, e }' \
            "$D/${l}_${k}_$b.csv"
    done
done
cmp -s "$D/lad_sobel_round.csv" build/demo/lad_msi.csv 2>/dev/null \
    && echo "  (sobel,round is the demo's output, byte for byte)" || true

[ "$M4" = 1 ] || exit 0
echo
echo "3. Cortex-M4 (qemu -icount), 160 x 120 frames, instructions per VVP frame and per decimated pixel"
$B/synthride --minutes 0.05 --seed 9 -o "$D/m4_ride.csv"
ffmpeg -loglevel error -y -loop 1 -i tests/data/camera_320x240.png -t 3 -r 10 \
    -vf "scale=160:120,rotate='0.2*sin(2*PI*t)':fillcolor=gray" -f yuv4mpegpipe -pix_fmt gray "$D/m4_ride.y4m"
make -s firmware BOARD=qemu-netduinoplus2 >/dev/null
for K in 1 2; do
    for kb in $COMBOS; do
        k=${kb%,*} b=${kb#*,}
        K_=$(echo "$k" | tr a-z A-Z) B_=$(echo "$b" | tr a-z A-Z)
        FW_DEFS="-DFW_VVP_KERNEL=VVP_KERNEL_$K_ -DFW_VVP_BINS=VVP_BINS_$B_" \
            hal/qemu/build.sh "$D/m4_ride.csv" "$D/m4_ride.y4m" $K "$D/m4_${K}_${k}_$b.elf" >/dev/null 2>&1
        timeout 300 qemu-system-arm -M netduinoplus2 -nographic -semihosting-config enable=on,target=native \
            -icount shift=0 -kernel "$D/m4_${K}_${k}_$b.elf" >"$D/m4_${K}_${k}_$b.log" 2>"$D/m4_${K}_${k}_$b.err"
        fr=$(sed -n 's/^qemu: \([0-9]*\) instructions per VVP frame.*/\1/p' "$D/m4_${K}_${k}_$b.err")
        awk -v K=$K -v kb="$kb" -v fr="$fr" 'BEGIN { px = int(160 / K) * int(120 / K)
            printf "  k=%d %-13s %9d per frame = %5.1f per decimated pixel\n", K, kb, fr, fr / px }'
    done
done
