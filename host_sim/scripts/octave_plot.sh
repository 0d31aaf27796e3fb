#!/usr/bin/env bash
# docs/img/octave_rides.svg, the Octave plot of docs/octave.md: the demo's
# LAD and WAD rides (ridegen, 2.5 min, camera 160x64 30 fps) through the
# MEX (octave/examples/plot_rides.m). Needs octave, liboctave-dev, gnuplot
# and fonts-freefont-otf (Octave's gnuplot toolkit renders text with it).
set -eu
cd "$(dirname "$0")/../.."
D=${1:-build/octave_plot}
OUT=${2:-docs/img/octave_rides.svg}
host_sim/scripts/deps.sh octave liboctave-dev gnuplot-nox fonts-freefont-otf
make --no-print-directory -s lib octave build/host/ridegen
mkdir -p "$D"
for c in LAD WAD; do
    l=$(echo $c | tr A-Z a-z)
    build/host/ridegen --condition $c --minutes 2.5 --drive-minutes 2 --seed 1 --width 160 --height 64 \
        --imu "$D/$l.csv" --video "$D/$l.y4m" 2>/dev/null
done
octave-cli --no-gui --norc --no-history --path build/host/octave octave/examples/plot_rides.m "$D" "$OUT"
