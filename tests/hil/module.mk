# tests/hil: the hardware-in-loop harness (issue 19). hil.py runs the scenario
# files tests/hil/scenarios/*.hil (GLib key-files) against the real armctld
# and a plant, inside tests/netns-run, and writes out/hil/<scenario>/ and
# out/hil/index.html. `make hil` runs every scenario; `make test` runs the
# subset in tests/hil/test_hil.py (HIL_QUICK there) and the deliberate failures.
HIL_SCENARIOS := $(sort $(wildcard tests/hil/scenarios/*.hil))

.PHONY: hil _hil
_hil: _all
	nice tests/netns-run .venv/bin/python tests/hil/hil.py --out out/hil $(HIL_SCENARIOS)
