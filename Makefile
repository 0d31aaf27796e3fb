# Helmet motion-sickness firmware: host tools, tests, benchmarks.
#
#   make          build the host tools into build/host/
#   make demo     replay the built-in synthetic ride through msisim
#   make test     install missing Debian packages (as root), build, run all tests
#   make bench    print ns per 100 Hz model step and per VVP frame (fixed, double)
#
# Everything builds from source with the Debian toolchain; nothing is
# downloaded except Debian packages through apt-get (tests/deps.sh).

CC       ?= gcc
ARM_CC   ?= arm-none-eabi-gcc
ARM_NM   ?= arm-none-eabi-nm
B        := build/host
CSTD     := -std=c99 -D_DEFAULT_SOURCE
WARN     := -Wall -Wextra -Wpedantic -Werror
CFLAGS   ?= -O2 -g
HOSTCC    = $(CC) $(CSTD) $(WARN) $(CFLAGS) -Ihost_sim -Itests

# Debian packages the tests need (installed by tests/deps.sh when missing).
TEST_DEPS := gcc make libc6-dev gcc-arm-none-eabi binutils-arm-none-eabi ffmpeg \
             python3 python3-canmatrix can-utils user-mode-linux kmod iproute2 \
             util-linux
DEMO_DEPS := gcc make libc6-dev

MODEL_SRC := $(wildcard model/*.c)
MODEL_HDR := $(wildcard model/*.h)
HOST_SRC  := host_sim/engine.c host_sim/ref/svc_ref.c host_sim/imu_csv.c \
             host_sim/synthride.c host_sim/y4m.c host_sim/ref/vvp_ref.c host_sim/scene.c \
             host_sim/errmsg.c
HOST_HDR  := $(wildcard host_sim/*.h host_sim/ref/*.h firmware/*.h hal/*.h hal/linux/*.h)
FW_SRC    := firmware/app.c firmware/can_msi.c hal/linux/replay.c hal/linux/can_socket.c \
             host_sim/candump_parse.c
LIB_SRC   := $(MODEL_SRC) $(HOST_SRC) $(FW_SRC)
DEPS_H    := $(MODEL_HDR) $(HOST_HDR) tests/harness.h

TOOLS     := $(B)/msisim $(B)/synthride $(B)/msimon
UNIT_TESTS := $(patsubst tests/%.c,$(B)/tests/%,$(wildcard tests/test_*.c))
SCRIPT_TESTS := tests/check_model.sh tests/test_cli.sh tests/test_video_cli.sh \
                tests/test_can_cli.sh tests/test_msimon.sh tests/test_can_socket.sh \
                tests/test_can_uml.sh

.PHONY: all demo test bench deps clean

all: $(TOOLS)

$(B)/msisim: host_sim/msisim.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ host_sim/msisim.c $(LIB_SRC) -lm

$(B)/msimon: host_sim/msimon.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ host_sim/msimon.c $(LIB_SRC) -lm

$(B)/synthride: host_sim/synthride_main.c host_sim/synthride.c host_sim/ref/svc_ref.c $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ host_sim/synthride_main.c host_sim/synthride.c host_sim/ref/svc_ref.c -lm

$(B)/tests/%: tests/%.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(HOSTCC) -o $@ $< $(LIB_SRC) -lm

$(B)/bench_model: tests/bench/bench_model.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(WARN) -O2 -o $@ $< $(LIB_SRC) -lm

deps:
	@tests/deps.sh $(TEST_DEPS)

test: deps
	@$(MAKE) --no-print-directory all $(UNIT_TESTS)
	@tests/run.sh $(UNIT_TESTS) $(SCRIPT_TESTS)

DEMO_DIR := build/demo
demo:
	@tests/deps.sh $(DEMO_DEPS)
	@$(MAKE) --no-print-directory all
	@mkdir -p $(DEMO_DIR)
	@echo "demo: generating a 25 min synthetic wheelchair slalom ride (20 min driving, 5 min stopped)"
	@$(B)/synthride --minutes 25 --drive-minutes 20 --seed 1 -o $(DEMO_DIR)/ride_imu.csv
	@echo "demo: running both models (fixed point) -> $(DEMO_DIR)/ride_msi.csv"
	@$(B)/msisim --imu $(DEMO_DIR)/ride_imu.csv --out $(DEMO_DIR)/ride_msi.csv
	@echo "demo: same ride on the double-precision reference -> $(DEMO_DIR)/ride_msi_double.csv"
	@$(B)/msisim --imu $(DEMO_DIR)/ride_imu.csv --out $(DEMO_DIR)/ride_msi_double.csv --engine double
	@awk -F, 'NR>1 && ($$1*100)%30000==0 {printf "  t=%6.0f s  MSI SVC %7.3f %%  SVC-VV %7.3f %%  theta_g %7.2f deg\n",$$1,$$4,$$5,$$3}' $(DEMO_DIR)/ride_msi.csv

$(B)/bench_vvp: tests/bench/bench_vvp.c $(LIB_SRC) $(DEPS_H)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(WARN) -O2 -o $@ $< $(LIB_SRC) -lm

bench: $(B)/bench_model $(B)/bench_vvp
	@$(B)/bench_model
	@$(B)/bench_vvp

clean:
	rm -rf build
