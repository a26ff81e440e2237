# armctl top-level Makefile.
#
# Public targets (each first runs `make deps`, which installs whatever is
# missing and is a no-op in well under 5 s when everything is present):
#   make / make all   build everything
#   make test         build and run every test (cmocka + pytest)
#   make demo         run the main demo
#   make bench        run the benchmarks (prints `bench: NAME median_us=...` lines)
#   make deps         install missing Debian packages and the .venv
#   make clean        remove the build tree
#
# Each area contributes a fragment `*/module.mk` (or deeper) that appends to
# the lists below; this file only holds the shared flags and the drivers.
# BUILD may be overridden (e.g. `make BUILD=build-x test`) so that several
# builds can share one work tree.

BUILD   ?= build
CC      ?= cc
PY      := $(CURDIR)/.venv/bin/python
LCMGEN  := /usr/bin/lcm-gen   # Debian's 1.3.1 on purpose: the venv's lcm wheel ships its own 1.5.3

OPT      ?= -O2
CSTD     := -std=c99 -Wall -Wextra -pedantic -Werror
# lcm-gen's C is not -pedantic clean (function pointer <-> void* casts).
CSTD_GEN := -std=c99 -Wall -Wextra -Werror -Wno-pedantic
CFLAGS_COMMON = $(OPT) -g -fPIC -D_POSIX_C_SOURCE=200809L -Icore/include
CFLAGS   = $(CSTD) $(CFLAGS_COMMON)

# Evaluated lazily (=), so they run after `make deps` has installed pkg-config files.
LCM_CFLAGS   = $(shell pkg-config --cflags lcm)
LCM_LIBS     = $(shell pkg-config --libs lcm)
CMOCKA_LIBS  = $(shell pkg-config --libs cmocka)
MUJOCO_LIBS  = -lmujoco
OSMESA_LIBS  = -lOSMesa -lz

# Lists the fragments append to.
LIBARMCTL_SRCS := $(sort $(wildcard core/src/*.c))
ALL_TARGETS    :=
UNIT_TESTS     :=
PYTEST_DEPS    :=
BENCH_RUNS     :=

export ARMCTL_BUILD := $(abspath $(BUILD))

.PHONY: all test demo bench deps clean _all _test _demo _bench
.DEFAULT_GOAL := all

all test demo bench:
	@tools/deps/install.sh
	@$(MAKE) --no-print-directory _$@

deps:
	@tools/deps/install.sh

clean:
	rm -rf $(BUILD)

# ---- core library -------------------------------------------------------
LIBARMCTL_OBJS = $(patsubst core/src/%.c,$(BUILD)/core/%.o,$(LIBARMCTL_SRCS))

$(BUILD)/core/%.o: core/src/%.c $(wildcard core/include/armctl/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/libarmctl.a: $(LIBARMCTL_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/libarmctl.so: $(LIBARMCTL_OBJS)
	$(CC) -shared -o $@ $^ -lm

ALL_TARGETS += $(BUILD)/libarmctl.a $(BUILD)/libarmctl.so
PYTEST_DEPS += $(BUILD)/libarmctl.so

# ---- cmocka unit tests: tests/unit/test_<module>.c -> $(BUILD)/tests/test_<module>
# A fragment may set TEST_OBJS_test_<module> (extra objects) and
# TEST_LIBS_test_<module> (extra libraries) for one test.
UNIT_TESTS += $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(wildcard tests/unit/test_*.c))

.SECONDEXPANSION:
$(BUILD)/tests/test_%: tests/unit/test_%.c $(BUILD)/libarmctl.a $$(TEST_OBJS_test_$$*)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(TEST_CFLAGS_test_$*) -o $@ $< $(TEST_OBJS_test_$*) $(BUILD)/libarmctl.a $(TEST_LIBS_test_$*) $(CMOCKA_LIBS) -lm

# ---- fragments ------------------------------------------------------------
include $(sort $(wildcard */module.mk */*/module.mk */*/*/module.mk))

_all: $(ALL_TARGETS) $(UNIT_TESTS) $(PYTEST_DEPS)

_test: _all
	@tests/run-all $(UNIT_TESTS)

_bench: $(BENCH_RUNS)

# A fragment defines _demo's recipe (the main demo); this is the fallback.
_demo: _all
