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
