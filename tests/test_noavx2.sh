#!/usr/bin/env bash
# The host binaries on an x86-64 CPU without AVX2 (issue 27): msisim (its
# VVP picks the AVX2 row pass and decimation at vvp_init from the CPU's
# features, model/vvp.c) runs under qemu-x86_64 -cpu Nehalem (SSE4.2, no
# AVX) and must give the native run's CSV (--out-format exact) and CAN
# log byte for byte, on a ride with 320 x 128 video at --decimate 1 and 2
# and with the Scharr kernel. tests/cpu_probe.c shows which path each run
# had: AVX2 natively (where the host has it), none under qemu; and ridegen's
# IMU CSV and video, natively and under qemu, byte for byte. The forced
# portable path in the same process (vvp_t.simd = 0) against the AVX2 one
# is build/host/tests/test_vvp_fast's part.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
B=build/host
QCPU=Nehalem
if ! command -v qemu-x86_64 >/dev/null; then
    bad "qemu-x86_64 missing (apt-get install qemu-user)"; finish test_noavx2; exit 1
fi
for t in msisim ridegen tests/cpu_probe; do
    [ -x "$B/$t" ] || { bad "$B/$t not built (make test-build)"; finish test_noavx2; exit 1; }
done
native=$($B/tests/cpu_probe); emul=$(qemu-x86_64 -cpu $QCPU $B/tests/cpu_probe)
[ "$emul" = "avx2 0" ] && ok || bad "qemu-x86_64 -cpu $QCPU: the probe says '$emul', want 'avx2 0'"
echo "  native CPU: $native; qemu-x86_64 -cpu $QCPU: $emul"

$B/ridegen --condition LAD --minutes 0.2 --seed 4 --width 320 --height 128 \
    --imu "$tmp/ride.csv" --video "$tmp/ride.y4m" 2>/dev/null && ok || bad ridegen
run() { # NAME msisim-options...
    local name=$1; shift
    $B/msisim --imu "$tmp/ride.csv" --video "$tmp/ride.y4m" "$@" --out-format exact \
        --out "$tmp/$name.n.csv" --candump "$tmp/$name.n.log" >/dev/null 2>"$tmp/$name.n.err" \
        || { bad "$name: native msisim: $(cat "$tmp/$name.n.err")"; return; }
    qemu-x86_64 -cpu $QCPU $B/msisim --imu "$tmp/ride.csv" --video "$tmp/ride.y4m" "$@" --out-format exact \
        --out "$tmp/$name.q.csv" --candump "$tmp/$name.q.log" >/dev/null 2>"$tmp/$name.q.err" \
        || { bad "$name: msisim under qemu-x86_64 -cpu $QCPU: $(cat "$tmp/$name.q.err")"; return; }
    cmp -s "$tmp/$name.n.csv" "$tmp/$name.q.csv" && ok || bad "$name: CSV differs without AVX2"
    cmp -s "$tmp/$name.n.log" "$tmp/$name.q.log" && ok || bad "$name: CAN log differs without AVX2"
    echo "  $name: $(($(wc -l <"$tmp/$name.n.csv") - 1)) rows, $(wc -l <"$tmp/$name.n.log") CAN frames, identical"
}
run k1 --decimate 1
run k2 --decimate 2
run k1_scharr --decimate 1 --vvp-kernel scharr

# ridegen's rides and renders (host_sim/sim/dmath.h: SLEEF's scalar math, not
# glibc's libm, whose FMA variants on an FMA + AVX2 CPU gave other last bits
# and so other pixels: every case of tests/test_render_bytes.sh differed
# under -cpu $QCPU before): the IMU CSV and the video byte for byte, the
# flat room (the demo's and test_render_bytes.sh's) and the perspective
# room with the camera realism
rg() { # NAME ridegen-options...
    local name=$1; shift
    $B/ridegen "$@" --minutes 0.05 --width 160 --height 64 --imu "$tmp/$name.n.csv" \
        --video "$tmp/$name.n.y4m" >/dev/null 2>"$tmp/$name.n.err" || { bad "$name: native ridegen: $(cat "$tmp/$name.n.err")"; return; }
    qemu-x86_64 -cpu $QCPU $B/ridegen "$@" --minutes 0.05 --width 160 --height 64 --imu "$tmp/$name.q.csv" \
        --video "$tmp/$name.q.y4m" >/dev/null 2>"$tmp/$name.q.err" || { bad "$name: ridegen under qemu: $(cat "$tmp/$name.q.err")"; return; }
    cmp -s "$tmp/$name.n.csv" "$tmp/$name.q.csv" && ok || bad "ridegen $name: IMU CSV differs without FMA / AVX2"
    cmp -s "$tmp/$name.n.y4m" "$tmp/$name.q.y4m" && ok || bad "ridegen $name: video differs without FMA / AVX2"
    echo "  ridegen $name: $(($(wc -c <"$tmp/$name.n.y4m") / 1024)) KiB of video, identical"
}
rg lad_flat --condition LAD --seed 1 --content paper
rg wad_flat --condition WAD --seed 2 --participant 3 --head-motion paper --tablet stand --hands 0.12
rg lad_none --condition LAD --seed 7 --participant 3 --realism none
rg wad_paper --condition WAD --seed 5 --participant 4 --realism paper
finish test_noavx2
