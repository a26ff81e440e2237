# tools/bench: `make bench` for the generated arms (see tools/bench/README.md).
#
# bench_arm_NAME links tools/bench/bench_arms.c with codegen's libNAME.a
# (descriptor NAME_model) and MuJoCo, and times the generated M, g, Cdq,
# J(EE), T(EE), dJ(EE), C and the fused osc_terms against MuJoCo's sequence
# on the same model file. bench-codegen times the generator itself (one run
# per arm; the machine is shared, so these are wall-clock seconds).

BENCH_DIR       := $(BUILD)/bench
BENCH_ARM_NAMES := $(filter onejoint twojoint threejoint ur5 jaco2,$(ARM_NAMES))
BENCH_ARM_BINS  := $(foreach a,$(BENCH_ARM_NAMES),$(BENCH_DIR)/bench_arm_$(a))
BENCH_BATCHES   ?= 4000

define BENCH_ARM_RULES
$(BENCH_DIR)/bench_arm_$(1): tools/bench/bench_arms.c tools/bench/bench_timing.h $(ARMS_DIR)/$(1)/lib$(1).a core/include/armctl/model.h
	@mkdir -p $$(@D)
	$(CC) $(CFLAGS) -Itools/bench -DARM_DESC=$(1)_model -o $$@ $$< $(ARMS_DIR)/$(1)/lib$(1).a $(MUJOCO_LIBS) -lm
endef
$(foreach a,$(BENCH_ARM_NAMES),$(eval $(call BENCH_ARM_RULES,$(a))))

ALL_TARGETS += $(BENCH_ARM_BINS)

.PHONY: bench-arms bench-codegen
bench-arms: $(BENCH_ARM_BINS)
	@for a in $(BENCH_ARM_NAMES); do $(BENCH_DIR)/bench_arm_$$a sim/models/$$a.xml $(BENCH_BATCHES) || exit 1; done

# Generation time: every shipped arm and the random 8-joint arm (randarm seed 6),
# run once each into a scratch directory (never the make-managed $(ARMS_DIR)).
# seconds = `python -m codegen` wall time (what the issue's limits are about);
# cc_O2_seconds = compiling the generated C afterwards, for information.
# engine = the symbolic engine that ran (ARMCTL_SYMBOLIC, default sympy, the
# engine of record; the issue's target is <= 10 s an arm on it).
bench-codegen:
	@mkdir -p $(BENCH_DIR)/gen
	@$(PY) tests/codegen/randarm.py 6 > $(BENCH_DIR)/gen/randarm8.xml
	@eng=$$($(PY) -c 'from codegen import symbolic; print(symbolic.NAME)') || exit 1; \
	total=0; for m in $(addprefix sim/models/,$(addsuffix .xml,$(ARM_NAMES))) $(BENCH_DIR)/gen/randarm8.xml; do \
	  a=$$(basename $$m .xml); rm -rf $(BENCH_DIR)/gen/$$a; \
	  t0=$$(date +%s%N); \
	  $(PY) -m codegen $$m --name $$a --out $(BENCH_DIR)/gen/$$a --quiet || exit 1; \
	  t1=$$(date +%s%N); us=$$(( (t1 - t0) / 1000 )); \
	  $(CC) $(CFLAGS) -I$(BENCH_DIR)/gen/$$a -c $(BENCH_DIR)/gen/$$a/$$a.c -o $(BENCH_DIR)/gen/$$a/$$a.o || exit 1; \
	  t2=$$(date +%s%N); \
	  case $$a in randarm*) ;; *) total=$$((total + us));; esac; \
	  echo "bench: codegen_$$a median_us=$$us p99_us=$$us runs=1 seconds=$$(awk "BEGIN{printf \"%.2f\", $$us/1e6}") engine=$$eng target_seconds=10 cc_O2_seconds=$$(awk "BEGIN{printf \"%.2f\", ($$t2-$$t1)/1e9}") c_bytes=$$(wc -c < $(BENCH_DIR)/gen/$$a/$$a.c)"; \
	done; \
	echo "bench: codegen_shipped_total median_us=$$total p99_us=$$total runs=1 seconds=$$(awk "BEGIN{printf \"%.2f\", $$total/1e6}") engine=$$eng target_seconds=60"

BENCH_RUNS += bench-arms bench-codegen
