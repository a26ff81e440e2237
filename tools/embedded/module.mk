# tools/embedded: the core on a Cortex-M7 (issue 20), and `make install`.
#
# `make embedded` (ARM=NAME picks the arm, default ur5) cross-compiles, with
# Debian's arm-none-eabi-gcc and newlib's libm, into $(BUILD)/embedded/:
#   libarmctl.a            core/src/*.c (not core/daemon): la, rot, path, controllers
#   arms/NAME/NAME.o       the generated arm (codegen writes $(BUILD)/arms/NAME/NAME.c)
#   check_NAME.elf         tools/embedded/check.c + startup.c + mps2_an500.ld: the
#                          program tests/embedded runs under qemu-system-arm -M mps2-an500
#   nmax7/...              the same with -DARMCTL_NMAX=7 (a smaller stack)
#   qemu_NAME.txt          its output (one run, semihosted), for the report
#   report.txt             worst-case stack of one OSC step and of a path next-row
#                          call from the linked ELF's call graph and -fstack-usage,
#                          the measured high-water marks, code/data sizes per part
# and $(BIN)/embedded_check_NAME, the same check.c on the host (the reference).
#
# Why here and not in core/: core/ holds the library itself; this is a second
# build of it for another target (start-up code, a linker script, a board),
# like tools/bench is a set of programs over it.
#
# Flags: -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard, C99 -Wall -Wextra
# -pedantic -Werror, -ffreestanding. -ffreestanding implies -fno-builtin,
# which would turn every sqrt and fabs into a libm call; -fbuiltin gives GCC
# back the standard functions' meaning (libm is linked anyway) and
# -fno-math-errno lets sqrt be the FPU's vsqrt.f64 (tests/embedded checks
# it). -ffp-contract=off (also the ISO C default) keeps a*b+c unfused, as on
# the host. The host's CFLAGS/LDFLAGS do not reach these lines on purpose
# (-fsanitize=... or -march=native mean nothing to this compiler); add
# target flags with EMB_CFLAGS / EMB_LDFLAGS.
#
# Asserts: this folder's include/assert.h comes first on the include path,
# so core/'s assert() is __builtin_trap() (a UDF instruction), never
# newlib's __assert_func -> fiprintf.

EMB          := $(BUILD)/embedded
EMB_PREFIX   ?= arm-none-eabi-
EMB_CC       := $(EMB_PREFIX)gcc
EMB_QEMU     ?= qemu-system-arm
ARM          ?= ur5
EMB_NMAX_SMALL ?= 7
EMB_ARCH     := -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb
EMB_CFLAGS   ?=
EMB_LDFLAGS  ?=
EMB_CFLAGS_ALL = $(CSTD) $(OPT) -g $(EMB_ARCH) -ffreestanding -fbuiltin -fno-math-errno \
                 -ffp-contract=off -ffunction-sections -fdata-sections -fstack-usage \
                 -Itools/embedded/include -Icore/include $(EMB_CFLAGS)
EMB_LDFLAGS_ALL = $(EMB_ARCH) -nostdlib -Wl,--gc-sections -Ttools/embedded/mps2_an500.ld $(EMB_LDFLAGS)
EMB_CORE_OBJS = $(patsubst core/src/%.c,$(1)/core/%.o,$(sort $(wildcard core/src/*.c)))
EMB_HDRS     := $(wildcard core/include/armctl/*.h) $(wildcard core/src/*.h) tools/embedded/include/assert.h
# the qemu command line (tests/embedded uses the same); a run that never
# reaches its semihosting exit is killed rather than hanging the build
EMB_QEMU_RUN  = timeout 120 $(EMB_QEMU) -M mps2-an500 -display none -monitor none -serial none \
                -semihosting-config enable=on,target=native -kernel

# One variant of the cross build: $(1) = output dir, $(2) = extra -D flags.
define EMB_VARIANT
$(1)/core/%.o: core/src/%.c $(EMB_HDRS)
	@mkdir -p $$(@D)
	$$(EMB_CC) $$(EMB_CFLAGS_ALL) $(2) -c $$< -o $$@

$(1)/libarmctl.a: $(call EMB_CORE_OBJS,$(1))
	rm -f $$@ && $(EMB_PREFIX)ar rcs $$@ $$^

$(1)/arms/%.o: $(BUILD)/arms/%.c $(BUILD)/arms/%.h $(EMB_HDRS)
	@mkdir -p $$(@D)
	$$(EMB_CC) $$(EMB_CFLAGS_ALL) $(2) -I$$(<D) -c $$< -o $$@

$(1)/check_%.o: tools/embedded/check.c tools/embedded/emb.h $(EMB_HDRS)
	@mkdir -p $$(@D)
	$$(EMB_CC) $$(EMB_CFLAGS_ALL) $(2) -DARMCTL_EMB_TARGET -Itools/embedded -DARM_DESC=$$*_model -c $$< -o $$@

$(1)/startup.o: tools/embedded/startup.c tools/embedded/emb.h
	@mkdir -p $$(@D)
	$$(EMB_CC) $$(EMB_CFLAGS_ALL) $(2) -Itools/embedded -c $$< -o $$@

# libm and the C library's memcpy/memset/memmove (a group: newlib's libm
# reaches back into libc); the ELF's call graph is checked by tests/embedded.
$(1)/check_$(ARM).elf: $(1)/check_$(ARM).o $(1)/startup.o $(1)/arms/$(ARM)/$(ARM).o $(1)/libarmctl.a tools/embedded/mps2_an500.ld
	$$(EMB_CC) $$(EMB_LDFLAGS_ALL) -Wl,-Map=$$(@:.elf=.map) -o $$@ $$(filter %.o %.a,$$^) \
	  -Wl,--start-group -lm -lc -lgcc -Wl,--end-group

$(1)/qemu_%.txt: $(1)/check_%.elf
	$$(EMB_QEMU_RUN) $$< > $$@.tmp 2>&1 && grep -q '^E armctl-embedded-check' $$@.tmp && mv $$@.tmp $$@
endef

$(eval $(call EMB_VARIANT,$(EMB),))
$(eval $(call EMB_VARIANT,$(EMB)/nmax$(EMB_NMAX_SMALL),-DARMCTL_NMAX=$(EMB_NMAX_SMALL)))

# The host twin of check_NAME.elf: what the emulated run is compared with.
$(BIN)/embedded_check_%: tools/embedded/check.c $(EMB_HDRS) $(BUILD)/libarmctl.a $$(ARMS_DIR)/$$*/lib$$*.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -DARM_DESC=$*_model $(LDFLAGS) -o $@ $< $(ARMS_DIR)/$*/lib$*.a $(BUILD)/libarmctl.a -lm

# Rebuild the report when ARM changes (its inputs are named after the arm,
# but an older jaco2 ELF would not be newer than a ur5 report).
$(EMB)/config.txt: FORCE_EMB
	@mkdir -p $(@D)
	@echo 'ARM=$(ARM) NMAX_SMALL=$(EMB_NMAX_SMALL) EMB_CFLAGS=$(EMB_CFLAGS)' | cmp -s - $@ || \
	  echo 'ARM=$(ARM) NMAX_SMALL=$(EMB_NMAX_SMALL) EMB_CFLAGS=$(EMB_CFLAGS)' > $@
.PHONY: FORCE_EMB
FORCE_EMB:

EMB_SMALL := $(EMB)/nmax$(EMB_NMAX_SMALL)
EMB_REPORT_INPUTS = $(EMB)/check_$(ARM).elf $(EMB_SMALL)/check_$(ARM).elf \
                    $(EMB)/qemu_$(ARM).txt $(EMB_SMALL)/qemu_$(ARM).txt \
                    tools/embedded/callgraph.py $(EMB)/config.txt

# callgraph.py fails (and the report stays report.txt.tmp, shown) if the OSC
# step's bound exceeds 8 KiB or a step reaches a function it may not.
$(EMB)/report.txt: $(EMB_REPORT_INPUTS)
	$(PY) tools/embedded/callgraph.py report --prefix $(EMB_PREFIX) --arm $(ARM) \
	  --build $(EMB) --small $(EMB_SMALL) --nmax-small $(EMB_NMAX_SMALL) > $@.tmp && mv $@.tmp $@ || \
	  { cat $@.tmp; exit 1; }

EMB_PRODUCTS = $(EMB)/report.txt $(BIN)/embedded_check_$(ARM)

.PHONY: _embedded
_embedded: $$(EMB_PRODUCTS)
	@cat $(EMB)/report.txt

# tests/embedded needs them: part of `make` / `make test` (make deps installs
# the cross compiler and qemu; without them the build fails, it never skips).
PYTEST_DEPS += $(EMB_PRODUCTS)

# ---- make install -----------------------------------------------------------
# `make install PREFIX=dir` (default /usr/local; DESTDIR is honoured):
#   lib/libarmctl.a              the host library (core/module.mk's)
#   include/armctl/*.h           the public headers
#   lib/libarmctl_NAME.a         every generated arm (codegen's libNAME.a)
#   include/armctl/arms/NAME.h   its header (it includes <armctl/model.h>)
#   share/armctl/models/NAME.xml its MJCF model, for a simulator
#   lib/pkgconfig/armctl.pc      Cflags/Libs, and modeldir
# tools/examples/embed builds from these alone. $(BUILD)/stage/ is the same
# install made by `make`, for that example.
PREFIX         ?= /usr/local
DESTDIR        ?=
ARMCTL_VERSION := $(shell sed -n 's/^version = "\(.*\)"/\1/p' tools/pyproject.toml)
ARMCTL_STAGE   := $(BUILD)/stage
ARMCTL_STAGE_STAMP := $(ARMCTL_STAGE)/.installed

# $(1) = where to copy, $(2) = the prefix written into armctl.pc
define ARMCTL_INSTALL
	install -d $(1)/lib/pkgconfig $(1)/include/armctl/arms $(1)/share/armctl/models
	install -m 644 $(BUILD)/libarmctl.a $(1)/lib/libarmctl.a
	install -m 644 core/include/armctl/*.h $(1)/include/armctl/
	for a in $(ARM_NAMES); do \
	  install -m 644 $(ARMS_DIR)/$$a/lib$$a.a $(1)/lib/libarmctl_$$a.a && \
	  install -m 644 $(ARMS_DIR)/$$a/$$a.h $(1)/include/armctl/arms/$$a.h && \
	  install -m 644 sim/models/$$a.xml $(1)/share/armctl/models/$$a.xml || exit 1; \
	done
	sed -e 's|@PREFIX@|$(2)|' -e 's|@VERSION@|$(ARMCTL_VERSION)|' tools/embedded/armctl.pc.in \
	  > $(1)/lib/pkgconfig/armctl.pc
endef

ARMCTL_INSTALL_DEPS = $(BUILD)/libarmctl.a $(ARM_LIBS_A) $(wildcard core/include/armctl/*.h) tools/embedded/armctl.pc.in

.PHONY: _install
_install: $$(ARMCTL_INSTALL_DEPS)
	$(call ARMCTL_INSTALL,$(DESTDIR)$(PREFIX),$(PREFIX))

$(ARMCTL_STAGE_STAMP): $$(ARMCTL_INSTALL_DEPS)
	rm -rf $(ARMCTL_STAGE)
	$(call ARMCTL_INSTALL,$(ARMCTL_STAGE),$(abspath $(ARMCTL_STAGE)))
	touch $@

ALL_TARGETS += $(ARMCTL_STAGE_STAMP)
