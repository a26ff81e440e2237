# core: the math kernel's benchmark (the core library itself is built by the
# top-level Makefile from core/src/*.c; nothing here redefines those rules).
#
# bench-la times armctl_la_* / armctl_rot_* on controller-sized inputs
# (6x6 Cholesky, 6x7 pinv, ...) against MuJoCo 2.2's mju_* routines where
# MuJoCo has the same operation. Cheap: about 2 s.

BENCH_LA_BIN := $(BUILD)/tools/bench/bench_la

$(BENCH_LA_BIN): tools/bench/bench_la.c tools/bench/bench_timing.h $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $< $(BUILD)/libarmctl.a $(MUJOCO_LIBS) -lm

ALL_TARGETS += $(BENCH_LA_BIN)

.PHONY: bench-la
bench-la: $(BENCH_LA_BIN)
	@$(BENCH_LA_BIN)

BENCH_RUNS += bench-la

# ---- stack report (issue 9 part 4) ----------------------------------------
# Every function's stack frame from gcc -fstack-usage, compiled at the
# library's own flags into a side directory (the library objects are
# untouched): $(BUILD)/core/stack.txt for core/src, and
# $(BUILD)/arms/NAME/NAME.stack.txt per generated arm. One line per
# function, largest first: "bytes<TAB>kind<TAB>function<TAB>file:line".
# tests/unit/test_stack.c holds them to la.h's ARMCTL_LA_FRAME_MAX.
STACK_DIR    := $(BUILD)/core/stack
STACK_CORE   := $(BUILD)/core/stack.txt
STACK_ARMS   := $(foreach a,$(ARM_NAMES),$(ARMS_DIR)/$(a)/$(a).stack.txt)
STACK_FORMAT  = awk -F'\t' '{ n = split($$1, p, ":"); print $$2 "\t" $$3 "\t" p[n] "\t" p[1] ":" p[2] }' $(1) | sort -t'	' -k1,1nr -k3,3

$(STACK_DIR)/%.su: core/src/%.c $(wildcard core/include/armctl/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -fstack-usage -c $< -o $(STACK_DIR)/$*.o

$(STACK_CORE): $(patsubst core/src/%.c,$(STACK_DIR)/%.su,$(LIBARMCTL_SRCS))
	$(call STACK_FORMAT,$^) > $@

define STACK_ARM_RULES
$(ARMS_DIR)/$(1)/stack/$(1).su: $(ARMS_DIR)/$(1)/$(1).c $(ARMS_DIR)/$(1)/$(1).h
	@mkdir -p $$(@D)
	$(CC) $(CFLAGS) -I$(ARMS_DIR)/$(1) -fstack-usage -c $$< -o $(ARMS_DIR)/$(1)/stack/$(1).o
$(ARMS_DIR)/$(1)/$(1).stack.txt: $(ARMS_DIR)/$(1)/stack/$(1).su
	$$(call STACK_FORMAT,$$<) > $$@
endef
$(foreach a,$(ARM_NAMES),$(eval $(call STACK_ARM_RULES,$(a))))

ALL_TARGETS += $(STACK_CORE) $(STACK_ARMS)

# The controllers' private helper header (core/src is not in the object rule's header list).
$(LIBARMCTL_OBJS): core/src/ctrl_internal.h
