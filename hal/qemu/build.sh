#!/usr/bin/env bash
# Build the emulated-target image (qemu-system-arm -M netduinoplus2) for a
# recorded ride: build.sh RIDE.csv RIDE.y4m|- K OUT.elf
# The ride is converted on the host by host_sim/tools/gen_replay.c (the same Q
# conversions as hal/linux) into const arrays linked into flash; K is the
# visual-vertical decimation. Needs the host tools (make all).
set -eu
[ $# = 4 ] || { echo "usage: $0 RIDE.csv RIDE.y4m|- K OUT.elf" >&2; exit 2; }
ride=$1 video=$2 k=$3 out=$4
dir=$(dirname "$out"); mkdir -p "$dir"
cd "$(dirname "$0")/../.."
gcc -std=c99 -D_DEFAULT_SOURCE -Wall -Wextra -Wpedantic -Werror -O2 -o "$dir/gen_replay" \
    host_sim/tools/gen_replay.c host_sim/ref/engine.c host_sim/ref/svc_ref.c host_sim/ref/msdv_ref.c \
    host_sim/io/imu_csv.c host_sim/io/y4m.c host_sim/io/errmsg.c host_sim/io/fxconv.c model/*.c -lm
"$dir/gen_replay" "$ride" "$video" "$dir/replay_data.c"
arm-none-eabi-gcc -std=c99 -Wall -Wextra -Wpedantic -Werror -mcpu=cortex-m4 -mthumb \
    -mfloat-abi=soft -O2 -g -ffunction-sections -fdata-sections -DVVP_MAX_W=160 -DVVP_MAX_H=120 \
    -DQEMU_VVP_K="$k" -Ihal/qemu -nostartfiles --specs=nano.specs -T hal/qemu/netduinoplus2.ld \
    -Wl,--gc-sections -Wl,-Map="${out%.elf}.map" -o "$out" \
    hal/qemu/startup.c hal/qemu/semihost.c hal/qemu/systick.c hal/qemu/replay_flash.c \
    hal/qemu/main.c hal/candump_line.c firmware/app.c firmware/can_msi.c model/*.c "$dir/replay_data.c"
