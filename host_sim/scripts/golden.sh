#!/usr/bin/env bash
# Checksums of the outputs that refactors and speed work must not change
# (docs/architecture.md, "Golden outputs"): the demo rides' IMU CSVs, videos,
# MSI CSVs and CAN logs (make demo), and the emulated board's CAN log
# (make firmware BOARD=qemu-netduinoplus2, run under qemu-system-arm).
#
#   golden.sh          print "sha256  name" lines for the current tree
#   golden.sh --check  compare them with tests/golden/golden.sha256
set -eu
cd "$(dirname "$0")/../.."
D=build/golden
rm -rf "$D"; mkdir -p "$D"
make -s demo DEMO_DIR="$D/demo" >"$D/demo.txt"
make -s firmware BOARD=qemu-netduinoplus2 >"$D/firmware.txt"
timeout 120 qemu-system-arm -M netduinoplus2 -nographic -semihosting-config enable=on,target=native \
    -kernel build/qemu-netduinoplus2/firmware.elf >"$D/qemu_can.log" 2>"$D/qemu.err"
out=$(cd "$D" && sha256sum demo/lad_imu.csv demo/lad.y4m demo/lad_msi.csv demo/lad_can.log \
    demo/wad_imu.csv demo/wad.y4m demo/wad_msi.csv demo/wad_can.log qemu_can.log)
if [ "${1:-}" = --check ]; then
    if diff <(printf '%s\n' "$out") tests/golden/golden.sha256; then
        echo "golden: all $(printf '%s\n' "$out" | wc -l) outputs identical"
    else
        echo "golden: outputs differ from tests/golden/golden.sha256" >&2; exit 1
    fi
else
    printf '%s\n' "$out"
fi
