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

# ---- stack report (issue 9 part 4) ----------------------------------------
# Every function's stack frame from gcc -fstack-usage, compiled at the
# library's own flags into a side directory (the library objects are
# untouched): $(BUILD)/core/stack.txt for core/src, and
# $(BUILD)/arms/NAME/NAME.stack.txt per generated arm. One line per
# function, largest first: "bytes<TAB>kind<TAB>function<TAB>file:line".
# tests/unit/test_stack.c holds them to la.h's ARMCTL_LA_FRAME_MAX.
STACK_DIR    := $(BUILD)/core/stack
STACK_CORE   := $(BUILD)/core/stack.txt
STACK_ARMS    = $(foreach a,$(ARM_NAMES),$(ARMS_DIR)/$(a)/$(a).stack.txt)   # (=: ARM_NAMES is codegen's)
STACK_FORMAT  = awk -F'\t' '{ n = split($$1, p, ":"); print $$2 "\t" $$3 "\t" p[n] "\t" p[1] ":" p[2] }' $(1) | sort -t'	' -k1,1nr -k3,3

$(STACK_DIR)/%.su: core/src/%.c $(wildcard core/include/armctl/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -fstack-usage -c $< -o $(STACK_DIR)/$*.o

$(STACK_CORE): $(patsubst core/src/%.c,$(STACK_DIR)/%.su,$(LIBARMCTL_SRCS))
	$(call STACK_FORMAT,$^) > $@

# One pattern rule (no foreach over codegen's ARM_NAMES, so the order in which
# fragments are read does not matter): % is NAME/NAME, the .su goes to NAME/stack/.
$(BUILD)/arms/%.stack.txt: $(BUILD)/arms/%.c $(BUILD)/arms/%.h
	@mkdir -p $(@D)/stack
	$(CC) $(CFLAGS) -I$(@D) -fstack-usage -c $< -o $(@D)/stack/$(notdir $*).o
	$(call STACK_FORMAT,$(@D)/stack/$(notdir $*).su) > $@

ALL_TARGETS += $(STACK_CORE) $(STACK_ARMS)

# The controllers' private helper header (core/src is not in the object rule's header list).
$(LIBARMCTL_OBJS): core/src/ctrl_internal.h
