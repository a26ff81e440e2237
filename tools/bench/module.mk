# tools/bench: every benchmark (`make bench` runs $(BENCH_RUNS); see README.md).
# Programs go to $(BIN); each prints `bench: NAME median_us=X p99_us=Y ...`
# lines with bench_timing.h's clock and median/p99.
#
#   bench-arms     bench_arm_NAME: tools/bench/bench_arms.c linked with
#                  codegen's libNAME.a (descriptor NAME_model) and MuJoCo; times
#                  the generated M, g, Cdq, J(EE), T(EE), dJ(EE), C and the fused
#                  osc_terms against MuJoCo's sequence on the same model file
#   bench-scaling  random serial arms of 2..16 joints (issue 15, bench_scaling.py):
#                  osc_terms vs MuJoCo's sequence per n, text_bytes, the fitted
#                  exponent, generate + compile time and the compiler's peak RSS;
#                  arms cached in $(BUILD)/bench/scaling (first run ~2 min)
#   bench-codegen  the generator itself (one run per arm; the machine is
#                  shared, so these are wall-clock seconds)
#   bench-la       armctl_la_* / armctl_rot_* on controller-sized inputs vs
#                  MuJoCo 2.2's mju_* (bench_la.c, about 2 s)
#   bench-path     the path planner: C, the Python API and a numpy baseline
#                  (bench_path.c + bench_path.py)
#   bench-lcm      decode+check cost, and the STATE -> COMMAND round trip
#                  over udpm inside a private network namespace (bench_lcm.c)
#   bench-demo     the demo's PD + g(q) step vs MuJoCo's g, one render, one
#                  PNG write (bench_demo.c, with sim/demo's controller)

# scratch output (bench-codegen's generated arms)
BENCH_DIR       := $(BUILD)/bench
BENCH_ARM_NAMES  = $(filter onejoint twojoint threejoint ur5 jaco2 panda iiwa14,$(ARM_NAMES))
BENCH_ARM_BINS   = $(foreach a,$(BENCH_ARM_NAMES),$(BIN)/bench_arm_$(a))
BENCH_BATCHES   ?= 4000
BENCH_LA_BIN    := $(BIN)/bench_la
BENCH_PATH_BIN  := $(BIN)/bench_path
BENCH_LCM_BIN   := $(BIN)/bench_lcm
BENCH_DEMO_BIN  := $(BIN)/bench_demo
BENCH_HDRS      := tools/bench/bench_timing.h $(wildcard core/include/armctl/*.h)

$(BIN)/bench_arm_%: tools/bench/bench_arms.c $(BENCH_HDRS) $$(ARMS_DIR)/$$*/lib$$*.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Itools/bench -DARM_DESC=$*_model $(LDFLAGS) -o $@ $< $(ARMS_DIR)/$*/lib$*.a $(MUJOCO_LIBS) -lm

$(BENCH_LA_BIN): tools/bench/bench_la.c $(BENCH_HDRS) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(BUILD)/libarmctl.a $(MUJOCO_LIBS) -lm

$(BENCH_PATH_BIN): tools/bench/bench_path.c $(BENCH_HDRS) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(BUILD)/libarmctl.a -lm

$(BENCH_LCM_BIN): tools/bench/bench_lcm.c $(BENCH_HDRS) $(wildcard core/daemon/*.h) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) $(LDFLAGS) -o $@ $< $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a $(LCM_LIBS) -lm

$(BENCH_DEMO_BIN): tools/bench/bench_demo.c $(BENCH_HDRS) $(wildcard sim/demo/*.h) $(wildcard sim/render/*.h) $$(DEMO_CTRL_OBJ) $$(DEMO_ARM) $$(ARMSIM_RENDER_OBJS) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(DEMO_CFLAGS) $(LDFLAGS) -o $@ $< $(DEMO_CTRL_OBJ) $(DEMO_ARM) $(ARMSIM_RENDER_OBJS) $(BUILD)/libarmctl.a $(MUJOCO_LIBS) $(OSMESA_LIBS) -lm

ALL_TARGETS += $(BENCH_ARM_BINS) $(BENCH_LA_BIN) $(BENCH_PATH_BIN) $(BENCH_LCM_BIN) $(BENCH_DEMO_BIN)

.PHONY: bench-arms bench-codegen bench-la bench-path bench-lcm bench-demo
bench-arms: $$(BENCH_ARM_BINS)
	@for a in $(BENCH_ARM_NAMES); do $(BIN)/bench_arm_$$a sim/models/$$a.xml $(BENCH_BATCHES) || exit 1; done

bench-la: $(BENCH_LA_BIN)
	@$(BENCH_LA_BIN)

bench-path: $(BENCH_PATH_BIN) $(BUILD)/libarmctl.so
	@$(PY) tools/bench/bench_path.py

bench-lcm: $(BENCH_LCM_BIN)
	@$(BENCH_LCM_BIN) decode
	@tests/netns-run $(BENCH_LCM_BIN) pingpong 2000

bench-demo: $(BENCH_DEMO_BIN)
	@$(BENCH_DEMO_BIN) sim/models/demo_vertical2.xml $(BUILD)/bench_demo.png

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

BENCH_RUNS += bench-arms bench-codegen bench-la bench-path bench-lcm bench-demo

.PHONY: bench-scaling
bench-scaling:
	@CC="$(CC)" CFLAGS="$(CSTD) $(CFLAGS_COMMON)" ARM_CFLAGS="$(ARM_CFLAGS)" MUJOCO_LIBS="$(MUJOCO_LIBS)" \
	  $(PY) tools/bench/bench_scaling.py --out $(BENCH_DIR)/scaling
BENCH_RUNS += bench-scaling

# ---- armctld (issue 13; bench_daemon.c, inside tests/netns-run) -------------
#   daemon_state_to_command_udpm (vs lcm_udpm_state_command_rtt of the same run),
#   auth_verify_state and daemon_state_to_command_udpm_auth (armctld --key, vs the
#   line without of the same run; issue 21),
#   lockstep_rtf_ur5 (armsim + armctld), daemon_jitter_1khz (10 s realtime)
BENCH_DAEMON_BIN := $(BIN)/bench_daemon
$(BENCH_DAEMON_BIN): tools/bench/bench_daemon.c $(BENCH_HDRS) $(wildcard core/daemon/*.h) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) $(LDFLAGS) -o $@ $< $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a $(LCM_LIBS) -lm
ALL_TARGETS += $(BENCH_DAEMON_BIN)
.PHONY: bench-daemon
bench-daemon: $(BENCH_DAEMON_BIN) $$(ARMCTLD_BIN) $$(ARMSIM_BIN) $$(ARM_LIBS_SO)
	@tests/netns-run $(BENCH_DAEMON_BIN) rtt $(ARMCTLD_BIN) 2000
	@tests/netns-run $(BENCH_DAEMON_BIN) rtf $(ARMCTLD_BIN) $(ARMSIM_BIN) 3
	@tests/netns-run $(BENCH_DAEMON_BIN) jitter $(ARMCTLD_BIN) $(ARMSIM_BIN) 10
BENCH_RUNS += bench-daemon

# ---- bench-osc: one OSC step, C vs armctl.controllers vs the numpy baseline --
# $(BIN)/bench_osc_NAME links tools/bench/bench_osc.c with libNAME.a; bench_osc.py
# times the Python API and the fixed numpy baseline and prints the three lines.
# (A pattern rule and lazy lists: ARM_NAMES is codegen's, read in any order.)
BENCH_OSC_ARMS  = $(filter ur5 jaco2,$(ARM_NAMES))
BENCH_OSC_BINS  = $(foreach a,$(BENCH_OSC_ARMS),$(BIN)/bench_osc_$(a))

$(BIN)/bench_osc_%: tools/bench/bench_osc.c $(BENCH_HDRS) $$(ARMS_DIR)/$$*/lib$$*.a $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Itools/bench -DARM_DESC=$*_model $(LDFLAGS) -o $@ $< $(ARMS_DIR)/$*/lib$*.a $(BUILD)/libarmctl.a -lm

ALL_TARGETS += $(BENCH_OSC_BINS)

.PHONY: bench-osc
bench-osc: $$(BENCH_OSC_BINS) $(BUILD)/libarmctl.so $$(ARM_LIBS_SO)
	@$(PY) tools/bench/bench_osc.py $(BENCH_OSC_ARMS)

BENCH_RUNS += bench-osc

# ---- bench-sliding (controllers part 2): one Cartesian Sliding step, C vs
# armctl.controllers vs a fixed numpy baseline (bench_sliding.c / .py; same
# shape as bench-osc).
BENCH_SLIDING_ARMS  = $(filter ur5 jaco2,$(ARM_NAMES))
BENCH_SLIDING_BINS  = $(foreach a,$(BENCH_SLIDING_ARMS),$(BIN)/bench_sliding_$(a))

$(BIN)/bench_sliding_%: tools/bench/bench_sliding.c $(BENCH_HDRS) $$(ARMS_DIR)/$$*/lib$$*.a $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Itools/bench -DARM_DESC=$*_model $(LDFLAGS) -o $@ $< $(ARMS_DIR)/$*/lib$*.a $(BUILD)/libarmctl.a -lm

ALL_TARGETS += $(BENCH_SLIDING_BINS)

.PHONY: bench-sliding
bench-sliding: $$(BENCH_SLIDING_BINS) $(BUILD)/libarmctl.so $$(ARM_LIBS_SO)
	@$(PY) tools/bench/bench_sliding.py $(BENCH_SLIDING_ARMS)

BENCH_RUNS += bench-sliding

# ---- two hosts (issue 22): two_host_state_to_command, bench_daemon's rtt mode
# across the veth of tests/netns-pair (armctld in the other namespace) beside
# the same rtt in one namespace, both in this run (tests/twohost/bench_rtt.sh)
.PHONY: bench-twohost
bench-twohost: $(BENCH_DAEMON_BIN) $$(ARMCTLD_BIN) $$(ARM_LIBS_SO)
	@tests/twohost/bench_rtt.sh $(BENCH_DAEMON_BIN) $(ARMCTLD_BIN) 2000
BENCH_RUNS += bench-twohost

# ---- bench-pinocchio (issue 15, optional, NOT in BENCH_RUNS or make test): armctl's
# osc_terms vs Pinocchio (PyPI `pin`, in $(BUILD)/pin-venv, made on first use; one
# C++ program, ~1 min and ~2.4 GB of g++ once) on ur5e's URDF, the MJCF arms and
# bench-scaling's random serial arms; `vs=pinocchio` lines (bench_pinocchio.py).
.PHONY: bench-pinocchio
bench-pinocchio: $$(ARM_LIBS_SO)
	@CC="$(CC)" CFLAGS="$(CSTD) $(CFLAGS_COMMON)" ARM_CFLAGS="$(ARM_CFLAGS)" \
	  $(PY) tools/bench/bench_pinocchio.py --build $(BUILD)
