"""armsim passes the driver conformance test (tests/drivers/conformance.py)
in both clocks, inside the private network namespace (tests/netns-run).

The conformance script is parametrised by the driver's command line; the
pygame plant and the Jaco2 driver reuse it with theirs (DRIVERS below is the
one place that lists drivers and how to start them)."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
ARMSIM = BUILD / "bin" / "armsim"

# name -> (command line with {prefix}, {clock} and {watchdog_ms}, conformance options)
DRIVERS = {
    "armsim-ur5": ([str(ARMSIM), "--arm", "ur5", "--prefix", "{prefix}", "--clock", "{clock}",
                    "--watchdog-ms", "{watchdog_ms}", "--quiet"], ["--tau-echo"]),
    # an arm with joints off its chain (the hand, held by armsim's PD)
    "armsim-jaco2": ([str(ARMSIM), "--arm", "jaco2", "--prefix", "{prefix}", "--clock", "{clock}",
                      "--watchdog-ms", "{watchdog_ms}", "--quiet"], ["--tau-echo"]),
    # the pygame driver's planar plant (drivers/pygame)
    "pygame-threejoint": ([sys.executable, "-m", "armctl_pygame.main", "--plant", "threejoint",
                           "--prefix", "{prefix}", "--clock", "{clock}", "--watchdog-ms", "{watchdog_ms}",
                           "--quiet"], ["--tau-echo"]),
}
# The script reads the watchdog time from DRIVER. Realtime runs with 150 ms
# rather than the default 50: the test streams COMMANDs from Python every
# 5 ms, and on this shared 2-CPU machine a niced Python can stall for ~50 ms
# (a trip while commanding was seen once). Lockstep keeps the default.
WATCHDOG_MS = {"realtime": 150, "lockstep": 50}

# every check the script makes, per clock (a check that silently stopped
# running would otherwise pass)
COMMON = {"first_state", "driver_status_valid", "driver_clock", "state_n_matches_driver",
          "no_command_safe_action", "torque_mode", "newest_command_applied", "hold_safe_action",
          "hold_zero_torque", "sigterm_exits_0", "sigterm_safe_action", "no_undecodable_messages"} | {
    "counted_rejected_" + r for r in ("size", "fingerprint", "joint_count", "nonfinite", "range",
                                      "stale", "invalid", "order")}
EXPECTED = {
    "realtime": COMMON | {"rate", "seq_increasing", "seq_few_gaps", "utime_matches_seq",
                          "utime_increasing", "newest_tau_applied", "malformed_not_applied",
                          "watchdog_safe_action", "watchdog_one_trip", "watchdog_trip_time",
                          "watchdog_trip_utime", "watchdog_zero_torque", "no_trip_while_commanded",
                          "watchdog_resume"},
    "lockstep": COMMON | {"republish_same_state", "republish_after_timeout", "republish_counted",
                          "one_step_per_answer", "answers_counted", "duplicate_no_step",
                          "duplicate_counted", "stale_no_step", "stale_counted", "malformed_no_step",
                          "hold_steps", "sigterm_no_step_in_lockstep"},
}


def run_conformance(driver, clock, prefix="CONF"):
    template, opts = DRIVERS[driver]
    cmd = [a.format(prefix=prefix, clock=clock, watchdog_ms=WATCHDOG_MS[clock]) for a in template]
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)  # netns-run sets the namespace's URL
    proc = subprocess.run(
        [str(REPO / "tests" / "netns-run"), sys.executable, str(REPO / "tests" / "drivers" / "conformance.py"),
         "--clock", clock, "--prefix", prefix] + opts + ["--"] + cmd,
        capture_output=True, text=True, timeout=60, env=env, cwd=str(REPO))
    assert proc.stdout.strip(), f"no output; rc={proc.returncode} stderr={proc.stderr}"
    return proc, json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("clock", ["realtime", "lockstep"])
@pytest.mark.parametrize("driver", sorted(DRIVERS))
def test_driver_conformance(driver, clock):
    assert ARMSIM.exists(), f"{ARMSIM} not built; run make"
    proc, result = run_conformance(driver, clock)
    failed = [c for c in result["checks"] if not c[1]]
    assert not failed, (failed, result["driver_out"])
    names = {c[0] for c in result["checks"]}
    assert names == EXPECTED[clock], (sorted(names ^ EXPECTED[clock]))
    assert result["driver_rc"] == 0
    assert proc.returncode == 0, proc.stderr
