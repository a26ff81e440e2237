# tests/support: helpers shared by tests (every test binary gets -Itests/support;
# tests/conftest.py puts this folder on pytest's sys.path).
#
# alloc_count: a malloc-counting interposer (see alloc_count.h). A test that
# proves "no allocation" adds, in tests/unit/module.mk,
#   TEST_OBJS_test_<x> += $(ALLOC_COUNT_OBJ)
#   TEST_LIBS_test_<x> += $(ALLOC_COUNT_LDFLAGS)
# and includes "alloc_count.h".
# testutil.h: header-only helpers of the cmocka tests (urand, maxdiff).
# mj22shim: the ctypes shim that lets pytest read MuJoCo 2.2's mjModel /
# mjData fields by name (see mj22.py, which compiles the shim on the fly when
# this build product is missing or older than its source).
ALLOC_COUNT_OBJ     := $(BUILD)/tests/support/alloc_count.o
ALLOC_COUNT_LDFLAGS := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free
ALLOC_COUNT_CFLAGS  := -Itests/support   # (every unit test has it already)
MJ22SHIM            := $(BUILD)/tests/support/libmj22shim.so

$(ALLOC_COUNT_OBJ): tests/support/alloc_count.c tests/support/alloc_count.h
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -c $< -o $@

$(MJ22SHIM): tests/support/mj22shim.c
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(OPT) -g -fPIC $(USER_CFLAGS) $(LDFLAGS) -shared -o $@ $< $(MUJOCO_LIBS)

PYTEST_DEPS += $(MJ22SHIM)
