# drivers/mujoco: armsim, the MuJoCo 2.2 driver -> $(BIN)/armsim.
#
#   armsim_plant.c  the simulated arm (chain, torque / safe action, hand PD)
#   armsim_cmd.c    COMMAND acceptance rules (sequence, lockstep, counters)
#   armsim.c        CLI, LCM I/O, realtime and lockstep loops, rendering
#
# Uses what other fragments export (lazily, so the order in which the
# fragments are read does not matter: prerequisites are second-expanded):
# LIBARMLCM, LCMTYPES_CFLAGS, LCMGEN_C_STAMP (lcmtypes/), ARMCTL_MSG_OBJS,
# ARMCTL_MSG_CFLAGS (core/daemon/), ARMSIM_RENDER_OBJS (sim/render/). Exported: ARMSIM_BIN, ARMSIM_OBJS
# (the plant and the command gate, for tests that link them).

ARMSIM_BIN  := $(BIN)/armsim
ARMSIM_OBJS := $(BUILD)/drivers/mujoco/armsim_plant.o $(BUILD)/drivers/mujoco/armsim_cmd.o
ARMSIM_DEFS  = -DARMSIM_MODELS_DIR='"$(abspath sim/models)"' -DARMSIM_REPO='"$(CURDIR)"' -DARMSIM_PYTHON='"$(PY)"'

ARMSIM_HDRS := $(wildcard drivers/mujoco/*.h sim/render/*.h core/daemon/*.h core/include/armctl/*.h)

$(BUILD)/drivers/mujoco/%.o: drivers/mujoco/%.c $(ARMSIM_HDRS) $$(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) $(ARMSIM_DEFS) -Isim/render -Idrivers/mujoco -c $< -o $@

ARMSIM_LINK = $(BUILD)/drivers/mujoco/armsim.o $(ARMSIM_OBJS) $(ARMCTL_MSG_OBJS) $(ARMSIM_RENDER_OBJS) \
              $(LIBARMLCM) $(BUILD)/libarmctl.a

# (one-line recipes: tests/python/test_build.py reads `make -n` line by line)
$(ARMSIM_BIN): $$(ARMSIM_LINK)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $(ARMSIM_LINK) $(MUJOCO_LIBS) $(OSMESA_LIBS) $(LCM_LIBS) -lpthread -lm

ALL_TARGETS += $(ARMSIM_BIN)
PYTEST_DEPS += $(ARMSIM_BIN)
