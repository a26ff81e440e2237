"""armctl.client and the `armctl` CLI (issue 14).

Everything on the wire runs client_scenarios.py inside tests/netns-run
against a real armsim + armctld (UR5, lockstep), one fresh network namespace
per scenario; EXPECTED lists every check a scenario must make. Here, outside
the namespace: `armctl plot` on the log the `log` scenario records (the PNG's
four panels, and the plotted data against the log's own messages), the
CLI's errors for bad input (memq://, no network), and lcm-spy's Java types
(built with javac, every type decoded and re-encoded by Java byte for byte).
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
ARMCTL = str(pathlib.Path(sys.executable).parent / "armctl")

CALLS = {"read_timeouts", "no_daemon_request_timeout", "status_fields", "state_arrays", "state_fresh",
         "info_fields", "driver_fields", "wait_without_target", "target_acked", "target_reached",
         "target_orientation", "frame_offset_target", "target_bad_arguments", "target_rejected_range",
         "wait_timeout", "path_acked_reached", "path_sin_given_start", "path_points_orientation",
         "path_bad_arguments", "gains_acked", "gains_partial", "gains_bad_arguments", "gains_rejected",
         "obstacles_acked", "obstacles_cleared", "obstacles_bad_arguments", "stop_acked", "resume_acked",
         "clear_fault_acked", "reset_integrator_acked", "switch_joint_acked",
         "task_target_rejected_for_joint", "joint_target_reached", "control_bad_arguments",
         "switch_sliding_acked", "switch_osc_acked", "second_client_accepted", "superseded",
         "second_client_reaches", "first_client_now_order", "unacknowledged_timeout"}
EXPECTED = {
    ("calls",): CALLS,
    ("fault",): {"fault_raised", "fault_named", "fault_status_attached", "recovers_after_restart",
                 "clear_fault_clears"},
    ("tmux",): {"tmux_one_screen", "tmux_mode_running", "tmux_sections", "tmux_live",
                "tmux_redraws_in_place", "piped_plain_lines", "piped_no_daemon"},
}


def run_scenario(*args, timeout=120):
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    proc = subprocess.run([str(REPO / "tests" / "netns-run"), sys.executable,
                           str(REPO / "tests" / "client" / "client_scenarios.py")] + list(args),
                          capture_output=True, text=True, timeout=timeout, env=env, cwd=str(REPO))
    assert proc.stdout.strip(), f"no output; rc={proc.returncode} stderr={proc.stderr[-2000:]}"
    return proc, json.loads(proc.stdout.strip().splitlines()[-1])


def _check(proc, result, expected):
    failed = [c for c in result["checks"] if not c[1]]
    assert not failed, (failed, result["figures"])
    names = {c[0] for c in result["checks"]}
    assert names == expected, sorted(names ^ expected)
    assert proc.returncode == 0


@pytest.mark.parametrize("scenario", sorted(EXPECTED), ids=lambda s: "-".join(s))
def test_scenario(scenario):
    assert (BUILD / "bin" / "armctld").exists(), "armctld not built; run make"
    proc, result = run_scenario(*scenario)
    _check(proc, result, EXPECTED[scenario])
    if scenario == ("tmux",):
        print("\n".join(result["figures"]["screen"]))


# ---- armctl plot on a recorded log ------------------------------------------------------------

@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    d = tmp_path_factory.mktemp("log")
    proc, result = run_scenario("log", str(d))
    _check(proc, result, {"log_recorded"})
    return d / "run.lcmlog"


def test_plot_cli_writes_four_panels(logged, tmp_path):
    png = tmp_path / "run.png"
    p = subprocess.run([ARMCTL, "plot", str(logged), "-o", str(png)], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    assert "UR5L" in p.stdout and "1 targets, 1 paths" in p.stdout, p.stdout
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert img.shape == (960, 800, 3)          # figsize 10 x 12 in at 80 dpi
    # four panels stacked: each horizontal band holds drawn (non-white, non-grey) pixels
    coloured = (np.abs(img[..., 0] - img[..., 2]) > 60) | (np.abs(img[..., 1] - img[..., 2]) > 60)
    bands = np.array_split(coloured, 4, axis=0)
    counts = [int(b.sum()) for b in bands]
    assert all(c > 1000 for c in counts), counts


def test_plot_panels_show_the_logged_data(logged, tmp_path):
    import lcm
    from armctl import msgs
    from armctl.cli import plot as P
    data = P.read_log(logged)
    fig = P.plot(data, tmp_path / "x.png")
    axes = {a.get_gid(): a for a in fig.axes}
    assert list(axes) == list(P.PANELS)
    # independently: the log's own STATUS / COMMAND messages
    st, cmd = [], []
    for ev in lcm.EventLog(str(logged), "r"):
        if ev.channel == "UR5L_STATUS":
            st.append(msgs.decode(msgs.status_t, ev.data))
        elif ev.channel == "UR5L_COMMAND":
            cmd.append(msgs.decode(msgs.command_t, ev.data))
    st = sorted((s for s in st if s.state_utime >= 0), key=lambda s: s.seq)
    lines = {l.get_label(): l for l in axes["errors"].get_lines()}
    np.testing.assert_allclose(lines["position error (m)"].get_ydata(),
                               np.maximum([s.error_pos for s in st], 1e-9))
    pos = {l.get_label(): l for l in axes["position"].get_lines()}
    np.testing.assert_allclose(pos["x actual"].get_ydata(), [s.x[0] for s in st])
    assert "target" in pos and "planned path" in pos
    # the planned path ends on the PATH's target position
    req = data["paths"][0][1]
    planned = [l for l in axes["position"].get_lines() if l.get_linestyle() == "--"]
    assert len(planned) == 3
    assert planned[1].get_ydata()[-1] == pytest.approx(req.target_position[1], abs=1e-12)
    tau = axes["torques"].get_lines()
    assert len(tau) == 6
    t0 = st[0].state_utime
    kept = [c for c in cmd if c.state_utime >= t0]
    np.testing.assert_allclose(tau[1].get_ydata(), [c.tau[1] for c in kept])
    assert len(axes["timing"].get_lines()) == 5
    comp = axes["timing"].get_lines()[0].get_ydata()
    np.testing.assert_allclose(comp, [s.compute_median_us for s in st])
    assert max(comp) > 0


# ---- the CLI's errors for bad input: one line, no traceback ----------------------------------------

@pytest.mark.parametrize("argv,needle", [
    (["reach", "ur5", "1", "2"], "give X Y Z or X Y Z A B G"),
    (["reach", "ur5", "0.1", "0.2", "0.3", "0", "0", "0", "--axes", "qxyz", "--lcm-url", "memq://"],
     "unknown Euler axis code"),
    (["path", "ur5", "0.1", "0.2", "0.3", "--max-velocity", "-1"], "must be > 0"),
    (["path", "ur5", "0.1", "0.2", "0.3", "--start", "1,2"], "3 comma-separated numbers"),
    (["plot", "/nonexistent/run.lcmlog"], "no such file"),
    (["status", "ur5", "--interval", "x"], "a number"),
    (["frobnicate"], "invalid choice"),
])
def test_cli_bad_input_is_one_line(argv, needle, tmp_path):
    p = subprocess.run([ARMCTL] + argv, capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert needle in p.stderr and "Traceback" not in p.stderr, p.stderr


def test_cli_plot_not_a_log(tmp_path):
    bad = tmp_path / "bad.lcmlog"
    bad.write_bytes(b"not a log at all" * 10)
    p = subprocess.run([ARMCTL, "plot", str(bad)], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "Traceback" not in p.stderr and "bad.lcmlog" in p.stderr, p.stderr


@pytest.mark.parametrize("cmd", ["reach", "path", "status", "plot", "spy"])
def test_cli_help(cmd):
    p = subprocess.run([ARMCTL, cmd, "--help"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and p.stdout.startswith(f"usage: armctl {cmd}"), p.stdout[:200]


def test_console_script_installed():
    # make deps installs the entry point of tools/pyproject.toml into the venv
    assert os.access(ARMCTL, os.X_OK)
    assert 'armctl = "armctl.cli:main"' in (REPO / "tools" / "pyproject.toml").read_text()


# ---- lcm-spy: the generated Java types decode what Python encodes ---------------------------------

def test_lcm_spy_java_types(tmp_path):
    from armctl import msgs
    from armctl.cli import spy
    p = subprocess.run([ARMCTL, "spy", "--build-only"], capture_output=True, text=True, timeout=180)
    if not shutil.which("javac"):
        # no JDK: the types cannot be built, and armctl spy says so in one line
        assert p.returncode == 1 and "javac not found" in p.stderr and "Traceback" not in p.stderr, p.stderr
        return
    assert p.returncode == 0, p.stderr
    jar = pathlib.Path(p.stdout.strip())
    assert jar.exists() and jar == BUILD.resolve() / "lcmgen" / "armlcm.jar"
    for name in msgs.TYPE_NAMES:
        m = msgs.TYPES[name]()
        if hasattr(m, "seq"):
            m.seq = 1234567
        (tmp_path / f"{name}.bin").write_bytes(m.encode())
    cp = os.pathsep.join([str(spy.lcm_jar()), str(jar), str(tmp_path)])
    src = REPO / "tests" / "client" / "JavaRoundTrip.java"
    c = subprocess.run(["javac", "-cp", cp, "-d", str(tmp_path), str(src)], capture_output=True, text=True,
                       timeout=180)
    assert c.returncode == 0, c.stderr
    r = subprocess.run(["java", "-cp", cp, "JavaRoundTrip", str(tmp_path)] + list(msgs.TYPE_NAMES),
                       capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr
    got = dict(l.split(" ", 1) for l in r.stdout.splitlines())
    assert set(got) == set(msgs.TYPE_NAMES)
    for name in msgs.TYPE_NAMES:
        fp = msgs.TYPES[name]._get_packed_fingerprint().hex().lstrip("0")
        assert got[name] == f"fingerprint={fp} same=true", (name, got[name], fp)


def test_fault_error_names_a_controller_error():
    # FAULT_CONTROLLER_ERROR carries the core's armctl_status: both are named
    from armctl import msgs
    from armctl.client import Fault, FaultError
    s = msgs.status_t()
    s.mode, s.fault, s.fault_status = s.MODE_HOLD, s.FAULT_CONTROLLER_ERROR, -2
    e = FaultError(s)
    assert e.fault == Fault.CONTROLLER_ERROR and e.fault.name == "CONTROLLER_ERROR"
    assert e.fault_status == -2 and e.fault_status.name == "ARMCTL_ENONFINITE"
    assert str(e) == "daemon in HOLD: fault CONTROLLER_ERROR (ARMCTL_ENONFINITE)"
    assert e.status is s
