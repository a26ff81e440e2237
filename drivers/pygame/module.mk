# drivers/pygame: the pygame driver is Python (armctl_pygame, installed with
# tools/armctl); what it needs built is its COMMAND gate, the C of
# drivers/mujoco/armsim_cmd.c behind three small calls (c/pygame_gate.c),
# as $(BUILD)/libpygame_gate.so for ctypes (armctl_pygame/gate.py), so both
# drivers accept COMMANDs by one implementation.
# Uses (second-expanded): ARMSIM_OBJS' gate object, ARMCTL_MSG_OBJS and
# ARMCTL_MSG_CFLAGS (core/daemon/), LIBARMLCM and LCMGEN_C_STAMP (lcmtypes/).
PYGAME_GATE_SO  := $(BUILD)/libpygame_gate.so
PYGAME_GATE_OBJ := $(BUILD)/drivers/pygame/pygame_gate.o

$(PYGAME_GATE_OBJ): drivers/pygame/c/pygame_gate.c drivers/mujoco/armsim_cmd.h $$(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) -Idrivers/mujoco -c $< -o $@

# (one-line recipes: tests/python/test_build.py reads `make -n` line by line)
$(PYGAME_GATE_SO): $(PYGAME_GATE_OBJ) $(BUILD)/drivers/mujoco/armsim_cmd.o $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) $(BUILD)/libarmctl.a
	$(CC) $(LDFLAGS) -shared -o $@ $(filter %.o,$^) $(LIBARMLCM) $(BUILD)/libarmctl.a $(LCM_LIBS) -lm

ALL_TARGETS += $(PYGAME_GATE_SO)
PYTEST_DEPS += $(PYGAME_GATE_SO)
