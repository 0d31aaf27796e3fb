# libFuzzer targets (docs/fuzzing.md), included from the Makefile.
#
#   build/fuzz/<target>   tests/fuzz/<target>.c + the sources it exercises,
#                         clang -fsanitize=fuzzer,address,undefined
#   make fuzz             each target for FUZZ_SECONDS (default 60) on a
#                         copy of its seed corpus; findings in build/fuzz/findings/
#   tests/fuzz/run_fuzz.sh  the short, reproducible run of make test

FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_B       := build/fuzz
FUZZ_CFLAGS  := -std=c99 -D_DEFAULT_SOURCE -Wall -Wextra -Wpedantic -Werror -O2 -g \
                -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
                -fno-omit-frame-pointer -Itests/fuzz
FUZZ_NAMES   := fuzz_imu_csv fuzz_y4m fuzz_candump fuzz_can_decode fuzz_model fuzz_vvp fuzz_app
FUZZ_TARGETS := $(addprefix $(FUZZ_B)/,$(FUZZ_NAMES))
FUZZ_DEPS    := tests/fuzz/fuzz_util.h tests/fuzz/fuzz.mk

FUZZ_SRC_fuzz_imu_csv    := host_sim/io/imu_csv.c host_sim/io/errmsg.c
FUZZ_SRC_fuzz_y4m        := host_sim/io/y4m.c host_sim/io/errmsg.c
FUZZ_SRC_fuzz_candump    := host_sim/io/candump_parse.c host_sim/io/errmsg.c hal/candump_line.c
FUZZ_SRC_fuzz_can_decode := firmware/can_msi.c
FUZZ_SRC_fuzz_model      := $(MODEL_SRC)
FUZZ_SRC_fuzz_vvp        := $(MODEL_SRC)
FUZZ_SRC_fuzz_app        := firmware/app.c firmware/can_msi.c $(MODEL_SRC)

define FUZZ_RULE
$(FUZZ_B)/$(1): tests/fuzz/$(1).c $(FUZZ_SRC_$(1)) $(DEPS_H) $(FUZZ_DEPS)
	@mkdir -p $$(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -o $$@ tests/fuzz/$(1).c $(FUZZ_SRC_$(1)) -lm
endef
$(foreach t,$(FUZZ_NAMES),$(eval $(call FUZZ_RULE,$(t))))

.PHONY: fuzz fuzz-build
fuzz-build: $(FUZZ_TARGETS)

# Long run: new corpus entries and crashes go to build/fuzz/findings/<target>/,
# never into the committed corpus. Fails if any target found something.
fuzz: deps fuzz-build
	@tests/fuzz/run_fuzz.sh --long $(FUZZ_SECONDS)
