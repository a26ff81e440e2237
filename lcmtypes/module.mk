# lcmtypes: LCM message definitions (package armlcm) -> generated C and Python.
#
# Generated code lives only in the build tree and is never committed. Debian's
# /usr/bin/lcm-gen (1.3.1, $(LCMGEN)) is used on purpose: the venv's lcm wheel
# ships its own 1.5.3 lcm-gen. One stamp per lcm-gen run, so a parallel make
# runs each generator once and everything downstream depends on the stamp.
#
# Exported for other fragments:
#   LCMGEN_C_DIR     generated C (.c/.h), include with $(LCMTYPES_CFLAGS)
#   LCMGEN_PY_DIR    generated Python package `armlcm` (tools/armctl/msgs.py)
#   LCMGEN_C_STAMP   depend on it before compiling against armlcm_*.h
#   LIBARMLCM        static library of the generated C (link with $(LCM_LIBS))
#   LCMTYPES_CFLAGS  -I for the generated headers plus LCM's own
# (The checked decoders of these types are core/daemon/module.mk's.)

LCMTYPES_SRCS   := $(sort $(wildcard lcmtypes/*.lcm))
LCMTYPES_NAMES  := $(basename $(notdir $(LCMTYPES_SRCS)))
LCMGEN_C_DIR    := $(BUILD)/lcmgen/c
LCMGEN_PY_DIR   := $(BUILD)/lcmgen/py
LCMGEN_C_STAMP  := $(BUILD)/lcmgen/c.stamp
LCMGEN_PY_STAMP := $(BUILD)/lcmgen/py.stamp
LIBARMLCM       := $(BUILD)/libarmlcm.a
LCMTYPES_CFLAGS  = -I$(LCMGEN_C_DIR) $(LCM_CFLAGS)
ARMLCM_OBJS     := $(patsubst %,$(BUILD)/lcmgen/obj/armlcm_%.o,$(LCMTYPES_NAMES))

# --c-typeinfo adds the introspection tables (armlcm_*_get_type_info) that the
# tests use to fill and compare every field generically.
$(LCMGEN_C_STAMP): $(LCMTYPES_SRCS) lcmtypes/module.mk
	rm -rf $(LCMGEN_C_DIR) && mkdir -p $(LCMGEN_C_DIR)
	$(LCMGEN) -c --c-typeinfo --c-cpath $(LCMGEN_C_DIR) --c-hpath $(LCMGEN_C_DIR) $(LCMTYPES_SRCS)
	@touch $@

$(LCMGEN_PY_STAMP): $(LCMTYPES_SRCS) lcmtypes/module.mk
	rm -rf $(LCMGEN_PY_DIR) && mkdir -p $(LCMGEN_PY_DIR)
	$(LCMGEN) -p --ppath $(LCMGEN_PY_DIR) $(LCMTYPES_SRCS)
	@touch $@

# The --c-typeinfo tables cast size_t (*)(void) to int (*)(void) and some
# cleanup stubs ignore their argument: generated code we cannot edit, so
# those two warnings are off for these files only.
ARMLCM_GEN_WFLAGS := -Wno-cast-function-type -Wno-unused-parameter

$(BUILD)/lcmgen/obj/armlcm_%.o: $(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CSTD_GEN) $(ARMLCM_GEN_WFLAGS) $(CFLAGS_COMMON) $(USER_CFLAGS) $(LCMTYPES_CFLAGS) -c $(LCMGEN_C_DIR)/armlcm_$*.c -o $@

$(LIBARMLCM): $(ARMLCM_OBJS)
	rm -f $@ && ar rcs $@ $^

ALL_TARGETS += $(LIBARMLCM) $(LCMGEN_PY_STAMP)
PYTEST_DEPS += $(LCMGEN_PY_STAMP)
