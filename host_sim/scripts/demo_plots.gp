# make demo: plots of a LAD and a WAD ride (gnuplot, SVG).
# Call: gnuplot -e "dir='build/demo'" host_sim/scripts/demo_plots.gp
# Reads DIR/lad_msi.csv and DIR/wad_msi.csv (msisim --out), writes
# DIR/msi.svg (MSI of both models over time, both conditions) and
# DIR/theta.svg (theta_vv against theta_g, both conditions).
if (!exists("dir")) dir = "build/demo"
set datafile separator ","
set key top left box opaque
set grid
set terminal svg size 900,420 dynamic font "sans,12" background rgb "white" noenhanced

set output dir."/msi.svg"
set title "Predicted motion sickness incidence"
set xlabel "time [min]"
set ylabel "MSI [%]"
plot dir."/lad_msi.csv" every 100 using ($1/60):4 with lines lw 2 lc rgb "#1f77b4" dt 2 title "LAD, 6 DoF SVC", \
     dir."/lad_msi.csv" every 100 using ($1/60):5 with lines lw 2 lc rgb "#1f77b4" title "LAD, 6 DoF SVC-VV", \
     dir."/wad_msi.csv" every 100 using ($1/60):4 with lines lw 2 lc rgb "#d62728" dt 2 title "WAD, 6 DoF SVC", \
     dir."/wad_msi.csv" every 100 using ($1/60):5 with lines lw 2 lc rgb "#d62728" title "WAD, 6 DoF SVC-VV"

set output dir."/theta.svg"
set title "Visual vertical against gravity direction (head frame)"
set xlabel "theta_g [deg]"
set ylabel "theta_vv [deg]"
set size ratio -1
set xrange [60:120]
set yrange [60:120]
plot x with lines lc rgb "#888888" dt 3 title "theta_vv = theta_g", \
     dir."/lad_msi.csv" every 10 using 3:2 with points pt 7 ps 0.2 lc rgb "#1f77b4" title "LAD", \
     dir."/wad_msi.csv" every 10 using 3:2 with points pt 7 ps 0.2 lc rgb "#d62728" title "WAD"
