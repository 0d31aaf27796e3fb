# Helmet motion-sickness firmware: host tools, tests, board images.
#
#   make          build the host tools into build/host/
#   make demo     replay the built-in synthetic rides through msisim
#   make study    the paper's cohort (27 x LAD/WAD, 25 min), resumable: docs/study.md
#   make check    the quick tier: unit tests of model, firmware and VVP (host build only)
#   make test     install missing Debian packages (as root), build, run all tests
#   make bench    benchmarks: model step, VVP frame, renderer frames/s, msisim realtime factor
#   make firmware BOARD=stm32f407-helmet|qemu-netduinoplus2   board images
#   make budget   flash/RAM/stack/instruction budgets of the images
#   make flash    write the helmet image with openocd (or st-flash)
#   make fuzz     run each libFuzzer target for FUZZ_S seconds (60; FUZZ_SECONDS too) (docs/fuzzing.md)
#   make print-flags FLAVOUR=arm-m4   the compiler and flags of a flavour
#
# Everything builds from source with the Debian toolchain; nothing is
# downloaded except Debian packages through apt-get (host_sim/scripts/deps.sh).
#
# How the build is laid out (docs/architecture.md, "Build"): every source
# is compiled once per flavour into build/<flavour>/obj/<path>.o, with a
# dependency file beside it (-MMD -MP); the objects of each layer go into
# one static library, build/<flavour>/lib/lib<layer>.a; a binary links its
# own object and the libraries it names, so it takes only what it uses.
# Flavours:
#   host     gcc -O2: the tools (build/host/), unit tests (build/host/tests/)
#   asan     gcc -O1 ASan+UBSan: the same tests and tools (build/asan/)
#   fuzz     clang libFuzzer+ASan+UBSan: tests/fuzz targets (build/fuzz/)
#   nofp     gcc -mgeneral-regs-only: model/ only, any floating point fails
#   arm-m4   arm-none-eabi-gcc Cortex-M4 soft float: the board images
#   arm-m0   arm-none-eabi-gcc Cortex-M0, freestanding: model/ only

.DEFAULT_GOAL := all

CC       ?= gcc
FUZZ_CC  ?= clang
ARM_CC   ?= arm-none-eabi-gcc
ARM_OBJCOPY ?= arm-none-eabi-objcopy
ARM_SIZE ?= arm-none-eabi-size
CFLAGS   ?= -O2 -g

CSTD     := -std=c99
WARN     := -Wall -Wextra -Wpedantic -Werror
SANITIZE := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
# the camera limits of the board (model/vvp.h VVP_MAX_W/H default to the
# host's 1920 x 1080)
ARM_VVP  := -DVVP_MAX_W=160 -DVVP_MAX_H=120
# FW_DEFS: extra -D options for the board images, e.g. the SVC-VV options
# FW_DEFS=-DFW_VV_SCALE=SVC_VV_PROJECTED, the VVP options
# FW_DEFS="-DFW_VVP_KERNEL=VVP_KERNEL_SCHARR -DFW_VVP_BINS=VVP_BINS_FLOOR"
# (hal/stm32f4/main.c, hal/qemu/main.c; default none)
FW_DEFS ?=
# the vp3d image (FW_DEFS=-DFW_VVP_METHOD=1) reserves 6 KiB of stack
# instead of 16 (the loop's high-water: under 1 KiB), for vp3d's edge list and coherence rows
# (docs/performance.md, "vp3d on the board")
comma := ,
FW_LDDEFS := $(if $(findstring FW_VVP_METHOD=1,$(FW_DEFS)),-Wl$(comma)--defsym=_stack_size=6144)

# ---- the one home of each flavour's compiler and flags ------------------
CC_host      = $(CC)
CFLAGS_host  = $(CSTD) -D_DEFAULT_SOURCE $(WARN) $(CFLAGS)
LDFLAGS_host =
# FFmpeg's libraries (host_sim/io/video_ff.c) for the host and asan
# binaries; the fuzz and ARM flavours never link them
# (--as-needed: only binaries that use the reader depend on them)
FFMPEG_LIBS  := -Wl,--as-needed -lavformat -lavcodec -lswscale -lavutil -Wl,--no-as-needed
# SLEEF's scalar math (host_sim/sim/dmath.h: the synthetic world's sin, cos,
# exp, ... the same bits on every x86-64 CPU, where glibc's libm picks an
# FMA variant by the CPU)
SLEEF_LIBS   := -Wl,--as-needed -lsleef -Wl,--no-as-needed
LDLIBS_host  = $(FFMPEG_LIBS) $(SLEEF_LIBS)
# the model's objects of the host flavour at -O3 (model/ and model/arch/:
# the pattern's % spans the folder): the VVP's plain row loops (model/vvp.c)
# are written for gcc's vectoriser, which -O2 leaves out; the
# code is integer-only, so the results are the same bits (tests/test_vvp_fast.c,
# the parity tests and golden.sh compare them)
build/host/obj/model/%.o: CFLAGS_host += -O3
# the head camera's pixel loops (ridegen --realism, docs/scene.md "Camera
# realism") at -O3 too, and sqrtf without errno (its argument is never
# negative) so that the noise loop vectorises: float code without
# -ffast-math, so the same bytes (tests/test_camfx.sh compares runs across CPUs).
# -fno-trapping-math (here and in scene.o): gcc may then if-convert the
# clamp before a float -> int conversion, so the clip-and-round loops
# vectorise; it changes no value (no reassociation, contraction or NaN and
# signed-zero assumptions: those are other flags), docs/scene.md "Speed of
# the study's rides"
build/host/obj/host_sim/sim/camfx.o: CFLAGS_host += -O3 -fno-math-errno -fno-trapping-math
# the head-camera renderer's row loops likewise (host_sim/sim/scene.c,
# docs/scene.md "Speed"): plain IEEE double arithmetic, no -ffast-math and
# no FP contraction (-std=c99), so vectorised or not the same bytes
# (tests/test_render_bytes.sh, golden.sh); both files' hottest functions
# are also built for AVX2 beside baseline x86-64 (host_sim/sim/hotclone.h)
build/host/obj/host_sim/sim/scene.o: CFLAGS_host += -O3 -fno-trapping-math
# pic: the host flavour's code position-independent, for the shared library
# build/host/libsvcvv.so (make lib) alone; the tools stay in the host flavour
# (PIE), where the VVP runs 6-8 % faster than with -fPIC. -fvisibility=hidden:
# only the API its header marks is exported (host_sim/lib/svcvv.h)
CC_pic       = $(CC)
CFLAGS_pic   = $(CFLAGS_host) -fPIC -fvisibility=hidden
LDFLAGS_pic  = $(LDFLAGS_host)
LDLIBS_pic   = $(LDLIBS_host)
build/pic/obj/model/%.o: CFLAGS_pic += -O3
CC_asan      = $(CC)
# -fPIC: the same objects also make build/asan/libsvcvv.so (make lib-asan)
CFLAGS_asan  = $(CSTD) -D_DEFAULT_SOURCE $(WARN) -O1 -g $(SANITIZE) -fPIC
LDFLAGS_asan = $(SANITIZE)
LDLIBS_asan  = $(FFMPEG_LIBS) $(SLEEF_LIBS)
LDLIBS_fuzz  = $(SLEEF_LIBS)
CC_fuzz      = $(FUZZ_CC)
CFLAGS_fuzz  = $(CSTD) -D_DEFAULT_SOURCE $(WARN) -O2 -g -fsanitize=fuzzer-no-link,address,undefined \
               -fno-sanitize-recover=all -fno-omit-frame-pointer
LDFLAGS_fuzz = -fsanitize=fuzzer,address,undefined
CC_nofp      = $(CC)
# -DVVP_NO_SIMD: without the AVX2 pass (model/arch/vvp_avx2.c compiles to
# nothing; its target attribute would bring the vector registers back), so
# the check covers all of model/
CFLAGS_nofp  = $(CSTD) $(WARN) -O2 -mgeneral-regs-only -DVVP_NO_SIMD
CC_arm-m4    = $(ARM_CC)
CFLAGS_arm-m4 = $(CSTD) $(WARN) -mcpu=cortex-m4 -mthumb -mfloat-abi=soft -O2 -g \
                -ffunction-sections -fdata-sections $(ARM_VVP) $(FW_DEFS)
LDFLAGS_arm-m4 = -mcpu=cortex-m4 -mthumb -mfloat-abi=soft -nostartfiles --specs=nano.specs -Wl,--gc-sections \
                 $(FW_LDDEFS)
CC_arm-m0    = $(ARM_CC)
CFLAGS_arm-m0 = $(CSTD) $(WARN) -mcpu=cortex-m0 -mthumb -mfloat-abi=soft -O2 -ffreestanding
FLAVOURS := host pic asan fuzz nofp arm-m4 arm-m0

# ---- layers: one static library each ------------------------------------
# (the direction they may include each other in: docs/architecture.md,
# checked by tests/check_layers.sh)
# (model/arch/: each file compiles to code on its own target alone)
SRC_model     := $(wildcard model/*.c model/arch/*.c)
SRC_firmware  := $(wildcard firmware/*.c)
SRC_hal_linux := $(wildcard hal/linux/*.c)
SRC_hostio    := $(wildcard host_sim/io/*.c)
SRC_replay    := $(wildcard host_sim/replay/*.c)
# analysis of recorded rides (the camera-to-IMU clock offset, host_sim/analysis/)
SRC_analysis  := $(wildcard host_sim/analysis/*.c)
SRC_sim       := $(wildcard host_sim/ref/*.c host_sim/sim/*.c host_sim/stats/*.c)
# libsvcvv's API and the output rows msisim shares with it
SRC_svcvv     := $(wildcard host_sim/lib/*.c)
# the board drivers, built for the host against fake register files
# (tests/board); the board's startup, port and main only run on the board
SRC_board_drivers := $(filter-out hal/stm32f4/port.c hal/stm32f4/startup.c hal/stm32f4/main.c,\
                     $(wildcard hal/stm32f4/*.c))
SRC_qemu      := $(filter-out hal/qemu/main.c,$(wildcard hal/qemu/*.c))
LAYERS   := model firmware hal_linux hostio analysis replay sim svcvv board_drivers qemu
# link order of all host layers (a library before those it uses)
HOST_LIBS := svcvv sim replay analysis hal_linux hostio firmware model

obj  = $(patsubst %.c,build/$(1)/obj/%.o,$(2))
lib  = $(foreach l,$(2),build/$(1)/lib/lib$(l).a)

# build/<flavour>/flags holds the flavour's compiler and flags, rewritten
# only when they change: every object depends on it, so a change of flags
# rebuilds the flavour instead of mixing old and new objects
.PHONY: FORCE
define FLAVOUR_RULES
build/$(1)/flags: FORCE
	@mkdir -p $$(@D)
	@echo '$$(CC_$(1)) $$(CFLAGS_$(1))' | cmp -s - $$@ || echo '$$(CC_$(1)) $$(CFLAGS_$(1))' > $$@
build/$(1)/obj/%.o: %.c build/$(1)/flags
	@mkdir -p $$(@D)
	$$(CC_$(1)) $$(CFLAGS_$(1)) -MMD -MP -c -o $$@ $$<
$(foreach l,$(LAYERS),
build/$(1)/lib/lib$(l).a: $(call obj,$(1),$(SRC_$(l)))
	@mkdir -p $$(@D)
	@rm -f $$@
	ar rcs $$@ $$^)
endef
$(foreach f,$(FLAVOURS),$(eval $(call FLAVOUR_RULES,$(f))))

# BIN flavour, binary, main source, libraries
define BIN
$(2): $(call obj,$(1),$(3)) $(call lib,$(1),$(4))
	@mkdir -p $$(@D)
	$$(CC_$(1)) $$(LDFLAGS_$(1)) -o $$@ $$^ $$(LDLIBS_$(1)) -lm
BINS_$(1) += $(2)
endef

# ---- host tools ---------------------------------------------------------
TOOL_NAMES := msisim msimon msistudy ridegen synthride
LIBS_msisim    := svcvv sim replay analysis hal_linux hostio firmware model
LIBS_msimon    := hal_linux hostio firmware model
LIBS_msistudy  := svcvv sim hostio model
LIBS_ridegen   := sim hostio model
LIBS_synthride := sim hostio model
LIBS_gen_replay := sim hostio model
$(foreach t,$(TOOL_NAMES) gen_replay,$(eval $(call BIN,host,build/host/$(t),host_sim/tools/$(t).c,$(LIBS_$(t)))))
$(foreach t,$(TOOL_NAMES),$(eval $(call BIN,asan,build/asan/host/$(t),host_sim/tools/$(t).c,$(LIBS_$(t)))))
TOOLS      := $(addprefix build/host/,$(TOOL_NAMES))
ASAN_TOOLS := $(addprefix build/asan/host/,$(TOOL_NAMES))

# ---- tests ---------------------------------------------------------------
UNIT_SRC  := $(wildcard tests/test_*.c)
BOARD_SRC := $(wildcard tests/board/test_*.c)
$(foreach f,host asan,$(foreach s,$(UNIT_SRC),\
    $(eval $(call BIN,$(f),build/$(f)/tests/$(basename $(notdir $(s))),$(s),$(HOST_LIBS)))))
$(foreach f,host asan,$(foreach s,$(BOARD_SRC),\
    $(eval $(call BIN,$(f),build/$(f)/tests/board/$(basename $(notdir $(s))),$(s) tests/board/poll_hook.c,board_drivers))))
# the drivers' test hook: in the host builds of hal/stm32f4 and its tests,
# st_poll() is tests/board/poll_hook.c's (hal/stm32f4/regs.h; empty on the board)
$(foreach f,host asan,$(eval build/$(f)/obj/hal/stm32f4/%.o build/$(f)/obj/tests/board/%.o: CFLAGS_$(f) += -DST_POLL_EXTERN))
$(eval $(call BIN,host,build/host/tests/long/test_longrun,tests/long/test_longrun.c,$(HOST_LIBS)))
$(eval $(call BIN,host,build/host/tests/can_socket_send,tests/can_socket_send.c,hal_linux hostio firmware))
# the x86 features the run-time dispatch reads, for tests/test_noavx2.sh
$(eval $(call BIN,host,build/host/tests/cpu_probe,tests/cpu_probe.c,))
# msisim without FFmpeg, for tests/test_valgrind.sh (tests/video_ff_stub.c says why)
build/host/tests/msisim_vg: build/host/obj/host_sim/tools/msisim.o build/host/obj/tests/video_ff_stub.o \
                            $(call lib,host,$(LIBS_msisim))
	@mkdir -p $(@D)
	$(CC_host) $(LDFLAGS_host) -o $@ $^ $(LDLIBS_host) -lm
# ridegen without FFmpeg, likewise (tests/camcodec_stub.c says why)
build/host/tests/ridegen_vg: build/host/obj/host_sim/tools/ridegen.o build/host/obj/tests/camcodec_stub.o \
                             $(call lib,host,$(LIBS_ridegen))
	@mkdir -p $(@D)
	$(CC_host) $(LDFLAGS_host) -o $@ $^ $(LDLIBS_host) -lm
# libsvcvv (docs/interfaces.md section 7): the svcvv layer whole, and what
# it uses; only the svcvv_* symbols are exported (host_sim/lib/svcvv.map)
SVCVV_DEPS := sim hostio firmware model
# SHLIB flavour, the library file
define SHLIB
$(2): $(call lib,$(1),svcvv $(SVCVV_DEPS)) host_sim/lib/svcvv.map
	@mkdir -p $$(@D)
	$$(CC_$(1)) $$(LDFLAGS_$(1)) -shared -Wl,-soname,libsvcvv.so \
	    -Wl,--version-script=host_sim/lib/svcvv.map -o $$@ \
	    -Wl,--whole-archive build/$(1)/lib/libsvcvv.a -Wl,--no-whole-archive \
	    $(call lib,$(1),$(SVCVV_DEPS)) $$(LDLIBS_$(1)) -lm
endef
$(eval $(call SHLIB,pic,build/host/libsvcvv.so))
$(eval $(call SHLIB,asan,build/asan/libsvcvv.so))
.PHONY: lib lib-asan
lib: build/host/libsvcvv.so
lib-asan: build/asan/libsvcvv.so
# The Octave/MATLAB MEX over it (octave/, docs/octave.md).
# make octave: build/host/octave/svcvv_run.mex and svcvv_vvp.mex, with the
# .m helpers beside them (one addpath). Each links build/host/libsvcvv.so
# with the run path $ORIGIN/.. (the library one directory up, wherever the
# build tree is), so the MEX runs exactly the library that Python and
# msisim's parity tests use, and an ASan or newer libsvcvv.so is swapped in
# without relinking; the C is plain mex.h (MATLAB: docs/octave.md).
# (mkoctfile hands its link line to a shell: hence \$ORIGIN)
MKOCTFILE ?= mkoctfile
OCT_DIR   := build/host/octave
OCT_MEX   := $(OCT_DIR)/svcvv_run.mex $(OCT_DIR)/svcvv_vvp.mex $(OCT_DIR)/svcvv_read_imu.mex
OCT_M     := $(patsubst octave/%,$(OCT_DIR)/%,$(wildcard octave/*.m))
OCT_CFLAGS := $(CSTD) $(WARN) -O2 -g
$(OCT_DIR)/%.mex: octave/%.c octave/svcvv_mexutil.c octave/svcvv_mexutil.h host_sim/lib/svcvv.h host_sim/lib/svcvv_io.h \
                  build/host/libsvcvv.so
	@mkdir -p $(@D)
	CFLAGS='$(OCT_CFLAGS)' $(MKOCTFILE) --mex -o $@ $< octave/svcvv_mexutil.c \
	    -Lbuild/host -lsvcvv '-Wl,-rpath,\$$ORIGIN/..'
$(OCT_DIR)/%.m: octave/%.m
	@mkdir -p $(@D)
	cp $< $@
.PHONY: octave
octave: $(OCT_MEX) $(OCT_M)
# the test driver of tests/test_svcvv.sh, linked against the shared library
# itself (its exported API), the readers from the static archive
build/host/tests/svcvv_drive: build/host/obj/tests/svcvv_drive.o build/host/libsvcvv.so \
                              $(call lib,host,hostio)
	@mkdir -p $(@D)
	$(CC_host) $(LDFLAGS_host) -o $@ $< $(call lib,host,hostio) -Lbuild/host -lsvcvv \
	    -Wl,-rpath,'$$ORIGIN/..' $(LDLIBS_host) -lm

UNIT_TESTS := $(patsubst tests/%.c,build/host/tests/%,$(UNIT_SRC) $(BOARD_SRC))
ASAN_TESTS := $(patsubst tests/%.c,build/asan/tests/%,$(UNIT_SRC) $(BOARD_SRC))
LONG_TESTS := build/host/tests/long/test_longrun

include tests/fuzz/fuzz.mk

# benchmarks (make bench)
$(eval $(call BIN,host,build/host/bench_model,host_sim/bench/bench_model.c,$(HOST_LIBS)))
$(eval $(call BIN,host,build/host/bench_vvp,host_sim/bench/bench_vvp.c,$(HOST_LIBS)))
$(eval $(call BIN,host,build/host/bench_vp3d,host_sim/bench/bench_vp3d.c,$(HOST_LIBS)))
$(eval $(call BIN,host,build/host/bench_render,host_sim/bench/bench_render.c,sim))

# Debian packages the tests need (installed by host_sim/scripts/deps.sh
# when missing), and the demo's
TEST_DEPS := gcc make libc6-dev gcc-arm-none-eabi binutils-arm-none-eabi ffmpeg \
             python3 python3-canmatrix python3-pandas can-utils user-mode-linux kmod iproute2 \
             util-linux qemu-system-arm qemu-user python3-can clang libclang-rt-14-dev valgrind \
             libavformat-dev libavcodec-dev libswscale-dev libavutil-dev libsleef-dev \
             python3-numpy python3-pytest python3-pip python3-setuptools python3-wheel \
             python3-matplotlib python3-distributed octave liboctave-dev
# make check alone: the host build of the unit tests
CHECK_DEPS := gcc make libc6-dev python3 \
             libavformat-dev libavcodec-dev libswscale-dev libavutil-dev libsleef-dev
DEMO_DEPS := gcc make libc6-dev gnuplot-nox \
             libavformat-dev libavcodec-dev libswscale-dev libavutil-dev libsleef-dev
# make bench alone: the OpenCV float pipeline it compares the VVP with
# (host_sim/bench/bench_opencv.py); never needed by make demo or make test
BENCH_DEPS := python3-opencv python3-numpy

# Test programs and scripts, run by tests/run.sh TEST_JOBS at a time. The slow
# ones (about 30 s or more each here) start first so that the two lanes
# finish together; the order of the rest does not matter.
# the command-line scripts again against the sanitized tools, one test each
# (tests/test_asan_tools.sh SCRIPT), so that they run side by side
ASAN_TOOL_TESTS := $(addprefix tests/test_asan_tools.sh@tests/,test_bad_input.sh test_reliability.sh test_msistudy.sh \
                   test_video_cli.sh test_msimon.sh test_ridegen.sh test_cli.sh test_can_cli.sh test_vp3d_cli.sh \
                   test_camera_mount.sh test_realism.sh test_camfx.sh)
SCRIPT_TESTS := tests/test_resample.sh tests/test_python.sh $(ASAN_TOOL_TESTS) tests/fuzz/run_fuzz.sh tests/test_valgrind.sh \
                tests/qemu/test_qemu_bitexact.sh tests/test_can_uml.sh tests/test_can_realtime.sh tests/test_can_socket.sh \
                tests/check_budget.sh tests/test_ridegen.sh tests/test_render_bytes.sh tests/check_model.sh tests/check_layers.sh tests/check_dmath.sh tests/check_readmes.sh tests/test_vvp_tables.sh \
                tests/test_cli.sh tests/test_video_cli.sh tests/test_can_cli.sh tests/test_msimon.sh \
                tests/test_msistudy.sh tests/test_bad_input.sh tests/test_resample_ride.sh \
                tests/test_cam_dropout.sh tests/test_video_sync.sh tests/test_bench_build.sh \
                tests/qemu/test_qemu_vvp_fast.sh tests/test_stream.sh tests/test_msistudy_rides.sh \
                tests/test_svcvv.sh tests/test_octave.sh tests/test_noavx2.sh tests/test_vp3d_cli.sh tests/test_log_time.sh tests/test_reliability.sh tests/test_vvp_eval.sh \
                tests/test_sweep.sh tests/test_camera_mount.sh tests/test_realism.sh tests/test_camfx.sh
SLOW_TESTS   := tests/test_asan_tools.sh@tests/test_bad_input.sh tests/test_can_realtime.sh tests/test_sweep.sh tests/test_python.sh tests/fuzz/run_fuzz.sh \
                tests/test_can_uml.sh tests/test_can_mixed.sh tests/test_ridegen.sh tests/test_video_sync.sh $(LONG_TESTS) \
                build/asan/tests/test_vvp_parity tests/test_valgrind.sh build/host/tests/test_vvp_parity \
                tests/test_bad_input.sh build/asan/tests/test_model tests/test_octave.sh
# (expanded when used: the install section below adds to SCRIPT_TESTS)
ALL_TESTS     = $(UNIT_TESTS) $(LONG_TESTS) $(SCRIPT_TESTS) $(ASAN_TESTS)
TEST_ORDER    = $(SLOW_TESTS) $(filter-out $(SLOW_TESTS),$(ALL_TESTS))
# make -j BUILD_JOBS (one per core) for the build; TEST_JOBS tests at a
# time, one more than the cores: several tests mostly wait (user-mode-linux
# boots, the 60 s paced CAN run, QEMU's start), and the extra lane keeps
# both cores busy meanwhile
NPROC      := $(shell nproc 2>/dev/null || echo 2)
BUILD_JOBS ?= $(NPROC)
TEST_JOBS  ?= $(shell echo $$(( $(NPROC) + 1 )))
# make check, the quick tier for the edit-compile loop: the unit tests of
# the model, the firmware loop and the VVP, host flavour only, and the
# layer and README rules (slowest first). make test runs all of these too.
CHECK_TESTS := $(addprefix build/host/tests/,test_vvp_fast test_vvp_parity test_model test_fx test_vvp \
                 test_parity test_vv_scale test_in1 test_msdv test_vvp_ref test_app test_faults) \
               tests/check_layers.sh tests/check_dmath.sh tests/check_readmes.sh

# ---- board images ----------------------------------------------------------
BOARDS := stm32f407-helmet qemu-netduinoplus2
BOARD ?= stm32f407-helmet
HELMET := build/stm32f407-helmet/firmware.elf
QEMU_IMG := build/qemu-netduinoplus2/firmware.elf
ARM_FW_LIBS := $(call lib,arm-m4,firmware model)

$(HELMET): $(call obj,arm-m4,$(wildcard hal/stm32f4/*.c)) $(ARM_FW_LIBS) hal/stm32f4/stm32f407.ld
	@mkdir -p $(@D)
	$(CC_arm-m4) $(LDFLAGS_arm-m4) -T hal/stm32f4/stm32f407.ld -Wl,-Map=$(@D)/firmware.map \
	    -o $@ $(filter %.o %.a,$^)
	$(ARM_OBJCOPY) -O binary $@ $(@D)/firmware.bin
	$(ARM_OBJCOPY) -O ihex $@ $(@D)/firmware.hex

# what hal/qemu/build.sh links: the replay generator, the emulator port
# and the firmware libraries, all up to date (it compiles hal/qemu/main.c
# itself, with the ride's decimation)
QEMU_PARTS := build/host/gen_replay $(call lib,arm-m4,qemu) $(ARM_FW_LIBS)
.PHONY: qemu-parts
qemu-parts: $(QEMU_PARTS)

# The emulated target replays a built-in 3 s ride (synthetic IMU, 10 fps
# video of the CC0 photograph in tests/data); hal/qemu/build.sh makes any
# ride's image.
QEMU_RIDE := build/qemu-netduinoplus2/ride
$(QEMU_RIDE).csv: build/host/synthride
	@mkdir -p $(@D)
	build/host/synthride --minutes 0.05 --seed 9 -o $@
$(QEMU_RIDE).y4m: tests/data/camera_320x240.png
	@mkdir -p $(@D)
	ffmpeg -loglevel error -y -loop 1 -i $< -t 3 -r 10 \
	    -vf "scale=160:120,rotate='0.2*sin(2*PI*t)':fillcolor=gray" \
	    -f yuv4mpegpipe -pix_fmt gray $@
$(QEMU_IMG): $(QEMU_RIDE).csv $(QEMU_RIDE).y4m $(QEMU_PARTS) hal/qemu/main.c hal/qemu/build.sh
	hal/qemu/build.sh $(QEMU_RIDE).csv $(QEMU_RIDE).y4m 2 $@
	$(ARM_OBJCOPY) -O binary $@ $(@D)/firmware.bin
	$(ARM_OBJCOPY) -O ihex $@ $(@D)/firmware.hex


.PHONY: firmware firmware-stm32f407-helmet firmware-qemu-netduinoplus2 budget flash check-board
check-board:
	@case " $(BOARDS) " in *" $(BOARD) "*) ;; *) \
	    echo "unknown BOARD '$(BOARD)'; boards: $(BOARDS)" >&2; exit 2;; esac
firmware: check-board
	@$(MAKE) --no-print-directory firmware-$(BOARD)
firmware-stm32f407-helmet: $(HELMET)
	@$(ARM_SIZE) $<
firmware-qemu-netduinoplus2: $(QEMU_IMG)
	@$(ARM_SIZE) $<

# not run by the tests (no board here): docs/board.md
flash: $(HELMET)
	@if command -v openocd >/dev/null; then \
	    openocd -f interface/stlink.cfg -f target/stm32f4x.cfg \
	        -c "program $(HELMET) verify reset exit"; \
	elif command -v st-flash >/dev/null; then \
	    st-flash --reset write build/stm32f407-helmet/firmware.bin 0x08000000; \
	else echo "flash: install openocd or stlink-tools (apt-get install -y openocd)" >&2; exit 2; fi

# ---- entry points --------------------------------------------------------
.PHONY: all demo study check test test-build bench bench-build deps clean print-flags
all: $(TOOLS)

deps:
	@host_sim/scripts/deps.sh $(TEST_DEPS)

# everything the tests run, built in one pass (make -j)
test-build: $(TOOLS) build/host/libsvcvv.so build/asan/libsvcvv.so build/host/tests/svcvv_drive bench-build $(UNIT_TESTS) $(ASAN_TESTS) $(ASAN_TOOLS) $(FUZZ_TARGETS) $(LONG_TESTS) \
            build/host/tests/can_socket_send build/host/tests/msisim_vg build/host/tests/ridegen_vg build/host/tests/cpu_probe $(HELMET) $(QEMU_IMG) qemu-parts \
            $(call lib,arm-m0,model) $(call lib,nofp,model) $(OCT_MEX) $(OCT_M)

# deps first and alone, then the build with both cores, then the tests
test:
	@$(MAKE) --no-print-directory deps
	@echo "test: building (make -j$(BUILD_JOBS) test-build, log in build/test-build.log)"
	@mkdir -p build; t0=$$(date +%s); \
	$(MAKE) --no-print-directory -j$(BUILD_JOBS) test-build >build/test-build.log 2>&1 \
	    || { tail -n 40 build/test-build.log; echo "test: build failed (build/test-build.log)"; exit 1; }; \
	echo "test: built in $$(( $$(date +%s) - t0 )) s"
	@tests/run.sh -j $(TEST_JOBS) $(TEST_ORDER)

check:
	@host_sim/scripts/deps.sh $(CHECK_DEPS)
	@echo "check: building the host unit tests (make -j$(BUILD_JOBS), log in build/check-build.log)"
	@mkdir -p build; t0=$$(date +%s); \
	$(MAKE) --no-print-directory -j$(BUILD_JOBS) $(filter build/%,$(CHECK_TESTS)) >build/check-build.log 2>&1 \
	    || { tail -n 40 build/check-build.log; echo "check: build failed (build/check-build.log)"; exit 1; }; \
	echo "check: built in $$(( $$(date +%s) - t0 )) s"
	@tests/run.sh -j $(TEST_JOBS) $(CHECK_TESTS)

DEMO_DIR := build/demo
demo:
	@host_sim/scripts/deps.sh $(DEMO_DEPS)
	@$(MAKE) --no-print-directory -j2 all
	@host_sim/scripts/demo.sh $(DEMO_DIR)

# the paper's cohort, generated and streamed, resumable (docs/study.md)
study:
	@$(MAKE) --no-print-directory -j2 all
	@host_sim/scripts/study.sh build/study

bench-build: $(TOOLS) build/host/bench_model build/host/bench_vvp build/host/bench_render build/host/bench_vp3d
bench:
	@$(MAKE) --no-print-directory deps
	@host_sim/scripts/deps.sh $(BENCH_DEPS)
	@$(MAKE) --no-print-directory -j2 bench-build
	@build/host/bench_model
	@build/host/bench_vvp
	@build/host/bench_vp3d
	@/usr/bin/python3 host_sim/bench/bench_opencv.py build/host/bench_vvp
	@build/host/bench_render
	@host_sim/scripts/bench_msisim.sh

budget:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory -j2 all $(HELMET) $(QEMU_IMG) qemu-parts $(call lib,arm-m4,model)
	@tests/check_budget.sh --figures

# FLAVOUR's compiler and flags, for the scripts: "CC=...", "CFLAGS=...",
# "LDFLAGS=..." lines
print-flags:
	@case " $(FLAVOURS) " in *" $(FLAVOUR) "*) ;; *) \
	    echo "unknown FLAVOUR '$(FLAVOUR)'; flavours: $(FLAVOURS)" >&2; exit 2;; esac
	@echo 'CC=$(CC_$(FLAVOUR))'
	@echo 'CFLAGS=$(CFLAGS_$(FLAVOUR))'
	@echo 'LDFLAGS=$(LDFLAGS_$(FLAVOUR))'

clean:
	rm -rf build

# dependency files of every object built so far
-include $(shell find build -name '*.d' -path '*/obj/*' 2>/dev/null)

# ---- issue 23 (bus and packaging): tests of the DBC, msimon, install ----
# kept in a block of its own (appended to the lists above) so that it
# merges with the other branches' changes to those lists
BUSPKG_TESTS := tests/test_dbc.py tests/test_python_pkg.sh tests/test_octave_help.sh tests/test_can_mixed.sh
SCRIPT_TESTS += $(BUSPKG_TESTS)
TEST_DEPS    += python3-mypy

# ---- make install / make uninstall (issue 23, item 5) ----------------------
#   make install PREFIX=/usr/local DESTDIR=/tmp/stage
# installs the tools (bin/), libsvcvv.so.VERSION with the SONAME
# libsvcvv.so.MAJOR and the symlinks libsvcvv.so.MAJOR and libsvcvv.so
# (lib/), svcvv.h and svcvv_io.h (include/), svcvv.pc (lib/pkgconfig/), a man page per tool
# (share/man/man1/, made by help2man from the tool's own --help: one source)
# and msi.dbc (share/svcvv/). The version is host_sim/version.h's. The
# installed library is a separate link of the same objects as
# build/host/libsvcvv.so (which keeps its unversioned SONAME for the MEX and
# the Python package of the build tree).
PREFIX  ?= /usr/local
DESTDIR ?=
HELP2MAN ?= help2man
SVCVV_VERSION := $(shell sed -n 's/^\#define SVCVV_VERSION "\(.*\)"/\1/p' host_sim/version.h)
SVCVV_SOMAJOR := $(firstword $(subst ., ,$(SVCVV_VERSION)))
PKG_DIR   := build/pkg
PKG_LIB   := $(PKG_DIR)/libsvcvv.so.$(SVCVV_VERSION)
MAN_PAGES := $(patsubst build/host/%,$(PKG_DIR)/man/%.1,$(TOOLS))
TEST_DEPS += help2man pkg-config
BUSPKG_TESTS += tests/test_install.sh
SCRIPT_TESTS += tests/test_install.sh
test-build: $(PKG_LIB) $(MAN_PAGES)

$(PKG_LIB): $(call lib,pic,svcvv $(SVCVV_DEPS)) host_sim/lib/svcvv.map host_sim/version.h
	@mkdir -p $(@D)
	$(CC_pic) $(LDFLAGS_pic) -shared -Wl,-soname,libsvcvv.so.$(SVCVV_SOMAJOR) \
	    -Wl,--version-script=host_sim/lib/svcvv.map -o $@ \
	    -Wl,--whole-archive build/pic/lib/libsvcvv.a -Wl,--no-whole-archive \
	    $(call lib,pic,$(SVCVV_DEPS)) $(LDLIBS_pic) -lm
$(PKG_DIR)/man/%.1: build/host/% host_sim/version.h
	@mkdir -p $(@D)
	$(HELP2MAN) --no-info --no-discard-stderr --version-string=$(SVCVV_VERSION) \
	    --source="svcvv $(SVCVV_VERSION)" --manual="svcvv tools" -o $@ ./$<

.PHONY: install uninstall
INST_BIN := $(DESTDIR)$(PREFIX)/bin
INST_LIB := $(DESTDIR)$(PREFIX)/lib
INST_INC := $(DESTDIR)$(PREFIX)/include
INST_MAN := $(DESTDIR)$(PREFIX)/share/man/man1
INST_DAT := $(DESTDIR)$(PREFIX)/share/svcvv
install: $(TOOLS) $(PKG_LIB) $(MAN_PAGES)
	install -d $(INST_BIN) $(INST_LIB)/pkgconfig $(INST_INC) $(INST_MAN) $(INST_DAT)
	install -m 755 $(TOOLS) $(INST_BIN)/
	install -m 755 $(PKG_LIB) $(INST_LIB)/
	ln -sf libsvcvv.so.$(SVCVV_VERSION) $(INST_LIB)/libsvcvv.so.$(SVCVV_SOMAJOR)
	ln -sf libsvcvv.so.$(SVCVV_SOMAJOR) $(INST_LIB)/libsvcvv.so
	install -m 644 host_sim/lib/svcvv.h host_sim/lib/svcvv_io.h $(INST_INC)/
	install -m 644 $(MAN_PAGES) $(INST_MAN)/
	install -m 644 docs/msi.dbc $(INST_DAT)/
	printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$${prefix}/lib' 'includedir=$${prefix}/include' '' \
	    'Name: svcvv' 'Description: 6 DoF SVC / SVC-VV motion-sickness model of the helmet firmware' \
	    'Version: $(SVCVV_VERSION)' 'Libs: -L$${libdir} -lsvcvv' 'Cflags: -I$${includedir}' \
	    >$(INST_LIB)/pkgconfig/svcvv.pc
uninstall:
	rm -f $(addprefix $(INST_BIN)/,$(notdir $(TOOLS))) \
	    $(INST_LIB)/libsvcvv.so.$(SVCVV_VERSION) $(INST_LIB)/libsvcvv.so.$(SVCVV_SOMAJOR) \
	    $(INST_LIB)/libsvcvv.so $(INST_LIB)/pkgconfig/svcvv.pc $(INST_INC)/svcvv.h $(INST_INC)/svcvv_io.h \
	    $(addprefix $(INST_MAN)/,$(notdir $(MAN_PAGES))) $(INST_DAT)/msi.dbc
	-rmdir $(INST_DAT) 2>/dev/null
