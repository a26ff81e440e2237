# tests/daemon: armctld against armsim (test_armctld.py runs scenarios.py
# inside tests/netns-run) and the tick-thread allocation counter it preloads
# into a daemon run (tick_alloc.c, an LD_PRELOAD shared object).
TICK_ALLOC_SO := $(BUILD)/tests/daemon/libtick_alloc.so

# lcm.h only (no armlcm types); -Wno-pedantic is not needed
$(TICK_ALLOC_SO): tests/daemon/tick_alloc.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCM_CFLAGS) $(LDFLAGS) -shared -o $@ $< -ldl

ALL_TARGETS += $(TICK_ALLOC_SO)
PYTEST_DEPS += $(TICK_ALLOC_SO)

# test_daemon_safety: cmocka, the daemon's safety and controller modules in-process on the
# generated UR5 (run by make test with the unit tests)
DAEMON_SAFETY_TEST := $(BIN)/test_daemon_safety
$(DAEMON_SAFETY_TEST): tests/daemon/test_daemon_safety.c $$(ARMCTLD_OBJS) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) $$(ALLOC_COUNT_OBJ) $$(ARMS_DIR)/ur5/libur5.a $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) $(ALLOC_COUNT_CFLAGS) $(LDFLAGS) -o $@ $< $(ARMCTLD_OBJS) $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(ALLOC_COUNT_OBJ) $(ARMS_DIR)/ur5/libur5.a $(BUILD)/libarmctl.a $(ALLOC_COUNT_LDFLAGS) $(LCM_LIBS) $(CMOCKA_LIBS) -ldl -lm
UNIT_TESTS += $(DAEMON_SAFETY_TEST)
