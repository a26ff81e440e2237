# core: the C99 library libarmctl (core/src/*.c, public headers core/include/armctl/*.h).
#
# Exported: $(BUILD)/libarmctl.a (C users link it, after their own objects)
# and $(BUILD)/libarmctl.so (the Python bindings, tools/armctl). Benchmarks
# of the core live in tools/bench/, its tests in tests/unit/.
LIBARMCTL_SRCS := $(sort $(wildcard core/src/*.c))
LIBARMCTL_OBJS := $(patsubst core/src/%.c,$(BUILD)/core/src/%.o,$(LIBARMCTL_SRCS))

$(BUILD)/core/src/%.o: core/src/%.c $(wildcard core/src/*.h) $(wildcard core/include/armctl/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/libarmctl.a: $(LIBARMCTL_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/libarmctl.so: $(LIBARMCTL_OBJS)
	$(CC) $(LDFLAGS) -shared -o $@ $^ -lm

ALL_TARGETS += $(BUILD)/libarmctl.a $(BUILD)/libarmctl.so
PYTEST_DEPS += $(BUILD)/libarmctl.so
