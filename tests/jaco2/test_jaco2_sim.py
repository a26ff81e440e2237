"""jaco2d against the simulated Jaco2 (sim/kinova_sim): the driver
conformance test (tests/drivers/conformance.py, realtime: the arm does not
wait, so jaco2d has no lockstep clock), the scenarios of jaco2_scenarios.py
(armctld's OSC reaching three targets through jaco2d, kill, faults, stall,
dead bus, a mute joint, the sign check, homing, the hand), all inside the private network namespace (tests/netns-run); and
jaco2d's errors about its vendor library, which need no network."""
import importlib.util
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
JACO2D = BUILD / "bin" / "jaco2d"
SIMLIB = BUILD / "sim" / "kinova_sim" / "libkinova_sim.so"
LAUNCHER = REPO / "tests" / "jaco2" / "jaco2d-on-sim"

# The conformance test's own list of realtime checks (tests/drivers), less the
# four that compare STATE.tau with the commanded torque (--tau-echo): the
# Jaco2's STATE.tau is the measured joint torque, which is not the command.
_spec = importlib.util.spec_from_file_location("armsim_conf", REPO / "tests" / "drivers" /
                                               "test_armsim_conformance.py")
_conf = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_conf)
TAU_ECHO_ONLY = {"newest_tau_applied", "malformed_not_applied", "hold_zero_torque", "watchdog_zero_torque"}
EXPECTED = _conf.EXPECTED["realtime"] - TAU_ECHO_ONLY
WATCHDOG_MS = _conf.WATCHDOG_MS["realtime"]


def _env():
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    return env


# --period-us 2500 (400 Hz) rather than the default 2000: the check that utime
# advances by period_us per seq (2 %) needs every cycle to fit its period, and
# on this shared 2-CPU machine (load 5-7) a 2 ms cycle with a 1.25-1.7 ms bus
# wait has too little slack. The reach scenario runs the default 500 Hz.
# The timing checks a process stall breaks, whatever the driver does: STATE's
# utime is the wall clock (CLOCK_MONOTONIC, as on hardware), so a driver the
# machine does not run for tens of ms has fewer seqs than periods in that
# window; a stalled kinova_simd is a silent bus, and jaco2d rightly withholds
# STATEs then. Such a run is repeated once, and only when jaco2d's own
# counters show it: woken 20 ms or more after a deadline (max_late_us) or
# STATEs withheld for a silent bus (states_withheld); any other failure, or
# a second one, fails. (watchdog_trip_time too: a trip is as late as the
# machine lets jaco2d run.)
STALL_SENSITIVE = {"rate", "utime_matches_seq", "seq_few_gaps", "watchdog_trip_time"}
STALL_US = 20000


def _conformance_run(tmp, attempt):
    log = os.path.join(tmp, f"arm{attempt}.log")
    stats = os.path.join(tmp, f"stats{attempt}.json")
    env = dict(_env(), KSIM_ARGS=f"--log {log}")
    proc = subprocess.run(
        [str(REPO / "tests" / "netns-run"), sys.executable, str(REPO / "tests" / "drivers" / "conformance.py"),
         "--clock", "realtime", "--prefix", "J2CONF", "--", str(LAUNCHER), "--prefix", "J2CONF",
         "--watchdog-ms", str(WATCHDOG_MS), "--period-us", "2500", "--stats", stats, "--quiet"],
        capture_output=True, text=True, timeout=60, env=env, cwd=str(REPO))
    assert proc.stdout.strip(), f"no output; rc={proc.returncode} stderr={proc.stderr}"
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    try:
        st = json.loads(pathlib.Path(stats).read_text())
    except (OSError, ValueError):
        st = {}
    return proc, result, log, st


def test_conformance_on_simulated_arm():
    for p in (JACO2D, SIMLIB, BUILD / "bin" / "kinova_simd"):
        assert p.exists(), f"{p} not built; run make"
    with tempfile.TemporaryDirectory() as tmp:
        proc, result, log, st = _conformance_run(tmp, 0)
        failed = [c for c in result["checks"] if not c[1]]
        stalled = st.get("max_late_us", 0) >= STALL_US or st.get("states_withheld", 0) > 0
        if failed and {c[0] for c in failed} <= STALL_SENSITIVE and stalled:
            proc, result, log, st = _conformance_run(tmp, 1)   # the machine stalled jaco2d: once more
            failed = [c for c in result["checks"] if not c[1]]
        assert not failed, (failed, result["driver_out"], st)
        names = {c[0] for c in result["checks"]}
        assert names == EXPECTED, sorted(names ^ EXPECTED)
        assert result["driver_rc"] == 0 and proc.returncode == 0, proc.stderr
        # what the arm did meanwhile (its log): torque mode entered through the
        # init on the first TORQUE commands, left for position mode on HOLD,
        # entered again through the init, left on the watchdog, entered again,
        # left on SIGTERM; the conformance torques applied as sent
        # the arm process exits with jaco2d (SIGTERM from --exit-with-parent): wait for its last line
        for _ in range(250):
            if pathlib.Path(log).read_text().endswith("# end\n"):
                break
            time.sleep(0.02)
        lines = pathlib.Path(log).read_text().splitlines()
        assert lines[-1] == "# end"
        ev = [l.split() for l in lines if l.startswith("E ")]
        entries = [int(e[2]) for e in ev if e[3] == "torque_mode"]
        exits = [int(e[2]) for e in ev if e[3] == "position_mode"]
        assert sorted(entries) == sorted(list(range(6)) * 3), [e[1:4] for e in ev]
        assert sorted(exits) == sorted(list(range(6)) * 3), ev   # HOLD, watchdog, SIGTERM
        tau_b = [0.25 * (i + 1) for i in range(6)]
        steps = [l.split() for l in lines if l.startswith("S ")]
        assert any(s[2] == "TTTTTT" and [float(x) for x in s[3:9]] == tau_b for s in steps)
        assert not any(e[3] in ("torque_timeout", "over_limit") for e in ev), ev


SCENARIOS = ["reach", "kill", "faults", "stall", "dead", "mute", "sign", "home", "hand"]


def _scenario(scenario):
    proc = subprocess.run([str(REPO / "tests" / "netns-run"), sys.executable,
                           str(REPO / "tests" / "jaco2" / "jaco2_scenarios.py"), scenario],
                          capture_output=True, text=True, timeout=60, env=_env(), cwd=str(REPO))
    assert proc.stdout.strip(), f"no output; rc={proc.returncode} stderr={proc.stderr[-2000:]}"
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    return proc, result, [c for c in result["checks"] if not c[1]]


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_scenario(scenario):
    proc, result, failed = _scenario(scenario)
    if failed and result.get("max_late_us", 0) >= STALL_US:
        # jaco2d's own counters say the machine left it unscheduled for 20 ms or
        # more (the scenarios' timing is then the machine's): once more
        proc, result, failed = _scenario(scenario)
    assert result["checks"] and not failed, (failed, result.get("max_late_us"))
    assert proc.returncode == 0, proc.stderr[-2000:]


def _jaco2d(*args, env=None):
    e = dict(os.environ)
    e.pop("ARMCTL_KINOVA_SDK", None)
    e.update(env or {})
    return subprocess.run([str(JACO2D), "--lcm-url", "memq://", *args], capture_output=True, text=True,
                          timeout=30, env=e)


def test_no_library_given():
    p = _jaco2d()
    assert p.returncode == 2 and "--sdk PATH" in p.stderr and "never searched" in p.stderr, p.stderr


def test_bare_library_name_refused(tmp_path):
    # a library of that name in the working directory must not be picked up
    (tmp_path / "Kinova.API.CommLayerUbuntu.so").write_bytes(SIMLIB.read_bytes())
    p = subprocess.run([str(JACO2D), "--lcm-url", "memq://", "--sdk", "Kinova.API.CommLayerUbuntu.so"],
                       capture_output=True, text=True, timeout=30, cwd=str(tmp_path))
    assert p.returncode == 2 and "give a path" in p.stderr, p.stderr


def test_library_lacking_the_functions():
    libm = next(p for p in ("/lib/x86_64-linux-gnu/libm.so.6", "/usr/lib/x86_64-linux-gnu/libm.so.6")
                if os.path.exists(p))
    p = _jaco2d("--sdk", libm)
    for f in ("InitCommunication", "CloseCommunication", "RS485_Activate", "RS485_Read", "RS485_Write"):
        assert f in p.stderr, p.stderr
    assert p.returncode == 2


def test_library_that_does_not_load(tmp_path):
    bad = tmp_path / "not_a_library.so"
    bad.write_text("nothing")
    p = _jaco2d("--sdk", str(bad))
    assert p.returncode == 2 and "cannot load the vendor library" in p.stderr, p.stderr
    p = _jaco2d(env={"ARMCTL_KINOVA_SDK": str(bad)})   # the environment variable is the same path
    assert p.returncode == 2 and str(bad) in p.stderr, p.stderr


def test_no_arm_behind_the_library(tmp_path):
    p = _jaco2d("--sim-sdk", str(SIMLIB), env={"KINOVA_SIM_SOCKET": str(tmp_path / "nobody.sock")})
    assert p.returncode == 3 and "InitCommunication returned 1015" in p.stderr, p.stderr


def test_bad_options():
    assert "realtime" in _jaco2d("--sim-sdk", str(SIMLIB), "--clock", "lockstep").stderr
    assert _jaco2d("--sim-sdk", str(SIMLIB), "--watchdog-ms", "250").returncode == 2   # above the arm's own 200
    assert _jaco2d("--sim-sdk", str(SIMLIB), "--sdk", str(SIMLIB)).returncode == 2
    assert _jaco2d("--help").returncode == 0
