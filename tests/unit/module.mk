# tests/unit: the cmocka tests, tests/unit/test_<module>.c -> $(BIN)/test_<module>,
# each linked with libarmctl.a and run by `make test` (tests/run-all).
#
# A test that needs more sets, here:
#   TEST_OBJS_test_<x>    extra objects/archives (before libarmctl.a)
#   TEST_LIBS_test_<x>    extra libraries and linker flags
#   TEST_CFLAGS_test_<x>  extra -I/-D
# (`+=` on a new variable is deferred and the rule reads them with $$, so the
# fragments that define the objects may be read before or after this one.)
UNIT_TESTS += $(patsubst tests/unit/%.c,$(BIN)/%,$(wildcard tests/unit/test_*.c))

$(BIN)/test_%: tests/unit/test_%.c $(wildcard tests/support/*.h) $(BUILD)/libarmctl.a $$(TEST_OBJS_test_$$*)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Itests/support $(TEST_CFLAGS_test_$*) $(LDFLAGS) -o $@ $< $(TEST_OBJS_test_$*) $(BUILD)/libarmctl.a $(TEST_LIBS_test_$*) $(CMOCKA_LIBS) -lm

# test_noalloc runs la, rot and a generated arm (UR5) under the malloc counter.
TEST_OBJS_test_noalloc   += $(ALLOC_COUNT_OBJ) $(ARMS_DIR)/ur5/libur5.a
TEST_LIBS_test_noalloc   += $(ALLOC_COUNT_LDFLAGS)
TEST_CFLAGS_test_noalloc += -I$(ARMS_DIR)/ur5

# test_path proves init/generate/next/sample allocate nothing.
TEST_OBJS_test_path += $(ALLOC_COUNT_OBJ)
TEST_LIBS_test_path += $(ALLOC_COUNT_LDFLAGS)

# test_png: the PNG writer (sim/render), decoded back with zlib and CRC-checked.
TEST_OBJS_test_png   += $(ARMSIM_PNG_OBJ)
TEST_LIBS_test_png   += -lz
TEST_CFLAGS_test_png += -Isim/render

# test_lcm_types: every armlcm type through lcm_fill (tests/lcm), the checked
# decoders (core/daemon) and the malloc counter.
TEST_OBJS_test_lcm_types   += $(LCMFILL_OBJ) $(ARMCTL_MSG_OBJS) $(ALLOC_COUNT_OBJ) $(LIBARMLCM)
TEST_CFLAGS_test_lcm_types += $(ARMCTL_MSG_CFLAGS) -Itests/lcm
TEST_LIBS_test_lcm_types   += $(ALLOC_COUNT_LDFLAGS) $(LCM_LIBS)

# test_stack reads the -fstack-usage reports core/module.mk builds.
TEST_CFLAGS_test_stack += -DSTACK_CORE='"$(STACK_CORE)"' -DSTACK_ARMS='"$(STACK_ARMS)"'
$(BIN)/test_stack: $$(STACK_CORE) $$(STACK_ARMS)

# test_osc: the controllers over three generated arms.
TEST_OBJS_test_osc   += $(ARMS_DIR)/threejoint/libthreejoint.a $(ARMS_DIR)/ur5/libur5.a $(ARMS_DIR)/jaco2/libjaco2.a
TEST_CFLAGS_test_osc += -I$(ARMS_DIR)/threejoint -I$(ARMS_DIR)/ur5 -I$(ARMS_DIR)/jaco2

# test_closedloop and test_closedloop2: the C controllers driving MuJoCo 2.2 on
# the same model files, through one plant (closedloop_plant.c).
CLOSEDLOOP_PLANT_OBJ = $(BUILD)/tests/unit/closedloop_plant.o
$(CLOSEDLOOP_PLANT_OBJ): tests/unit/closedloop_plant.c tests/unit/closedloop_plant.h $(wildcard tests/support/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Itests/support -DMODELS_DIR='"$(CURDIR)/sim/models"' -c -o $@ $<

TEST_OBJS_test_closedloop   += $(CLOSEDLOOP_PLANT_OBJ) $(ARMS_DIR)/threejoint/libthreejoint.a $(ARMS_DIR)/ur5/libur5.a $(ARMS_DIR)/jaco2/libjaco2.a
TEST_CFLAGS_test_closedloop += -Itests/unit -I$(ARMS_DIR)/threejoint -I$(ARMS_DIR)/ur5 -I$(ARMS_DIR)/jaco2
TEST_LIBS_test_closedloop   += $(MUJOCO_LIBS)

# test_sliding, test_avoid (controllers part 2): Sliding, AvoidJointLimits and
# AvoidObstacles over three generated arms.
TEST_OBJS_test_sliding   += $(ARMS_DIR)/threejoint/libthreejoint.a $(ARMS_DIR)/ur5/libur5.a $(ARMS_DIR)/jaco2/libjaco2.a
TEST_CFLAGS_test_sliding += -I$(ARMS_DIR)/threejoint -I$(ARMS_DIR)/ur5 -I$(ARMS_DIR)/jaco2
TEST_OBJS_test_avoid     += $(ARMS_DIR)/threejoint/libthreejoint.a $(ARMS_DIR)/ur5/libur5.a $(ARMS_DIR)/jaco2/libjaco2.a
TEST_CFLAGS_test_avoid   += -I$(ARMS_DIR)/threejoint -I$(ARMS_DIR)/ur5 -I$(ARMS_DIR)/jaco2

TEST_OBJS_test_closedloop2   += $(CLOSEDLOOP_PLANT_OBJ) $(ARMS_DIR)/threejoint/libthreejoint.a $(ARMS_DIR)/ur5/libur5.a $(ARMS_DIR)/jaco2/libjaco2.a
TEST_CFLAGS_test_closedloop2 += -Itests/unit -I$(ARMS_DIR)/threejoint -I$(ARMS_DIR)/ur5 -I$(ARMS_DIR)/jaco2
TEST_LIBS_test_closedloop2   += $(MUJOCO_LIBS)

# test_msg_auth: message authentication (core/daemon/msg_auth), with libsodium
# linked statically so the malloc counter (--wrap) sees its calls too.
TEST_OBJS_test_msg_auth   += $(ARMCTL_MSG_OBJS) $(ALLOC_COUNT_OBJ) $(LIBARMLCM)
TEST_CFLAGS_test_msg_auth += $(ARMCTL_MSG_CFLAGS)
TEST_LIBS_test_msg_auth   += $(shell pkg-config --variable=libdir libsodium)/libsodium.a $(ALLOC_COUNT_LDFLAGS) $(LCM_LIBS)
