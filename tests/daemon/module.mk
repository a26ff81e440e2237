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
