#!/usr/bin/env bash
# The measurements of docs/model.md, "vv_scale" (issue 15):
#   1. a still head pitched 0, 15, 35, 60 deg forward for 30 min, its visual
#      vertical agreeing (theta_vv = 90 = theta_g: --no-camera-vv upright
#      holds exactly that), SVC and SVC-VV under --vv-scale paper and
#      projected: a table and the figure docs/img/vv_pitch.svg;
#   2. the demo's LAD and WAD rides (make demo: ridegen, 2.5 min, seed 1,
#      160 x 64 camera at 30 fps) under both settings: a table, and the
#      figure's second panel.
#   host_sim/scripts/vv_scale.sh [OUTDIR] [FIGURE]
# Defaults: build/vv_scale, docs/img/vv_pitch.svg. Needs make all, gnuplot.
set -eu
cd "$(dirname "$0")/../.."
D=${1:-build/vv_scale}; FIG=${2:-docs/img/vv_pitch.svg}
B=build/host
mkdir -p "$D"

echo "still head, 30 min, theta_vv = theta_g = 90: MSI [%] at 10 and 30 min"
printf '  %5s  %-9s %10s %10s %10s %10s\n' pitch vv-scale "SVC 10'" "SVC 30'" "SVC-VV 10'" "SVC-VV 30'"
for p in 0 15 35 60; do
    awk -v p=$p 'BEGIN { pi = atan2(0, -1); c = 9.81 * cos(p * pi / 180); s = 9.81 * sin(p * pi / 180)
        print "t,ax,ay,az,wx,wy,wz"
        for (k = 0; k < 180000; k++) printf "%.2f,0,%.6f,%.6f,0,0,0\n", k / 100, c, s }' >"$D/still_$p.csv"
    for v in paper projected; do
        $B/msisim --imu "$D/still_$p.csv" --no-camera-vv upright --vv-scale $v \
            --out "$D/still_${p}_$v.csv" >"$D/still_${p}_$v.txt" 2>&1
        awk -F, -v p=$p -v v=$v 'NR > 1 && ($1 == "600.000000" || $1 == "1799.990000") { s[$1] = $4; w[$1] = $5 }
            END { printf "  %5s  %-9s %10.6f %10.6f %10.6f %10.6f\n", p, v, s["600.000000"], s["1799.990000"],
                  w["600.000000"], w["1799.990000"] }' "$D/still_${p}_$v.csv"
    done
done
if cmp -s "$D/still_0_paper.csv" "$D/still_0_projected.csv"; then
    echo "  zero pitch: paper and projected CSVs byte-identical"
else
    echo "  zero pitch: paper and projected CSVs DIFFER"
fi


echo
echo "demo rides (ridegen --minutes 2.5 --drive-minutes 2 --seed 1, 160 x 64 at 30 fps, --decimate 1)"
printf '  %-4s %-9s %11s %11s %12s %12s\n' cond vv-scale "SVC mean" "SVC max" "SVC-VV mean" "SVC-VV max"
for c in LAD WAD; do
    l=$(echo $c | tr A-Z a-z)
    [ -s "$D/${l}.y4m" ] || $B/ridegen --condition $c --minutes 2.5 --drive-minutes 2 --seed 1 --width 160 --height 64 \
        --imu "$D/${l}_imu.csv" --video "$D/${l}.y4m" 2>"$D/${l}_ridegen.txt"
    for v in paper projected; do
        $B/msisim --imu "$D/${l}_imu.csv" --video "$D/${l}.y4m" --decimate 1 --vv-scale $v \
            --out "$D/${l}_$v.csv" >"$D/${l}_$v.txt" 2>&1
        awk -F, -v c=$c -v v=$v 'NR > 1 { n++; s1 += $4; if ($4 > m1) m1 = $4
                if ($5 != "") { n2++; s2 += $5; if ($5 > m2) m2 = $5 } }
            END { printf "  %-4s %-9s %10.4f%% %10.4f%% %11.4f%% %11.4f%%\n", c, v, s1 / n, m1, s2 / n2, m2 }' "$D/${l}_$v.csv"
    done
done

gnuplot <<EOF
set terminal svg size 1100,460 dynamic font "sans,12" background rgb "white" noenhanced
set output "$FIG"
set datafile separator ","
set grid
set multiplot layout 1,2
set key top left box opaque
set title "Still head pitched forward, visual vertical agreeing"
set xlabel "time [min]"
set ylabel "MSI [%]"
set yrange [0:100]
plot "$D/still_15_paper.csv" every 1000 using (\$1/60):5 with lines lw 2 lc rgb "#2ca02c" title "SVC-VV paper, 15 deg", \
     "$D/still_35_paper.csv" every 1000 using (\$1/60):5 with lines lw 2 lc rgb "#ff7f0e" title "SVC-VV paper, 35 deg", \
     "$D/still_60_paper.csv" every 1000 using (\$1/60):5 with lines lw 2 lc rgb "#d62728" title "SVC-VV paper, 60 deg", \
     "$D/still_0_paper.csv" every 1000 using (\$1/60):5 with lines lw 2 lc rgb "#1f77b4" title "SVC-VV paper, 0 deg", \
     for [p in "0 15 35 60"] "$D/still_".p."_projected.csv" every 1000 using (\$1/60):5 with lines lw 2 dt 2 lc rgb "#000000" title (p eq "0" ? "SVC-VV projected, 0/15/35/60 deg" : ""), \
     for [p in "0 15 35 60"] "$D/still_".p."_paper.csv" every 1000 using (\$1/60):4 with lines lw 1 dt 3 lc rgb "#7f7f7f" title (p eq "0" ? "SVC (either setting), 0/15/35/60 deg" : "")
set title "Demo rides (2.5 min), SVC-VV"
set autoscale y
set key top left box opaque
plot "$D/wad_paper.csv" every 100 using (\$1/60):5 with lines lw 2 lc rgb "#d62728" title "WAD, paper", \\
     "$D/wad_projected.csv" every 100 using (\$1/60):5 with lines lw 2 dt 2 lc rgb "#d62728" title "WAD, projected", \\
     "$D/lad_paper.csv" every 100 using (\$1/60):5 with lines lw 2 lc rgb "#1f77b4" title "LAD, paper", \\
     "$D/lad_projected.csv" every 100 using (\$1/60):5 with lines lw 2 dt 2 lc rgb "#1f77b4" title "LAD, projected"
unset multiplot
EOF
echo "  figure: $FIG"
