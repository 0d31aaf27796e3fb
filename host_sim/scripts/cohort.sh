#!/usr/bin/env bash
# The synthetic cohort of docs/results.md: 12 participants (6 per order
# group), LAD and WAD rides from ridegen with varied seeds, then msistudy.
#   host_sim/scripts/cohort.sh [OUTDIR] [MINUTES] [DRIVE_MINUTES] [N] [MSISTUDY OPTIONS...]
# Defaults: build/cohort, 5 min rides (4 min slalom), 160x64 camera, N = 12
# participants (the first N/2 LAD->WAD); options after N go to msistudy
# (e.g. --vv-scale projected). Rides already rendered in OUTDIR are reused.
set -eu
cd "$(dirname "$0")/../.."
D=${1:-build/cohort}; MIN=${2:-5}; DRIVE=${3:-4}; N=${4:-12}
shift $(( $# < 4 ? $# : 4 ))
mkdir -p "$D"
echo "participant,group,condition,imu,video,misc" >"$D/manifest.csv"
jobs=()
for i in $(seq 1 "$N"); do
    g=$([ $i -le $((N / 2)) ] && echo "LAD->WAD" || echo "WAD->LAD")
    for c in LAD WAD; do
        w=0; [ $c = WAD ] && w=1
        seed=$((1000 + 10 * i + w))
        f="p$(printf %02d $i)_$c"
        echo "p$(printf %02d $i),$g,$c,$f.csv,$f.y4m," >>"$D/manifest.csv"
        [ -s "$D/$f.y4m" ] && continue
        build/host/ridegen --condition $c --minutes $MIN --drive-minutes $DRIVE --seed $seed \
            --width 160 --height 64 --imu "$D/$f.csv" --video "$D/$f.y4m" 2>"$D/$f.ridegen.txt" &
        jobs+=($!)
        if [ ${#jobs[@]} -ge "$(nproc)" ]; then wait "${jobs[0]}"; jobs=("${jobs[@]:1}"); fi
    done
done
wait
build/host/msistudy -j "$(nproc)" --decimate 1 "$@" "$D/manifest.csv" | tee "$D/study.txt"
