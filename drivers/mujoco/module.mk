# drivers/mujoco: armsim, the MuJoCo 2.2 driver -> $(BUILD)/bin/armsim.
#
#   armsim_plant.c  the simulated arm (chain, torque / safe action, hand PD)
#   armsim_cmd.c    COMMAND acceptance rules (sequence, lockstep, counters)
#   armsim.c        CLI, LCM I/O, realtime and lockstep loops, rendering
#
# Uses what other fragments export (names only, so the order in which the
# fragments are read does not matter: prerequisites are second-expanded):
# LIBARMLCM, ARMCTL_MSG_OBJS, LCMTYPES_CFLAGS, LCMGEN_C_STAMP (lcmtypes/),
# ARMSIM_RENDER_OBJS (sim/render/). Exported: ARMSIM_BIN, ARMSIM_OBJS
# (the plant and the command gate, for tests that link them).

ARMSIM_BIN  := $(BUILD)/bin/armsim
ARMSIM_OBJS := $(BUILD)/drivers/mujoco/armsim_plant.o $(BUILD)/drivers/mujoco/armsim_cmd.o
ARMSIM_DEFS  = -DARMSIM_MODELS_DIR='"$(abspath sim/models)"' -DARMSIM_REPO='"$(CURDIR)"' \
               -DARMSIM_PYTHON='"$(PY)"'

$(BUILD)/drivers/mujoco/%.o: drivers/mujoco/%.c $(wildcard drivers/mujoco/*.h) $$(LCMGEN_C_STAMP) \
                             $(wildcard sim/render/*.h) $(wildcard core/daemon/*.h) $(wildcard core/include/armctl/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCMTYPES_CFLAGS) $(ARMSIM_DEFS) -Icore/daemon -Isim/render -Idrivers/mujoco -c $< -o $@

$(ARMSIM_BIN): $(BUILD)/drivers/mujoco/armsim.o $(ARMSIM_OBJS) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) \
               $$(ARMSIM_RENDER_OBJS) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(filter %.o,$^) $(LIBARMLCM) $(BUILD)/libarmctl.a $(MUJOCO_LIBS) $(OSMESA_LIBS) \
	    $(LCM_LIBS) -lpthread -lm

ALL_TARGETS += $(ARMSIM_BIN)
PYTEST_DEPS += $(ARMSIM_BIN)
