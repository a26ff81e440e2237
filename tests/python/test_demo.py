"""`make demo-pd`: the two-link vertical arm under C PD + gravity compensation

Runs the demo binary (build tree: $ARMCTL_BUILD) on sim/models/demo_vertical2.xml
and checks, against independent values:
  * the g(q) codegen generates from the same XML equals MuJoCo's qfrc_bias
    at dq = 0 for random q (relative error <= 1e-12, via demo_gcheck);
  * the controlled run converges (final joint error <= 1e-3 rad, the demo's
    stated tolerance), torques stay within the actuator limits;
  * without gravity compensation the arm visibly falls (zero torque: EE drops
    > 0.5 m) or sags (plain PD: error > 0.05 rad), and the sagged equilibrium
    satisfies kp * e = g(q) with g computed here in numpy from the model's
    constants read from the XML;
  * out PNG decodes (PIL, an independent decoder) to the right size, is not
    blank, both panels show the arm colours, and the arm is raised at the end.
"""
import math
import os
import re
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PIL import Image

from armctl import _lib

REPO = _lib.REPO
MODEL = REPO / "sim" / "models" / "demo_vertical2.xml"
TOL_RAD = 1e-3   # the demo's default convergence tolerance (demo_pd --tol)


def _bin(name):
    path = _lib.build_dir() / "bin" / name
    if not path.exists():
        pytest.fail(f"{path} not built; run `make` (it is in PYTEST_DEPS)")
    return str(path)


def _run(args, cwd, expect_rc=0):
    out = subprocess.run([_bin("demo_pd"), str(MODEL)] + args, cwd=cwd,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == expect_rc, out.stdout + out.stderr
    return out.stdout


def _field(text, line_prefix, key):
    line = next(l for l in text.splitlines() if l.startswith(line_prefix))
    m = re.search(rf"{key}=\(?([-+0-9.eE]+)(?:,([-+0-9.eE]+)\))?", line)
    assert m, f"{key} missing in: {line}"
    return (float(m.group(1)), float(m.group(2))) if m.group(2) else float(m.group(1))


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("demo")
    png = tmp / "demo.png"
    stdout = _run([str(png)], cwd=tmp)
    return stdout, png


def _model_constants():
    """Masses, COM offsets and link lengths from the XML itself (not from the C)."""
    root = ET.parse(MODEL).getroot()
    bodies = {b.get("name"): b for b in root.iter("body")}
    def inertial(name):
        el = bodies[name].find("inertial")
        return float(el.get("mass")), float(el.get("pos").split()[0])
    m1, c1 = inertial("link1")
    m2, c2 = inertial("link2")
    l1 = float(bodies["link2"].get("pos").split()[0])
    g0 = -float(root.find("option").get("gravity").split()[2])
    return m1, c1, m2, c2, l1, g0


def _g_numpy(q):
    """Holding torque dV/dq of the vertical two-link arm (V = potential energy)."""
    m1, c1, m2, c2, l1, g0 = _model_constants()
    a1, a2 = q[0], q[0] + q[1]
    g2 = g0 * m2 * c2 * math.cos(a2)
    return np.array([g0 * (m1 * c1 + m2 * l1) * math.cos(a1) + g2, g2])


def test_gravity_matches_mujoco_qfrc_bias():
    out = subprocess.run([_bin("demo_gcheck"), str(MODEL), "2000", "1e-12"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout + out.stderr
    rel = float(re.search(r"max_rel_err=([-+0-9.eE]+)", out.stdout).group(1))
    assert rel <= 1e-12


def test_gcheck_detects_a_wrong_model(tmp_path):
    # The check must be able to fail: a heavier link2 in the XML breaks it.
    text = MODEL.read_text().replace('mass="1.0"', 'mass="1.01"')
    bad = tmp_path / "bad.xml"
    bad.write_text(text)
    out = subprocess.run([_bin("demo_gcheck"), str(bad), "50"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 1 and "FAIL" in out.stdout


def test_controlled_run_converges(demo):
    stdout, _ = demo
    p = "PD + gravity comp:"
    assert "-> CONVERGED" in stdout
    assert _field(stdout, p, "final_joint_error_rad") <= TOL_RAD
    assert _field(stdout, p, "final_speed_rad_s") < 1e-3
    q = _field(stdout, p, "q_final")
    assert q == pytest.approx((1.0, -0.7), abs=TOL_RAD)   # the default target
    # Saturated (the first error is large) but never above the 20 N.m ctrlrange.
    assert 0 < _field(stdout, p, "max_torque_Nm") <= 20.0 + 1e-12
    assert _field(stdout, "contacts_max", "contacts_max") == 0


def test_without_compensation_the_arm_falls(demo):
    stdout, _ = demo
    z = "zero torque (fall):"
    assert _field(stdout, z, "max_ee_drop_m") > 0.5      # the EE starts level with the shoulder
    assert _field(stdout, z, "joint_deviation_rad") > 0.3
    p = "PD, no gravity comp:"
    assert _field(stdout, p, "final_joint_error_rad") > 0.05


def test_plain_pd_sag_is_the_static_equilibrium(demo):
    # At rest under u = kp (q* - q), the plant needs u = g(q): check with numpy's g.
    stdout, _ = demo
    p = "PD, no gravity comp:"
    assert _field(stdout, p, "final_speed_rad_s") < 1e-6
    q = np.array(_field(stdout, p, "q_final"))
    kp = np.array([60.0, 30.0])
    u = kp * (np.array([1.0, -0.7]) - q)
    np.testing.assert_allclose(u, _g_numpy(q), rtol=0, atol=1e-6)   # q printed to 1e-10 rad


def test_png_shows_the_arm(demo):
    _, png = demo
    raw = png.read_bytes()
    assert raw[:8] == b"\x89PNG\r\n\x1a\n"
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert img.shape == (480, 2 * 640 + 4, 3)
    assert img.std() > 20                     # not blank
    left, right = img[:, :640], img[:, 644:]
    assert np.abs(left - right).mean() > 1.0  # the two panels differ

    def mask(panel, rgb):                     # pixels near a link colour (lit)
        r, g, b = panel[..., 0], panel[..., 1], panel[..., 2]
        if rgb == "orange":
            return (r > 170) & (g > 60) & (g < 170) & (b < 90)
        return (b > 150) & (r < 110) & (g > 40) & (g < 170)   # blue

    for panel in (left, right):
        assert mask(panel, "orange").sum() > 300
        assert mask(panel, "blue").sum() > 300
    # Start: link1 horizontal at shoulder height; end: raised (image rows grow downward).
    row_left = np.nonzero(mask(left, "orange"))[0].mean()
    row_right = np.nonzero(mask(right, "orange"))[0].mean()
    assert row_right < row_left - 20


def test_not_converging_exits_nonzero(tmp_path):
    stdout = _run(["--no-render", "--duration", "0.05"], cwd=tmp_path, expect_rc=1)
    assert "NOT CONVERGED" in stdout


def test_bad_arguments_exit_2(tmp_path):
    _run(["--duration"], cwd=tmp_path, expect_rc=2)
    _run(["--no-render", "--kp", "1"], cwd=tmp_path, expect_rc=2)
    out = subprocess.run([_bin("demo_pd"), str(tmp_path / "missing.xml"), "--no-render"],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "cannot load" in out.stderr
