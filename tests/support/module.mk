# tests/support: helpers shared by test binaries.
#
# alloc_count: a malloc-counting interposer (see alloc_count.h). A test that
# proves "no allocation" adds, in its own fragment,
#   TEST_OBJS_test_<x> += $(ALLOC_COUNT_OBJ)
#   TEST_LIBS_test_<x> += $(ALLOC_COUNT_LDFLAGS)
# and includes "alloc_count.h" (add $(ALLOC_COUNT_CFLAGS) to its CFLAGS).
ALLOC_COUNT_OBJ     := $(BUILD)/tests/support/alloc_count.o
ALLOC_COUNT_LDFLAGS := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free
ALLOC_COUNT_CFLAGS  := -Itests/support

$(ALLOC_COUNT_OBJ): tests/support/alloc_count.c tests/support/alloc_count.h
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c $< -o $@
