"""DH tables (codegen/dh.py) -> MJCF: checked against the DH formulas and MuJoCo 2.2.

References are independent of the converter (tests/codegen/urdf_dh_util.py):
forward kinematics straight from the standard / modified DH formulas, and M
and g from COM Jacobians of the table's masses, COMs and inertias.
Tolerances: frames 1e-12 (absolute, arms of ~1 m); M and g 1e-12 relative to
max|M| / max|g| (measured worst: 4e-15, full inertias included, because the
converter hands MuJoCo principal axes instead of `fullinertia`).
"""
import pathlib
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import mj22
import urdf_dh_util as U
from codegen import convert, dh, sources
from urdf_dh_util import load_mj

REPO = pathlib.Path(__file__).resolve().parents[2]
UR5E = REPO / "sim" / "models" / "ur5e.dh.toml"
NQ = 20   # random states per arm


def check_against_mujoco(table, m, rng, n_states=NQ):
    """FK of every DH frame and the EE site, M and g: DH formulas vs MuJoCo."""
    names = [L.get("name", "link%d" % (i + 1)) for i, L in enumerate(table["link"])]
    n = len(names)
    assert m.nq == n
    bodies = U.dh_links(table)
    dofs_of = [list(range(k + 1)) for k in range(n)]
    gvec = table.get("gravity", [0, 0, -9.81])
    for _ in range(n_states):
        q = rng.uniform(-np.pi, np.pi, n)
        Ts, Tee, joints = U.dh_fk(table, q)
        m.forward(q)
        for nm, T in zip(names, Ts):
            np.testing.assert_allclose(m.xpos(nm), T[:3, 3], rtol=0, atol=1e-12)
            np.testing.assert_allclose(m.xmat(nm), T[:3, :3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(m.site_xpos("EE"), Tee[:3, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(m.site_xmat("EE"), Tee[:3, :3], rtol=0, atol=1e-12)
        U.assert_dynamics_match(m, Ts, bodies, joints, dofs_of, n, gvec)


def test_ur5e_table_matches_dh_formulas_in_mujoco(tmp_path):
    table = tomllib.loads(UR5E.read_text())
    m = load_mj(tmp_path, sources.to_mjcf(UR5E))
    check_against_mujoco(table, m, np.random.default_rng(1))


def test_ur5e_published_numbers():
    """The shipped table carries UR's published UR5e numbers (the brief's list)."""
    t = tomllib.loads(UR5E.read_text())
    L = t["link"]
    assert [r["d"] for r in L] == [0.1625, 0, 0, 0.1333, 0.0997, 0.0996]
    assert [r["a"] for r in L] == [0, -0.425, -0.3922, 0, 0, 0]
    np.testing.assert_allclose([r["alpha"] for r in L], [np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0],
                               rtol=0, atol=1e-16)
    assert [r["mass"] for r in L] == [3.761, 8.058, 2.846, 1.37, 1.3, 0.365]
    assert [r["effort"] for r in L] == [150, 150, 150, 28, 28, 28]


def test_ur5e_limits_rest_and_actuators(tmp_path):
    m = load_mj(tmp_path, sources.to_mjcf(UR5E))
    t = tomllib.loads(UR5E.read_text())
    for r in t["link"]:
        assert m.jnt_limited(r["joint"])
        np.testing.assert_array_equal(m.jnt_range(r["joint"]), r["limits"])
        np.testing.assert_array_equal(m.actuator_ctrlrange(r["joint"]), [-r["effort"], r["effort"]])
        assert m.actuator_joint(r["joint"]) == r["joint"]
    np.testing.assert_array_equal(m.key_qpos("rest"), t["rest"])
    assert m.ncon == 0


def test_ur5e_xml_regenerates_byte_identical(monkeypatch):
    """sim/models/ur5e.xml is exactly what `python -m codegen.convert` writes today."""
    monkeypatch.chdir(REPO)
    text = convert.render("sim/models/ur5e.dh.toml", "sim/models/ur5e.xml")
    assert text == (REPO / "sim" / "models" / "ur5e.xml").read_text()
    assert text.startswith("<!-- Written by: python -m codegen.convert sim/models/ur5e.dh.toml "
                           "-o sim/models/ur5e.xml -->\n")


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize("seed", range(6))
def test_random_dh_matches_formulas_in_mujoco(tmp_path, convention, seed):
    text, table = U.random_dh(seed, convention)
    p = tmp_path / ("rand%d.dh.toml" % seed)
    p.write_text(text)
    mjcf = sources.to_mjcf(p)
    assert mjcf == sources.to_mjcf(p)   # deterministic
    m = load_mj(tmp_path, mjcf)
    check_against_mujoco(table, m, np.random.default_rng(seed), n_states=8)
    # prismatic rows become slide joints
    jt = m.field("jnt_type").ravel()
    assert [int(x) for x in jt] == [2 if L["type"] == "prismatic" else 3 for L in table["link"]]


def _row(name, joint, a, mass, com, inertia, effort, alpha=0.0):
    return ('[[link]]\nname = "%s"\njoint = "%s"\na = %r\nalpha = %r\nd = 0.0\ntheta = 0.0\n'
            'mass = %r\ncom = %r\ninertia = %r\neffort = %r\n'
            % (name, joint, a, alpha, mass, com, inertia, effort))


# The shipped planar arms (sim/models/*.xml) written as modified-DH tables.
SHIPPED_AS_DH = {
    "twojoint": 'convention = "modified"\n'
    + _row("link1", "joint0", 0.0, 1.98, [1.0, 0.0, 0.0], [2.56, 2.56, 2.56, 0.0, 0.0, 0.0], 100.0)
    + _row("link2", "joint1", 2.0, 1.32, [0.6, 0.0, 0.0], [0.6336, 0.6336, 0.6336, 0.0, 0.0, 0.0], 100.0)
    + "[ee]\npos = [1.2, 0.0, 0.0]\n",
    "threejoint": 'convention = "modified"\n'
    + _row("link1", "joint0", 0.0, 1.98, [1.0, 0.0, 0.0], [5.0, 5.0, 10.0, 0.0, 0.0, 0.0], 100.0)
    + _row("link2", "joint1", 2.0, 1.32, [0.6, 0.0, 0.0], [5.0, 5.0, 10.0, 0.0, 0.0, 0.0], 100.0)
    + _row("link3", "joint2", 1.2, 0.8, [0.35, 0.0, 0.0], [5.0, 5.0, 10.0, 0.0, 0.0, 0.0], 100.0)
    + "[ee]\npos = [0.7, 0.0, 0.0]\n",
    # onejoint turns about world -y: DH frame 0 is the world turned +90 deg about x (z0 = -y),
    # so link1's DH y/z axes are world z/-y (its inertia is symmetric in y, z anyway) and the
    # EE quat turns back to the world-aligned site of the MJCF.
    "onejoint": 'convention = "modified"\n'
    + _row("link1", "joint0", 0.0, 1.0, [0.25, 0.0, 0.0],
           [0.0003125, 0.020989583333333333, 0.020989583333333333, 0.0, 0.0, 0.0], 10.0)
    + "[base]\nquat = [0.7071067811865476, 0.7071067811865476, 0.0, 0.0]\n"
    + "[ee]\npos = [0.5, 0.0, 0.0]\nquat = [0.7071067811865476, -0.7071067811865476, 0.0, 0.0]\n",
}


@pytest.mark.parametrize("arm", sorted(SHIPPED_AS_DH))
def test_shipped_arm_as_dh_table_matches_shipped_mjcf(tmp_path, arm):
    """Each shipped planar arm, written as a DH table, is the shipped MJCF in MuJoCo:
    EE pose, link frames (where they coincide), M, g and C dq, torque limits."""
    p = tmp_path / ("%s.dh.toml" % arm)
    p.write_text(SHIPPED_AS_DH[arm])
    a = load_mj(tmp_path, sources.to_mjcf(p))
    b = mj22.Model(str(REPO / "sim" / "models" / ("%s.xml" % arm)))
    assert a.nv == b.nv
    rng = np.random.default_rng(3)
    for _ in range(NQ):
        q = rng.uniform(-np.pi, np.pi, a.nv)
        dq = rng.normal(0, 2, a.nv)
        a.forward(q, dq)
        b.forward(q, dq)
        if arm != "onejoint":   # onejoint's DH frames are turned against its MJCF bodies
            for body in b.names("body")[1:]:
                np.testing.assert_allclose(a.xpos(body), b.xpos(body), rtol=0, atol=1e-12)
                np.testing.assert_allclose(a.xmat(body), b.xmat(body), rtol=0, atol=1e-12)
        np.testing.assert_allclose(a.site_xpos("EE"), b.site_xpos("EE"), rtol=0, atol=1e-12)
        np.testing.assert_allclose(a.site_xmat("EE"), b.site_xmat("EE"), rtol=0, atol=1e-12)
        np.testing.assert_allclose(a.fullM(), b.fullM(), rtol=0, atol=1e-12 * np.abs(b.fullM()).max())
        np.testing.assert_allclose(a.qfrc_bias(), b.qfrc_bias(), rtol=0,
                                   atol=1e-12 * max(1.0, np.abs(b.qfrc_bias()).max()))
    for act in b.names("actuator"):
        np.testing.assert_array_equal(a.actuator_ctrlrange(act), b.actuator_ctrlrange(act))


def test_standard_dh_joint_acts_about_parent_z(tmp_path):
    """Analytic case: one standard-DH row, alpha = pi/2; the hinge is world z (z_0), so
    the frame origin sweeps a circle of radius |a| in the plane z = d."""
    p = tmp_path / "one.dh.toml"
    p.write_text('convention = "standard"\n[[link]]\na = 0.5\nalpha = 1.5707963267948966\n'
                 'd = 0.25\ntheta = 0.0\nmass = 1.0\ncom = [0.0, 0.0, 0.0]\n'
                 'inertia = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]\n')
    m = load_mj(tmp_path, sources.to_mjcf(p))
    for q in (0.0, 0.7, -2.0):
        m.forward([q])
        np.testing.assert_allclose(m.xpos("link1"), [0.5 * np.cos(q), 0.5 * np.sin(q), 0.25], atol=1e-15)
        np.testing.assert_allclose(m.xaxis("joint1"), [0, 0, 1], atol=1e-15)
        np.testing.assert_allclose(m.xanchor("joint1"), [0, 0, 0], atol=1e-15)


# ------------------------------------------------------------------ via the generator
def _arms():
    import armctl.arms   # a failing import must fail these tests, not skip them
    return armctl.arms


_same_dynamics = U.same_dynamics


def test_load_dh_equals_load_equivalent_mjcf_ur5e():
    arms = _arms()
    a = arms.load(str(UR5E))
    b = arms.load(str(REPO / "sim" / "models" / "ur5e.xml"))
    assert a.ndof == b.ndof == 6
    _same_dynamics(a, b, 6, np.random.default_rng(5), ["EE", "wrist_3_link", "forearm_link"])
    # the table's limits, efforts, rest and gravity reach the descriptor
    t = tomllib.loads(UR5E.read_text())
    np.testing.assert_array_equal(a.tau_max, [r["effort"] for r in t["link"]])
    np.testing.assert_array_equal(a.q_min, [r["limits"][0] for r in t["link"]])
    np.testing.assert_array_equal(a.q_max, [r["limits"][1] for r in t["link"]])
    assert all(a.joint_limited)
    np.testing.assert_array_equal(a.q_rest, t["rest"])
    np.testing.assert_array_equal(a.gravity, t["gravity"])


# generation costs seconds per arm: one small modified-DH arm with a prismatic row
@pytest.mark.parametrize("convention,seed", [("modified", 2)])   # standard: the UR5e case above
def test_load_random_dh_equals_load_equivalent_mjcf(tmp_path, convention, seed):
    arms = _arms()
    text, table = U.random_dh(seed, convention)
    p = tmp_path / ("rdh%d%s.dh.toml" % (seed, convention[0]))
    p.write_text(text)
    x = tmp_path / ("rdh%d%s.xml" % (seed, convention[0]))
    x.write_text(sources.to_mjcf(p))
    a, b = arms.load(str(p)), arms.load(str(x))
    _same_dynamics(a, b, len(table["link"]), np.random.default_rng(seed), ["EE", "link1"], n_states=5)


def test_load_twojoint_dh_equals_load_shipped_twojoint(tmp_path):
    arms = _arms()
    p = tmp_path / "twojoint_dh.dh.toml"
    p.write_text(SHIPPED_AS_DH["twojoint"])
    a, b = arms.load(str(p)), arms.load("twojoint")
    _same_dynamics(a, b, 2, np.random.default_rng(8), ["EE", "link1", "link2"])
    np.testing.assert_array_equal(a.tau_max, b.tau_max)


# ------------------------------------------------------------------ malformed tables
GOOD_ROW = {"a": "0.1", "alpha": "0.0", "d": "0.2", "theta": "0.0", "mass": "1.0",
            "com": "[0.0, 0.0, 0.0]", "inertia": "[0.1, 0.1, 0.1, 0.0, 0.0, 0.0]"}


def table_text(top='convention = "standard"', rows=(None,), extra=""):
    out = [top, extra]
    for r in rows:
        row = dict(GOOD_ROW)
        row.update(r or {})
        out.append("[[link]]")
        out += ["%s = %s" % (k, v) for k, v in row.items() if v is not None]
    return "\n".join(out) + "\n"


BAD_TABLES = {
    "missing_convention": (table_text(top=""), r"missing key 'convention'"),
    "unknown_convention": (table_text(top='convention = "craig"'), r"convention: unknown convention 'craig'"),
    "no_links": ('convention = "standard"\n', r"missing \[\[link\]\] rows"),
    "missing_key": (table_text(rows=(None, {"alpha": None})), r"\[\[link\]\] row 2: missing key 'alpha'"),
    "unknown_key": (table_text(rows=({"lenght": "1.0"},)), r"\[\[link\]\] row 1: unknown key\(s\) lenght"),
    "unknown_type": (table_text(rows=({"type": '"ball"'},)), r"row 1 type: unknown joint type 'ball'"),
    "non_number": (table_text(rows=(None, {"d": '"0.2"'})), r"row 2 d: expected a number, got '0.2'"),
    "bool_number": (table_text(rows=({"mass": "true"},)), r"row 1 mass: expected a number"),
    "com_wrong_length": (table_text(rows=({"com": "[0.0, 0.0]"},)), r"row 1 com: expected 3 numbers, got 2"),
    "inertia_wrong_length": (table_text(rows=({"inertia": "[0.1, 0.1, 0.1]"},)),
                             r"row 1 inertia: expected 6 numbers, got 3"),
    "inertia_element_not_number": (table_text(rows=({"inertia": '[0.1, "x", 0.1, 0.0, 0.0, 0.0]'},)),
                                   r"row 1 inertia\[1\]: expected a number"),
    "inertia_not_pd": (table_text(rows=({"inertia": "[0.1, -0.1, 0.1, 0.0, 0.0, 0.0]"},)),
                       r"row 1 inertia: inertia is not positive definite"),
    "inertia_triangle": (table_text(rows=({"inertia": "[0.1, 0.1, 0.5, 0.0, 0.0, 0.0]"},)),
                         r"row 1 inertia: inertia violates the triangle inequality"),
    "mass_zero": (table_text(rows=({"mass": "0.0"},)), r"row 1 mass: mass must be > 0"),
    "limits_wrong_length": (table_text(rows=({"limits": "[1.0]"},)), r"row 1 limits: expected 2 numbers"),
    "limits_reversed": (table_text(rows=({"limits": "[1.0, -1.0]"},)), r"row 1 limits: lower limit"),
    "effort_negative": (table_text(rows=({"effort": "-3.0"},)), r"row 1 effort: must be > 0"),
    "rest_wrong_length": (table_text(extra="rest = [0.0, 0.0, 0.0]"), r"rest: expected 1 numbers, got 3"),
    "gravity_wrong_length": (table_text(extra="gravity = [0.0, -9.81]"), r"gravity: expected 3 numbers"),
    "ee_unknown_key": (table_text() + "[ee]\nposition = [0.0, 0.0, 0.1]\n", r"\[ee\]: unknown key\(s\) position"),
    "ee_quat_zero": (table_text() + "[ee]\nquat = [0.0, 0.0, 0.0, 0.0]\n", r"\[ee\].quat: quaternion has zero norm"),
    "duplicate_joint": (table_text(rows=({"joint": '"j"'}, {"joint": '"j"'})), r"row 2 joint: duplicate joint name 'j'"),
    "not_toml": ("convention = \n", r"not valid TOML"),
}


@pytest.mark.parametrize("case", sorted(BAD_TABLES))
def test_malformed_table_names_row_and_key(tmp_path, case):
    text, pattern = BAD_TABLES[case]
    p = tmp_path / ("bad_%s.dh.toml" % case)
    p.write_text(text)
    with pytest.raises(sources.ModelError, match=pattern) as e:
        sources.to_mjcf(p)
    assert str(p) in str(e.value)


def test_good_table_text_is_good(tmp_path):
    """The base of BAD_TABLES converts (so each bad case fails for its one reason)."""
    p = tmp_path / "good.dh.toml"
    p.write_text(table_text(rows=(None, None)))
    load_mj(tmp_path, sources.to_mjcf(p))


def test_convert_cli(tmp_path):
    out = tmp_path / "ur5e.xml"
    r = subprocess.run([sys.executable, "-m", "codegen.convert", str(UR5E), "--out", str(out)],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out.read_text().endswith(dh.to_mjcf(UR5E))
    bad = tmp_path / "bad.dh.toml"
    bad.write_text(BAD_TABLES["missing_key"][0])
    r = subprocess.run([sys.executable, "-m", "codegen.convert", str(bad), "-o", str(tmp_path / "x.xml")],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 1
    assert "row 2: missing key 'alpha'" in r.stderr and str(bad) in r.stderr
    assert not (tmp_path / "x.xml").exists()
    # a "--" in a path must not break the XML comment naming the command: codegen's
    # MJCF reader (ElementTree) is strict where MuJoCo's is not
    odd = tmp_path / "my--arm.dh.toml"
    odd.write_text(UR5E.read_text())
    text = convert.render(odd, tmp_path / "out--x.xml")
    ET.fromstring(text)
    load_mj(tmp_path, text, "odd.xml")
