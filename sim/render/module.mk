# sim/render: headless MuJoCo rendering (OSMesa) and the zlib PNG writer.
# Users link $(ARMSIM_RENDER_OBJS) $(MUJOCO_LIBS) $(OSMESA_LIBS) (or only
# $(ARMSIM_PNG_OBJ) with -lz) and add -Isim/render.
ARMSIM_PNG_OBJ     := $(BUILD)/sim/render/armsim_png.o
ARMSIM_RENDER_OBJS := $(BUILD)/sim/render/armsim_render.o $(ARMSIM_PNG_OBJ)

$(BUILD)/sim/render/%.o: sim/render/%.c $(wildcard sim/render/*.h) $(wildcard core/include/armctl/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Isim/render -c $< -o $@

ALL_TARGETS += $(ARMSIM_RENDER_OBJS)
