"""Lockstep proof: a scripted fake controller (fake_ctrl.c) drives armsim
over udpm inside the private network namespace, and the trajectory it sees
equals a plain in-process MuJoCo 2.2 run with the same torques (mj_ref.c),
bit for bit. Killing the controller (SIGKILL, mid-run) freezes simulated
time: only the same state is re-published; a restarted controller (a new
session, its seq from 0) continues where it stopped."""
import json
import os
import pathlib
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
ARMSIM = BUILD / "bin" / "armsim"
FAKE = BUILD / "bin" / "fake_ctrl"
MJREF = BUILD / "bin" / "mj_ref"
NSTEPS = 600


def read_log(text):
    rows = {}
    for line in text.splitlines():
        f = line.split()
        rows.setdefault(int(f[0]), tuple(f[1:]))   # hex doubles compared as text: exact
    return rows


def test_lockstep_kill_restart_bit_exact(tmp_path):
    for p in (ARMSIM, FAKE, MJREF):
        assert p.exists(), f"{p} not built; run make"
    log = tmp_path / "ctrl.log"
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    proc = subprocess.run(
        [str(REPO / "tests" / "netns-run"), sys.executable, str(REPO / "tests" / "drivers" / "lockstep_kill.py"),
         str(ARMSIM), str(FAKE), "ur5", str(NSTEPS), str(log)],
        capture_output=True, text=True, timeout=90, env=env, cwd=str(REPO))
    assert proc.returncode == 0 and proc.stdout.strip(), proc.stderr
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    # killed mid-run; while no controller runs, time stands still
    assert 50 <= r["killed_at"] < NSTEPS, r
    assert r["frozen_seqs"] == [r["killed_at"]], r
    assert len(r["frozen_utimes"]) == 1 and r["frozen_copies"] >= 4, r
    assert r["timeouts_during_freeze"] >= 4, r
    # the restarted controller (seq from 0 again) is accepted and finishes the run
    assert r["ctrl2_rc"] == 0 and r["final_seq"] == NSTEPS, r
    assert r["driver_applied"] == NSTEPS and r["driver_rejected_order"] == 0, r
    assert r["armsim_rc"] == 0, r

    got = read_log(log.read_text())
    assert sorted(got) == list(range(NSTEPS + 1)), "every state seen once"
    ref = subprocess.run([str(MJREF), str(REPO / "sim" / "models" / "ur5.xml"), str(NSTEPS), "0.001"],
                         capture_output=True, text=True, timeout=30, check=True)
    want = read_log(ref.stdout)
    diff = [k for k in range(NSTEPS + 1) if got[k] != want[k]]
    assert not diff, (diff[:5], got[diff[0]], want[diff[0]])
    # and the arm did move (the comparison is not between two resting arms)
    assert got[0][1:7] != got[NSTEPS][1:7]
