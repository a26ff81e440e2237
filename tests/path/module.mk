# tests/path: the path planner's unit test links the malloc-counting
# interposer (tests/support) to prove init/generate/next/sample allocate
# nothing; its benchmark compares C, the Python API and a numpy baseline.
# (`+=` on a new variable is deferred, so tests/support/module.mk may be read
# after this file.)
TEST_OBJS_test_path   += $(ALLOC_COUNT_OBJ)
TEST_LIBS_test_path   += $(ALLOC_COUNT_LDFLAGS)
TEST_CFLAGS_test_path += $(ALLOC_COUNT_CFLAGS)

BENCH_PATH_BIN := $(BUILD)/tools/bench/bench_path

$(BENCH_PATH_BIN): tools/bench/bench_path.c tools/bench/bench_timing.h $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $< $(BUILD)/libarmctl.a -lm

ALL_TARGETS += $(BENCH_PATH_BIN)

.PHONY: bench-path
bench-path: $(BENCH_PATH_BIN) $(BUILD)/libarmctl.so
	@$(PY) tools/bench/bench_path.py

BENCH_RUNS += bench-path
