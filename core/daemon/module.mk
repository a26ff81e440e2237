# core/daemon: the message library (checked decoding and validation of every
# armlcm type: msg_decode.c, msg_check.c); armctld will be built here too.
#
# Exported:
#   ARMCTL_MSG_OBJS    the two objects; link them before $(BUILD)/libarmctl.a
#                      (PATH checks use the planner's profile constructors)
#                      and $(LIBARMLCM) $(LCM_LIBS)
#   ARMCTL_MSG_CFLAGS  -I for their headers and the generated armlcm ones
ARMCTL_MSG_OBJS   := $(BUILD)/core/daemon/msg_decode.o $(BUILD)/core/daemon/msg_check.o
ARMCTL_MSG_CFLAGS  = -Icore/daemon $(LCMTYPES_CFLAGS)

# The generated armlcm_*.h come from lcmtypes/module.mk's stamp.
$(BUILD)/core/daemon/%.o: core/daemon/%.c $(wildcard core/daemon/*.h) $(wildcard core/include/armctl/*.h) $$(LCMGEN_C_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) -c $< -o $@

ALL_TARGETS += $(ARMCTL_MSG_OBJS)
