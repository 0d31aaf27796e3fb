#!/usr/bin/env bash
# The figure of docs/results.md for the paper-scale cohort (make study):
# MSI over time, mean +- SD over the participants, per condition (LAD, WAD)
# and model (6 DoF SVC; 6 DoF SVC-VV with vv_scale paper and, when its run
# exists, projected), from the trials' MSI CSVs kept by msistudy.
#   host_sim/scripts/study_plot.sh [DIR [OUT.svg]]
# Defaults: build/study (DIR/cohort.study, DIR/cohort_projected.study),
# docs/img/study_msi.svg. Samples every 10 s. An SVC-VV field left empty (no
# camera frame: not available) is not averaged. Needs gnuplot.
set -eu
D=${1:-build/study}; OUT=${2:-docs/img/study_msi.svg}
# mean_sd DIR COLUMN -> lines "t mean_LAD sd_LAD mean_WAD sd_WAD n_LAD n_WAD"
mean_sd() {
    local dir=$1 col=$2 f
    for f in "$dir"/*-LAD.msi.csv "$dir"/*-WAD.msi.csv; do
        [ -f "$f" ] || { echo "study_plot: no trials in $dir" >&2; exit 3; }
        case "$f" in *-LAD.msi.csv) c=L ;; *) c=W ;; esac
        awk -F, -v c="$c" -v col="$col" 'NR > 1 && $col != "" {
            t = $1 + 0; k = int(t / 10 + 0.5)
            if (t - 10 * k < 1e-6 && 10 * k - t < 1e-6) print c, k * 10, $col }' "$f"
    done | awk '{ n[$1, $2]++; s[$1, $2] += $3; q[$1, $2] += $3 * $3; ts[$2] = 1 }
        END { for (t in ts) {
            ml = n["L", t] ? s["L", t] / n["L", t] : 0; mw = n["W", t] ? s["W", t] / n["W", t] : 0
            vl = n["L", t] > 1 ? (q["L", t] - n["L", t] * ml * ml) / (n["L", t] - 1) : 0
            vw = n["W", t] > 1 ? (q["W", t] - n["W", t] * mw * mw) / (n["W", t] - 1) : 0
            printf "%g %.6f %.6f %.6f %.6f %d %d\n", t / 60, ml, sqrt(vl > 0 ? vl : 0), mw, sqrt(vw > 0 ? vw : 0), n["L", t], n["W", t] } }' | sort -g
}
P="$D/cohort.study"; Q="$D/cohort_projected.study"
mean_sd "$P" 4 >"$D/ts_svc.txt"
mean_sd "$P" 5 >"$D/ts_svcvv.txt"
panels=2
if [ -d "$Q" ]; then mean_sd "$Q" 5 >"$D/ts_svcvv_projected.txt"; panels=3; fi
n=$(ls "$P"/*-LAD.msi.csv | wc -l)
{
    echo "set terminal svg size $((420 * panels)),380 dynamic font 'sans,12' background rgb 'white' noenhanced"
    echo "set output '$OUT'"
    echo "set multiplot layout 1,$panels title 'MSI over the ride, mean +- SD over $n participants'"
    echo "set grid; set key top left box opaque; set xlabel 'time [min]'; set ylabel 'MSI [%]'; set yrange [0:*]"
    plot1() { # FILE TITLE
        echo "set title '$2'"
        echo "plot '$1' using 1:(\$2-\$3):(\$2+\$3) with filledcurves fs transparent solid 0.25 noborder lc rgb '#1f77b4' notitle, \\"
        echo "     '$1' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'LAD', \\"
        echo "     '$1' using 1:(\$4-\$5):(\$4+\$5) with filledcurves fs transparent solid 0.25 noborder lc rgb '#d62728' notitle, \\"
        echo "     '$1' using 1:4 with lines lw 2 lc rgb '#d62728' title 'WAD'"
    }
    plot1 "$D/ts_svc.txt" "6 DoF SVC"
    plot1 "$D/ts_svcvv.txt" "6 DoF SVC-VV (vv_scale paper)"
    [ "$panels" = 3 ] && plot1 "$D/ts_svcvv_projected.txt" "6 DoF SVC-VV (vv_scale projected)"
    echo "unset multiplot"
} | gnuplot
echo "study_plot: $OUT (LAD/WAD at 25 min: SVC $(tail -n 1 "$D/ts_svc.txt" | awk '{printf "%.2f/%.2f %%", $2, $4}'), SVC-VV $(tail -n 1 "$D/ts_svcvv.txt" | awk '{printf "%.2f/%.2f %%", $2, $4}'))"
