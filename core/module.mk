# core: the math kernel's benchmark (the core library itself is built by the
# top-level Makefile from core/src/*.c; nothing here redefines those rules).
#
# bench-la times armctl_la_* / armctl_rot_* on controller-sized inputs
# (6x6 Cholesky, 6x7 pinv, ...) against MuJoCo 2.2's mju_* routines where
# MuJoCo has the same operation. Cheap: about 2 s.

BENCH_LA_BIN := $(BUILD)/tools/bench/bench_la

$(BENCH_LA_BIN): tools/bench/bench_la.c tools/bench/bench_timing.h $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -o $@ $< $(BUILD)/libarmctl.a $(MUJOCO_LIBS) -lm

ALL_TARGETS += $(BENCH_LA_BIN)

.PHONY: bench-la
bench-la: $(BENCH_LA_BIN)
	@$(BENCH_LA_BIN)

BENCH_RUNS += bench-la
