#!/usr/bin/env bash
# The bad-input table (docs/interfaces.md sections 2-4, docs/msisim.md "Exit
# status" and "Output files"): every bad-input case of msisim, for both
# engines, checked for its exit status, its message on stderr (file and
# line or frame where INTERFACES requires it) and the output-file rule:
#   on any failure FILE.partial is removed and --out FILE / --candump FILE
#   are left exactly as they were: an earlier run's file stays byte for
#   byte (stderr then says it is from an earlier run), and no new file
#   appears.
# Also the bad arguments of msimon, msistudy, ridegen and synthride.
# test_cli.sh and test_video_cli.sh test some of these cases one by one
# (and the good runs); this script is the systematic table.
set -u
cd "$(dirname "$0")/.."
B=${TOOLS:-build/host}; M=$B/msisim
. tests/lib.sh

EARLIER="earlier run, complete"
# bad_run RC PATTERN ENGINE [MSG] -- msisim args...: msisim with --out and
# (fixed engine) --candump over files of an earlier run. MSG 1: the outputs
# were open when the error came, so stderr must say they were not written.
bad_run() {
    local rc=$1 pat=$2 eng=$3 msg=$4; shift 5
    local extra=() got
    echo "$EARLIER" >"$tmp/o.csv"; echo "$EARLIER" >"$tmp/d.log"
    [ "$eng" = fixed ] && extra=(--candump "$tmp/d.log")
    "$M" "$@" --engine "$eng" --out "$tmp/o.csv" "${extra[@]}" >"$tmp/out" 2>"$tmp/err"; got=$?
    local what="msisim $* --engine $eng"
    if [ "$got" != "$rc" ]; then bad "$what -> exit $got, want $rc ($(head -c 300 "$tmp/err"))"; return; fi
    if ! grep -qE -- "$pat" "$tmp/err"; then bad "$what -> stderr lacks /$pat/: $(head -c 300 "$tmp/err")"; return; fi
    if [ "$(cat "$tmp/o.csv")" != "$EARLIER" ] || [ "$(cat "$tmp/d.log")" != "$EARLIER" ]; then
        bad "$what -> an earlier output was replaced"; return; fi
    if ls "$tmp"/*.partial >/dev/null 2>&1; then bad "$what -> .partial left: $(ls "$tmp"/*.partial)"; return; fi
    if [ "$msg" = 1 ] && ! grep -q 'o.csv not written; the file there is from an earlier run' "$tmp/err"; then
        bad "$what -> no 'not written' notice: $(head -c 300 "$tmp/err")"; return; fi
    ok
}
# no_new FILE...: none of these exists, nor its .partial
no_new() {
    local f
    for f in "$@"; do
        if [ -e "$f" ] || [ -e "$f.partial" ]; then bad "left behind: $(ls -d "$f"*)"; return; fi
    done
    ok
}

# ---- inputs --------------------------------------------------------------
$B/synthride --minutes 0.5 --seed 11 -o "$tmp/ride.csv" && ok || bad "synthride"
H='t,ax,ay,az,wx,wy,wz'; R='0,0,9.81,0,0,0,0'
mk() { printf "$H\n$R\n%s\n" "$2" >"$tmp/$1.csv"; }
mk fields_short '0.01,0,9.81,0,0,0'
mk fields_long  '0.01,0,9.81,0,0,0,0,1'
mk nonnum       '0.01,0,9.81,zero,0,0,0'
mk emptyfield   '0.01,0,9.81,,0,0,0'
mk nan          '0.01,0,nan,0,0,0,0'
mk inf          '0.01,0,9.81,0,-inf,0,0'
mk overflow     '0.01,0,9.81e999,0,0,0,0'
mk backwards    '-0.01,0,9.81,0,0,0,0'
mk duptime      '0,0,9.81,0,0,0,0'
printf "$H\n$R\n\n0.02,0,9.81,0,0,0,0\n" >"$tmp/blank.csv"
printf "$H\n$R\n0.01,0,9.81,0,0,0,0\n0.02,0,9.81,0,0,0,0\n0.03,0,9.81,0,0,0,0\n0.08,0,9.81,0,0,0,0\n" >"$tmp/gap.csv"
awk 'NR == 1 || NR % 2 == 0' "$tmp/ride.csv" >"$tmp/half.csv"     # 50 Hz
{ printf "$H\n$R\n0.01,0,9.81,0,0,0,"; head -c 5000 /dev/zero | tr '\0' 0; printf '\n'; } >"$tmp/longline.csv"
printf 't,ax,ay,az,wx,wy\n0,0,9.81,0,0,0\n' >"$tmp/missing.csv"
printf 't,ax,ay,az,wx,wy,wz,ay\n0,0,9.81,0,0,0,0,1\n' >"$tmp/dupcol.csv"
: >"$tmp/zero.csv"
printf "$H\n" >"$tmp/header_only.csv"
printf "$H\n0,0,0.5,0,0,0,0\n" >"$tmp/weak.csv"
# a bad row in the middle: 1500 good rows (15 s of output written) first
head -n 1501 "$tmp/ride.csv" >"$tmp/mid.csv"; echo "15.00,0.1,9.8,0.2,x,0,0" >>"$tmp/mid.csv"
tail -n +1503 "$tmp/ride.csv" >>"$tmp/mid.csv"

for e in fixed double; do
    # IMU CSV (docs/interfaces.md 2): FILE:LINE, exit 3
    bad_run 3 'fields_short.csv:3: expected 7 fields, got 6' $e 1 -- --imu "$tmp/fields_short.csv"
    bad_run 3 'fields_long.csv:3: expected 7 fields, got 8' $e 1 -- --imu "$tmp/fields_long.csv"
    bad_run 3 'nonnum.csv:3: field 4 \(az\) is not a number: "zero"' $e 1 -- --imu "$tmp/nonnum.csv"
    bad_run 3 'emptyfield.csv:3: field 4 \(az\) is empty' $e 1 -- --imu "$tmp/emptyfield.csv"
    bad_run 3 'nan.csv:3: field 3 \(ay\) is not finite' $e 1 -- --imu "$tmp/nan.csv"
    bad_run 3 'inf.csv:3: field 5 \(wx\) is not finite' $e 1 -- --imu "$tmp/inf.csv"
    bad_run 3 'overflow.csv:3: field 3 \(ay\) is not finite' $e 1 -- --imu "$tmp/overflow.csv"
    # out-of-order and repeated times: errors with --strict (without it the
    # rows are dropped and counted, tests/test_resample.sh)
    bad_run 3 'backwards.csv:3: time not increasing' $e 1 -- --imu "$tmp/backwards.csv" --strict
    bad_run 3 'duptime.csv:3: time not increasing' $e 1 -- --imu "$tmp/duptime.csv" --strict
    bad_run 3 'gap.csv:6: gap of 0.050 s before this row \(--strict\)' $e 1 -- --imu "$tmp/gap.csv" --strict
    # --resample off: one step per row, so only 95..105 Hz
    bad_run 3 'half.csv: sampled at 50.00 Hz: --resample off' $e 1 -- --imu "$tmp/half.csv" --resample off
    bad_run 3 'blank.csv:3: empty line' $e 1 -- --imu "$tmp/blank.csv"
    bad_run 3 'longline.csv:3: line longer than' $e 1 -- --imu "$tmp/longline.csv"
    bad_run 3 'mid.csv:1502: field 5 \(wx\) is not a number' $e 1 -- --imu "$tmp/mid.csv"
    bad_run 3 'missing.csv:1: missing column "wz"' $e 0 -- --imu "$tmp/missing.csv"
    bad_run 3 'dupcol.csv:1: duplicate column "ay"' $e 0 -- --imu "$tmp/dupcol.csv"
    bad_run 3 'zero.csv:1: empty file \(no header line\)' $e 0 -- --imu "$tmp/zero.csv"
    bad_run 3 'header_only.csv: no samples after the header' $e 1 -- --imu "$tmp/header_only.csv"
    bad_run 3 'weak.csv: first IMU sample has \|f\| < 1' $e 1 -- --imu "$tmp/weak.csv"
    bad_run 3 'nosuch.csv.*(cannot open|No such file)' $e 0 -- --imu "$tmp/nosuch.csv"
    bad_run 3 'missing column "Time \(s\)"' $e 0 -- --imu "$tmp/ride.csv" --imu-col 't=Time (s)'
    # importer options: usage errors, exit 2, nothing opened
    bad_run 2 'imu-col: unknown key "bogus"' $e 0 -- --imu "$tmp/ride.csv" --imu-col bogus=x
    bad_run 2 'imu-col: expected KEY=NAME' $e 0 -- --imu "$tmp/ride.csv" --imu-col ax
    bad_run 2 'time-unit: unknown unit "min"' $e 0 -- --imu "$tmp/ride.csv" --time-unit min
    bad_run 2 'acc-unit' $e 0 -- --imu "$tmp/ride.csv" --acc-unit furlongs
    bad_run 2 'gyro-unit: unknown unit' $e 0 -- --imu "$tmp/ride.csv" --gyro-unit rpm
    bad_run 2 'axis-remap: raw axis x used twice' $e 0 -- --imu "$tmp/ride.csv" --axis-remap x=x,y=x,z=z
    bad_run 2 'axis-remap: head axis y missing' $e 0 -- --imu "$tmp/ride.csv" --axis-remap x=y
    # stream options
    bad_run 2 "--resample: 'sometimes' is not auto or off" $e 0 -- --imu "$tmp/ride.csv" --resample sometimes
    bad_run 2 '--acc and --gyro go together' $e 0 -- --acc "$tmp/ride.csv"
    bad_run 2 '--imu or --acc and --gyro, not both' $e 0 -- --imu "$tmp/ride.csv" --acc "$tmp/ride.csv" --gyro "$tmp/ride.csv"
    bad_run 2 'need --resample auto' $e 0 -- --acc "$tmp/ride.csv" --gyro "$tmp/ride.csv" --resample off
done

# Y4M (docs/interfaces.md 3): frame number named, exit 3, both engines
$B/synthride --minutes 0.05 --seed 2 -o "$tmp/imu.csv"
ffmpeg -loglevel error -f lavfi -i testsrc=size=64x48:rate=30 -t 2 -f yuv4mpegpipe -pix_fmt gray "$tmp/v.y4m" && ok || bad "ffmpeg"
head -c $(( $(stat -c %s "$tmp/v.y4m") - 1000 )) "$tmp/v.y4m" >"$tmp/trunc.y4m"       # inside frame 59
head -c $(( ($(stat -c %s "$tmp/v.y4m") - 1000) / 2 )) "$tmp/v.y4m" >"$tmp/trunc_mid.y4m"
printf 'YUV4MPEG2 W64 H48 F30:1 Cmono\nFRAME\n' >"$tmp/frame0.y4m"
{ head -n 1 "$tmp/v.y4m"; printf 'FRAMX\n'; } >"$tmp/marker.y4m"
printf 'NOTY4M W64 H48\n' >"$tmp/magic.y4m"
: >"$tmp/empty.y4m"
printf 'YUV4MPEG2 W64 F30:1 Cmono\n' >"$tmp/noh.y4m"
printf 'YUV4MPEG2 W64 H48 F30:0 Cmono\n' >"$tmp/rate0.y4m"
printf 'YUV4MPEG2 W64 H48 Fx:1 Cmono\n' >"$tmp/ratex.y4m"
printf 'YUV4MPEG2 W64 H48 F30:1 C420p10\n' >"$tmp/deep.y4m"
printf 'YUV4MPEG2 W4000 H48 F30:1 Cmono\n' >"$tmp/wide.y4m"
for e in fixed double; do
    V=(--imu "$tmp/imu.csv" --video)
    bad_run 3 'trunc.y4m: frame 59: truncated' $e 1 -- "${V[@]}" "$tmp/trunc.y4m"
    bad_run 3 'trunc_mid.y4m: frame (2[0-9]|3[0-9]): truncated' $e 1 -- "${V[@]}" "$tmp/trunc_mid.y4m"
    bad_run 3 'frame0.y4m: frame 0: truncated' $e 1 -- "${V[@]}" "$tmp/frame0.y4m"
    bad_run 3 'marker.y4m: frame 0: expected FRAME' $e 0 -- "${V[@]}" "$tmp/marker.y4m"
    bad_run 3 'magic.y4m: not a YUV4MPEG2 stream' $e 0 -- "${V[@]}" "$tmp/magic.y4m"
    bad_run 3 'empty.y4m: empty file' $e 0 -- "${V[@]}" "$tmp/empty.y4m"
    bad_run 3 'noh.y4m: header: missing H' $e 0 -- "${V[@]}" "$tmp/noh.y4m"
    bad_run 3 'rate0.y4m: header: bad frame rate' $e 0 -- "${V[@]}" "$tmp/rate0.y4m"
    bad_run 3 'ratex.y4m: header: bad frame rate' $e 0 -- "${V[@]}" "$tmp/ratex.y4m"
    bad_run 3 'deep.y4m: header: unsupported colour space "C420p10"' $e 0 -- "${V[@]}" "$tmp/deep.y4m"
    bad_run 3 'wide.y4m.*exceeds the maximum' $e 0 -- "${V[@]}" "$tmp/wide.y4m"
    bad_run 3 'none.y4m.*(cannot open|No such file)' $e 0 -- "${V[@]}" "$tmp/none.y4m"
    bad_run 2 'decimate' $e 0 -- "${V[@]}" "$tmp/v.y4m" --decimate 0
    bad_run 2 'video-t0' $e 0 -- "${V[@]}" "$tmp/v.y4m" --video-t0 nan
    # standard input: named <stdin>
    bad_run 3 '<stdin>: frame 59: truncated' $e 1 -- "${V[@]}" - <"$tmp/trunc.y4m"
    bad_run 3 '<stdin>: empty file' $e 0 -- "${V[@]}" - </dev/null
done

# FFmpeg inputs and image lists (docs/interfaces.md 3): the file named
head -c 20000 /dev/urandom >"$tmp/junk.mp4"
mkdir -p "$tmp/cam0/data"
ffmpeg -loglevel error -f lavfi -i testsrc=size=64x48:rate=30 -frames:v 3 -start_number 0 "$tmp/cam0/data/%d.png" \
    && ok || bad "ffmpeg pngs"
cp "$tmp/junk.mp4" "$tmp/cam0/data/junk.png"
printf '#timestamp [ns],filename\n0,0.png\n33333333,gone.png\n' >"$tmp/cam0/gone.csv"
printf '#timestamp [ns],filename\n' >"$tmp/cam0/empty.csv"
printf '0,0.png\n33333333,1.png\n66666666,junk.png\n' >"$tmp/cam0/junk.csv"
printf '0,0.png\n0,1.png\n' >"$tmp/cam0/order.csv"
for e in fixed double; do
    F=(--imu "$tmp/imu.csv" --video-frames)
    bad_run 3 'junk.mp4: not a video FFmpeg can read' $e 0 -- --imu "$tmp/imu.csv" --video "$tmp/junk.mp4"
    bad_run 3 'none.mp4: cannot open' $e 0 -- --imu "$tmp/imu.csv" --video "$tmp/none.mp4"
    bad_run 3 'gone.csv:3: .*data/gone.png: cannot open' $e 0 -- "${F[@]}" "$tmp/cam0/gone.csv"
    bad_run 3 'empty.csv: no images listed' $e 0 -- "${F[@]}" "$tmp/cam0/empty.csv"
    bad_run 3 'order.csv:2: time stamp 0 ns is not after' $e 0 -- "${F[@]}" "$tmp/cam0/order.csv"
    bad_run 3 'junk.csv: frame 2: .*junk.png' $e 1 -- "${F[@]}" "$tmp/cam0/junk.csv"
    bad_run 3 'none.csv: cannot open' $e 0 -- "${F[@]}" "$tmp/cam0/none.csv"
done

# CLI usage errors (exit 2): nothing opened, earlier outputs untouched
for e in fixed double; do
    bad_run 2 'imu FILE is required' $e 0 --
    bad_run 2 "unknown option '--bogus'" $e 0 -- --imu "$tmp/ride.csv" --bogus 1
    bad_run 2 "unexpected argument 'stray'" $e 0 -- --imu "$tmp/ride.csv" stray
    bad_run 2 'hill-n' $e 0 -- --imu "$tmp/ride.csv" --hill-n 0
    bad_run 2 'cf-gain' $e 0 -- --imu "$tmp/ride.csv" --cf-gain nan
    bad_run 2 'gravity' $e 0 -- --imu "$tmp/ride.csv" --gravity up
    bad_run 2 'can-base' $e 0 -- --imu "$tmp/ride.csv" --can-base 0x800
    bad_run 2 'can-name' $e 0 -- --imu "$tmp/ride.csv" --can-name 'a b'
    bad_run 2 '1..15 characters, no space, CR or LF' $e 0 -- --imu "$tmp/ride.csv" --can-name "$(printf 'can0\rx')"
    bad_run 2 '1..15 characters, no space, CR or LF' $e 0 -- --imu "$tmp/ride.csv" --can-name "$(printf 'can\n0')"
done
bad_run 2 'need --engine fixed' double 0 -- --imu "$tmp/ride.csv" --candump "$tmp/d.log"
expect 2 'cannot both use standard output' -- $M --imu "$tmp/ride.csv" --out - --candump -

# outputs that cannot be written: exit 1, neither output appears
expect 1 'nodir/o.csv.partial: No such file' -- $M --imu "$tmp/ride.csv" --out "$tmp/nodir/o.csv" --candump "$tmp/n1.log"
no_new "$tmp/n1.log"
expect 1 'nodir/d.log.partial: No such file' -- $M --imu "$tmp/ride.csv" --out "$tmp/n2.csv" --candump "$tmp/nodir/d.log"
no_new "$tmp/n2.csv"
mkdir -p "$tmp/adir"
expect 1 'adir: is a directory' -- $M --imu "$tmp/ride.csv" --out "$tmp/adir" --candump "$tmp/n3.log"
no_new "$tmp/n3.log"
expect 1 'adir: is a directory' -- $M --imu "$tmp/ride.csv" --out "$tmp/n4.csv" --candump "$tmp/adir"
no_new "$tmp/n4.csv"
for e in fixed double; do
    $M --imu "$tmp/ride.csv" --out - --engine $e >/dev/full 2>"$tmp/err"; rc=$?
    [ $rc = 1 ] && grep -q '<stdout>: write error' "$tmp/err" && ok || bad "--out - to a full device ($e): rc $rc $(cat "$tmp/err")"
done
$M --imu "$tmp/ride.csv" --candump - --out "$tmp/n5.csv" >/dev/full 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && grep -q '<stdout>: write error' "$tmp/err" && ok || bad "--candump - to a full device: rc $rc $(cat "$tmp/err")"
no_new "$tmp/n5.csv"
# a failed run with no earlier file leaves none, for both engines and the log
for e in fixed double; do
    X=(); [ $e = fixed ] && X=(--candump "$tmp/m_$e.log")
    expect 3 'mid.csv:1502:' -- $M --imu "$tmp/mid.csv" --engine $e --out "$tmp/m_$e.csv" "${X[@]}"
    no_new "$tmp/m_$e.csv" "$tmp/m_$e.log"
done
# and a good run afterwards replaces the earlier file, leaving no .partial
echo "$EARLIER" >"$tmp/o.csv"
$M --imu "$tmp/ride.csv" --out "$tmp/o.csv" >/dev/null 2>&1 && [ "$(head -c 2 "$tmp/o.csv")" = "t," ] \
    && [ ! -e "$tmp/o.csv.partial" ] && ok || bad "good run did not replace the earlier file"

# ---- msimon (exit 2 usage, 3 unreadable input or malformed line; the line
# cases are in test_msimon.sh)
expect 2 "unknown option '--bogus'" -- $B/msimon --bogus
expect 2 'needs a value' -- $B/msimon --base
expect 3 'nosuch.log: cannot open' -- $B/msimon "$tmp/nosuch.log"
printf '(1700000000.000000) can0 4D0#00\n(17000x0000.000000) can0 4D0#00\n' >"$tmp/bad.log"
expect 3 'bad.log:2: bad timestamp' -- $B/msimon "$tmp/bad.log"

# ---- msistudy (exit 2 usage, 3 bad manifest; manifest contents in test_msistudy.sh)
expect 2 'usage' -- $B/msistudy
expect 2 'unknown option --bogus' -- $B/msistudy --bogus m.csv
expect 2 '\-j 0: need 1..64' -- $B/msistudy -j 0 m.csv
expect 2 'unexpected argument' -- $B/msistudy a.csv b.csv
expect 3 'nosuch.csv: No such file' -- $B/msistudy "$tmp/nosuch.csv"

# ---- ridegen (exit 2 usage, 3 output not written; outputs only when complete)
RG=$B/ridegen
expect 2 'bad --minutes' -- $RG --condition LAD --minutes 0 --imu "$tmp/r.csv"
expect 2 'bad --minutes' -- $RG --condition LAD --minutes x --imu "$tmp/r.csv"
expect 2 'bad --seed' -- $RG --condition LAD --seed -3 --imu "$tmp/r.csv"
expect 2 'bad --width' -- $RG --condition LAD --width 0 --imu "$tmp/r.csv"
expect 2 'missing value or unknown option' -- $RG --condition LAD --bogus
expect 2 'condition is required' -- $RG --imu "$tmp/r.csv"
no_new "$tmp/r.csv"
expect 3 'nodir/r.csv.partial|nodir/r.csv' -- $RG --condition LAD --minutes 0.01 --imu "$tmp/nodir/r.csv" --no-video
# the video cannot be written: the IMU file (complete by then) must not appear
expect 3 'nodir/v.y4m' -- $RG --condition LAD --minutes 0.01 --imu "$tmp/r.csv" --video "$tmp/nodir/v.y4m"
no_new "$tmp/r.csv"
echo "$EARLIER" >"$tmp/r.csv"
expect 3 'nodir/v.y4m' -- $RG --condition LAD --minutes 0.01 --imu "$tmp/r.csv" --video "$tmp/nodir/v.y4m"
[ "$(cat "$tmp/r.csv")" = "$EARLIER" ] && [ ! -e "$tmp/r.csv.partial" ] && ok || bad "ridegen replaced an earlier IMU file"
expect 0 '' -- $RG --condition LAD --minutes 0.01 --imu "$tmp/r.csv" --video "$tmp/r.y4m"
[ "$(head -c 2 "$tmp/r.csv")" = "t," ] && [ ! -e "$tmp/r.csv.partial" ] && [ ! -e "$tmp/r.y4m.partial" ] && ok || bad "ridegen good run"

# ---- synthride (exit 2 usage, 3 output not written)
S=$B/synthride
expect 2 "minutes: bad value '-1'" -- $S --minutes -1
expect 2 "minutes: bad value 'abc'" -- $S --minutes abc
expect 2 "minutes: bad value '1e300'" -- $S --minutes 1e300 -o "$tmp/s.csv"
expect 2 "seed: bad value '1.5'" -- $S --seed 1.5
expect 2 "noise: bad value 'nan'" -- $S --noise nan
expect 2 'unknown option --bogus' -- $S --bogus 1
expect 2 'missing value' -- $S --seed
no_new "$tmp/s.csv"
expect 3 'nodir/s.csv.partial: No such file' -- $S --minutes 0.01 -o "$tmp/nodir/s.csv"
$S --minutes 0.01 >/dev/full 2>"$tmp/err"; rc=$?
[ $rc = 3 ] && grep -q 'write error' "$tmp/err" && ok || bad "synthride to a full device: rc $rc"

finish test_bad_input
