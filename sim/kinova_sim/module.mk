# sim/kinova_sim: the simulated Jaco2 behind the vendor's RS-485 ABI.
#
#   kinova_sim_lib.c -> $(BUILD)/sim/kinova_sim/libkinova_sim.so: exactly the
#                       vendor's five functions, forwarding over a UNIX socket
#   ksim_fw.c           the actuators' firmware model (pure logic)
#   kinova_simd.c    -> $(BIN)/kinova_simd: the arm process (MuJoCo jaco2 through
#                       drivers/mujoco's armsim_plant.o, linked; firmware; faults; log)
#
# Other fragments' variables are used lazily. Exported: KINOVA_SIM_LIB,
# KINOVA_SIMD_BIN, KSIM_FW_OBJ.

KINOVA_SIM_LIB  := $(BUILD)/sim/kinova_sim/libkinova_sim.so
KINOVA_SIMD_BIN := $(BIN)/kinova_simd
KSIM_FW_OBJ     := $(BUILD)/sim/kinova_sim/ksim_fw.o
KSIM_HDRS       := $(wildcard sim/kinova_sim/*.h drivers/mujoco/armsim_plant.h)
KSIM_DEFS        = -DKSIM_MODEL='"$(abspath sim/models/jaco2.xml)"'

$(BUILD)/sim/kinova_sim/%.o: sim/kinova_sim/%.c $(KSIM_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(KSIM_DEFS) -fvisibility=hidden -Isim/kinova_sim -Idrivers/mujoco -c $< -o $@

$(KINOVA_SIM_LIB): $(BUILD)/sim/kinova_sim/kinova_sim_lib.o
	$(CC) $(LDFLAGS) -shared -o $@ $^

KINOVA_SIMD_LINK = $(BUILD)/sim/kinova_sim/kinova_simd.o $(KSIM_FW_OBJ) $(BUILD)/drivers/mujoco/armsim_plant.o

$(KINOVA_SIMD_BIN): $$(KINOVA_SIMD_LINK)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $(KINOVA_SIMD_LINK) $(MUJOCO_LIBS) -lm

ALL_TARGETS += $(KINOVA_SIM_LIB) $(KINOVA_SIMD_BIN)
PYTEST_DEPS += $(KINOVA_SIM_LIB) $(KINOVA_SIMD_BIN)
