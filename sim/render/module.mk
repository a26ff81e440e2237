# sim/render: headless MuJoCo rendering (OSMesa) and the zlib PNG writer.
# Users link $(ARMSIM_RENDER_OBJS) $(MUJOCO_LIBS) $(OSMESA_LIBS) (or only
# armsim_png.o with -lz) and add -Isim/render.
ARMSIM_RENDER_OBJS := $(BUILD)/sim/render/armsim_render.o $(BUILD)/sim/render/armsim_png.o

$(BUILD)/sim/render/%.o: sim/render/%.c $(wildcard sim/render/*.h) $(wildcard core/include/armctl/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Isim/render -c $< -o $@

ALL_TARGETS += $(ARMSIM_RENDER_OBJS)

# tests/unit/test_png.c: the PNG writer, decoded back with zlib and CRC-checked.
TEST_OBJS_test_png   := $(BUILD)/sim/render/armsim_png.o
TEST_LIBS_test_png   := -lz
TEST_CFLAGS_test_png := -Isim/render
