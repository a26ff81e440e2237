# core/daemon: the message library (checked decoding and validation of every
# armlcm type: msg_decode.c, msg_check.c) and armctld, the control daemon
# ($(BUILD)/bin/armctld; its modules are listed in core/daemon/daemon.h).
#
# Exported:
#   ARMCTL_MSG_OBJS    the objects (msg_decode, msg_check, msg_auth); link them
#                      before $(BUILD)/libarmctl.a (PATH checks use the
#                      planner's profile constructors) and $(LIBARMLCM)
#                      $(LCM_LIBS) (which carries libsodium for msg_auth)
#   ARMCTL_MSG_CFLAGS  -I for their headers and the generated armlcm ones
#   ARMCTLD_BIN        the daemon
#   ARMCTLD_OBJS       its objects except main (armctld.o), for tests that link them
ARMCTL_MSG_OBJS   := $(BUILD)/core/daemon/msg_decode.o $(BUILD)/core/daemon/msg_check.o \
                     $(BUILD)/core/daemon/msg_auth.o
ARMCTL_MSG_CFLAGS  = -Icore/daemon $(LCMTYPES_CFLAGS)

# The build tree, repository and Python are compiled in, so `--arm NAME` and
# model files work from any directory ($ARMCTL_BUILD / $ARMCTL_PYTHON override).
ARMCTLD_BIN  := $(BUILD)/bin/armctld
ARMCTLD_OBJS := $(patsubst core/daemon/%.c,$(BUILD)/core/daemon/%.o,\
                  $(filter-out core/daemon/armctld.c core/daemon/msg_%.c,$(sort $(wildcard core/daemon/*.c))))
ARMCTLD_DEFS  = -DARMCTLD_BUILD_DIR='"$(abspath $(BUILD))"' -DARMCTLD_REPO='"$(CURDIR)"' \
                -DARMCTLD_PYTHON='"$(PY)"'

# The generated armlcm_*.h come from lcmtypes/module.mk's stamp.
$(BUILD)/core/daemon/%.o: core/daemon/%.c $(wildcard core/daemon/*.h) $(wildcard core/include/armctl/*.h) $$(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) $(if $(filter %/daemon_arm.o,$@),$(ARMCTLD_DEFS)) -c $< -o $@

$(ARMCTLD_BIN): $(BUILD)/core/daemon/armctld.o $(ARMCTLD_OBJS) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $(filter %.o,$^) $(LIBARMLCM) $(BUILD)/libarmctl.a $(LCM_LIBS) -ldl -lm

ALL_TARGETS += $(ARMCTL_MSG_OBJS) $(ARMCTLD_BIN)
PYTEST_DEPS += $(ARMCTLD_BIN)
