#!/usr/bin/env bash
# Issue 25, every case of its "Why" (docs/reliability.md, section "Output
# files, bounded work, one writer"): bounded work (a huge time stamp, a huge
# gap), no writing through a planted link, FIFOs and device nodes written
# through and left in place, no output over an input, no two outputs on one
# path, one writer (msistudy's lock, msisim's commit), lost stdout reported,
# msistudy's workers stopped and reaped on SIGINT/SIGTERM, .partial removed
# on SIGINT/TERM/HUP/PIPE, `ulimit -f` a reported write error. Everything in
# a temporary directory: the device nodes are made there with mknod (no test
# touches a system device node); without mknod (no CAP_MKNOD) those checks
# are skipped and say so.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
B=${TOOLS:-build/host}
M=$B/msisim; R="$B/ridegen --condition LAD"; S=$B/synthride; ST=$B/msistudy; MON=$B/msimon
for x in "$M" "$B/ridegen" "$S" "$ST" "$MON"; do [ -x "$x" ] || { bad "$x missing (make all)"; finish test_reliability; exit 1; }; done
T=$tmp
is_link() { [ -L "$1" ]; }
sum() { cksum <"$1"; }
# wait_for FILE: up to 10 s for it to appear
# dfl: run with SIGINT, SIGPIPE and SIGHUP at their defaults (a background job
# of a script starts with SIGINT ignored, python with SIGPIPE, anything under
# nohup with SIGHUP: the SIGHUP case below would wait for ever)
dfl() { exec python3 -c 'import signal, os, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); signal.signal(signal.SIGPIPE, signal.SIG_DFL); signal.signal(signal.SIGHUP, signal.SIG_DFL); os.execv(sys.argv[1], sys.argv[1:])' "$@"; }
wait_for() { local k=0; while [ ! -e "$1" ] && [ $k -lt 100 ]; do sleep 0.1; k=$((k + 1)); done; [ -e "$1" ]; }

$S --minutes 0.1 --drive-minutes 0.05 -o "$T/ride.csv" 2>/dev/null || bad "synthride"
timeout 60 $M --imu "$T/ride.csv" --out "$T/ref.csv" --candump "$T/ref.log" >/dev/null 2>&1 || bad "reference run"
nref=$(wc -l <"$T/ref.csv")

# ---- 1. bounded work ----
printf 't,ax,ay,az,wx,wy,wz\n0,0,9.81,0,0,0,0\n1e300,0,9.81,0,0,0,0\n' >"$T/huge.csv"
for extra in "" "--strict" "--engine double"; do
    # shellcheck disable=SC2086
    expect 3 'huge.csv:3: time 1e\+300 s is outside -1e10 \.\. 1e10 s' -- timeout 10 $M --imu "$T/huge.csv" --out "$T/h.csv" $extra
    [ ! -e "$T/h.csv" ] && [ ! -e "$T/h.csv.partial" ] && ok || bad "huge time $extra: an output left"
done
head -n 602 "$T/ride.csv" >"$T/six.csv"; echo "10000,0,9.81,0,0,0,0" >>"$T/six.csv" # 6 s, then t = 10000 s
expect 3 'six.csv:602: gap of 9994.01 s from line 601 .* over --max-gap 1 s' -- timeout 10 $M --imu "$T/six.csv" --out "$T/g.csv"
[ ! -e "$T/g.csv" ] && ok || bad "gap: output left"
expect 0 'grid split at 1 gaps' -- timeout 10 $M --imu "$T/six.csv" --out "$T/g.csv" --gap split
n=$(wc -l <"$T/g.csv")
[ "$n" = 602 ] && ok || bad "--gap split: $n lines, want 602 (601 rows + the one after the gap + header)"
tail -n 1 "$T/g.csv" | grep -q '^10000.000000,' && ok || bad "--gap split: last row $(tail -n 1 "$T/g.csv" | cut -c1-30)"
expect 2 'max-gap' -- $M --imu "$T/six.csv" --out "$T/g.csv" --max-gap 5000
expect 2 'max-gap' -- $M --imu "$T/six.csv" --out "$T/g.csv" --max-gap 0
expect 2 'gap' -- $M --imu "$T/six.csv" --out "$T/g.csv" --gap fill
# a 1.5 s gap: an error by default, filled (held) with --max-gap 2
awk -F, 'NR == 1 || $1 < 2 || $1 >= 3.5' "$T/ride.csv" >"$T/gap15.csv"
expect 3 'gap15.csv:[0-9]+: gap of 1.51 s' -- $M --imu "$T/gap15.csv" --out "$T/g15.csv"
expect 0 '' -- $M --imu "$T/gap15.csv" --out "$T/g15.csv" --max-gap 2
[ "$(wc -l <"$T/g15.csv")" = "$nref" ] && ok || bad "--max-gap 2: $(wc -l <"$T/g15.csv") lines, want $nref"
# a 0.5 s gap: filled by default, as before
awk -F, 'NR == 1 || $1 < 2 || $1 >= 2.5' "$T/ride.csv" >"$T/gap05.csv"
expect 0 '' -- $M --imu "$T/gap05.csv" --out "$T/g05.csv"
[ "$(wc -l <"$T/g05.csv")" = "$nref" ] && ok || bad "0.5 s gap: $(wc -l <"$T/g05.csv") lines"

# ---- 2. safe output paths ----
echo precious >"$T/precious.txt"
ln -s precious.txt "$T/out.csv.partial"
expect 1 'out.csv.partial exists and is a symlink: not written through' -- $M --imu "$T/ride.csv" --out "$T/out.csv"
[ "$(cat "$T/precious.txt")" = precious ] && ok || bad "precious.txt written through a planted link"
[ ! -e "$T/out.csv" ] && ! is_link "$T/out.csv" && ok || bad "out.csv appeared"
is_link "$T/out.csv.partial" && ok || bad "the planted link was removed or replaced"
rm -f "$T/out.csv.partial"
ln -s precious.txt "$T/r.imu.partial"
expect 3 'r.imu.partial exists and is a symlink' -- $R --minutes 0.05 --drive-minutes 0.05 --no-video --imu "$T/r.imu"
[ "$(cat "$T/precious.txt")" = precious ] && ok || bad "ridegen wrote through a planted link"
rm -f "$T/r.imu.partial"
# a stale .partial (a SIGKILLed run's, nobody holds it): replaced
echo stale >"$T/st.csv.partial"
expect 0 '' -- $M --imu "$T/ride.csv" --out "$T/st.csv"
cmp -s "$T/st.csv" "$T/ref.csv" && [ ! -e "$T/st.csv.partial" ] && ok || bad "stale .partial"
# a symlink at PATH: followed, the link stays, its target gets the output
ln -s tgt.csv "$T/lnk.csv"
expect 0 '' -- $M --imu "$T/ride.csv" --out "$T/lnk.csv"
is_link "$T/lnk.csv" && cmp -s "$T/tgt.csv" "$T/ref.csv" && ok || bad "symlink at PATH not followed"
expect 0 '' -- $M --imu "$T/ride.csv" --out "$T/lnk.csv" # the target there now: replaced atomically
is_link "$T/lnk.csv" && cmp -s "$T/tgt.csv" "$T/ref.csv" && ok || bad "symlink to an existing file"
# a FIFO: its reader gets the whole output, the FIFO stays
mkfifo "$T/f"
timeout 20 cat "$T/f" >"$T/fifo.got" &
cpid=$!
expect 0 '' -- timeout 20 $M --imu "$T/ride.csv" --out "$T/f"
wait $cpid
cmp -s "$T/fifo.got" "$T/ref.csv" && ok || bad "FIFO reader got $(wc -c <"$T/fifo.got") bytes"
[ -p "$T/f" ] && ok || bad "the FIFO was replaced"
timeout 20 cat "$T/f" >"$T/fifo2.got" &
cpid=$!
expect 0 '' -- timeout 20 $R --minutes 0.05 --drive-minutes 0.05 --no-video --imu "$T/f"
wait $cpid
expect 0 "" -- $R --minutes 0.05 --drive-minutes 0.05 --no-video --imu "$T/r.csv"
cmp -s "$T/fifo2.got" "$T/r.csv" && [ -p "$T/f" ] && ok || bad "ridegen into a FIFO"
# a stdout alias (/proc/self/fd/1, treated as /dev/stdout and "-"): streamed to standard output
timeout 20 $M --imu "$T/ride.csv" --out /proc/self/fd/1 2>/dev/null | cat >"$T/so.csv"
cmp -s "$T/so.csv" "$T/ref.csv" && ok || bad "--out /proc/self/fd/1"
# character devices (made here, as /dev/null is: 1,3) written through and left
if mknod "$T/null" c 1 3 2>/dev/null; then
    before=$(stat -c '%F %t,%T %i' "$T/null")
    expect 0 '' -- $M --imu "$T/ride.csv" --out "$T/null" --candump "$T/null"
    expect 0 "" -- $R --minutes 0.05 --drive-minutes 0.05 --width 64 --height 48 --imu "$T/null" --video "$T/null2"
    rm -f "$T/null2"
    [ "$(stat -c '%F %t,%T %i' "$T/null")" = "$before" ] && ok || bad "device node replaced: $(stat -c '%F %i' "$T/null")"
    [ ! -e "$T/null.partial" ] && ok || bad "a null.partial"
    if mknod "$T/blk" b 7 200 2>/dev/null; then
        expect 2 'blk: a block device: refused' -- $M --imu "$T/ride.csv" --out "$T/blk"
        [ -b "$T/blk" ] && ok || bad "block node replaced"
    fi
else
    echo "test_reliability: mknod not permitted here: device-node checks skipped" >&2
fi
python3 -c 'import socket,sys; s=socket.socket(socket.AF_UNIX); s.bind(sys.argv[1])' "$T/sock" 2>/dev/null &&
    expect 2 'sock: a socket: refused' -- $M --imu "$T/ride.csv" --out "$T/sock"
mkdir "$T/adir"
expect 1 'adir: is a directory' -- $M --imu "$T/ride.csv" --out "$T/adir"

# ---- 3. no output over an input, no two outputs on one path ----
cp "$T/ride.csv" "$T/in.csv"; s0=$(sum "$T/in.csv")
expect 2 '--out .*in.csv is the input --imu' -- $M --imu "$T/in.csv" --out "$T/in.csv"
expect 2 '--candump .*in.csv is the input --imu' -- $M --imu "$T/in.csv" --candump "$T/in.csv"
ln -s in.csv "$T/alias.csv"; ln "$T/in.csv" "$T/hard.csv"
expect 2 'is the input --imu' -- $M --imu "$T/in.csv" --out "$T/alias.csv"
expect 2 'is the input --imu' -- $M --imu "$T/in.csv" --out "$T/hard.csv"
expect 2 'is the input --imu' -- $M --imu - --out "$T/in.csv" <"$T/in.csv"
[ "$(sum "$T/in.csv")" = "$s0" ] && ok || bad "the input was changed"
$R --minutes 0.05 --drive-minutes 0.05 --width 64 --height 48 --imu "$T/v.imu" --video "$T/v.y4m" 2>/dev/null
s1=$(sum "$T/v.y4m")
expect 2 '--out .*v.y4m is the input --video' -- $M --imu "$T/v.imu" --video "$T/v.y4m" --out "$T/v.y4m"
[ "$(sum "$T/v.y4m")" = "$s1" ] && ok || bad "the video was changed"
expect 2 '--out .*X and --candump .*X are the same file' -- $M --imu "$T/ride.csv" --out "$T/X" --candump "$T/./X"
[ ! -e "$T/X" ] && [ ! -e "$T/X.partial" ] && ok || bad "X written"
grep -q 'earlier run' "$T/err" && bad "says 'earlier run'" || ok
expect 2 'are the same file' -- $R --minutes 0.05 --drive-minutes 0.05 --imu "$T/Y" --video "$T/Y"
[ ! -e "$T/Y" ] && ok || bad "ridegen Y written"

# ---- 4. one writer ----
# msisim: a second run on one --out while the first still writes it
mkfifo "$T/in.fifo"
exec 7<>"$T/in.fifo"
$M --imu "$T/in.fifo" --out "$T/w.csv" >/dev/null 2>"$T/w1.err" 7>&- &
w1=$!
head -n 1 "$T/ride.csv" >&7
if wait_for "$T/w.csv.partial"; then ok; else bad "first writer's .partial"; fi
expect 1 'w.csv: another process is writing it' -- $M --imu "$T/ride.csv" --out "$T/w.csv"
tail -n +2 "$T/ride.csv" >&7
exec 7>&-
wait $w1; rc=$?
[ $rc = 0 ] && cmp -s "$T/w.csv" "$T/ref.csv" && ok || bad "first writer: rc $rc, $(cat "$T/w1.err")"
# msistudy: a second run on one study directory
{ echo "participant,group,condition,seed,minutes,drive_minutes,width,height"
  for p in 1 2 3; do g=LAD-\>WAD; [ $p = 2 ] && g=WAD-\>LAD
      for c in LAD WAD; do echo "P$p,$g,$c,$((20 + p)),0.3,0.2,96,48"; done; done; } >"$T/st.csv"
mkdir -p "$T/st.study"
ln -s ../precious.txt "$T/st.study/P1-LAD.msi.csv.partial" # planted where msistudy writes
ln -s ../precious.txt "$T/st.study/P1-LAD.log"
ln -s ../precious.txt "$T/st.study/P1-LAD.done.partial"
$ST -j 1 "$T/st.csv" >"$T/st1.out" 2>"$T/st1.err" &
s1pid=$!
wait_for "$T/st.study/.msistudy.lock" && sleep 0.3
expect 2 "another msistudy \(pid $s1pid\) is using .*st.study" -- $ST -j 1 "$T/st.csv"
wait $s1pid; rc=$?
[ $rc = 0 ] && grep -q '^2x2 mixed ANOVA' "$T/st1.out" && ok || bad "first msistudy: rc $rc $(tail -n 2 "$T/st1.err")"
[ "$(cat "$T/precious.txt")" = precious ] && ok || bad "msistudy wrote through a planted link"
expect 0 '6 of 6 trials already complete' -- $ST "$T/st.csv" # every .done record's hash right
cmp -s "$T/out" "$T/st1.out" && ok || bad "the kept study's report differs"

# ---- 5. every lost write reported ----
expect 1 'msistudy: <stdout>: write error: No space left' -- sh -c "$ST '$T/st.csv' >/dev/full"
expect 1 'msimon: <stdout>: write error: No space left' -- sh -c "$MON --csv '$T/ref.log' >/dev/full"
expect 1 'msimon: <stdout>: write error: File too large' -- sh -c "ulimit -f 1; $MON --csv '$T/ref.log' >'$T/mon.csv'"

# ---- 6. signals ----
# msistudy's workers stopped and reaped (the signal to its pid only)
rm -rf "$T/st.study"
for sig in INT TERM; do
    $ST -j 2 "$T/st.csv" >/dev/null 2>&1 &
    sp=$!
    k=0; kids=""; gk=""
    while [ $k -lt 100 ]; do
        kids=$(ps -o pid= --ppid $sp | tr -d ' ')
        [ -n "$kids" ] && gk=$(for c in $kids; do ps -o pid= --ppid "$c"; done | tr -d ' ') && [ -n "$gk" ] && break
        sleep 0.1; k=$((k + 1))
    done
    [ -n "$kids" ] && ok || bad "no workers seen"
    kill -$sig $sp
    wait $sp; rc=$?
    want=$([ $sig = INT ] && echo 130 || echo 143)
    [ $rc = "$want" ] && ok || bad "msistudy SIG$sig: exit $rc, want $want"
    left=""
    for p in $kids $gk; do # a zombie (its parent gone, not yet reaped by init) is not running
        st=$(ps -o stat= -p "$p" 2>/dev/null); case $st in ""|Z*) ;; *) left="$left $p($st)";; esac
    done
    [ -z "$left" ] && ok || bad "SIG$sig: workers still running:$left"
    ls "$T"/st.study/*.partial >/dev/null 2>&1 && bad "SIG$sig: a .partial left: $(ls "$T"/st.study/*.partial)" || ok
done
expect 0 '' -- timeout 300 $ST -j 2 "$T/st.csv" # a rerun after that completes
# msisim: .partial removed and said so, dies of the signal
for sig in INT TERM HUP PIPE; do
    rm -f "$T/sg.csv" "$T/sg.csv.partial"
    exec 7<>"$T/in.fifo"
    # (a background job of a script starts with SIGINT ignored, python with SIGPIPE: dfl restores both)
    dfl $M --imu "$T/in.fifo" --out "$T/sg.csv" >/dev/null 2>"$T/sg.err" 7>&- &
    mp=$!
    head -n 1 "$T/ride.csv" >&7
    wait_for "$T/sg.csv.partial" || bad "SIG$sig: no .partial to remove"
    kill -$sig $mp
    wait $mp 2>/dev/null; rc=$? # (no "Hangup" job notice)
    exec 7>&-
    [ $rc -gt 128 ] && ok || bad "msisim SIG$sig: exit $rc"
    [ ! -e "$T/sg.csv.partial" ] && [ ! -e "$T/sg.csv" ] && ok || bad "SIG$sig: .partial or output left"
    grep -q "msisim: SIG$sig: .*sg.csv not written" "$T/sg.err" && ok || bad "SIG$sig message: $(cat "$T/sg.err")"
done
# ulimit -f: "write error: File too large", each tool's write-error status
# (msisim 1; ridegen and synthride 3, "output not written"), nothing left
for tool in msisim ridegen synthride; do
    case $tool in
    msisim) cmd="$M --imu '$T/ride.csv' --out '$T/fz.out'"; want=1;;
    ridegen) cmd="$R --minutes 0.05 --drive-minutes 0.05 --no-video --imu '$T/fz.out'"; want=3;;
    synthride) cmd="$S --minutes 0.1 --drive-minutes 0.05 -o '$T/fz.out'"; want=3;;
    esac
    expect $want 'fz.out.partial: write error: File too large' -- sh -c "ulimit -f 4; $cmd"
    [ ! -e "$T/fz.out" ] && [ ! -e "$T/fz.out.partial" ] && ok || bad "$tool under ulimit -f: a file left"
done

finish test_reliability
