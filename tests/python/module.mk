# tests/python: the ctypes shim that lets pytest read MuJoCo 2.2's mjModel /
# mjData fields by name (see tests/python/mj22.py). mj22.py compiles the shim
# on the fly when this build product is missing or older than its source.
MJ22SHIM := $(BUILD)/tests/python/libmj22shim.so

$(MJ22SHIM): tests/python/mj22shim.c
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(OPT) -g -fPIC -shared -o $@ $< $(MUJOCO_LIBS)

PYTEST_DEPS += $(MJ22SHIM)
