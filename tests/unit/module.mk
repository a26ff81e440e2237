# tests/unit: extra link inputs of unit tests that need more than libarmctl.
# test_noalloc runs la, rot and a generated arm (UR5) under the malloc counter.
# (`+=` on new variables is deferred, so later fragments' variables resolve.)
TEST_OBJS_test_noalloc   += $(ALLOC_COUNT_OBJ) $(ARMS_DIR)/ur5/libur5.a
TEST_LIBS_test_noalloc   += $(ALLOC_COUNT_LDFLAGS)
TEST_CFLAGS_test_noalloc += $(ALLOC_COUNT_CFLAGS) -I$(ARMS_DIR)/ur5

# test_stack reads the -fstack-usage reports core/module.mk builds.
TEST_CFLAGS_test_stack += -DSTACK_CORE='"$(STACK_CORE)"' -DSTACK_ARMS='"$(STACK_ARMS)"'
$(BUILD)/tests/test_stack: $(STACK_CORE) $(STACK_ARMS)

# test_osc: the controllers over three generated arms.
TEST_OBJS_test_osc   += $(ARMS_DIR)/threejoint/libthreejoint.a $(ARMS_DIR)/ur5/libur5.a $(ARMS_DIR)/jaco2/libjaco2.a
TEST_CFLAGS_test_osc += -I$(ARMS_DIR)/threejoint -I$(ARMS_DIR)/ur5 -I$(ARMS_DIR)/jaco2

# test_closedloop: the C controllers driving MuJoCo 2.2 on the same model files.
TEST_OBJS_test_closedloop   += $(ARMS_DIR)/threejoint/libthreejoint.a $(ARMS_DIR)/ur5/libur5.a $(ARMS_DIR)/jaco2/libjaco2.a
TEST_CFLAGS_test_closedloop += -I$(ARMS_DIR)/threejoint -I$(ARMS_DIR)/ur5 -I$(ARMS_DIR)/jaco2 -DMODELS_DIR='"$(CURDIR)/sim/models"'
TEST_LIBS_test_closedloop   += $(MUJOCO_LIBS)
