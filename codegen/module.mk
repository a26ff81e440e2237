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

define ARM_RULES
$(ARMS_DIR)/$(1)/$(1).c: sim/models/$(1).xml $(CODEGEN_SRCS)
	@mkdir -p $$(@D)
	ARMCTL_SYMBOLIC=$(ARMCTL_SYMBOLIC) $(PY) -m codegen $$< --name $(1) --out $(ARMS_DIR)/$(1)
$(ARMS_DIR)/$(1)/$(1).h: $(ARMS_DIR)/$(1)/$(1).c
	@test -f $$@
$(ARMS_DIR)/$(1)/$(1).o: $(ARMS_DIR)/$(1)/$(1).c $(ARMS_DIR)/$(1)/$(1).h
	$(CC) $(CFLAGS) -I$(ARMS_DIR)/$(1) -c $$< -o $$@
$(ARMS_DIR)/$(1)/lib$(1).a: $(ARMS_DIR)/$(1)/$(1).o
	rm -f $$@ && ar rcs $$@ $$^
$(ARMS_DIR)/$(1)/lib$(1).so: $(ARMS_DIR)/$(1)/$(1).o
	$(CC) -shared -o $$@ $$^ -lm
endef

$(foreach a,$(ARM_NAMES),$(eval $(call ARM_RULES,$(a))))

ALL_TARGETS += $(ARM_LIBS_SO) $(ARM_LIBS_A)
PYTEST_DEPS += $(ARM_LIBS_SO)
