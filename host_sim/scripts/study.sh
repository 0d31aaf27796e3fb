#!/usr/bin/env bash
# make study: the paper's cohort, generated on the fly (docs/study.md).
#   host_sim/scripts/study.sh [DIR]     (default build/study)
# 27 participants (P01..P14 LAD->WAD, P15..P27 WAD->LAD), each a different
# person (ridegen --participant i), LAD and WAD rides of STUDY_MIN minutes
# (STUDY_DRIVE of them driving), 320 x 128, msistudy -j STUDY_JOBS --decimate 2
# --vv-scale STUDY_VV (paper, the default, or projected: docs/model.md).
# Finished trials (IMU and MSI CSVs) are kept in DIR/cohort.study
# (DIR/cohort_projected.study for STUDY_VV=projected), so running it again
# after an interruption resumes. Report: DIR/report.txt (report_projected.txt).
set -eu
D=${1:-build/study}
N=${STUDY_N:-27}; MIN=${STUDY_MIN:-25}; DRIVE=${STUDY_DRIVE:-20}; J=${STUDY_JOBS:-2}
W=${STUDY_W:-320}; H=${STUDY_H:-128}; VV=${STUDY_VV:-paper}
R="$D/report.txt"; S="$D/cohort.study"
[ "$VV" = paper ] || { R="$D/report_$VV.txt"; S="$D/cohort_$VV.study"; }
mkdir -p "$D"
m="$D/cohort.csv"
{
    echo "participant,group,condition,seed,person,minutes,drive_minutes,width,height"
    for i in $(seq 1 "$N"); do
        p=$(printf 'P%02d' "$i")
        g="LAD->WAD"; [ "$i" -gt $(((N + 1) / 2)) ] && g="WAD->LAD"
        echo "$p,$g,LAD,$((100 + i)),$i,$MIN,$DRIVE,$W,$H"
        echo "$p,$g,WAD,$((200 + i)),$i,$MIN,$DRIVE,$W,$H"
    done
} >"$m.new"
cmp -s "$m.new" "$m" 2>/dev/null && rm "$m.new" || mv "$m.new" "$m"
echo "study: $N participants x LAD/WAD, $MIN min ($DRIVE driving), ${W}x$H, -j $J, vv-scale $VV -> $R" >&2
t0=$(date +%s)
build/host/msistudy -j "$J" --decimate 2 --vv-scale "$VV" --out-dir "$S" "$m" >"$R"
echo "study: done in $(( $(date +%s) - t0 )) s; report $R" >&2
