# sim/demo: `make demo` (two-link vertical arm, PD + gravity comp, MuJoCo plant,
# OSMesa render) and the g(q)-vs-MuJoCo check program used by tests/python/test_demo.py.
DEMO_BIN    := $(BUILD)/sim/demo_pd
DEMO_GCHECK := $(BUILD)/sim/demo_gcheck
DEMO_ARM     = $(ARMS_DIR)/demo_vertical2/libdemo_vertical2.a   # codegen/module.mk
DEMO_CFLAGS  = $(CFLAGS) -Isim/demo -Isim/render -Itools/bench -I$(ARMS_DIR)/demo_vertical2
# (render objects named directly: this fragment is read before sim/render/module.mk)

$(BUILD)/sim/demo/%.o: sim/demo/%.c $(wildcard sim/demo/*.h) $(wildcard sim/render/*.h) tools/bench/bench_timing.h $(wildcard core/include/armctl/*.h) $(DEMO_ARM)
	@mkdir -p $(@D)
	$(CC) $(DEMO_CFLAGS) -c $< -o $@

$(DEMO_BIN): $(BUILD)/sim/demo/demo_pd.o $(BUILD)/sim/demo/demo_ctrl.o $(DEMO_ARM) $(BUILD)/sim/render/armsim_render.o $(BUILD)/sim/render/armsim_png.o $(BUILD)/libarmctl.a
	$(CC) -o $@ $^ $(MUJOCO_LIBS) $(OSMESA_LIBS) -lm

$(DEMO_GCHECK): $(BUILD)/sim/demo/demo_gcheck.o $(DEMO_ARM)
	$(CC) -o $@ $^ $(MUJOCO_LIBS) -lm

DEMO_BENCH := $(BUILD)/sim/demo_bench
$(DEMO_BENCH): $(BUILD)/sim/demo/demo_bench.o $(BUILD)/sim/demo/demo_ctrl.o $(DEMO_ARM) $(BUILD)/sim/render/armsim_render.o $(BUILD)/sim/render/armsim_png.o $(BUILD)/libarmctl.a
	$(CC) -o $@ $^ $(MUJOCO_LIBS) $(OSMESA_LIBS) -lm

ALL_TARGETS += $(DEMO_BIN) $(DEMO_GCHECK) $(DEMO_BENCH)
PYTEST_DEPS += $(DEMO_BIN) $(DEMO_GCHECK)

_demo: $(DEMO_BIN)
	@mkdir -p out && $(DEMO_BIN) sim/models/demo_vertical2.xml out/demo.png

.PHONY: bench_demo
BENCH_RUNS += bench_demo
bench_demo: $(DEMO_BENCH)
	@$(DEMO_BENCH) sim/models/demo_vertical2.xml $(BUILD)/demo_bench.png
