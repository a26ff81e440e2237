# tests/hil: the hardware-in-loop harness (issue 19). hil.py runs the scenario
# files tests/hil/scenarios/*.hil (GLib key-files) against the real armctld
# and a plant, inside tests/netns-run, and writes out/hil/<scenario>/ and
# out/hil/index.html. `make hil` runs every scenario; `make test` runs the
# subset in tests/hil/test_hil.py (HIL_QUICK there) and the deliberate failures.
HIL_SCENARIOS := $(sort $(wildcard tests/hil/scenarios/*.hil))

.PHONY: hil _hil
_hil: _all
	nice tests/netns-run .venv/bin/python tests/hil/hil.py --out out/hil $(HIL_SCENARIOS)

# keyfile_dump: a scenario file as GLib itself reads it (JSON), so test_hil.py
# can check that hil.py's configparser reading is GLib's
HIL_KEYFILE_DUMP := $(BIN)/keyfile_dump
GLIB_CFLAGS = $(shell pkg-config --cflags glib-2.0)
GLIB_LIBS   = $(shell pkg-config --libs glib-2.0)
$(HIL_KEYFILE_DUMP): tests/hil/keyfile_dump.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(GLIB_CFLAGS) $(LDFLAGS) -o $@ $< $(GLIB_LIBS)

ALL_TARGETS += $(HIL_KEYFILE_DUMP)
PYTEST_DEPS += $(HIL_KEYFILE_DUMP)
