# tests/fuzz: `make fuzz` (issue 16): libFuzzer targets for every LCM
# decode+check entry point (fuzz_msg.c, once per type), the PATH request ->
# planner path (fuzz_path.c), and the model readers (fuzz_models.py, under
# Atheris: MJCF, URDF and DH tables through codegen's readers).
#
# `make fuzz FUZZ_SECONDS=N` runs each target N s (default 60);
# `make _fuzz-smoke` (run by `make test`) runs each FUZZ_SMOKE_SECONDS (3).
# The C targets build in their own tree $(FUZZ_BUILD) (default
# $(BUILD)-fuzz) with Debian's clang ($(FUZZ_CC)) and libFuzzer, and
# ASan+UBSan, through the structure's user CFLAGS/LDFLAGS: the objects get
# -fsanitize=fuzzer-no-link, only the fuzz programs link -fsanitize=fuzzer.
# Seeds are in tests/fuzz/corpus/<target>/ (valid messages and the shipped
# models; tests/fuzz/make_seeds.py writes the message seeds); what a run
# finds goes to $(FUZZ_BUILD)/corpus/<target>/ and crashes to
# $(FUZZ_BUILD)/crash/, never into the repo. tests/fuzz/run prints one
# `fuzz: TARGET execs=... seconds=... corpus=...` line per target.
FUZZ_BUILD          ?= $(BUILD)-fuzz
FUZZ_CC             ?= clang
FUZZ_SECONDS        ?= 60
FUZZ_SMOKE_SECONDS  ?= 3
FUZZ_MSG_TYPES      := state command target path_request gains control status \
                       driver_status sim_command hand obstacles
FUZZ_C_NAMES        := $(addprefix fuzz_msg_,$(FUZZ_MSG_TYPES)) fuzz_path
FUZZ_C_BINS          = $(addprefix $(BIN)/,$(FUZZ_C_NAMES))
FUZZ_SAN            := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

.PHONY: _fuzz _fuzz-smoke _fuzz-run
_fuzz _fuzz-smoke:
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) CC=$(FUZZ_CC) OPT=-O1 \
	  CFLAGS="$(USER_CFLAGS) $(FUZZ_SAN) -fsanitize=fuzzer-no-link" \
	  LDFLAGS="$(LDFLAGS) -fsanitize=address,undefined" \
	  FUZZ_RUN_SECONDS=$(if $(filter _fuzz-smoke,$@),$(FUZZ_SMOKE_SECONDS),$(FUZZ_SECONDS)) _fuzz-run

# Runs in the fuzz tree (BUILD is $(FUZZ_BUILD) there).
_fuzz-run: $$(FUZZ_C_BINS) $$(LCMGEN_PY_STAMP)
	@tests/fuzz/run $(FUZZ_RUN_SECONDS) $(BUILD) $(FUZZ_C_NAMES) fuzz_models

$(BIN)/fuzz_msg_%: tests/fuzz/fuzz_msg.c $(wildcard core/daemon/*.h) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) -DFUZZ_TYPE=$* -DFUZZ_ID=FUZZ_$(shell echo $* | tr a-z A-Z) \
	  $(LDFLAGS) -fsanitize=fuzzer -o $@ $< $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a $(LCM_LIBS) -lm

$(BIN)/fuzz_path: tests/fuzz/fuzz_path.c $(wildcard core/daemon/*.h) $$(ARMCTL_MSG_OBJS) $$(LIBARMLCM) $(BUILD)/libarmctl.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ARMCTL_MSG_CFLAGS) $(LDFLAGS) -fsanitize=fuzzer -o $@ $< \
	  $(ARMCTL_MSG_OBJS) $(LIBARMLCM) $(BUILD)/libarmctl.a $(LCM_LIBS) -lm
