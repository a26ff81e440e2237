"""Authenticated messages (issue #21) in the processes: the attack scenario
(tests/daemon/auth_scenario.py) and the tick-thread allocation counter with
every process authenticating (scenarios.py `alloc lockstep auth`), each in a
fresh tests/netns-run namespace; and the key-file refusals of armctld (command
line and config file), armsim and jaco2d, which need no network."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
BIN = BUILD / "bin"

ATTACK = {"status_and_state_signed", "signed_target_reached", "legit_messages_accepted",
          "daemon_counted_every_attempt", "driver_counted_every_attempt", "other_prefix_daemon_counted",
          "other_prefix_driver_counted", "targets_unchanged", "never_stopped_or_faulted",
          "forged_state_never_used", "arm_not_moved", "gains_and_obstacles_unchanged",
          "driver_kept_applying_daemon", "other_prefix_untouched", "flood_counted", "flood_safe_action",
          "client_with_key", "client_without_key_rejected", "client_other_key_sees_no_status",
          "cli_key", "cli_counted", "control_without_key_forgeries_work"}
ALLOC = {"alloc_report", "alloc_window_zero", "alloc_interposer_counts", "alloc_run_did_work"}


def run_in_netns(script, *args, timeout=180):
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    proc = subprocess.run([str(REPO / "tests" / "netns-run"), sys.executable,
                           str(REPO / "tests" / "daemon" / script)] + list(args),
                          capture_output=True, text=True, timeout=timeout, env=env, cwd=str(REPO))
    assert proc.stdout.strip(), f"no output; rc={proc.returncode} stderr={proc.stderr[-2000:]}"
    return proc, json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("script,args,expected", [
    ("auth_scenario.py", ("attack",), ATTACK),
    ("scenarios.py", ("alloc", "lockstep", "auth"), ALLOC),
], ids=["attack", "alloc-lockstep-auth"])
def test_scenario(script, args, expected):
    proc, result = run_in_netns(script, *args)
    failed = [c for c in result["checks"] if not c[1]]
    assert not failed, (failed, result["figures"])
    names = {c[0] for c in result["checks"]}
    assert names == expected, sorted(names ^ expected)
    print(args, result["figures"])
    assert proc.returncode == 0


@pytest.fixture
def badkey(tmp_path):
    k = tmp_path / "key"
    k.write_bytes(os.urandom(32))
    k.chmod(0o644)
    return k


def refused(cmd, path, says):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert str(path) in r.stderr and says in r.stderr, r.stderr
    return r


def test_group_readable_key_refused_everywhere(badkey, tmp_path):
    says = "mode 0644 gives group/other access; refused (chmod 600"
    refused([BIN / "armctld", "--arm", "ur5", "--key", badkey], badkey, says)
    conf = tmp_path / "d.conf"
    conf.write_text(f"[armctld]\narm = ur5\nkey = {badkey}\n")
    refused([BIN / "armctld", "--config", conf], badkey, says)
    refused([BIN / "armsim", "--arm", "ur5", "--key", badkey], badkey, says)
    refused([BIN / "jaco2d", "--sim-sdk", "/nonexistent/libkinova_sim.so", "--key", badkey], badkey, says)


def test_wrong_size_and_missing_key_refused(tmp_path):
    k = tmp_path / "short"
    k.write_bytes(b"0123456789")
    k.chmod(0o600)
    refused([BIN / "armctld", "--arm", "ur5", "--key", k], k, "10 bytes, need exactly 32 raw bytes")
    refused([BIN / "armsim", "--arm", "ur5", "--key", k], k, "need exactly 32")
    refused([BIN / "jaco2d", "--sim-sdk", "/nonexistent/libkinova_sim.so", "--key", k], k, "need exactly 32")
    missing = tmp_path / "missing"
    refused([BIN / "armctld", "--arm", "ur5", "--key", missing], missing, "cannot open")


def test_key_option_documented():
    for exe in ("armctld", "armsim", "jaco2d"):
        out = subprocess.run([str(BIN / exe), "--help"], capture_output=True, text=True).stdout
        assert "--key FILE" in out and "Authentication" in out, exe
