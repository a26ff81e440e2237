# codegen: generated arm dynamics for every shipped MJCF model.
#
# For each sim/models/NAME.xml (every file there is an arm: README.md's "drop
# the file into sim/models/ and make generates it with the others"), writes
# $(BUILD)/arms/NAME/NAME.{c,h} with `python -m codegen`, then compiles
# $(BUILD)/arms/NAME/libNAME.so (ctypes / armctl.arms.load) and
# $(BUILD)/arms/NAME/libNAME.a (C users: link it, include NAME.h with
# -I$(BUILD)/arms/NAME). An arm is regenerated only when its model file or a
# generator source (codegen/*.py, core/include/armctl/model.h) changes.
#
# Set: ARMCTL_SYMBOLIC (the engine make generates with; default auto).
# Exported: ARMS_DIR, ARM_NAMES, ARM_LIBS_SO, ARM_LIBS_A.

ARMS_DIR      := $(BUILD)/arms
# symengine when installed (faster), else SymPy: the output is byte-identical
# (tests/codegen/test_engines.py), so the choice only changes the build time.
ARMCTL_SYMBOLIC ?= auto
ARM_NAMES     := $(basename $(notdir $(sort $(wildcard sim/models/*.xml))))
CODEGEN_SRCS  := $(sort $(wildcard codegen/*.py)) core/include/armctl/model.h
ARM_LIBS_SO   := $(foreach a,$(ARM_NAMES),$(ARMS_DIR)/$(a)/lib$(a).so)
ARM_LIBS_A    := $(foreach a,$(ARM_NAMES),$(ARMS_DIR)/$(a)/lib$(a).a)
# Generated arms only: one section per function and per table, so a static link that
# uses only NAME_osc_terms (not the descriptor) drops the rest with --gc-sections
# (tests/codegen/test_sections.py); and no variable-location tracking under -g, which
# is most of gcc's time on long straight-line functions (bench-scaling's cc_s) while
# the line tables stay.
ARM_CFLAGS    := -ffunction-sections -fdata-sections \
                 $(shell $(CC) -fno-var-tracking-assignments -E -x c /dev/null >/dev/null 2>&1 && echo -fno-var-tracking-assignments)

define ARM_RULES
$(ARMS_DIR)/$(1)/$(1).c: sim/models/$(1).xml $(CODEGEN_SRCS)
	@mkdir -p $$(@D)
	ARMCTL_SYMBOLIC=$(ARMCTL_SYMBOLIC) $(PY) -m codegen $$< --name $(1) --out $(ARMS_DIR)/$(1)
$(ARMS_DIR)/$(1)/$(1).h: $(ARMS_DIR)/$(1)/$(1).c
	@test -f $$@
$(ARMS_DIR)/$(1)/$(1).o: $(ARMS_DIR)/$(1)/$(1).c $(ARMS_DIR)/$(1)/$(1).h
	$(CC) $(CFLAGS) $(ARM_CFLAGS) -I$(ARMS_DIR)/$(1) -c $$< -o $$@
$(ARMS_DIR)/$(1)/lib$(1).a: $(ARMS_DIR)/$(1)/$(1).o
	rm -f $$@ && ar rcs $$@ $$^
$(ARMS_DIR)/$(1)/lib$(1).so: $(ARMS_DIR)/$(1)/$(1).o
	$(CC) -shared -o $$@ $$^ -lm
endef

$(foreach a,$(ARM_NAMES),$(eval $(call ARM_RULES,$(a))))

ALL_TARGETS += $(ARM_LIBS_SO) $(ARM_LIBS_A)
PYTEST_DEPS += $(ARM_LIBS_SO)
