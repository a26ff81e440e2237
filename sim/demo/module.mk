# sim/demo: `make demo`, the whole stack (armsim + armctld + armctl.demo, a Python
# client sending three paths to a UR5, inside tests/netns-run; tools/armctl/demo.py),
# and `make demo-pd`, the first demo (two-link vertical arm, PD + gravity comp,
# MuJoCo plant, OSMesa render), with the g(q)-vs-MuJoCo check program used by
# tests/python/test_demo.py.
# Exported: DEMO_CTRL_OBJ (the PD controller; tools/bench's bench_demo times it),
# DEMO_ARM (the generated arm's archive), DEMO_CFLAGS.
DEMO_BIN      := $(BIN)/demo_pd
DEMO_GCHECK   := $(BIN)/demo_gcheck
DEMO_CTRL_OBJ := $(BUILD)/sim/demo/demo_ctrl.o
# the generated arm (codegen/module.mk)
DEMO_ARM       = $(ARMS_DIR)/demo_vertical2/libdemo_vertical2.a
DEMO_CFLAGS    = -Isim/demo -Isim/render -I$(ARMS_DIR)/demo_vertical2

$(BUILD)/sim/demo/%.o: sim/demo/%.c $(wildcard sim/demo/*.h) $(wildcard sim/render/*.h) $(wildcard core/include/armctl/*.h) $$(DEMO_ARM)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DEMO_CFLAGS) -c $< -o $@

$(DEMO_BIN): $(BUILD)/sim/demo/demo_pd.o $(DEMO_CTRL_OBJ) $$(DEMO_ARM) $$(ARMSIM_RENDER_OBJS) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $^ $(MUJOCO_LIBS) $(OSMESA_LIBS) -lm

$(DEMO_GCHECK): $(BUILD)/sim/demo/demo_gcheck.o $$(DEMO_ARM)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) -o $@ $^ $(MUJOCO_LIBS) -lm

ALL_TARGETS += $(DEMO_BIN) $(DEMO_GCHECK)
PYTEST_DEPS += $(DEMO_BIN) $(DEMO_GCHECK)

# the whole stack: armsim and armctld from _all, the generated ur5, the client
_demo: _all
	@mkdir -p out && tests/netns-run $(PY) -m armctl.demo --out out

_demo-pd: $(DEMO_BIN)
	@mkdir -p out && $(DEMO_BIN) sim/models/demo_vertical2.xml out/demo-pd.png
