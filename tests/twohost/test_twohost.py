"""Two hosts (issue 22): armsim in one network namespace, armctld and the
client in another, joined only by the veth link of tests/netns-pair. Each
scenario of scenarios.py runs in a fresh pair; EXPECTED lists every check it
must make, so one that silently stopped running fails. Figures (realtime loop
statistics, outage and recovery times) are printed, not asserted: the machine
is shared."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
ARMSIM = BUILD / "bin" / "armsim"
ARMCTLD = BUILD / "bin" / "armctld"

OUTAGE = {"link_down", "link_up", "stale_hold_ends_by_itself", "driver_one_trip_in_time", "driver_torque_again"}
EXPECTED = {
    "reach": {"namespace_b", "state_across_link", "driver_lockstep_in_a", "reached_status", "reached_fk_1mm",
              "no_rejections", "sigterm_exit_0"},
    "realtime": {"namespace_b", "observer_in_a", "running", "rt_stats_consistent", "rt_commands_answer_states",
                 "rt_driver_applies", "a_daemon_hold_stale_in_time", "reaches_after_recovery", "fault_latched",
                 "clear_fault", "b_observer_saw_watchdog_safe", "b_observer_saw_zero_torque",
                 "b_observer_saw_torque_again", "a_observer_silent_while_own_end_down"}
                | {e + "_" + c for e in "ab" for c in OUTAGE},
}
CLOCK = {"reach": "lockstep", "realtime": "realtime"}
SIM_EXTRA = {"reach": [], "realtime": ["--watchdog-ms", "150"]}   # scenarios.py: --stale-ms 150


def run_pair(scenario, timeout=120):
    prefix = {"reach": "TWOREACH", "realtime": "TWORT"}[scenario]
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    cmd = [str(REPO / "tests" / "netns-pair"),
           str(ARMSIM), "--arm", "ur5", "--prefix", prefix, "--clock", CLOCK[scenario], "--quiet"] + SIM_EXTRA[scenario] + ["--",
           sys.executable, str(REPO / "tests" / "twohost" / "scenarios.py"), scenario, prefix]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env, cwd=str(REPO))
    lines = [l for l in proc.stdout.splitlines() if l.startswith("{")]
    assert lines, f"no output; rc={proc.returncode} stderr={proc.stderr[-2000:]}"
    return proc, json.loads(lines[-1])


@pytest.mark.parametrize("scenario", sorted(EXPECTED))
def test_two_hosts(scenario):
    assert ARMSIM.exists() and ARMCTLD.exists(), "armsim / armctld not built; run make"
    proc, result = run_pair(scenario)
    failed = [c for c in result["checks"] if not c[1]]
    assert not failed, (failed, result["figures"])
    names = {c[0] for c in result["checks"]}
    assert names == EXPECTED[scenario], sorted(names ^ EXPECTED[scenario])
    print(scenario, result["figures"])
    assert proc.returncode == 0, proc.stderr[-2000:]
