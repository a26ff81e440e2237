# tests/sanitize: `make sanitize` (issue 16). The whole build again, in its
# own tree $(SAN_BUILD) (default $(BUILD)-san), with $(SAN_CFLAGS) added to
# every compile line and $(SAN_LDFLAGS) to every link line through the
# structure's user CFLAGS/LDFLAGS; then tests/sanitize/run runs there:
#   - every cmocka unit test except test_stack (it holds -fstack-usage frame
#     sizes to la.h's limit; ASan's redzones make every frame larger, so
#     under ASan it measures the sanitizer, not the code), leaks detected;
#   - a focused pytest subset ($(SAN_PYTESTS)) with ARMCTL_BUILD=$(SAN_BUILD):
#     the interpreter runs with LD_PRELOAD of libasan + libubsan and
#     detect_leaks=0 (CPython keeps its arenas to exit), so the instrumented
#     libarmctl.so and arm .so files run inside it, and the programs those
#     tests start (demo_pd and demo_gcheck: the generated arm checked
#     against MuJoCo; lcm_peer: the udpm integration round trip) are the
#     instrumented ones of $(SAN_BUILD)/bin.
# Any ASan/UBSan report fails the run (-fno-sanitize-recover=all, halt_on_error).
SAN_CFLAGS  := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
SAN_LDFLAGS := -fsanitize=address,undefined
SAN_BUILD   ?= $(BUILD)-san
SAN_PYTESTS := tests/python/test_path_planner.py tests/python/test_la.py \
               tests/python/test_ffi.py tests/python/test_demo.py tests/python/test_lcm_udpm.py \
               tests/python/test_models.py tests/controllers/test_api.py
# (test_stack: see above)
SAN_UNIT_SKIP = $(BIN)/test_stack

.PHONY: _sanitize _sanitize-run
# -O1: what the sanitizers' documentation recommends, and the arms compile faster.
_sanitize:
	@$(MAKE) --no-print-directory BUILD=$(SAN_BUILD) OPT=-O1 \
	  CFLAGS="$(USER_CFLAGS) $(SAN_CFLAGS)" LDFLAGS="$(LDFLAGS) $(SAN_LDFLAGS)" _sanitize-run

# Runs in the sanitizer tree (BUILD is $(SAN_BUILD) there).
# (test_stack is not even built: its prerequisites are every arm's stack report,
# a second instrumented compile of every arm for nothing)
_sanitize-run: $$(filter-out $$(SAN_UNIT_SKIP),$$(UNIT_TESTS)) $$(PYTEST_DEPS)
	@CC="$(CC)" tests/sanitize/run $(filter-out $(SAN_UNIT_SKIP),$(UNIT_TESTS)) -- $(SAN_PYTESTS)
