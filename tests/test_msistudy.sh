#!/usr/bin/env bash
# msistudy on a small cohort (4 participants, both order groups, LAD and
# WAD): the report's sections are there, per-trial means equal an
# independent awk over msisim's own CSV, -j 1 and -j 3 agree, and bad
# manifests are refused before any work starts, naming the line.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
S=${TOOLS:-build/host}/synthride; M=${TOOLS:-build/host}/msistudy
mkdir -p "$tmp/c"
ffmpeg -loglevel error -loop 1 -i tests/data/camera_320x240.png -t 60 -r 10 \
    -vf "scale=160:120,rotate='0.15*sin(2*PI*t/9)':fillcolor=gray" -f yuv4mpegpipe -pix_fmt gray "$tmp/c/v.y4m"
echo "participant,group,condition,imu,video,misc" >"$tmp/c/manifest.csv"
seed=1
for p in P1 P2 P3 P4; do
    case $p in P1|P2) g="LAD->WAD";; *) g="WAD->LAD";; esac
    for c in LAD WAD; do
        $S --minutes 1 --drive-minutes 1 --seed $seed -o "$tmp/c/$p-$c.csv"; seed=$((seed + 1))
        { echo "minute,misc"; echo "0,$((seed % 3))"; echo "1,$((seed % 4))"; } >"$tmp/c/$p-$c-misc.csv"
        echo "$p,$g,$c,$p-$c.csv,v.y4m,$p-$c-misc.csv" >>"$tmp/c/manifest.csv"
    done
done
$M -j 3 "$tmp/c/manifest.csv" >"$tmp/out3" 2>"$tmp/err3" && ok || bad "msistudy -j 3: $(tail -n 3 "$tmp/err3")"
$M -j 1 "$tmp/c/manifest.csv" >"$tmp/out1" 2>/dev/null && ok || bad "msistudy -j 1"
cmp -s "$tmp/out1" "$tmp/out3" && ok || bad "-j 1 and -j 3 differ"
[ "$(grep -c '^2x2 mixed ANOVA' "$tmp/out3")" = 4 ] && ok || bad "expected 4 ANOVA tables"
for e in Groups Conditions Interaction; do [ "$(grep -c "^  $e " "$tmp/out3")" = 4 ] && ok || bad "$e rows"; done
grep -q '^Paired t-test of r(theta_vv, theta_g), LAD vs WAD: .* t(3) = ' "$tmp/out3" && ok || bad "t-test line: $(grep Paired "$tmp/out3")"
[ "$(grep -c '^MSI vs MISC' "$tmp/out3")" = 4 ] && ok || bad "confusion lines"
grep -q '8/8 trials done\|8/8 trials' "$tmp/err3" && ok || bad "progress: $(cat "$tmp/err3")"
# per-trial mean MSI (SVC) against awk over msisim's CSV for P3 WAD
${TOOLS:-build/host}/msisim --imu "$tmp/c/P3-WAD.csv" --video "$tmp/c/v.y4m" --decimate 2 --out "$tmp/p3w.csv" >/dev/null
want=$(awk -F, 'NR>1 {s+=$4; n++} END {printf "%.4f", s/n}' "$tmp/p3w.csv")
got=$(awk '$1=="P3" && $3=="WAD" {sub("%","",$4); printf "%.4f", $4}' "$tmp/out3")
[ -n "$got" ] && [ "$got" = "$want" ] && ok || bad "P3 WAD mean SVC: msistudy $got, msisim CSV $want"
# bad manifests: clear error, exit 3, no work done
sed 's/P2-LAD.csv/nope.csv/' "$tmp/c/manifest.csv" >"$tmp/c/m1.csv"
expect 3 'm1.csv:4: IMU file .*nope.csv not found' -- $M "$tmp/c/m1.csv"
grep -v '^P4,WAD->LAD,WAD' "$tmp/c/manifest.csv" >"$tmp/c/m2.csv"
expect 3 'participant P4 has no WAD trial' -- $M "$tmp/c/m2.csv"
sed 's/^P1,LAD->WAD,WAD/P1,LAD->WAD,LAD/' "$tmp/c/manifest.csv" >"$tmp/c/m3.csv"
expect 3 'participant P1 has two LAD rows' -- $M "$tmp/c/m3.csv"
sed 's/^P3,WAD->LAD,LAD/P3,sideways,LAD/' "$tmp/c/manifest.csv" >"$tmp/c/m4.csv"
expect 3 'group "sideways"' -- $M "$tmp/c/m4.csv"
grep -q 'trials done\|trials$' "$tmp/err" && bad "work started for a bad manifest" || ok
expect 2 'unknown option' -- $M --frobnicate "$tmp/c/manifest.csv"
# the VVP options are passed on to msisim: P3 WAD's mean SVC-VV MSI (the
# per-trial table's "mean VV", over the steps with camera frames) is the
# one msisim's CSV under the same options gives, and not the defaults'
expect 2 '--vvp-kernel prewitt: need sobel or scharr' -- $M --vvp-kernel prewitt "$tmp/c/manifest.csv"
expect 2 '--vvp-bins ceil: need round or floor' -- $M --vvp-bins ceil "$tmp/c/manifest.csv"
$M -j 2 --vvp-kernel scharr --vvp-bins floor "$tmp/c/manifest.csv" >"$tmp/outo" 2>/dev/null && ok || bad "msistudy --vvp-kernel scharr --vvp-bins floor"
${TOOLS:-build/host}/msisim --imu "$tmp/c/P3-WAD.csv" --video "$tmp/c/v.y4m" --decimate 2 --vvp-kernel scharr \
    --vvp-bins floor --out "$tmp/p3wo.csv" >/dev/null
vv_of() { awk -F, 'NR>1 && $5!="" {s+=$5; n++} END {printf "%.4f", s/n}' "$1"; }
got_o=$(awk '$1=="P3" && $3=="WAD" {sub("%","",$6); print $6}' "$tmp/outo")
got_d=$(awk '$1=="P3" && $3=="WAD" {sub("%","",$6); print $6}' "$tmp/out3")
[ -n "$got_o" ] && [ "$got_o" = "$(vv_of "$tmp/p3wo.csv")" ] && [ "$got_d" = "$(vv_of "$tmp/p3w.csv")" ] && [ "$got_o" != "$got_d" ] \
    && ok || bad "P3 WAD mean SVC-VV: msistudy $got_o (defaults $got_d), msisim CSVs $(vv_of "$tmp/p3wo.csv") ($(vv_of "$tmp/p3w.csv"))"
finish test_msistudy
