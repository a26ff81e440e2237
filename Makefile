# armctl top-level Makefile: shared flags, the lists fragments append to, and
# the public targets. It builds nothing itself.
#
# Public targets (each first runs `make deps`, which installs whatever is
# missing and is a no-op in well under 5 s when everything is present):
#   make / make all   build everything
#   make test         build and run every test (cmocka + pytest)
#   make demo         run the main demo (the whole stack; make demo-pd: the two-link PD demo)
#   make bench        run the benchmarks (prints `bench: NAME median_us=...` lines)
#   make embedded     cross-build for a Cortex-M7 and report its stack (ARM=NAME; tools/embedded)
#   make install      static library, headers, arms, armctl.pc into PREFIX (default /usr/local)
#   make deps         install missing Debian packages and the .venv
#   make sanitize     every unit test and a pytest subset under ASan+UBSan, in
#                     a separate tree $(BUILD)-san (tests/sanitize/module.mk)
#   make fuzz         every libFuzzer target for FUZZ_SECONDS (default 60) s each,
#                     in $(BUILD)-fuzz (tests/fuzz/module.mk)
#   make hil          the hardware-in-loop scenarios (tests/hil)
#   make clean        remove the build tree
# (Not wrapped here: `make bench-pinocchio`, optional, tools/bench/module.mk.)
#
# Every source folder that builds something has a `module.mk` that builds
# only the sources in that folder (tests/python/test_build.py checks it):
#   core/         libarmctl.a / libarmctl.so
#   core/daemon/  the checked message decoders ($(ARMCTL_MSG_OBJS))
#   codegen/      the generated arms          lcmtypes/  generated LCM C/Python
#   sim/render/   headless rendering          sim/demo/  `make demo`
#   tests/unit/   cmocka tests                tests/lcm/ LCM test helpers
#   tests/support/ shared test helpers        tools/bench/ every benchmark
#   tools/embedded/ Cortex-M7 build, install  tools/examples/embed/ embedding example
# Fragments are read in any order (the test reads them reversed too): they
# define what they export with plain names of build products, and refer to
# another fragment's variables only lazily (recipes, `=` variables, or
# `$$(VAR)` in prerequisites, which .SECONDEXPANSION expands after every
# fragment has been read). Programs go to $(BIN); objects to
# $(BUILD)/<source folder>/.
#
# BUILD may be overridden (e.g. `make BUILD=build-x test`) so that several
# builds can share one work tree. User flags are added to the project's:
#   make CFLAGS+=-fsanitize=address LDFLAGS+=-fsanitize=address test
# (CPPFLAGS and CFLAGS reach every compile line, LDFLAGS every link line).

BUILD   ?= build
BIN     := $(BUILD)/bin
CC      ?= cc
PY      := $(CURDIR)/.venv/bin/python
LCMGEN  := /usr/bin/lcm-gen   # Debian's 1.3.1 on purpose: the venv's lcm wheel ships its own 1.5.3

OPT      ?= -O2
CSTD     := -std=c99 -Wall -Wextra -pedantic -Werror
# lcm-gen's C is not -pedantic clean (function pointer <-> void* casts).
CSTD_GEN := -std=c99 -Wall -Wextra -Werror -Wno-pedantic
CFLAGS_COMMON := $(OPT) -g -fPIC -D_POSIX_C_SOURCE=200809L -Icore/include
# The user's CPPFLAGS/CFLAGS (command line or environment) go after the
# project's, so they add to them (and a later -O wins); `override` because a
# command-line CFLAGS would otherwise replace the project flags. Rules use
# $(CFLAGS) for the whole set; a rule that needs other -std/-W flags uses
# $(CFLAGS_COMMON) $(USER_CFLAGS).
USER_CFLAGS := $(CPPFLAGS) $(CFLAGS)
override CFLAGS := $(CSTD) $(CFLAGS_COMMON) $(USER_CFLAGS)
LDFLAGS ?=

# Evaluated lazily (=), so they run after `make deps` has installed pkg-config files.
LCM_CFLAGS   = $(shell pkg-config --cflags lcm)
# libsodium rides with LCM: every program that links the message objects
# ($(ARMCTL_MSG_OBJS), core/daemon/msg_auth.c) links LCM too.
LCM_LIBS     = $(shell pkg-config --libs lcm libsodium)
CMOCKA_LIBS  = $(shell pkg-config --libs cmocka)
MUJOCO_LIBS  = -lmujoco
OSMESA_LIBS  = -lOSMesa -lz

# Lists the fragments append to. Recursive (=), so `+=` keeps what a fragment
# appends unexpanded until the lists are used below, after every fragment.
ALL_TARGETS  =
UNIT_TESTS   =
PYTEST_DEPS  =
BENCH_RUNS   =

export ARMCTL_BUILD := $(abspath $(BUILD))

.PHONY: all test demo demo-pd bench embedded install sanitize fuzz deps clean _all _test _demo _demo-pd _bench
.DEFAULT_GOAL := all

# Builds run JOBS-wide (default: every CPU); `make bench` stays serial so no
# benchmark shares the machine with another. Tests themselves run one at a
# time (tests/run-all), whatever JOBS is.
JOBS ?= $(shell nproc 2>/dev/null || echo 1)

all test demo demo-pd bench embedded install sanitize fuzz hil:
	@tools/deps/install.sh
	@$(MAKE) --no-print-directory $(if $(filter bench,$@),-j1,-j$(JOBS)) _$@

deps:
	@tools/deps/install.sh

clean:
	rm -rf $(BUILD) $(BUILD)-san $(BUILD)-fuzz

# ---- fragments ------------------------------------------------------------
.SECONDEXPANSION:
FRAGMENTS ?= $(sort $(wildcard */module.mk */*/module.mk */*/*/module.mk))
include $(FRAGMENTS)

_all: $$(ALL_TARGETS) $$(UNIT_TESTS) $$(PYTEST_DEPS)

_test: _all
	+@tests/run-all $(UNIT_TESTS)   # + : its `make _sanitize` / `_fuzz-smoke` share the jobserver

_bench: $$(BENCH_RUNS)

# A fragment defines _demo's recipe (the main demo); this is the fallback.
_demo: _all
