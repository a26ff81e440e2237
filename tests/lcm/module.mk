# tests/lcm: helpers for the LCM message tests.
#   lcm_fill.o  generic fill/compare of any armlcm type (C twin of lcmfill.py)
#   lcm_peer    C side of the udpm round trip (tests/python/test_lcm_udpm.py)
# The cmocka test tests/unit/test_lcm_types.c links lcm_fill.o, libarmlcm.a,
# the checked decoders and the malloc counter.
LCMFILL_OBJ := $(BUILD)/tests/lcm/lcm_fill.o
LCM_PEER    := $(BUILD)/tests/lcm/lcm_peer

$(LCMFILL_OBJ): tests/lcm/lcm_fill.c tests/lcm/lcm_fill.h $(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCMTYPES_CFLAGS) -c $< -o $@

$(LCM_PEER): tests/lcm/lcm_peer.c $(LCMFILL_OBJ) $(LIBARMLCM)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCMTYPES_CFLAGS) -o $@ $< $(LCMFILL_OBJ) $(LIBARMLCM) $(LCM_LIBS) -lm

ALL_TARGETS += $(LCM_PEER)
PYTEST_DEPS += $(LCM_PEER)

TEST_OBJS_test_lcm_types   = $(LCMFILL_OBJ) $(ARMCTL_MSG_OBJS) $(ALLOC_COUNT_OBJ) $(LIBARMLCM)
TEST_CFLAGS_test_lcm_types = $(LCMTYPES_CFLAGS) $(ALLOC_COUNT_CFLAGS) -Itests/lcm -Icore/daemon
TEST_LIBS_test_lcm_types   = $(ALLOC_COUNT_LDFLAGS) $(LCM_LIBS)

# make bench: decode+check cost, and the STATE -> COMMAND round trip over udpm
# (inside a private network namespace, like every udpm test).
LCM_BENCH := $(BUILD)/tests/lcm/lcm_bench
$(LCM_BENCH): tests/lcm/lcm_bench.c tools/bench/bench_timing.h $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCMTYPES_CFLAGS) -Icore/daemon -Itools/bench -o $@ $< $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a $(LCM_LIBS) -lm

.PHONY: bench-lcm
bench-lcm: $(LCM_BENCH)
	@$(LCM_BENCH) decode
	@tests/netns-run $(LCM_BENCH) pingpong 2000

ALL_TARGETS += $(LCM_BENCH)
BENCH_RUNS  += bench-lcm
