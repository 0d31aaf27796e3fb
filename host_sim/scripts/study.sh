#!/usr/bin/env bash
# make study: the paper's cohort, generated on the fly (docs/study.md).
#   host_sim/scripts/study.sh [DIR]     (default build/study)
# 27 participants (P01..P14 LAD->WAD, P15..P27 WAD->LAD), each a different
# person (ridegen --participant i), LAD and WAD rides of STUDY_MIN minutes
# (STUDY_DRIVE of them driving), 320 x 128, msistudy -j STUDY_JOBS --decimate 2
# --vv-scale STUDY_VV (paper, the default, or projected: docs/model.md),
# ridegen --realism STUDY_REALISM (paper, the default, or none: the rides
# before issue 26, bit for bit; docs/scene.md).
# Finished trials (IMU and MSI CSVs) are kept in DIR/cohort.study, so running
# it again after an interruption resumes. Report: DIR/report.txt with the
# paper's figures and issue 26's bands beside ours, and DIR/report.json (the
# numbers). Every name gets _none for STUDY_REALISM=none and _projected for
# STUDY_VV=projected (DIR/cohort_none.study, DIR/report_none_projected.txt,
# ...), so that the variants never clobber each other.
# STUDY_SEED_LAD, STUDY_SEED_WAD, STUDY_PERSON (default 100, 200, 0): seed
# LAD i = STUDY_SEED_LAD + i, WAD STUDY_SEED_WAD + i, person STUDY_PERSON + i
# (host_sim/scripts/calibrate_study.sh moves them off the reported cohort).
# STUDY_RIDEGEN, STUDY_MSISIM: the ridegen and msisim msistudy runs
# (--ridegen, --msisim; default msistudy's, beside it in build/host;
# host_sim/scripts/calibrate_room.sh passes a ridegen wrapper with more
# options).
set -eu
D=${1:-build/study}
N=${STUDY_N:-27}; MIN=${STUDY_MIN:-25}; DRIVE=${STUDY_DRIVE:-20}; J=${STUDY_JOBS:-2}
W=${STUDY_W:-320}; H=${STUDY_H:-128}; VV=${STUDY_VV:-paper}; REAL=${STUDY_REALISM:-paper}
SL=${STUDY_SEED_LAD:-100}; SW=${STUDY_SEED_WAD:-200}; SP=${STUDY_PERSON:-0}
case "$REAL" in none|paper) ;; *) echo "study: STUDY_REALISM=$REAL: need paper or none" >&2; exit 2 ;; esac
sfx=""
[ "$REAL" = paper ] || sfx="_$REAL"
[ "$VV" = paper ] || sfx="${sfx}_$VV"
R="$D/report$sfx.txt"; J_OUT="$D/report$sfx.json"; S="$D/cohort$sfx.study"
mkdir -p "$D"
m="$D/cohort$sfx.csv"
{
    echo "participant,group,condition,seed,person,minutes,drive_minutes,width,height,realism"
    for i in $(seq 1 "$N"); do
        p=$(printf 'P%02d' "$i")
        g="LAD->WAD"; [ "$i" -gt $(((N + 1) / 2)) ] && g="WAD->LAD"
        echo "$p,$g,LAD,$((SL + i)),$((SP + i)),$MIN,$DRIVE,$W,$H,$REAL"
        echo "$p,$g,WAD,$((SW + i)),$((SP + i)),$MIN,$DRIVE,$W,$H,$REAL"
    done
} >"$m.new"
cmp -s "$m.new" "$m" 2>/dev/null && rm "$m.new" || mv "$m.new" "$m"
echo "study: $N participants x LAD/WAD, $MIN min ($DRIVE driving), ${W}x$H, -j $J, vv-scale $VV, realism $REAL -> $R" >&2
t0=$(date +%s)
tools=()
[ -z "${STUDY_RIDEGEN:-}" ] || tools+=(--ridegen "$STUDY_RIDEGEN")
[ -z "${STUDY_MSISIM:-}" ] || tools+=(--msisim "$STUDY_MSISIM")
build/host/msistudy -j "$J" --decimate 2 --vv-scale "$VV" --out-dir "$S" --compare paper \
    --report-json "$J_OUT" "${tools[@]}" "$m" >"$R"
echo "study: done in $(( $(date +%s) - t0 )) s; report $R, numbers $J_OUT" >&2
