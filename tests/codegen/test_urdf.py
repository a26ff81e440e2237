"""URDF (codegen/urdf.py) -> MJCF: checked against URDF semantics and MuJoCo 2.2.

References are independent of the converter (tests/codegen/urdf_dh_util.py
reads the URDF itself): forward kinematics T_child = T_parent . T_origin .
Motion(axis, q) with R(rpy) = Rz(y) Ry(p) Rx(r), and M and g from COM
Jacobians of the URDF's masses, inertial origins and tensors.
Tolerances: frames 1e-12 (absolute, arms of ~1 m); M and g 1e-12 relative to
max|M| / max|g| (measured worst: 8e-15, full inertias included, because the
converter hands MuJoCo principal axes instead of `fullinertia`).
"""
import pathlib
import subprocess
import sys
import tomllib

import numpy as np
import pytest

import mj22
import urdf_dh_util as U
from codegen import sources, urdf
from urdf_dh_util import load_mj

REPO = pathlib.Path(__file__).resolve().parents[2]
UR5E_URDF = REPO / "sim" / "models" / "ur5e.urdf"
UR5E_DH = REPO / "sim" / "models" / "ur5e.dh.toml"
NQ = 20


def check_against_mujoco(urdf_text, m, rng, gvec=(0, 0, -9.81), n_states=NQ):
    chain = U.urdf_chain(urdf_text)
    mov = U.moving(chain)
    n = len(mov)
    assert m.nq == n
    # MuJoCo's joint order must be the URDF's moving joints, depth first
    assert m.names("joint") == [chain[k]["joint"] for k in mov]
    bodies = [(L["mass"], L["com"], L["I"]) for L in chain]
    dofs_of = U.urdf_ancestors(chain)
    for _ in range(n_states):
        q = rng.uniform(-np.pi, np.pi, n)
        for i, k in enumerate(mov):
            if chain[k]["type"] == "prismatic":
                q[i] *= 0.2
        Ts, joints = U.urdf_fk(chain, q)
        m.forward(q)
        for L, T in zip(chain, Ts):
            if L["name"] == "EE":   # a link named EE is the site EE
                np.testing.assert_allclose(m.site_xpos("EE"), T[:3, 3], rtol=0, atol=1e-12)
                np.testing.assert_allclose(m.site_xmat("EE"), T[:3, :3], rtol=0, atol=1e-12)
                continue
            np.testing.assert_allclose(m.xpos(L["name"]), T[:3, 3], rtol=0, atol=1e-12)
            np.testing.assert_allclose(m.xmat(L["name"]), T[:3, :3], rtol=0, atol=1e-12)
        for (z, o, _), k in zip(joints, mov):
            np.testing.assert_allclose(m.xaxis(chain[k]["joint"]), z, rtol=0, atol=1e-12)
            np.testing.assert_allclose(m.xanchor(chain[k]["joint"]), o, rtol=0, atol=1e-12)
        U.assert_dynamics_match(m, Ts, bodies, joints, dofs_of, n, gvec)
    return chain


def test_ur5e_urdf_matches_urdf_semantics_in_mujoco(tmp_path):
    text = UR5E_URDF.read_text()
    m = load_mj(tmp_path, sources.to_mjcf(UR5E_URDF))
    check_against_mujoco(text, m, np.random.default_rng(2))
    assert m.id("body", "tool0") == int(m.field("site_bodyid")[m.id("site", "EE"), 0])


def test_ur5e_urdf_equals_ur5e_dh_table(tmp_path):
    """The two shipped UR5e descriptions are the same arm: same EE pose, M, g."""
    a = load_mj(tmp_path, sources.to_mjcf(UR5E_URDF), "u.xml")
    b = load_mj(tmp_path, sources.to_mjcf(UR5E_DH), "d.xml")
    rng = np.random.default_rng(4)
    for _ in range(NQ):
        q = rng.uniform(-np.pi, np.pi, 6)
        a.forward(q)
        b.forward(q)
        np.testing.assert_allclose(a.site_xpos("EE"), b.site_xpos("EE"), rtol=0, atol=1e-12)
        np.testing.assert_allclose(a.site_xmat("EE"), b.site_xmat("EE"), rtol=0, atol=1e-12)
        # URDF link i+1 has the origin of DH frame i
        for ul, dl in zip(["upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link"],
                          ["shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link"]):
            np.testing.assert_allclose(a.xpos(ul), b.xpos(dl), rtol=0, atol=1e-12)
        Mb = b.fullM()
        np.testing.assert_allclose(a.fullM(), Mb, rtol=0, atol=1e-12 * np.abs(Mb).max())
        gb = b.qfrc_bias()
        np.testing.assert_allclose(a.qfrc_bias(), gb, rtol=0, atol=1e-12 * np.abs(gb).max())
    t = tomllib.loads(UR5E_DH.read_text())
    for r in t["link"]:
        np.testing.assert_array_equal(a.jnt_range(r["joint"]), r["limits"])
        np.testing.assert_array_equal(a.actuator_ctrlrange(r["joint"]), [-r["effort"], r["effort"]])


@pytest.mark.parametrize("seed", range(8))
def test_random_urdf_matches_urdf_semantics_in_mujoco(tmp_path, seed):
    text, n = U.random_urdf(seed)
    p = tmp_path / ("rand%d.urdf" % seed)
    p.write_text(text)
    mjcf = sources.to_mjcf(p)
    assert mjcf == sources.to_mjcf(p)   # deterministic
    m = load_mj(tmp_path, mjcf)
    assert m.nq == n
    check_against_mujoco(text, m, np.random.default_rng(seed), n_states=8)
    assert m.body_mass("marker") == 0.0
    assert "EE" not in m.names("body")   # link EE became the site EE on the last link
    last = [L for L in U.urdf_chain(text) if L["name"] == "EE"][0]["parent"]
    assert m.names("body")[int(m.field("site_bodyid")[m.id("site", "EE"), 0])] == \
        U.urdf_chain(text)[last]["name"]


def test_limits_effort_velocity_dynamics_mapping(tmp_path):
    p = tmp_path / "lim.urdf"
    p.write_text("""<robot name="lim">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="c"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="rev" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 2"/>
    <limit lower="-1" upper="1.5" effort="12" velocity="2.5"/><dynamics damping="0.5" friction="0.25"/></joint>
  <joint name="cont" type="continuous"><parent link="a"/><child link="b"/><limit effort="7" velocity="4"/></joint>
  <joint name="pri" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="0.5"/></joint>
</robot>
""")
    text = sources.to_mjcf(p)
    m = load_mj(tmp_path, text)
    assert m.jnt_limited("rev") and not m.jnt_limited("cont") and m.jnt_limited("pri")
    np.testing.assert_array_equal(m.jnt_range("rev"), [-1, 1.5])
    np.testing.assert_array_equal(m.jnt_range("pri"), [-0.1, 0.2])
    np.testing.assert_array_equal(m.actuator_ctrlrange("rev"), [-12, 12])
    np.testing.assert_array_equal(m.actuator_ctrlrange("cont"), [-7, 7])
    np.testing.assert_array_equal(m.actuator_ctrlrange("pri"), [-100, 100])
    assert [int(x) for x in m.field("jnt_type").ravel()] == [3, 3, 2]   # hinge hinge slide
    np.testing.assert_array_equal(m.field("dof_damping").ravel(), [0.5, 0, 0])
    np.testing.assert_array_equal(m.field("dof_frictionloss").ravel(), [0.25, 0, 0])
    np.testing.assert_allclose(m.field("jnt_axis"), [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=0)
    for j, v in (("rev", 2.5), ("cont", 4), ("pri", 0.5)):
        assert '<numeric name="velocity_limit_%s" data="%s"/>' % (j, "%.17g" % v) in text
    # no <limit> on a continuous joint: unlimited, no torque limit
    p.write_text(p.read_text().replace('<limit effort="7" velocity="4"/>', ""))
    m = load_mj(tmp_path, sources.to_mjcf(p), "b.xml")
    assert not bool(m.field("actuator_ctrllimited")[m.id("actuator", "cont"), 0])


EE_BASE = """<robot name="ee">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="a"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  %s
</robot>
"""


def _fixed(name, parent="a"):
    return ('<link name="%s"/><joint name="%s_j" type="fixed"><parent link="%s"/><child link="%s"/>'
            '<origin xyz="0.1 0 0"/></joint>' % (name, name, parent, name))


@pytest.mark.parametrize("extra,ee", [
    ("", "a"),                                               # only leaf
    (_fixed("tool0") + _fixed("flange", "tool0"), "tool0"),  # a named EE link wins over depth
    (_fixed("tool0") + _fixed("EE"), "a"),                   # link EE (the site, on a) before tool0
    (_fixed("x") + _fixed("y", "x") + _fixed("z"), "y"),     # deepest leaf
])
def test_ee_rule(tmp_path, extra, ee):
    p = tmp_path / "ee.urdf"
    p.write_text(EE_BASE % extra)
    m = load_mj(tmp_path, sources.to_mjcf(p))
    assert m.names("body")[int(m.field("site_bodyid")[m.id("site", "EE"), 0])] == ee


def test_ee_explicit_link_and_ambiguous_leaves(tmp_path):
    p = tmp_path / "ee.urdf"
    p.write_text(EE_BASE % (_fixed("x") + _fixed("z")))
    with pytest.raises(sources.ModelError, match=r"EE: no link named EE/ee_link/tool0 and several "
                       r"deepest leaf links x, z"):
        sources.to_mjcf(p)
    m = load_mj(tmp_path, urdf.to_mjcf(p, ee="z"))
    assert m.names("body")[int(m.field("site_bodyid")[m.id("site", "EE"), 0])] == "z"
    with pytest.raises(sources.ModelError, match=r"EE: link 'nope' does not exist"):
        urdf.to_mjcf(p, ee="nope")


# ------------------------------------------------------------------ via the generator
def _arms():
    import armctl.arms   # a failing import must fail these tests, not skip them
    return armctl.arms


_same_dynamics = U.same_dynamics


def test_load_urdf_ur5e_equals_dh_arm_and_mujoco(tmp_path):
    """arms.load(ur5e.urdf): every link frame and J against MuJoCo on the converted MJCF, and
    T/J of EE, M, g, Cdq equal to arms.load(ur5e.dh.toml) (the same arm written as DH).
    (URDF vs its own equivalent .xml through the generator: the random-URDF test below;
    one UR5e generation less keeps this suite fast.)"""
    arms = _arms()
    a, c = arms.load(str(UR5E_URDF)), arms.load(str(UR5E_DH))
    assert a.ndof == c.ndof == 6
    np.testing.assert_array_equal(a.tau_max, c.tau_max)
    m = load_mj(tmp_path, sources.to_mjcf(UR5E_URDF))
    links = [L["name"] for L in U.urdf_chain(UR5E_URDF.read_text())]
    rng = np.random.default_rng(6)
    for _ in range(10):
        q = rng.uniform(-np.pi, np.pi, 6)
        dq = rng.normal(0, 2, 6)
        m.forward(q)
        for ln in links:
            T = a.T(ln, q)
            np.testing.assert_allclose(T[:3, 3], m.xpos(ln), rtol=0, atol=1e-10)
            np.testing.assert_allclose(T[:3, :3], m.xmat(ln), rtol=0, atol=1e-10)
            np.testing.assert_allclose(a.J(ln, q), m.jac(ln, m.xpos(ln)), rtol=0, atol=1e-10)
        M = m.fullM()
        np.testing.assert_allclose(a.M(q), M, rtol=0, atol=1e-10 * np.abs(M).max())
        g = m.qfrc_bias()
        np.testing.assert_allclose(a.g(q), g, rtol=0, atol=1e-10 * np.abs(g).max())
        m.forward(q, dq)
        cdq = m.qfrc_bias() - g
        np.testing.assert_allclose(a.Cdq(q, dq), cdq, rtol=0, atol=1e-10 * max(1.0, np.abs(cdq).max()))
        for fn, args in (("M", (q,)), ("g", (q,)), ("Cdq", (q, dq))):
            ra, rc = getattr(a, fn)(*args), getattr(c, fn)(*args)
            np.testing.assert_allclose(ra, rc, rtol=0, atol=1e-10 * max(1.0, np.abs(rc).max()))
        np.testing.assert_allclose(a.T("EE", q), c.T("EE", q), rtol=0, atol=1e-10)
        np.testing.assert_allclose(a.J("EE", q), c.J("EE", q), rtol=0, atol=1e-10)


@pytest.mark.parametrize("seed", [2])   # 4 dof with a fixed joint in the chain; generation is slow
def test_load_random_urdf_equals_load_equivalent_mjcf(tmp_path, seed):
    arms = _arms()
    text, n = U.random_urdf(seed)
    p = tmp_path / ("ru%d.urdf" % seed)
    p.write_text(text)
    x = tmp_path / ("ru%d.xml" % seed)
    x.write_text(sources.to_mjcf(p))
    _same_dynamics(arms.load(str(p)), arms.load(str(x)), n, np.random.default_rng(seed), ["EE", "l1"],
                   n_states=5)


# ------------------------------------------------------------------ malformed URDF
INERTIAL = '<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>'


def robot(links=("base", "a", "b"), joints=(), inertial=INERTIAL):
    out = ['<robot name="bad">']
    for ln in links:
        out.append('<link name="%s">%s</link>' % (ln, inertial if ln != "base" else ""))
    out += list(joints)
    out.append("</robot>")
    return "\n".join(out)


def rev(name, parent, child, extra="", attrs='type="revolute"'):
    return ('<joint name="%s" %s><parent link="%s"/><child link="%s"/>'
            '<limit lower="-1" upper="1" effort="5" velocity="1"/>%s</joint>' % (name, attrs, parent, child, extra))


GOOD_JOINTS = (rev("j1", "base", "a"), rev("j2", "a", "b"))

BAD_URDFS = {
    "mimic": (robot(joints=(rev("j1", "base", "a"), rev("j2", "a", "b", '<mimic joint="j1"/>'))),
              r"joint 'j2' <mimic>: mimic joints are not supported"),
    "floating": (robot(joints=(rev("j1", "base", "a", attrs='type="floating"'), rev("j2", "a", "b"))),
                 r"joint 'j1': floating joints are not supported"),
    "planar": (robot(joints=(rev("j1", "base", "a"), rev("j2", "a", "b", attrs='type="planar"'))),
               r"joint 'j2': planar joints are not supported"),
    "unknown_type": (robot(joints=(rev("j1", "base", "a", attrs='type="ball"'), rev("j2", "a", "b"))),
                     r"joint 'j1': unknown joint type 'ball'"),
    "two_parents": (robot(joints=GOOD_JOINTS + (rev("j3", "base", "b"),)),
                    r"joint 'j3': link 'b' already has parent joint 'j2': two parents"),
    "closed_loop_no_root": (robot(links=("a", "b"), joints=(rev("j1", "a", "b"), rev("j2", "b", "a"))),
                            r"<robot>: no root link: the joints form a closed loop"),
    "closed_loop_detached": (robot(links=("base", "a", "b", "c"),
                                   joints=(rev("j1", "base", "a"), rev("j2", "b", "c"), rev("j3", "c", "b"))),
                             r"link 'b': not connected to the root 'base'"),
    "multiple_roots": (robot(links=("base", "a", "b", "other"), joints=GOOD_JOINTS),
                       r"<robot>: multiple root links base, other"),
    "missing_parent_link": (robot(joints=(rev("j1", "nolink", "a"), rev("j2", "a", "b"))),
                            r"joint 'j1' <parent>: link 'nolink' does not exist"),
    "missing_child_link": (robot(joints=(rev("j1", "base", "a"), rev("j2", "a", "nolink"))),
                           r"joint 'j2' <child>: link 'nolink' does not exist"),
    "missing_child_element": (robot(joints=(rev("j1", "base", "a"),
                                            '<joint name="j2" type="fixed"><parent link="a"/></joint>')),
                              r"joint 'j2': missing <child>"),
    "malformed_origin_number": (robot(joints=(rev("j1", "base", "a", '<origin xyz="0 0.1x 0"/>'),
                                              rev("j2", "a", "b"))),
                                r"joint 'j1' <origin> xyz: malformed number '0.1x'"),
    "origin_wrong_count": (robot(joints=(rev("j1", "base", "a", '<origin rpy="0 0"/>'), rev("j2", "a", "b"))),
                           r"joint 'j1' <origin> rpy: expected 3 numbers"),
    "nan_number": (robot(joints=(rev("j1", "base", "a", '<axis xyz="0 nan 1"/>'), rev("j2", "a", "b"))),
                   r"joint 'j1' <axis> xyz: number 'nan' is not finite"),
    "zero_axis": (robot(joints=(rev("j1", "base", "a", '<axis xyz="0 0 0"/>'), rev("j2", "a", "b"))),
                  r"joint 'j1' <axis>: axis has zero length"),
    "missing_joint_type": (robot(joints=(rev("j1", "base", "a", attrs=""), rev("j2", "a", "b"))),
                           r"joint 'j1': missing required attribute 'type'"),
    "missing_joint_name": (robot(joints=(rev("j1", "base", "a").replace(' name="j1"', ""), rev("j2", "a", "b"))),
                           r"<joint>: missing required attribute 'name'"),
    "missing_link_name": (robot(joints=GOOD_JOINTS).replace('<link name="b">', "<link>"),
                          r"<link>: missing required attribute 'name'"),
    "missing_limit_effort": (robot(joints=(rev("j1", "base", "a").replace(' effort="5"', ""), rev("j2", "a", "b"))),
                             r"joint 'j1' <limit>: missing required attribute 'effort'"),
    "missing_limit_revolute": (robot(joints=(rev("j1", "base", "a").replace(
        '<limit lower="-1" upper="1" effort="5" velocity="1"/>', ""), rev("j2", "a", "b"))),
        r"joint 'j1': missing <limit>"),
    "limit_reversed": (robot(joints=(rev("j1", "base", "a").replace('lower="-1" upper="1"', 'lower="1" upper="-1"'),
                                     rev("j2", "a", "b"))),
                       r"joint 'j1' <limit>: lower 1.0 must be below upper -1.0"),
    "missing_mass_value": (robot(joints=GOOD_JOINTS, inertial=INERTIAL.replace(' value="1"', "")),
                           r"link 'a' <inertial> <mass>: missing required attribute 'value'"),
    "missing_inertia_element": (robot(joints=GOOD_JOINTS, inertial='<inertial><mass value="1"/></inertial>'),
                                r"link 'a' <inertial>: missing <inertia>"),
    "missing_inertia_attr": (robot(joints=GOOD_JOINTS, inertial=INERTIAL.replace(' iyz="0"', "")),
                             r"link 'a' <inertial> <inertia>: missing required attribute 'iyz'"),
    "malformed_mass": (robot(joints=GOOD_JOINTS, inertial=INERTIAL.replace('value="1"', 'value="one"')),
                       r"link 'a' <inertial> <mass> attribute 'value': malformed number 'one'"),
    "inertia_not_pd": (robot(joints=GOOD_JOINTS, inertial=INERTIAL.replace('iyy="0.1"', 'iyy="-0.1"')),
                       r"link 'a' <inertial> <inertia>: inertia is not positive definite"),
    "inertia_singular": (robot(joints=GOOD_JOINTS, inertial=INERTIAL.replace('ixy="0"', 'ixy="0.1"')),
                         r"link 'a' <inertial> <inertia>: inertia is not positive definite"),
    "inertia_triangle": (robot(joints=GOOD_JOINTS, inertial=INERTIAL.replace('izz="0.1"', 'izz="0.5"')),
                         r"link 'a' <inertial> <inertia>: inertia violates the triangle inequality"),
    "negative_mass": (robot(joints=GOOD_JOINTS, inertial=INERTIAL.replace('value="1"', 'value="-1"')),
                      r"link 'a' <inertial> <mass>: negative mass"),
    "massless_moving_link": (robot(links=("base", "a"), joints=(rev("j1", "base", "a"),), inertial=""),
                             r"link 'a': has no mass but moves on joint 'j1'"),
    "duplicate_link": (robot(links=("base", "a", "a"), joints=GOOD_JOINTS),
                       r"link 'a': duplicate link name"),
    "no_moving_joint": (robot(joints=(rev("j1", "base", "a", attrs='type="fixed"'),
                                      rev("j2", "a", "b", attrs='type="fixed"'))),
                        r"EE: no moving joint between the root link 'base' and the end-effector link 'b'"),
    "ee_link_moves": (robot(links=("base", "a", "EE"), joints=(rev("j1", "base", "a"), rev("j2", "a", "EE"))),
                      r"link 'EE': a link named EE becomes the EE site, so it must be a leaf on a fixed joint"),
    "ee_link_has_mass": (robot(links=("base", "a", "EE"), joints=(rev("j1", "base", "a"),
                               rev("j2", "a", "EE", attrs='type="fixed"'))),
                         r"link 'EE': a link named EE becomes the EE site, so it must be massless"),
    "not_xml": ('<robot name="x"><link name="a"></robot>', r"not well-formed XML"),
    "not_robot": ('<mujoco/>', r"<mujoco>: the root element must be <robot>"),
}


@pytest.mark.parametrize("case", sorted(BAD_URDFS))
def test_malformed_urdf_names_element(tmp_path, case):
    text, pattern = BAD_URDFS[case]
    p = tmp_path / ("bad_%s.urdf" % case)
    p.write_text(text)
    with pytest.raises(sources.ModelError, match=pattern) as e:
        sources.to_mjcf(p)
    assert str(p) in str(e.value)


def test_good_robot_text_is_good(tmp_path):
    """The base of BAD_URDFS converts (so each bad case fails for its one reason)."""
    p = tmp_path / "good.urdf"
    p.write_text(robot(joints=GOOD_JOINTS))
    load_mj(tmp_path, sources.to_mjcf(p))


def test_massless_link_carried_by_fixed_child_is_accepted(tmp_path):
    """A visual-only link on a moving joint is fine when a link fixed to it has mass (MuJoCo counts it)."""
    p = tmp_path / "carry.urdf"
    p.write_text(robot(links=("base",), joints=(
        '<link name="a"><visual><geometry><cylinder radius="0.05" length="0.2"/></geometry></visual></link>',
        '<link name="b">%s</link>' % INERTIAL, rev("j1", "base", "a"),
        '<joint name="f" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0"/></joint>')))
    m = load_mj(tmp_path, sources.to_mjcf(p))
    assert m.body_mass("a") == 0.0 and m.body_mass("b") == 1.0


def test_convert_cli_urdf_error(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text(BAD_URDFS["mimic"][0])
    r = subprocess.run([sys.executable, "-m", "codegen.convert", str(bad), "-o", str(tmp_path / "x.xml")],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 1
    assert "joint 'j2' <mimic>" in r.stderr


def test_ee_link_conflicts_with_explicit_ee(tmp_path):
    p = tmp_path / "ee.urdf"
    p.write_text(EE_BASE % (_fixed("EE") + _fixed("z")))
    with pytest.raises(sources.ModelError, match=r"EE: end-effector link 'z' given, but link 'EE' exists"):
        urdf.to_mjcf(p, ee="z")


def test_codegen_cli_accepts_urdf_and_dh(tmp_path):
    """`python -m codegen MODEL.urdf|.dh.toml` goes through to_mjcf (the codegen engineer's CLI)."""
    p = tmp_path / "small.dh.toml"
    p.write_text('convention = "modified"\n[[link]]\na = 0.0\nalpha = 0.0\nd = 0.0\ntheta = 0.0\n'
                 'mass = 1.0\ncom = [0.5, 0.0, 0.0]\ninertia = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]\n')
    u = tmp_path / "small.urdf"
    u.write_text(robot(links=("base", "a"), joints=(rev("j1", "base", "a"),)))
    for src, name in ((p, "small_dh"), (u, "small_urdf")):
        r = subprocess.run([sys.executable, "-m", "codegen", str(src), "--name", name, "--out",
                            str(tmp_path / name)], cwd=REPO, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        assert (tmp_path / name / (name + ".c")).exists()
    bad = tmp_path / "bad.urdf"
    bad.write_text(BAD_URDFS["planar"][0])
    r = subprocess.run([sys.executable, "-m", "codegen", str(bad), "--name", "bad", "--out", str(tmp_path / "b")],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode != 0 and "joint 'j2': planar joints are not supported" in r.stderr


def test_ee_link_through_cli_and_load(tmp_path):
    """`--ee LINK` / arms.load(ee=LINK) on a URDF puts the EE at that link: the chain
    (and q) stop there and the EE frame is that link's frame; a DH table refuses."""
    u = tmp_path / "three.urdf"
    u.write_text(robot(links=("base", "a", "b"), joints=(rev("j1", "base", "a"), rev("j2", "a", "b"))))
    r = subprocess.run([sys.executable, "-m", "codegen", str(u), "--name", "three_a", "--ee", "a",
                        "--out", str(tmp_path / "three_a")], cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "1 joints (j1)" in (tmp_path / "three_a" / "three_a.h").read_text()
    arms = _arms()
    full, at_a = arms.load(u), arms.load(u, ee="a")
    assert (full.ndof, at_a.ndof) == (2, 1) and at_a.ee_site == "EE"
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(-3, 3, 2)
        np.testing.assert_allclose(at_a.T("EE", q[:1]), full.T("a", q), rtol=0, atol=1e-14)
        np.testing.assert_allclose(at_a.J("EE", q[:1]), full.J("a", q)[:, :1], rtol=0, atol=1e-14)
    with pytest.raises(sources.ModelError, match="no_such_link"):
        arms.load(u, ee="no_such_link")
    d = tmp_path / "one.dh.toml"
    d.write_text('convention = "standard"\n[[link]]\na = 0.5\nalpha = 0.0\nd = 0.0\ntheta = 0.0\n'
                 'mass = 1.0\ncom = [0.25, 0.0, 0.0]\ninertia = [0.1, 0.1, 0.1, 0.0, 0.0, 0.0]\n')
    with pytest.raises(sources.ModelError, match="one end effector"):
        arms.load(d, ee="link1")


TWOJOINT_URDF = """<robot name="twojoint">
  <link name="world"/>
  <link name="link1"><inertial><origin xyz="1 0 0"/><mass value="1.98"/>
    <inertia ixx="2.56" ixy="0" ixz="0" iyy="2.56" iyz="0" izz="2.56"/></inertial></link>
  <link name="link2"><inertial><origin xyz="0.6 0 0"/><mass value="1.32"/>
    <inertia ixx="0.6336" ixy="0" ixz="0" iyy="0.6336" iyz="0" izz="0.6336"/></inertial></link>
  <link name="EE"/>
  <joint name="joint0" type="continuous"><parent link="world"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit effort="100" velocity="10"/></joint>
  <joint name="joint1" type="continuous"><parent link="link1"/><child link="link2"/><axis xyz="0 0 1"/>
    <origin xyz="2 0 0"/><limit effort="100" velocity="10"/></joint>
  <joint name="ee" type="fixed"><parent link="link2"/><child link="EE"/><origin xyz="1.2 0 0"/></joint>
</robot>
"""


def test_twojoint_as_urdf_matches_shipped_mjcf(tmp_path):
    """The shipped twojoint arm written as URDF (root link 'world', link EE) is sim/models/twojoint.xml."""
    p = tmp_path / "twojoint.urdf"
    p.write_text(TWOJOINT_URDF)
    a = load_mj(tmp_path, sources.to_mjcf(p))
    b = mj22.Model(str(REPO / "sim" / "models" / "twojoint.xml"))
    rng = np.random.default_rng(9)
    for _ in range(NQ):
        q, dq = rng.uniform(-np.pi, np.pi, 2), rng.normal(0, 2, 2)
        a.forward(q, dq)
        b.forward(q, dq)
        for body in ("link1", "link2"):
            np.testing.assert_allclose(a.xpos(body), b.xpos(body), rtol=0, atol=1e-12)
            np.testing.assert_allclose(a.xmat(body), b.xmat(body), rtol=0, atol=1e-12)
        np.testing.assert_allclose(a.site_xpos("EE"), b.site_xpos("EE"), rtol=0, atol=1e-12)
        np.testing.assert_allclose(a.fullM(), b.fullM(), rtol=0, atol=1e-12 * np.abs(b.fullM()).max())
        np.testing.assert_allclose(a.qfrc_bias(), b.qfrc_bias(), rtol=0, atol=1e-12)
    for act in ("joint0", "joint1"):
        np.testing.assert_array_equal(a.actuator_ctrlrange(act), b.actuator_ctrlrange(act))
