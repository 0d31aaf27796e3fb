#!/usr/bin/env bash
# hal/linux/can_socket against a real SocketCAN stack: the host kernel has no
# CAN, so the checks run inside user-mode-linux (tests/uml/run_in_uml.sh)
# on vcan0. candump -L records what the sender (tests/can_socket_send.c)
# puts on the bus; every frame must arrive, in order, with its payload.
# Also: open errors (missing interface, non-CAN interface), argument checks,
# a send on a downed interface, a full transmit queue (sch_plug qdisc).
# N (CAN_TEST_FRAMES, default 100) must stay well below what candump's
# socket receive buffer holds (about 500 frames here): vcan delivers
# instantly and candump may not run until the sender is done.
# If UML cannot boot here this is a failure, unless ALLOW_UML_SKIP=1.
set -u
cd "$(dirname "$0")/.." || exit 1
. tests/lib.sh
N=${CAN_TEST_FRAMES:-100}
S=$tmp/can_socket_send
O=$tmp/uml

# the sender (built by make with the host flavour)
if make -s --no-print-directory build/host/tests/can_socket_send >"$tmp/cc.err" 2>&1 && cp build/host/tests/can_socket_send "$S"; then ok
else bad "building tests/can_socket_send.c: $(head -c 600 "$tmp/cc.err")"; finish test_can_socket; exit; fi

# inside the guest: results go to files in $UML_OUTDIR, checked below
cat >"$tmp/guest.sh" <<EOF
set -u
O=\$UML_OUTDIR
S=$(printf '%q' "$S")
N=$N
candump -L vcan0 >"\$O/candump.log" 2>"\$O/candump.err" &
cdpid=\$!
# wait until candump has bound its socket (it shows up in the receive list)
for i in \$(seq 200); do grep -qE '^ +vcan0 ' /proc/net/can/rcvlist_all && break; sleep 0.05; done
"\$S" vcan0 "\$N" >"\$O/send.out" 2>"\$O/send.err"; echo \$? >"\$O/send.rc"
for i in \$(seq 200); do [ "\$(wc -l <"\$O/candump.log")" -ge "\$N" ] && break; sleep 0.05; done
sleep 0.2   # anything beyond N would show up now
kill -INT \$cdpid; wait \$cdpid; echo \$? >"\$O/candump.rc"
"\$S" --open vcan9 >/dev/null 2>"\$O/open9.err"; echo \$? >"\$O/open9.rc"
"\$S" --open lo >/dev/null 2>"\$O/openlo.err"; echo \$? >"\$O/openlo.rc"
"\$S" --bad-args vcan0 >"\$O/badargs.out" 2>&1; echo \$? >"\$O/badargs.rc"
ip link set down vcan0
"\$S" vcan0 1 >"\$O/down.out" 2>"\$O/down.err"; echo \$? >"\$O/down.rc"
# a full transmit queue: the plug qdisc holds frames, 160 bytes = 10 frames of 16 bytes
ip link set up vcan0
{ insmod /usr/lib/uml/modules/\$(uname -r)/kernel/net/sched/sch_plug.ko \
  && tc qdisc add dev vcan0 root plug limit 160; } >"\$O/plug.log" 2>&1
"\$S" --burst vcan0 20 >"\$O/full.out" 2>"\$O/full.err"; echo \$? >"\$O/full.rc"
exit 0
EOF

start=$(date +%s.%N)
tests/uml/run_in_uml.sh "$tmp/guest.sh" "$O" 2>"$tmp/uml.err"; rc=$?
secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}')
if [ "$rc" = 77 ]; then
    echo "************************************************************" >&2
    cat "$tmp/uml.err" >&2
    echo "test_can_socket: SKIPPED: SocketCAN was not tested (no UML)" >&2
    echo "************************************************************" >&2
    if [ "${ALLOW_UML_SKIP:-0}" = 1 ]; then
        echo "test_can_socket: 0 passed, 0 failed"; exit 0
    fi
    echo "test_can_socket: 0 passed, 1 failed (set ALLOW_UML_SKIP=1 to allow the skip)"
    exit 1
fi
if [ "$rc" = 0 ]; then ok; cat "$tmp/uml.err" >&2; else
    bad "guest run: run_in_uml.sh exit $rc: $(cat "$tmp/uml.err") $(tail -c 400 "$O/stderr" 2>/dev/null)"
    tail -n 15 "$O/console.log" >&2 2>/dev/null
fi
echo "test_can_socket: UML boot + guest checks took ${secs} s"

val() { cat "$O/$1" 2>/dev/null || echo missing; }

# the sender: all N frames handed to the kernel, no errors
if [ "$(val send.rc)" = 0 ] && grep -qE "^sent=$N dropped_full=[0-9]+ errors=0$" "$O/send.out" 2>/dev/null; then ok
else bad "sender: rc $(val send.rc), $(val send.out) $(val send.err)"; fi
grep -qE 'dropped_full=[1-9]' "$O/send.out" 2>/dev/null && echo "test_can_socket: note: $(cat "$O/send.out") (queue full, retried)"

# what candump saw: N lines in candump -L format, exactly the frames sent, in order
[ "$(val candump.rc)" = 0 ] && ok || bad "candump: rc $(val candump.rc): $(val candump.err)"
got=$(wc -l <"$O/candump.log" 2>/dev/null || echo 0)
[ "$got" = "$N" ] && ok || bad "candump saw $got frames, want $N"
if grep -vqE '^\([0-9]+\.[0-9]{6}\) vcan0 [0-9A-F]{3}#([0-9A-F]{2}){0,8}$' "$O/candump.log" 2>/dev/null; then
    bad "candump -L line format: $(grep -vE '^\([0-9]+\.[0-9]{6}\) vcan0 [0-9A-F]{3}#([0-9A-F]{2}){0,8}$' "$O/candump.log" | head -n 3)"
else ok; fi
awk -v n="$N" 'BEGIN {
    for (i = 0; i < n; i++) {
        s = sprintf("vcan0 %03X#", 1232 + i % 4)          # 0x4D0 + i % 4
        for (j = 0; j < i % 9; j++) s = s sprintf("%02X", (i + 17 * j) % 256)
        print s
    } }' >"$tmp/expected"
sed -E 's/^\([0-9]+\.[0-9]+\) //' "$O/candump.log" 2>/dev/null >"$tmp/got"
if cmp -s "$tmp/expected" "$tmp/got"; then ok
else bad "frames differ from what was sent (expected vs got): $(diff "$tmp/expected" "$tmp/got" | head -n 6 | tr '\n' ' ')"; fi

# open errors: documented one-line messages
[ "$(val open9.rc)" = 1 ] && [ "$(cat "$O/open9.err" 2>/dev/null)" = "can_socket_send: vcan9: no such CAN interface" ] && ok \
    || bad "open vcan9: rc $(val open9.rc), stderr '$(val open9.err)', want 'vcan9: no such CAN interface'"
[ "$(val openlo.rc)" = 1 ] && [ "$(cat "$O/openlo.err" 2>/dev/null)" = "can_socket_send: lo: not a CAN interface" ] && ok \
    || bad "open lo: rc $(val openlo.rc), stderr '$(val openlo.err)', want 'lo: not a CAN interface'"
# bad id / dlc / data, send after close
[ "$(val badargs.rc)" = 0 ] && ok || bad "argument checks: $(val badargs.out)"
# interface down: -1 with the kernel's reason, counted as an error
[ "$(val down.rc)" = 1 ] && grep -q 'vcan0: CAN send: Network is down' "$O/down.err" 2>/dev/null \
    && grep -q 'sent=0 dropped_full=0 errors=1' "$O/down.out" 2>/dev/null && ok \
    || bad "send on a downed vcan0: rc $(val down.rc), $(val down.out) $(val down.err)"
# a full queue: frames beyond the plug qdisc's 10 are dropped and counted, never blocking
[ "$(val full.rc)" = 0 ] && grep -qx 'sent=10 dropped_full=10 errors=0' "$O/full.out" 2>/dev/null && ok \
    || bad "queue full (plug qdisc): rc $(val full.rc), $(val full.out) $(val full.err) $(val plug.log)"

# on this host (no CAN in the kernel here): open fails with a documented message, or works
"$S" --open vcan0 >/dev/null 2>"$tmp/host.err"; hrc=$?
if [ "$hrc" = 0 ] || { [ "$(wc -l <"$tmp/host.err")" = 1 ] && grep -qE '^can_socket_send: vcan0: (PF_CAN not supported by this kernel \(no CAN support\)|no such CAN interface)$' "$tmp/host.err"; }; then ok
else bad "host open vcan0: rc $hrc: $(cat "$tmp/host.err")"; fi

finish test_can_socket
