#!/usr/bin/env bash
# Plots for docs/results.md from msistudy's report (build/cohort/study.txt):
# per participant, mean MSI under WAD against LAD for both models, and r.
set -eu
D=${1:-build/cohort}; OUT=${2:-docs/img}
awk '/^Per trial/ {on=1; next} on && /^  p[0-9]/ {gsub("%",""); print $1, $3, $4, $6, $8}
     on && /^$/ {on=0}' "$D/study.txt" >"$D/trials.txt"   # participant cond meanSVC meanVV r
awk '{k=$1; if ($2=="LAD") {l1[k]=$3; l2[k]=$4; lr[k]=$5} else {w1[k]=$3; w2[k]=$4; wr[k]=$5}}
     END {for (k in l1) print k, l1[k], w1[k], l2[k], w2[k], lr[k], wr[k]}' "$D/trials.txt" | sort >"$D/pairs.txt"
gnuplot <<EOF
set terminal svg size 900,420 dynamic font "sans,12" background rgb "white" noenhanced
set output "$OUT/cohort_msi.svg"
set multiplot layout 1,2
set grid; set key top left box opaque
set size ratio -1
set title "Mean MSI per participant [%]"
set xlabel "LAD"; set ylabel "WAD"
set key bottom right box opaque
set xrange [0.9:1.7]; set yrange [0.9:1.7]
plot x with lines dt 3 lc rgb "#888888" title "WAD = LAD", \
     "$D/pairs.txt" using 2:3 with points pt 7 ps 0.7 lc rgb "#ff7f0e" title "6 DoF SVC", \
     "$D/pairs.txt" using 4:5 with points pt 5 ps 0.7 lc rgb "#2ca02c" title "6 DoF SVC-VV"
set title "r(theta_vv, theta_g) per participant"
set key top left box opaque
set xrange [0:1]; set yrange [0:1]
plot x with lines dt 3 lc rgb "#888888" title "WAD = LAD", \
     "$D/pairs.txt" using 6:7 with points pt 7 ps 0.7 lc rgb "#1f77b4" title "r"
unset multiplot
EOF
echo "results_plot: $OUT/cohort_msi.svg"
