# Helmet motion-sickness firmware: host tools, tests, benchmarks.
#
#   make          build the host tools into build/host/
#   make demo     replay the built-in synthetic ride through msisim
#   make test     install missing Debian packages (as root), build, run all tests
#   make bench    print ns per 100 Hz model step and per VVP frame (fixed, double)
#   make firmware BOARD=stm32f407-helmet|qemu-netduinoplus2   board images
#   make budget   flash/RAM/stack/instruction budgets of the images
#   make flash    write the helmet image with openocd (or st-flash)
#   make fuzz     run each libFuzzer target for FUZZ_SECONDS (60) (docs/fuzzing.md)
#
# Everything builds from source with the Debian toolchain; nothing is
# downloaded except Debian packages through apt-get (host_sim/scripts/deps.sh).

CC       ?= gcc
ARM_CC   ?= arm-none-eabi-gcc
ARM_NM   ?= arm-none-eabi-nm
B        := build/host
CSTD     := -std=c99 -D_DEFAULT_SOURCE
WARN     := -Wall -Wextra -Wpedantic -Werror
CFLAGS   ?= -O2 -g
HOSTCC    = $(CC) $(CSTD) $(WARN) $(CFLAGS) -Itests

# Debian packages the tests need (installed by host_sim/scripts/deps.sh when missing).
TEST_DEPS := gcc make libc6-dev gcc-arm-none-eabi binutils-arm-none-eabi ffmpeg \
             python3 python3-canmatrix can-utils user-mode-linux kmod iproute2 \
             util-linux qemu-system-arm clang libclang-rt-14-dev valgrind
DEMO_DEPS := gcc make libc6-dev

MODEL_SRC := $(wildcard model/*.c)
MODEL_HDR := $(wildcard model/*.h)
HOST_SRC  := $(wildcard host_sim/io/*.c host_sim/ref/*.c host_sim/sim/*.c host_sim/stats/*.c)
HOST_HDR  := $(wildcard host_sim/*/*.h firmware/*.h hal/*.h hal/linux/*.h)
FW_SRC    := firmware/app.c firmware/can_msi.c hal/linux/replay.c hal/linux/can_socket.c \
             hal/candump_line.c
LIB_SRC   := $(MODEL_SRC) $(HOST_SRC) $(FW_SRC)
DEPS_H    := $(MODEL_HDR) $(HOST_HDR) tests/harness.h tests/fault_hal.h

TOOLS     := $(B)/msisim $(B)/synthride $(B)/msimon $(B)/msistudy $(B)/ridegen
UNIT_TESTS := $(patsubst tests/%.c,$(B)/tests/%,$(wildcard tests/test_*.c)) \
              $(patsubst tests/%.c,$(B)/tests/%,$(wildcard tests/board/test_*.c))
# the same unit tests built with AddressSanitizer + UndefinedBehaviorSanitizer
ASAN_TESTS := $(patsubst tests/%.c,build/asan/tests/%,$(wildcard tests/test_*.c)) \
              $(patsubst tests/%.c,build/asan/tests/%,$(wildcard tests/board/test_*.c))
# the host tools built with the same sanitizers: tests/test_asan_tools.sh runs
# the CLI test scripts against them (TOOLS=build/asan/host)
ASAN_B     := build/asan/host
ASAN_TOOLS := $(ASAN_B)/msisim $(ASAN_B)/synthride $(ASAN_B)/msimon $(ASAN_B)/msistudy $(ASAN_B)/ridegen
SANITIZE   := -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
# long runs (24 h ride, 7-day still head; tests/long), -O2, not under ASan
LONG_TESTS := $(B)/tests/long/test_longrun
SCRIPT_TESTS := tests/check_model.sh tests/test_cli.sh tests/test_video_cli.sh \
                tests/test_can_cli.sh tests/test_msimon.sh tests/test_can_socket.sh \
                tests/test_can_uml.sh tests/qemu/test_qemu_bitexact.sh tests/check_budget.sh \
                tests/test_msistudy.sh tests/test_ridegen.sh tests/test_bad_input.sh \
                tests/fuzz/run_fuzz.sh tests/test_valgrind.sh tests/test_asan_tools.sh

.PHONY: all demo test bench deps clean fuzz

all: $(TOOLS)

$(B)/msisim: host_sim/tools/msisim.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ host_sim/tools/msisim.c $(LIB_SRC) -lm

$(B)/msimon: host_sim/tools/msimon.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ host_sim/tools/msimon.c $(LIB_SRC) -lm

$(B)/ridegen: host_sim/tools/ridegen.c host_sim/sim/scene.c host_sim/sim/head.c host_sim/ref/svc_ref.c host_sim/io/outfile.c $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ host_sim/tools/ridegen.c host_sim/sim/scene.c host_sim/sim/head.c host_sim/ref/svc_ref.c host_sim/io/outfile.c -lm

$(B)/msistudy: host_sim/tools/msistudy.c host_sim/stats/stats.c host_sim/stats/stats.h
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ host_sim/tools/msistudy.c host_sim/stats/stats.c -lm

$(B)/synthride: host_sim/tools/synthride.c host_sim/sim/synthride.c host_sim/sim/head.c host_sim/ref/svc_ref.c host_sim/io/outfile.c $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ host_sim/tools/synthride.c host_sim/sim/synthride.c host_sim/sim/head.c host_sim/ref/svc_ref.c host_sim/io/outfile.c -lm

$(B)/tests/%: tests/%.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ $< $(LIB_SRC) -lm

# long runs: always -O2 (about a minute), whatever CFLAGS says
$(B)/tests/long/%: tests/long/%.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(WARN) -O2 -g -Itests -o $@ $< $(LIB_SRC) -lm

# board drivers against fake register files (host)
$(B)/tests/board/%: tests/board/%.c $(wildcard hal/stm32f4/*.[ch]) tests/harness.h
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ $< $(filter-out hal/stm32f4/port.c hal/stm32f4/startup.c hal/stm32f4/main.c,$(wildcard hal/stm32f4/*.c)) -lm

# ---- board images -------------------------------------------------------
BOARDS := stm32f407-helmet qemu-netduinoplus2
BOARD ?= stm32f407-helmet
ARM_OBJCOPY ?= arm-none-eabi-objcopy
ARM_SIZE ?= arm-none-eabi-size
ARMFLAGS := -std=c99 -Wall -Wextra -Wpedantic -Werror -mcpu=cortex-m4 -mthumb -mfloat-abi=soft \
            -O2 -g -ffunction-sections -fdata-sections -DVVP_MAX_W=160 -DVVP_MAX_H=120
FW_DIR = build/$(BOARD)

.PHONY: firmware budget flash check-board
check-board:
	@case " $(BOARDS) " in *" $(BOARD) "*) ;; *) \
	    echo "unknown BOARD '$(BOARD)'; boards: $(BOARDS)" >&2; exit 2;; esac

firmware: check-board
	@$(MAKE) --no-print-directory firmware-$(BOARD)

firmware-stm32f407-helmet:
	@mkdir -p build/stm32f407-helmet
	$(ARM_CC) $(ARMFLAGS) -nostartfiles --specs=nano.specs -T hal/stm32f4/stm32f407.ld \
	    -Wl,--gc-sections -Wl,-Map=build/stm32f407-helmet/firmware.map \
	    -o build/stm32f407-helmet/firmware.elf hal/stm32f4/*.c firmware/app.c firmware/can_msi.c model/*.c
	$(ARM_OBJCOPY) -O binary build/stm32f407-helmet/firmware.elf build/stm32f407-helmet/firmware.bin
	$(ARM_OBJCOPY) -O ihex build/stm32f407-helmet/firmware.elf build/stm32f407-helmet/firmware.hex
	@$(ARM_SIZE) build/stm32f407-helmet/firmware.elf

# the emulated target replays a built-in 3 s ride (synthetic IMU, 10 fps
# video of the CC0 photograph in tests/data)
firmware-qemu-netduinoplus2: all
	@mkdir -p build/qemu-netduinoplus2
	@$(B)/synthride --minutes 0.05 --seed 9 -o build/qemu-netduinoplus2/ride.csv
	@ffmpeg -loglevel error -y -loop 1 -i tests/data/camera_320x240.png -t 3 -r 10 \
	    -vf "scale=160:120,rotate='0.2*sin(2*PI*t)':fillcolor=gray" \
	    -f yuv4mpegpipe -pix_fmt gray build/qemu-netduinoplus2/ride.y4m
	hal/qemu/build.sh build/qemu-netduinoplus2/ride.csv build/qemu-netduinoplus2/ride.y4m 2 \
	    build/qemu-netduinoplus2/firmware.elf
	$(ARM_OBJCOPY) -O binary build/qemu-netduinoplus2/firmware.elf build/qemu-netduinoplus2/firmware.bin
	$(ARM_OBJCOPY) -O ihex build/qemu-netduinoplus2/firmware.elf build/qemu-netduinoplus2/firmware.hex
	@$(ARM_SIZE) build/qemu-netduinoplus2/firmware.elf

budget: deps all
	@tests/check_budget.sh --figures

# not run by the tests (no board here): docs/board.md
flash: firmware-stm32f407-helmet
	@if command -v openocd >/dev/null; then \
	    openocd -f interface/stlink.cfg -f target/stm32f4x.cfg \
	        -c "program build/stm32f407-helmet/firmware.elf verify reset exit"; \
	elif command -v st-flash >/dev/null; then \
	    st-flash --reset write build/stm32f407-helmet/firmware.bin 0x08000000; \
	else echo "flash: install openocd or stlink-tools (apt-get install -y openocd)" >&2; exit 2; fi

build/asan/tests/%: tests/%.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(WARN) $(SANITIZE) -Itests -o $@ $< $(LIB_SRC) -lm

build/asan/tests/board/%: tests/board/%.c $(wildcard hal/stm32f4/*.[ch]) tests/harness.h
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(WARN) $(SANITIZE) -Itests -o $@ $< \
	    $(filter-out hal/stm32f4/port.c hal/stm32f4/startup.c hal/stm32f4/main.c,$(wildcard hal/stm32f4/*.c)) -lm

ASANCC = $(CC) $(CSTD) $(WARN) $(SANITIZE) -Itests
$(ASAN_B)/msisim: host_sim/tools/msisim.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(ASANCC) -o $@ host_sim/tools/msisim.c $(LIB_SRC) -lm
$(ASAN_B)/msimon: host_sim/tools/msimon.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(ASANCC) -o $@ host_sim/tools/msimon.c $(LIB_SRC) -lm
$(ASAN_B)/ridegen: host_sim/tools/ridegen.c host_sim/sim/scene.c host_sim/sim/head.c host_sim/ref/svc_ref.c host_sim/io/outfile.c $(DEPS_H)
	@mkdir -p $(@D)
	$(ASANCC) -o $@ host_sim/tools/ridegen.c host_sim/sim/scene.c host_sim/sim/head.c host_sim/ref/svc_ref.c host_sim/io/outfile.c -lm
$(ASAN_B)/msistudy: host_sim/tools/msistudy.c host_sim/stats/stats.c host_sim/stats/stats.h
	@mkdir -p $(@D)
	$(ASANCC) -o $@ host_sim/tools/msistudy.c host_sim/stats/stats.c -lm
$(ASAN_B)/synthride: host_sim/tools/synthride.c host_sim/sim/synthride.c host_sim/sim/head.c host_sim/ref/svc_ref.c host_sim/io/outfile.c $(DEPS_H)
	@mkdir -p $(@D)
	$(ASANCC) -o $@ host_sim/tools/synthride.c host_sim/sim/synthride.c host_sim/sim/head.c host_sim/ref/svc_ref.c host_sim/io/outfile.c -lm

$(B)/bench_model: host_sim/bench/bench_model.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(WARN) -O2 -o $@ $< $(LIB_SRC) -lm

deps:
	@host_sim/scripts/deps.sh $(TEST_DEPS)

test: deps
	@$(MAKE) --no-print-directory all $(UNIT_TESTS) $(ASAN_TESTS) $(ASAN_TOOLS) $(FUZZ_TARGETS) $(LONG_TESTS)
	@tests/run.sh $(UNIT_TESTS) $(LONG_TESTS) $(SCRIPT_TESTS) $(ASAN_TESTS)

DEMO_DIR := build/demo
DEMO_DEPS += gnuplot-nox
demo:
	@host_sim/scripts/deps.sh $(DEMO_DEPS)
	@$(MAKE) --no-print-directory all
	@host_sim/scripts/demo.sh $(DEMO_DIR)

bench: deps all $(B)/bench_model $(B)/bench_vvp
	@$(B)/bench_model
	@$(B)/bench_vvp
	@host_sim/scripts/bench_msisim.sh

clean:
	rm -rf build

include tests/fuzz/fuzz.mk
