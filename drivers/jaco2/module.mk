# drivers/jaco2: jaco2d, the Kinova Jaco2 driver -> $(BIN)/jaco2d.
#
#   jaco2_const.h   every number about the arm (addresses, codes, gains, limits, timing)
#   jaco2_proto.c   the RS-485 packet layer (messages, reply sorting), no I/O
#   jaco2_bus.c     the vendor library (dlopen) and one bus exchange
#   jaco2_arm.c     connect, mode switches, the eight-step torque init, the cycle
#   jaco2d.c        CLI, LCM I/O, safety, homing, the hand, the sign check
#
# Links drivers/mujoco's COMMAND gate (armsim_cmd.o, built by that fragment)
# rather than copying it, and the generated jaco2 dynamics (g(q) for the sign
# check). Other fragments' variables are used lazily (second expansion), so
# fragment order does not matter. Exported: JACO2D_BIN, JACO2_PROTO_OBJ.

JACO2D_BIN      := $(BIN)/jaco2d
JACO2_PROTO_OBJ := $(BUILD)/drivers/jaco2/jaco2_proto.o
JACO2_OBJS      := $(JACO2_PROTO_OBJ) $(BUILD)/drivers/jaco2/jaco2_bus.o $(BUILD)/drivers/jaco2/jaco2_arm.o
JACO2_HDRS      := $(wildcard drivers/jaco2/*.h drivers/mujoco/armsim_cmd.h core/daemon/*.h core/include/armctl/*.h)

$(BUILD)/drivers/jaco2/%.o: drivers/jaco2/%.c $(JACO2_HDRS) $$(LCMGEN_C_STAMP) $$(ARMS_DIR)/jaco2/jaco2.h
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) -Idrivers/jaco2 -Idrivers/mujoco -I$(ARMS_DIR)/jaco2 -c $< -o $@

JACO2D_LINK = $(BUILD)/drivers/jaco2/jaco2d.o $(JACO2_OBJS) $(BUILD)/drivers/mujoco/armsim_cmd.o \
              $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(ARMS_DIR)/jaco2/libjaco2.a $(BUILD)/libarmctl.a

$(JACO2D_BIN): $$(JACO2D_LINK)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $(JACO2D_LINK) $(LCM_LIBS) -ldl -lm

ALL_TARGETS += $(JACO2D_BIN)
PYTEST_DEPS += $(JACO2D_BIN)
