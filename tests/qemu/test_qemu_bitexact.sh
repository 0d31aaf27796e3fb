#!/usr/bin/env bash
# Emulated target: the firmware loop (firmware/app.c, model/*.c,
# firmware/can_msi.c) built for qemu -M netduinoplus2 (STM32F405,
# Cortex-M4) on the flash replay port (hal/qemu), run on a 3 s synthetic
# ride with a 160 x 120 10 fps video, prints a candump -L log on QEMU's
# stdout that must be byte-identical to msisim --candump on the same files.
# A second run under -icount shift=0 (1 ns per instruction) reports the
# instruction figures read from SysTick (168 MHz: instructions = ticks x
# 1000 / 168), on QEMU's stderr as "qemu: ..." lines.
set -u
cd "$(dirname "$0")/../.."
. tests/lib.sh

if ! command -v qemu-system-arm >/dev/null 2>&1; then
    echo "test_qemu_bitexact: qemu-system-arm missing: apt-get install -y qemu-system-arm"
    DEBIAN_FRONTEND=noninteractive apt-get install -y qemu-system-arm >"$tmp/apt.log" 2>&1 \
        || { bad "apt-get install qemu-system-arm: $(tail -n 3 "$tmp/apt.log")"; finish test_qemu_bitexact; exit 1; }
fi
make -s -C . all >"$tmp/make.log" 2>&1 && ok || bad "make all: $(tail -n 5 "$tmp/make.log")"

# 3 s of IMU at 100 Hz; 30 frames of 160 x 120 (576 KB of flash)
build/host/synthride --minutes 0.05 --seed 9 -o "$tmp/RIDE.csv" && ok || bad synthride
ffmpeg -loglevel error -loop 1 -i tests/data/camera_320x240.png -t 3 -r 10 \
    -vf "scale=160:120,rotate='0.2*sin(2*PI*t)':fillcolor=gray" \
    -f yuv4mpegpipe -pix_fmt gray "$tmp/RIDE.y4m" && ok || bad ffmpeg

# generator (host) and the replay data
HOSTCC="gcc -std=c99 -D_DEFAULT_SOURCE -Wall -Wextra -Wpedantic -Werror -O2"
$HOSTCC -o "$tmp/gen_replay" tests/qemu/gen_replay.c host_sim/engine.c host_sim/ref/svc_ref.c \
    host_sim/imu_csv.c host_sim/y4m.c host_sim/errmsg.c model/*.c -lm && ok || bad "build gen_replay"
"$tmp/gen_replay" "$tmp/RIDE.csv" "$tmp/RIDE.y4m" "$tmp/replay_data.c" 2>"$tmp/gen.err" && ok \
    || bad "gen_replay: $(cat "$tmp/gen.err")"

# target image
ARMCC="arm-none-eabi-gcc -std=c99 -Wall -Wextra -Wpedantic -Werror -mcpu=cortex-m4 -mthumb \
 -mfloat-abi=soft -O2 -g -ffunction-sections -fdata-sections -DVVP_MAX_W=160 -DVVP_MAX_H=120"
$ARMCC -Ihal/qemu -nostartfiles --specs=nano.specs -T hal/qemu/netduinoplus2.ld -Wl,--gc-sections \
    -Wl,-Map="$tmp/image.map" -o "$tmp/image.elf" \
    hal/qemu/startup.c hal/qemu/semihost.c hal/qemu/systick.c hal/qemu/replay_flash.c hal/qemu/main.c \
    firmware/app.c firmware/can_msi.c model/*.c "$tmp/replay_data.c" >"$tmp/armcc.log" 2>&1 && ok \
    || bad "arm build: $(head -n 20 "$tmp/armcc.log")"
arm-none-eabi-size "$tmp/image.elf"
# no floating point may reach the image (the loop is integer only)
if arm-none-eabi-nm "$tmp/image.elf" | grep -qE '__aeabi_[dfi]2|__aeabi_[df](add|sub|mul|div|cmp)'; then
    bad "floating-point helpers linked: $(arm-none-eabi-nm "$tmp/image.elf" | grep -E '__aeabi_[df]' | head -5)"
else
    ok
fi

# the host tool on the same files
build/host/msisim --imu "$tmp/RIDE.csv" --video "$tmp/RIDE.y4m" --decimate 1 \
    --candump "$tmp/host.log" --out "$tmp/host.csv" >"$tmp/msisim.err" 2>&1 && ok \
    || bad "msisim: $(cat "$tmp/msisim.err")"

QEMU="qemu-system-arm -M netduinoplus2 -nographic -semihosting-config enable=on,target=native"
check_run() { # NAME EXTRA_QEMU_ARGS...
    local name=$1; shift
    timeout 120 $QEMU "$@" -kernel "$tmp/image.elf" >"$tmp/$name.log" 2>"$tmp/$name.err"
    local rc=$?
    [ "$rc" = 0 ] && ok || bad "$name: qemu exit $rc: $(head -c 400 "$tmp/$name.err")"
    grep -q 'fault\|APP_ERR' "$tmp/$name.err" && bad "$name: $(cat "$tmp/$name.err")" || ok
    cmp "$tmp/host.log" "$tmp/$name.log" && ok || {
        bad "$name: candump log differs from msisim's"
        diff "$tmp/host.log" "$tmp/$name.log" | head -n 10 >&2
    }
}
check_run plain
check_run icount -icount shift=0

n=$(wc -l <"$tmp/host.log")
[ "$n" -ge 50 ] && ok || bad "only $n candump lines"
for id in 4D0 4D1 4D2 4D3; do
    grep -q " can0 $id#" "$tmp/host.log" && ok || bad "no frame with id $id"
done
echo "test_qemu_bitexact: $n candump lines identical (qemu vs msisim)"
cat "$tmp/icount.err"
grep -q 'instructions per 100 Hz step (incl. VVP frames)' "$tmp/icount.err" && ok \
    || bad "no instruction figure"
finish test_qemu_bitexact
