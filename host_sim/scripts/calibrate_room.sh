#!/usr/bin/env bash
# The calibration cohort of calibrate_study.sh (LAD seeds 1101.., WAD
# 1201.., persons 1001..; never make study's) with --realism paper on the
# flat room or the perspective room (docs/scene.md, "The perspective room"):
#
#   CAL_ROOM=flat|paper [CAL_N=10 CAL_MIN=5 CAL_DRIVE=4] [CAL_RG_ARGS='...'] host_sim/scripts/calibrate_room.sh [DIR]
#
# CAL_RG_ARGS: more ridegen options for every ride (e.g. '--tablet-follow
# 0.25'), after --room, so they override the preset's.
#
# (default DIR build/calibrate_room_$CAL_ROOM). The study is study.sh's
# (320 x 128, msistudy --decimate 2 --vv-scale paper --compare paper) on
# the calibration seeds; --room and CAL_RG_ARGS reach ridegen through a
# wrapper in DIR (study.sh's STUDY_RIDEGEN, msistudy --ridegen), since the
# manifest's realism column sets only --realism.
# Prints LAD and WAD r_f (and r against theta_g) and the SVC-VV figures; leaves report.txt and
# report.json in DIR. Copies the binaries into DIR first, so a rebuild
# during the run does not change them.
set -eu
cd "$(dirname "$0")/../.."
ROOM=${CAL_ROOM:-paper}
case "$ROOM" in flat|paper) ;; *) echo "calibrate_room: CAL_ROOM=$ROOM: need flat or paper" >&2; exit 2 ;; esac
N=${CAL_N:-10}; MIN=${CAL_MIN:-5}; DRIVE=${CAL_DRIVE:-4}; J=${CAL_JOBS:-2}
D=${1:-build/calibrate_room_$ROOM}
mkdir -p "$D/bin"
for t in ridegen msisim; do cp "build/host/$t" "$D/bin/$t"; done
B=$(cd "$D/bin" && pwd)
printf '#!/bin/sh\nexec "%s/ridegen" "$@" --room %s %s\n' "$B" "$ROOM" "${CAL_RG_ARGS:-}" >"$B/ridegen_room"
chmod +x "$B/ridegen_room"
STUDY_N=$N STUDY_MIN=$MIN STUDY_DRIVE=$DRIVE STUDY_JOBS=$J STUDY_REALISM=paper STUDY_VV=paper \
    STUDY_SEED_LAD=1100 STUDY_SEED_WAD=1200 STUDY_PERSON=1000 \
    STUDY_RIDEGEN="$B/ridegen_room" STUDY_MSISIM="$B/msisim" host_sim/scripts/study.sh "$D"
python3 - "$D/report.json" "$ROOM" "$N" "$MIN" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print("calibrate_room: room %s, %s riders, %s min: LAD r_f %.3f (SD %.3f), WAD r_f %.3f (SD %.3f) "
      "(against msisim's theta_g: LAD %.3f, WAD %.3f), "
      "SVC-VV WAD - LAD %.2f pp, F mean %.2f, F max %.2f, SVC p %.3f"
      % (sys.argv[2], sys.argv[3], sys.argv[4], d["lad_r_mean"], d["lad_r_sd"], d["wad_r_mean"],
         d["wad_r_sd"], d["lad_r_g_mean"], d["wad_r_g_mean"], d["svcvv_wad_minus_lad_pp"],
         d["svcvv_F_mean"], d["svcvv_F_max"], d["svc_p"]))
PY
