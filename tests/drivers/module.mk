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
