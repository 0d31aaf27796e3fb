#!/usr/bin/env bash
# msistudy on a ride manifest (ridegen parameters, each ride streamed into
# msisim, no video files): a run to completion; the same study killed after
# its first trial and resumed gives the same report without rerunning the
# finished trial; a corrupted finished trial is redone; bad manifests give
# exit 3 naming the line (docs/study.md).
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
M=${TOOLS:-build/host}/msistudy
[ -x "$M" ] || make -C . all >/dev/null 2>&1 || bad "make all failed"
mk() { # the manifest: 3 participants, both groups, short rides
    echo "participant,group,condition,seed,minutes,drive_minutes,width,height"
    for p in 1 2 3; do
        g=LAD-\>WAD; [ $p = 2 ] && g=WAD-\>LAD
        for c in LAD WAD; do echo "P$p,$g,$c,$((10 + p)),0.4,0.3,160,64"; done
    done
}
mk >"$tmp/full.csv"
$M -j 2 "$tmp/full.csv" >"$tmp/full.out" 2>"$tmp/full.err" && ok || bad "full run: $(tail -n 3 "$tmp/full.err")"
grep -q '6/6 trials done, [0-9]* s elapsed' "$tmp/full.err" && ok || bad "progress lines: $(tail -n 2 "$tmp/full.err")"
grep -q 'about [0-9]* s left' "$tmp/full.err" && ok || bad "no time-left estimate"
[ "$(grep -c '^2x2 mixed ANOVA' "$tmp/full.out")" = 4 ] && ok || bad "report"
ls "$tmp"/full.study/*.y4m >/dev/null 2>&1 && bad "a video file was written" || ok
# run again: everything kept, same report
$M -j 2 "$tmp/full.csv" >"$tmp/again.out" 2>"$tmp/again.err" && ok || bad "second run"
grep -q '6 of 6 trials already complete' "$tmp/again.err" && ok || bad "not kept: $(head -2 "$tmp/again.err")"
cmp -s "$tmp/full.out" "$tmp/again.out" && ok || bad "kept results give another report"

# interrupted after the first finished trial, then resumed
mk >"$tmp/int.csv"
setsid $M -j 1 "$tmp/int.csv" >/dev/null 2>&1 &
pid=$!
for i in $(seq 1 600); do ls "$tmp"/int.study/*.done >/dev/null 2>&1 && break; sleep 0.05; done
kill -- -"$pid" 2>/dev/null; wait "$pid" 2>/dev/null
n=$(ls "$tmp"/int.study/*.done 2>/dev/null | wc -l)
[ "$n" -ge 1 ] && [ "$n" -lt 6 ] && ok || bad "interrupt: $n trials finished, want 1..5"
first=$(ls "$tmp"/int.study/*.done | head -1)
before=$(stat -c %Y.%s "${first%.done}.msi.csv")
sleep 1.1
$M -j 2 "$tmp/int.csv" >"$tmp/int.out" 2>"$tmp/int.err" && ok || bad "resume: $(tail -n 3 "$tmp/int.err")"
grep -q "$n of 6 trials already complete" "$tmp/int.err" && ok || bad "resume kept: $(head -2 "$tmp/int.err")"
[ "$(stat -c %Y.%s "${first%.done}.msi.csv")" = "$before" ] && ok || bad "a finished trial was rerun"
cmp -s "$tmp/full.out" "$tmp/int.out" && ok || bad "resumed study differs from the uninterrupted one"

# a corrupted finished trial (result changed, or its record) is redone
echo "0,0,0,0,0" >>"$tmp/int.study/P2-WAD.msi.csv"
sed -i 's/^0/1/;t;s/^[0-9a-f]/0/' "$tmp/int.study/P3-LAD.done"  # a key that starts with 0 too
$M -j 2 "$tmp/int.csv" >"$tmp/cor.out" 2>"$tmp/cor.err" && ok || bad "corrupted run"
grep -q '4 of 6 trials already complete' "$tmp/cor.err" && ok || bad "corrupted trials kept: $(head -2 "$tmp/cor.err")"
cmp -s "$tmp/full.out" "$tmp/cor.out" && ok || bad "redone trials give another report"

# the realism column (issue 26): none (or empty) keeps the keys of a
# manifest without the column, so the finished study is kept as it is;
# paper passes --realism paper to ridegen (its readings are whole LSBs of
# the ICM-20948) and is another trial key (redone, not kept)
mk | awk -F, 'NR == 1 { print $0 ",realism"; next } { print $0 "," (NR % 2 ? "none" : "") }' >"$tmp/rn.csv"
$M -j 2 --out-dir "$tmp/full.study" "$tmp/rn.csv" >"$tmp/rn.out" 2>"$tmp/rn.err" && ok || bad "realism none run"
grep -q '6 of 6 trials already complete' "$tmp/rn.err" && ok || bad "realism none changed the keys: $(head -2 "$tmp/rn.err")"
cmp -s "$tmp/full.out" "$tmp/rn.out" && ok || bad "realism none gives another report"
cp -r "$tmp/full.study" "$tmp/rp.study"
mk | awk -F, 'NR == 1 { print $0 ",realism"; next } { print $0 ",paper" }' >"$tmp/rp.csv"
$M -j 2 --out-dir "$tmp/rp.study" --compare paper --report-json "$tmp/rp.json" "$tmp/rp.csv" \
    >"$tmp/rp.out" 2>"$tmp/rp.err" && ok || bad "realism paper run: $(tail -n 3 "$tmp/rp.err")"
grep -q 'already complete' "$tmp/rp.err" && bad "realism paper kept the none trials" || ok
cmp -s "$tmp/rp.study/P1-LAD.imu.csv" "$tmp/full.study/P1-LAD.imu.csv" && bad "realism paper: same IMU as none" || ok
awk -F, 'NR > 1 { c = $2 / (9.80665 / 8192); d = c - int(c + (c < 0 ? -0.5 : 0.5)); if (d < 0) d = -d; if (d > m) m = d }
         END { exit !(NR > 100 && m < 0.005) }' "$tmp/rp.study/P2-WAD.imu.csv" && ok ||
    bad "realism paper did not reach ridegen (IMU not quantised)"
mk | awk -F, 'NR == 1 { print $0 ",realism"; next } { print $0 ",full" }' >"$tmp/rb.csv"
expect 3 'rb.csv:2: realism "full" is not none or paper' -- $M "$tmp/rb.csv"
expect 2 '--compare x: need paper or none' -- $M --compare x "$tmp/rp.csv"

# the summary: --compare paper ends the report with the paper's figures and
# the bands; --report-json holds the same numbers (the ANOVA's condition F
# and p, r, WAD - LAD) as JSON numbers
grep -q '^Against the paper' "$tmp/rp.out" && ok || bad "--compare paper: no comparison section"
grep -q 'SVC-VV, condition effect on max MSI, F *10.72 ' "$tmp/rp.out" && ok || bad "paper's max F missing"
grep -q '^Against the paper' "$tmp/full.out" && bad "comparison printed without --compare" || ok
python3 - "$tmp/rp.json" "$tmp/rp.out" "$tmp/rp.study" <<'PY' && ok || bad "report JSON"
import csv, json, math, re, sys
j = json.load(open(sys.argv[1]))
rep = open(sys.argv[2]).read()
for k in ("lad_r_mean", "lad_r_sd", "svc_F", "svc_p", "svcvv_F_mean", "svcvv_F_max", "svcvv_wad_minus_lad_pp"):
    assert isinstance(j[k], float), (k, j[k])
assert j["participants"] == 3 and j["realism"] == "paper", j
# the F and p of the report's condition rows (mean SVC, mean and max SVC-VV)
f = [float(re.split(r" +", l.strip())[5]) for l in rep.splitlines() if l.startswith("  Conditions")]
assert len(f) == 4, f
for got, want in ((j["svc_F"], f[0]), (j["svc_F_max"], f[1]), (j["svcvv_F_mean"], f[2]), (j["svcvv_F_max"], f[3])):
    assert abs(got - want) <= 1e-4 * max(1.0, abs(want)), (got, want)
# per-trial means: WAD - LAD of the SVC-VV's mean MSI
t = [l.split() for l in rep.splitlines() if re.match(r"^  P[0-9] ", l)]
lad = [float(x[5].rstrip("%")) for x in t if x[2] == "LAD"]
wad = [float(x[5].rstrip("%")) for x in t if x[2] == "WAD"]
d = sum(wad) / len(wad) - sum(lad) / len(lad)
assert abs(j["svcvv_wad_minus_lad_pp"] - d) < 1e-3, (j["svcvv_wad_minus_lad_pp"], d)
# r: against msisim's theta_g (lad_r_g_mean); r_f: against the measured
# f's direction (lad_r_mean, the paper's evaluation), and it differs
r = [float(x[7]) for x in t if x[2] == "LAD"]
rf = [float(x[8]) for x in t if x[2] == "LAD"]
assert abs(j["lad_r_g_mean"] - sum(r) / len(r)) < 1e-3, (j["lad_r_g_mean"], r)
assert abs(j["lad_r_mean"] - sum(rf) / len(rf)) < 1e-3, (j["lad_r_mean"], rf)
assert all(abs(a - b) > 1e-4 for a, b in zip(r, rf)), (r, rf)
# r_f of P1's LAD trial from its own files: theta_vv of msisim's CSV against
# atan2(ay, ax) of the ride's IMU CSV, row by row
m = list(csv.DictReader(open(sys.argv[3] + "/P1-LAD.msi.csv")))
u = list(csv.DictReader(open(sys.argv[3] + "/P1-LAD.imu.csv")))
x = [float(a["theta_vv"]) for a in m]
y = [math.degrees(math.atan2(float(b["ay"]), float(b["ax"]))) for b in u[:len(m)]]
mx, my = sum(x) / len(x), sum(y) / len(y)
cxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
want = cxy / math.sqrt(sum((a - mx) ** 2 for a in x) * sum((b - my) ** 2 for b in y))
got = [float(l[8]) for l in t if l[0] == "P1" and l[2] == "LAD"][0]
assert abs(got - want) < 1e-3, (got, want)
assert set(j["bands"]) >= {"lad_r_mean", "lad_r_sd", "svc_p", "svcvv_wad_minus_lad_pp", "svcvv_F_mean", "svcvv_F_max"}
assert j["bands"]["svc_p"]["in_band"] == (j["svc_p"] > 0.05)
PY

# study.sh: STUDY_REALISM picks the column and the names (paper: report.txt,
# report.json; none: report_none.*), the two never share a directory; and
# calibrate_study.sh rides other seeds and persons than the study
export STUDY_N=3 STUDY_MIN=0.1 STUDY_DRIVE=0.08 STUDY_W=32 STUDY_H=16
host_sim/scripts/study.sh "$tmp/st" 2>"$tmp/st.err" && ok || bad "study.sh paper: $(tail -n 2 "$tmp/st.err")"
STUDY_REALISM=none host_sim/scripts/study.sh "$tmp/st" 2>"$tmp/stn.err" && ok || bad "study.sh none: $(tail -n 2 "$tmp/stn.err")"
for f in report.txt report.json cohort.csv cohort.study report_none.txt report_none.json cohort_none.csv cohort_none.study; do
    [ -e "$tmp/st/$f" ] || bad "study.sh: no $f"
done
ok
grep -q ',paper$' "$tmp/st/cohort.csv" && grep -q ',none$' "$tmp/st/cohort_none.csv" && ok || bad "study.sh realism column"
grep -q '"realism": "paper"' "$tmp/st/report.json" && grep -q '"realism": "none"' "$tmp/st/report_none.json" && ok ||
    bad "study.sh JSON realism"
cmp -s "$tmp/st/report.txt" "$tmp/st/report_none.txt" && bad "paper and none studies gave the same report" || ok
expect 2 'STUDY_REALISM=full' -- env STUDY_REALISM=full host_sim/scripts/study.sh "$tmp/st"
CAL_N=3 CAL_MIN=0.1 CAL_DRIVE=0.08 CAL_IMU_ONLY=1 host_sim/scripts/calibrate_study.sh "$tmp/cal" >"$tmp/cal.out" 2>"$tmp/cal.err" &&
    ok || bad "calibrate_study.sh: $(tail -n 2 "$tmp/cal.err")"
grep -q '^Against the paper' "$tmp/cal.out" && grep -q 'seeds 1101.. LAD, 1201.. WAD, persons 1001..' "$tmp/cal.out" && ok ||
    bad "calibrate_study.sh output: $(head -3 "$tmp/cal.out")"
python3 -c "import json, sys; j = json.load(open(sys.argv[1])); assert isinstance(j['svc_F'], float) and j['svcvv_F_mean'] is None" \
    "$tmp/cal/report_imu.json" && ok || bad "calibrate_study.sh IMU-only JSON"
# its SVC per trial differs from the study's (other seeds, other persons)
s1=$(grep '^  P01 .* LAD ' "$tmp/st/report.txt" | awk '{print $4}'); s2=$(grep '^  C01 .* LAD ' "$tmp/cal/report_imu.txt" | awk '{print $4}')
[ -n "$s1" ] && [ -n "$s2" ] && [ "$s1" != "$s2" ] && ok || bad "calibration rides are the study's ($s1, $s2)"
unset STUDY_N STUDY_MIN STUDY_DRIVE STUDY_W STUDY_H

# bad manifests: exit 3 with the line, before any work
{ echo "participant,group,condition,seed,colour"; echo "P1,0,LAD,1,red"; } >"$tmp/b1.csv"
expect 3 'b1.csv:1: unknown column "colour"' -- $M "$tmp/b1.csv"
mk | sed '4s/,0.4,0.3,/,-2,0.3,/' >"$tmp/b2.csv"
expect 3 'b2.csv:4: minutes "-2"' -- $M "$tmp/b2.csv"
mk | sed '6s/,160,64$/,160,5000/' >"$tmp/b3.csv"
expect 3 'b3.csv:6: height "5000"' -- $M "$tmp/b3.csv"
mk | sed '4s/^P2,WAD->LAD,LAD/P1,LAD->WAD,LAD/' >"$tmp/b4.csv"
expect 3 'b4.csv:4: participant P1 has two LAD rows' -- $M "$tmp/b4.csv"
mk | sed '3s/,1[0-9],/,x1,/' >"$tmp/b5.csv"
expect 3 'b5.csv:3: seed "x1"' -- $M "$tmp/b5.csv"
ls -d "$tmp"/b*.study >/dev/null 2>&1 && bad "work started for a bad manifest" || ok
finish test_msistudy_rides
