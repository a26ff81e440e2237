# tests/lcm: helpers for the LCM message tests.
#   lcm_fill.o  generic fill/compare of any armlcm type (C twin of lcmfill.py);
#               tests/unit/test_lcm_types.c links it (see tests/unit/module.mk)
#   lcm_peer    C side of the udpm round trip (tests/python/test_lcm_udpm.py)
#   auth_tool   core/daemon/msg_auth on the command line (tests/python/test_auth_interop.py)
# Exported: LCMFILL_OBJ, LCM_PEER, AUTH_TOOL.
LCMFILL_OBJ := $(BUILD)/tests/lcm/lcm_fill.o
LCM_PEER    := $(BIN)/lcm_peer
AUTH_TOOL   := $(BIN)/auth_tool

$(LCMFILL_OBJ): tests/lcm/lcm_fill.c tests/lcm/lcm_fill.h $$(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCMTYPES_CFLAGS) -c $< -o $@

$(LCM_PEER): tests/lcm/lcm_peer.c $(LCMFILL_OBJ) $$(LIBARMLCM)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LCMTYPES_CFLAGS) $(LDFLAGS) -o $@ $< $(LCMFILL_OBJ) $(LIBARMLCM) $(LCM_LIBS) -lm

ALL_TARGETS += $(LCM_PEER)
PYTEST_DEPS += $(LCM_PEER)

$(AUTH_TOOL): tests/lcm/auth_tool.c $(wildcard core/daemon/*.h) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) $(LDFLAGS) -o $@ $< $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a $(LCM_LIBS) -lm

ALL_TARGETS += $(AUTH_TOOL)
PYTEST_DEPS += $(AUTH_TOOL)
