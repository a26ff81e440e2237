"""The HIL harness (tests/hil/hil.py) inside tests/netns-run: the quick
subset of scenarios make test runs (HIL_QUICK; `make hil` runs them all), and
expectations broken on purpose, each of which must fail its scenario with the
measured figure that broke it:
  - jaco2d with its watchdog effectively disabled (--watchdog-ms 180, the
    largest it takes: the actuators' own 200 ms fallback would come first)
    fails armctld-killed's "jaco2d falls back within 100 ms" expectations;
  - an expectation tightened beyond physics (the simulated arm falls back
    150 ms after its last torque packet; its firmware does that at 200 ms)
    fails dead-bus."""
import json
import os
import pathlib
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
SC = REPO / "tests" / "hil" / "scenarios"
HIL_QUICK = ["nominal-reach", "dead-bus", "malformed-commands", "fault-corrupted",   # fault-corrupted: jaco2d's plausibility check (it found that defect)
             "authenticated"]   # jaco2d and armctld (config-file key) with --key, issue 21


def _hil(out, names, *sets):
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    args = [a for s in sets for a in ("--set", s)]
    return subprocess.run([str(REPO / "tests" / "netns-run"), "nice", sys.executable,
                           str(REPO / "tests" / "hil" / "hil.py"), "--out", str(out), *args,
                           *[str(SC / f"{n}.hil") for n in names]],
                          capture_output=True, text=True, timeout=120, env=env, cwd=str(REPO))


def _report(out, name):
    return json.loads((out / name / "report.json").read_text())


def test_quick_subset(tmp_path):
    p = _hil(tmp_path, HIL_QUICK)
    assert p.returncode == 0, p.stdout + p.stderr[-2000:]
    for n in HIL_QUICK:
        r = _report(tmp_path, n)
        assert r["pass"] and r["expectations"] and all(e["pass"] for e in r["expectations"]), r
        assert (tmp_path / n / "plot.png").stat().st_size > 10000
        assert r["loop_rate_hz"] > 0
    index = (tmp_path / "index.html").read_text()
    assert all(f"{n}/plot.png" in index for n in HIL_QUICK) and f"{len(HIL_QUICK)}/{len(HIL_QUICK)} scenarios pass" in index


def test_watchdog_disabled_fails(tmp_path):
    p = _hil(tmp_path, ["armctld-killed"], "plant.jaco2d-args=--watchdog-ms;180")
    assert p.returncode == 1, p.stdout + p.stderr[-2000:]
    assert "hil armctld-killed: FAIL" in p.stdout
    ex = {e["name"]: e for e in _report(tmp_path, "armctld-killed")["expectations"]}
    assert not ex["watchdog"]["pass"] and ex["watchdog"]["measured"] == "180 ms", ex["watchdog"]
    fb = ex["fallback"]
    assert not fb["pass"] and fb["measured"].startswith("tripped ") and "watchdog 180 ms" in fb["measured"], fb
    lag = float(fb["measured"].split()[1])
    assert 179 <= lag < 400, fb
    assert "FAIL fallback: tripped" in p.stdout
    # the rest of the scenario still holds: only the broken expectations fail
    assert ex["limits"]["pass"] and ex["driver_torque"]["pass"], ex


def test_expectation_beyond_physics_fails(tmp_path):
    p = _hil(tmp_path, ["dead-bus"], "expect.arm_fallback=arm_fallback ms=150 slack_ms=0")
    assert p.returncode == 1, p.stdout + p.stderr[-2000:]
    ex = {e["name"]: e for e in _report(tmp_path, "dead-bus")["expectations"]}
    fb = ex["arm_fallback"]
    assert not fb["pass"] and fb["wanted"] == "150 ms (+0)", fb
    lo, hi = (float(x) for x in fb["measured"].split()[1].split(".."))
    assert lo >= 199.9, fb   # the arm's firmware: 200 ms, not the 150 asked
    assert "FAIL arm_fallback: lags" in p.stdout
    assert ex["hold"]["pass"], ex


def test_scenario_files_read_as_glib_reads_them():
    """hil.py reads the key-files with configparser; GLib (keyfile_dump, built
    from tests/hil/keyfile_dump.c) must read every scenario file the same."""
    sys.path.insert(0, str(REPO / "tests" / "hil"))
    import hil
    files = sorted(SC.glob("*.hil"))
    assert len(files) >= 17
    for f in files:
        p = subprocess.run([str(BUILD / "bin" / "keyfile_dump"), str(f)], capture_output=True, text=True,
                           timeout=10)
        assert p.returncode == 0, p.stderr
        glib = json.loads(p.stdout)
        cp = hil.read_scenario(f)
        mine = {g: dict(cp[g]) for g in cp.sections()}
        assert mine == glib, f
        assert {"scenario", "expect"} <= set(mine) and mine["expect"], f
