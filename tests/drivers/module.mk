# tests/drivers: the driver conformance test (conformance.py, run by
# test_armsim_conformance.py) and the lockstep proof against MuJoCo:
#   fake_ctrl        scripted lockstep controller (answers STATEs with fake_script.h torques)
#   mj_ref           the same torques applied by a plain in-process MuJoCo 2.2 run
#   test_armsim_cmd  cmocka test of drivers/mujoco/armsim_cmd.c (run by make test
#                    with the unit tests)
# Other fragments' variables are used lazily (second-expanded prerequisites,
# `=` variables, recipes), so the order the fragments are read in does not
# matter. One-line recipes: tests/python/test_build.py reads `make -n` by line.
FAKE_CTRL       := $(BIN)/fake_ctrl
MJ_REF          := $(BIN)/mj_ref
ARMSIM_CMD_TEST := $(BIN)/test_armsim_cmd
FAKE_CTRL_LINK   = $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a
ARMSIM_CMD_LINK  = $(BUILD)/drivers/mujoco/armsim_cmd.o $(ALLOC_COUNT_OBJ) $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a

$(FAKE_CTRL): tests/drivers/fake_ctrl.c tests/drivers/fake_script.h $$(FAKE_CTRL_LINK) $$(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) $(LDFLAGS) -o $@ $< $(FAKE_CTRL_LINK) $(LCM_LIBS) -lm

$(MJ_REF): tests/drivers/mj_ref.c tests/drivers/fake_script.h
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(MUJOCO_LIBS) -lm

$(ARMSIM_CMD_TEST): tests/drivers/test_armsim_cmd.c $$(ARMSIM_CMD_LINK)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) -Itests/support -Idrivers/mujoco $(LDFLAGS) -o $@ $< $(ARMSIM_CMD_LINK) $(ALLOC_COUNT_LDFLAGS) $(LCM_LIBS) $(CMOCKA_LIBS) -lm

ALL_TARGETS += $(FAKE_CTRL) $(MJ_REF)
PYTEST_DEPS += $(FAKE_CTRL) $(MJ_REF)
UNIT_TESTS  += $(ARMSIM_CMD_TEST)
