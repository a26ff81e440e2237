# tests/drivers: the driver conformance test (conformance.py, run by
# test_armsim_conformance.py) and the lockstep proof against MuJoCo:
#   fake_ctrl  scripted lockstep controller (answers STATEs with fake_script.h torques)
#   mj_ref     the same torques applied by a plain in-process MuJoCo 2.2 run
# Prerequisites second-expanded: lcmtypes/module.mk is read after this fragment.
FAKE_CTRL := $(BUILD)/tests/drivers/fake_ctrl
MJ_REF    := $(BUILD)/tests/drivers/mj_ref

$(FAKE_CTRL): tests/drivers/fake_ctrl.c tests/drivers/fake_script.h $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) \
              $(BUILD)/libarmctl.a $$(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCMTYPES_CFLAGS) -Icore/daemon -o $@ $< $(ARMCTL_MSG_OBJS) $(LIBARMLCM) \
	    $(BUILD)/libarmctl.a $(LCM_LIBS) -lm

$(MJ_REF): tests/drivers/mj_ref.c tests/drivers/fake_script.h
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $< $(MUJOCO_LIBS) -lm

ALL_TARGETS += $(FAKE_CTRL) $(MJ_REF)
PYTEST_DEPS += $(FAKE_CTRL) $(MJ_REF)

# test_armsim_cmd: cmocka test of drivers/mujoco/armsim_cmd.c (run by make test with the unit tests)
ARMSIM_CMD_TEST := $(BUILD)/tests/test_armsim_cmd
$(ARMSIM_CMD_TEST): tests/drivers/test_armsim_cmd.c $$(ARMSIM_OBJS) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) \
                    $$(ALLOC_COUNT_OBJ) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCMTYPES_CFLAGS) $(ALLOC_COUNT_CFLAGS) -Icore/daemon -Idrivers/mujoco -o $@ $< \
	    $(BUILD)/drivers/mujoco/armsim_cmd.o $(ALLOC_COUNT_OBJ) $(ARMCTL_MSG_OBJS) $(LIBARMLCM) \
	    $(BUILD)/libarmctl.a $(ALLOC_COUNT_LDFLAGS) $(LCM_LIBS) $(CMOCKA_LIBS) -lm
UNIT_TESTS += $(ARMSIM_CMD_TEST)
