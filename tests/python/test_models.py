"""The shipped arm models (sim/models/*.xml) load in Debian's MuJoCo 2.2 and
say what their comment blocks say: chain, dof, EE, masses, limits, rest,
contacts, and kinematics against independent references (standard-DH FK in
numpy for the UR5; abr_control's published MuJoCo results for the Jaco2;
closed forms for the planar and one-joint arms).

Tolerances: 1e-12 where the reference is exact arithmetic on the same
numbers (round-off of a handful of products of O(1) values); abr_control
comparisons at the precision its numbers were published with (4 decimals).
"""
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import mj22

MODELS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "sim", "models")

PI = np.pi
ARMS = ["onejoint", "twojoint", "threejoint", "ur5", "jaco2"]

# Expected facts per arm: chain bodies (world -> EE body), arm joints,
# masses of chain bodies, torque limits, rest posture.
SPEC = {
    "onejoint": dict(bodies=["link1"], masses=[1.0], tau=[10], rest=[PI / 2]),
    "twojoint": dict(bodies=["link1", "link2"], masses=[1.98, 1.32], tau=[100, 100],
                     rest=[PI / 4] * 2),
    "threejoint": dict(bodies=["link1", "link2", "link3"], masses=[1.98, 1.32, 0.8],
                       tau=[100] * 3, rest=[PI / 4] * 3),
    "ur5": dict(bodies=["link%d" % i for i in range(1, 7)],
                masses=[3.7, 8.393, 2.275, 1.219, 1.219, 0.1879],
                tau=[150, 150, 150, 28, 28, 28],
                rest=[0, -PI / 2, PI / 2, -PI / 2, -PI / 2, 0]),
    "jaco2": dict(bodies=["base_link"] + ["link%d" % i for i in range(1, 7)],
                  masses=[1.226, 0.754, 1.010, 0.559, 0.417, 0.417, 0.727],
                  tau=[40, 80, 40, 20, 20, 20],
                  rest=[2.0, 3.14, 1.57, 4.71, 0.0, 3.04, 1.1, 0, 1.1, 0, 1.1, 0]),
}
for _s in SPEC.values():
    _s["joints"] = ["joint%d" % i for i in range(len(_s["tau"]))]

JACO2_FINGERS = ["joint_thumb", "joint_thumb_distal", "joint_index",
                 "joint_index_distal", "joint_pinky", "joint_pinky_distal"]


def path(arm):
    return os.path.join(MODELS_DIR, arm + ".xml")


_cache = {}


def model(arm):
    if arm not in _cache:
        _cache[arm] = mj22.Model(path(arm))
    return _cache[arm]


def random_q(m, rng):
    """Random qpos inside the joint ranges (limited) or in [-pi, pi) + qpos0."""
    q = m.field("qpos0").ravel().copy()
    lim = m.field("jnt_limited").ravel()
    rng_ = m.field("jnt_range")
    for j in range(m.njnt):
        a = m.qposadr(j)
        if lim[j]:
            q[a] = rng.uniform(rng_[j, 0], rng_[j, 1])
        else:
            q[a] = q[a] + rng.uniform(-PI, PI)
    return q


# ---------------------------------------------------------------- generic
@pytest.mark.parametrize("arm", ARMS)
def test_loads_without_warnings(arm):
    m = model(arm)
    assert m.warnings == ""
    m.forward(m.key_qpos("rest"))
    assert all(v == 0 for v in m.warning_counts().values()), m.warning_counts()


@pytest.mark.parametrize("arm", ARMS)
def test_file_rules(arm):
    """Primitive geoms only, no meshes/includes, explicit inertial on every body,
    inertia never inferred from geoms, radians."""
    root = ET.parse(path(arm)).getroot()
    assert root.find(".//mesh") is None and root.find(".//include") is None
    comp = root.find("compiler")
    assert comp.get("angle") == "radian" and comp.get("inertiafromgeom") == "false"
    for g in root.iter("geom"):
        assert g.get("type") in (None, "capsule", "cylinder", "box", "sphere", "plane")
    for b in root.iter("body"):
        assert b.find("inertial") is not None, b.get("name")
        assert b.find("inertial").get("mass") is not None, b.get("name")


@pytest.mark.parametrize("arm", ARMS)
def test_chain_and_dof(arm):
    m, s = model(arm), SPEC[arm]
    ee_body = int(m.field("site_bodyid")[m.id("site", "EE"), 0])
    names = m.names("body")
    assert [names[b] for b in m.chain(ee_body)] == s["bodies"]
    dofs = m.arm_dofs(ee_body)
    assert dofs == [m.dofadr(j) for j in s["joints"]] == list(range(len(s["joints"])))
    extra = JACO2_FINGERS if arm == "jaco2" else []
    assert m.names("joint") == s["joints"] + extra
    assert m.nq == m.nv == len(s["joints"]) + len(extra)
    assert set(m.field("jnt_type").ravel()) == {3}  # all hinges


@pytest.mark.parametrize("arm", ARMS)
def test_masses(arm):
    m, s = model(arm), SPEC[arm]
    for b, mass in zip(s["bodies"], s["masses"]):
        assert m.body_mass(b) == pytest.approx(mass, rel=1e-15, abs=0)


@pytest.mark.parametrize("arm", ARMS)
def test_torque_limits(arm):
    m, s = model(arm), SPEC[arm]
    assert all(m.field("actuator_ctrllimited").ravel() == 1)
    assert list(m.field("actuator_trntype").ravel()) == [0] * m.nu   # joint transmissions
    assert all(m.field("actuator_gear")[:, 0] == 1)
    acts = [m.actuator_joint(a) for a in range(m.nu)]
    assert acts[:len(s["joints"])] == s["joints"]
    for a, lim in enumerate(s["tau"]):
        assert list(m.actuator_ctrlrange(a)) == [-lim, lim]
    if arm == "jaco2":  # motors on the three proximal finger joints only
        assert acts[6:] == ["joint_thumb", "joint_index", "joint_pinky"]
    else:
        assert m.nu == len(s["joints"])


@pytest.mark.parametrize("arm", ARMS)
def test_rest_keyframe(arm):
    m, s = model(arm), SPEC[arm]
    assert m.names("key") == ["rest"]
    np.testing.assert_allclose(m.key_qpos("rest"), s["rest"], rtol=0, atol=1e-15)
    # the rest posture respects the joint ranges
    lim, r = m.field("jnt_limited").ravel(), m.field("jnt_range")
    q = m.key_qpos("rest")
    for j in range(m.njnt):
        if lim[j]:
            assert r[j, 0] <= q[m.qposadr(j)] <= r[j, 1]


@pytest.mark.parametrize("arm", ARMS)
def test_no_armature_damping_or_springs_on_arm(arm):
    m, s = model(arm), SPEC[arm]
    n = len(s["joints"])
    assert not m.field("dof_armature").any()
    assert not m.field("dof_damping")[:n].any()
    assert not m.field("jnt_stiffness")[:n].any()
    assert not m.field("dof_frictionloss").any()


@pytest.mark.parametrize("arm", ARMS)
def test_no_contacts(arm):
    """Contact policy: every geom is non-colliding (contype = conaffinity = 0),
    so there is never a contact, at rest or anywhere."""
    m = model(arm)
    assert not m.field("geom_contype").any() and not m.field("geom_conaffinity").any()
    rng = np.random.default_rng(1)
    for q in [m.key_qpos("rest")] + [random_q(m, rng) for _ in range(30)]:
        m.forward(q)
        assert m.ncon == 0, m.contacts()


@pytest.mark.parametrize("arm", ARMS)
def test_gravity_is_minus_z(arm):
    np.testing.assert_array_equal(model(arm).field("opt_gravity").ravel(), [0, 0, -9.81])


# ------------------------------------------------------ mj22 helper itself
@pytest.mark.parametrize("arm", ["threejoint", "ur5", "jaco2"])
def test_mj22_jacobian_matches_finite_difference(arm):
    """mj22.jac / jac_site agree with a central difference of site_xpos and of
    the site orientation (1e-7: O(h^2) truncation with h = 1e-5)."""
    m = model(arm)
    rng = np.random.default_rng(2)
    q = random_q(m, rng)
    m.forward(q)
    J = m.jac_site("EE")
    R0 = m.site_xmat("EE")
    h = 1e-5
    for k in range(m.nv):
        dq = np.zeros(m.nq)
        dq[k] = h
        p1, R1 = m.forward(q + dq).site_xpos("EE"), m.site_xmat("EE")
        p2, R2 = m.forward(q - dq).site_xpos("EE"), m.site_xmat("EE")
        np.testing.assert_allclose(J[:3, k], (p1 - p2) / (2 * h), atol=1e-7)
        W = (R1 - R2) / (2 * h) @ R0.T    # skew(omega)
        np.testing.assert_allclose(J[3:, k], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-7)
    m.forward(q)
    M = m.fullM()
    np.testing.assert_allclose(M, M.T, atol=0)
    assert np.all(np.linalg.eigvalsh(M) > 0)


# ------------------------------------------------------------- per arm
def test_onejoint():
    m = model("onejoint")
    for q in np.linspace(-PI, PI, 13):
        m.forward([q])
        np.testing.assert_allclose(m.site_xpos("EE"), [0.5 * np.cos(q), 0, 0.5 * np.sin(q)],
                                   atol=1e-15)
        # hold torque m g l_c cos q (qfrc_bias at dq = 0)
        assert m.qfrc_bias()[0] == pytest.approx(1.0 * 9.81 * 0.25 * np.cos(q), abs=1e-13)
        # M = I_yy(COM) + m l_c^2, I_yy of the stated solid cylinder (m 1 kg, r 0.025, l 0.5 m)
        i_yy = 1.0 * (3 * 0.025 ** 2 + 0.5 ** 2) / 12
        assert m.fullM()[0, 0] == pytest.approx(i_yy + 1.0 * 0.25 ** 2, abs=1e-15)


@pytest.mark.parametrize("arm,L,com,I", [
    ("twojoint", [2.0, 1.2], [1.0, 0.6], [2.56, 0.6336]),
    ("threejoint", [2.0, 1.2, 0.7], [1.0, 0.6, 0.35], [10, 10, 10]),
])
def test_planar(arm, L, com, I):
    m = model(arm)
    m.forward(np.zeros(m.nq))
    np.testing.assert_allclose(m.site_xpos("EE"), [sum(L), 0, 0], atol=1e-15)
    np.testing.assert_allclose(m.site_xmat("EE"), np.eye(3), atol=0)
    for b, c in zip(SPEC[arm]["bodies"], com):
        np.testing.assert_allclose(m.xipos(b), m.xpos(b) + [c, 0, 0], atol=1e-15)
    np.testing.assert_allclose(m.field("body_inertia")[1:, 2], I, rtol=1e-15)
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = rng.uniform(-PI, PI, m.nq)
        m.forward(q)
        # planar FK in closed form; every joint axis is world z
        th = np.cumsum(q)
        ee = [np.dot(L, np.cos(th)), np.dot(L, np.sin(th)), 0]
        np.testing.assert_allclose(m.site_xpos("EE"), ee, atol=1e-12)
        np.testing.assert_allclose(m.field("xaxis"), np.tile([0, 0, 1], (m.njnt, 1)), atol=1e-15)
        np.testing.assert_allclose(m.qfrc_bias(), 0, atol=1e-12)   # g == 0


UR5_D = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823]
UR5_A = [0, -0.425, -0.39225, 0, 0, 0]
UR5_ALPHA = [PI / 2, 0, 0, PI / 2, -PI / 2, 0]
UR5_COM = [(0, -0.02561, 0.00193), (0.2125, 0, 0.11336), (0.15, 0, 0.0265),
           (0, -0.0018, 0.01634), (0, 0.0018, 0.01634), (0, 0, -0.001159)]


def ur5_dh(q):
    """Standard-DH frames 0..6 (world <- frame i), Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    T, out = np.eye(4), [np.eye(4)]
    for th, d, a, al in zip(q, UR5_D, UR5_A, UR5_ALPHA):
        ct, st, ca, sa = np.cos(th), np.sin(th), np.cos(al), np.sin(al)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct],
                          [st, ct * ca, -ct * sa, a * st],
                          [0, sa, ca, d],
                          [0, 0, 0, 1]])
        out.append(T)
    return out


def test_ur5_equals_standard_dh():
    """Body linkI == DH frame I, EE site == DH frame 6 (flange), joint I-1's anchor
    == origin of DH frame I-1 with axis z_{I-1}, COMs == published COM in frame I."""
    m = model("ur5")
    rng = np.random.default_rng(4)
    for k in range(300):
        q = rng.uniform(-2 * PI, 2 * PI, 6) if k else np.zeros(6)
        m.forward(q)
        F = ur5_dh(q)
        for i in range(1, 7):
            b = "link%d" % i
            np.testing.assert_allclose(m.xpos(b), F[i][:3, 3], atol=1e-12)
            np.testing.assert_allclose(m.xmat(b), F[i][:3, :3], atol=1e-12)
            np.testing.assert_allclose(m.xanchor("joint%d" % (i - 1)), F[i - 1][:3, 3], atol=1e-12)
            np.testing.assert_allclose(m.xaxis("joint%d" % (i - 1)), F[i - 1][:3, 2], atol=1e-12)
            np.testing.assert_allclose(m.xipos(b), F[i][:3, :3] @ UR5_COM[i - 1] + F[i][:3, 3],
                                       atol=1e-12)
        np.testing.assert_allclose(m.site_xpos("EE"), F[6][:3, 3], atol=1e-12)
        np.testing.assert_allclose(m.site_xmat("EE"), F[6][:3, :3], atol=1e-12)


def test_ur5_joint_ranges():
    m = model("ur5")
    assert all(m.field("jnt_limited").ravel() == 1)
    np.testing.assert_array_equal(m.field("jnt_range"), np.tile([-2 * PI, 2 * PI], (6, 1)))


def jaco2_variant(tmp_path, ref314=False, fingers=True):
    """A copy of jaco2.xml with abr_control's ref = 3.14 and/or without the fingers."""
    tree = ET.parse(path("jaco2"))
    root = tree.getroot()
    for j in root.iter("joint"):
        if ref314 and j.get("ref") == "3.141592653589793":
            j.set("ref", "3.14")
    if not fingers:
        for b in root.iter("body"):
            for c in list(b):
                if c.tag == "body" and c.get("name", "").endswith("_proximal"):
                    b.remove(c)
        act = root.find("actuator")
        for a in list(act):
            if a.get("joint").startswith("joint_"):
                act.remove(a)
        key = root.find("keyframe/key")
        key.set("qpos", " ".join(key.get("qpos").split()[:6]))
    out = tmp_path / ("jaco2_%d_%d.xml" % (ref314, fingers))
    tree.write(str(out))
    return mj22.Model(str(out))


# abr_control.md §8.5 (MuJoCo jaco2.xml, fingers removed, 4 decimals)
ABR_EE_START = [0.1804, 0.4183, 0.6120]
ABR_QUAT_START = [0.1145, 0.1862, 0.6819, 0.6981]
ABR_EE_ZERO = [0.00065, 0.0641, 0.3210]
ABR_MDIAG_ZERO = [1.2545, 1.1075, 0.8648, 0.3809, 0.2095, 0.0250]
ABR_G_START = [0, 6.258, -6.258, 0.0076, 0.0005, 0.0053]   # abr sign: -qfrc_bias
START = [2.0, 3.14, 1.57, 4.71, 0.0, 3.04]


def test_jaco2_reproduces_abr_control_with_its_conventions(tmp_path):
    """With ref = 3.14 and no fingers (how §8.5's numbers were made) the model
    reproduces them to their published precision: 1e-4 for EE and quaternion,
    5e-5 for q = 0, 1e-4 relative on M's diagonal, 1e-3 N m on g."""
    m = jaco2_variant(tmp_path, ref314=True, fingers=False)
    assert m.warnings == ""
    m.forward(START)
    np.testing.assert_allclose(m.site_xpos("EE"), ABR_EE_START, atol=1e-4)
    np.testing.assert_allclose(m.xquat("link6"), ABR_QUAT_START, atol=1e-4)
    np.testing.assert_allclose(-m.qfrc_bias(), ABR_G_START, atol=1e-3)
    m.forward(np.zeros(6))
    np.testing.assert_allclose(m.site_xpos("EE"), ABR_EE_ZERO, atol=5e-5)
    np.testing.assert_allclose(np.diag(m.fullM()), ABR_MDIAG_ZERO, rtol=1e-4, atol=1e-4)


def test_jaco2_shipped(tmp_path):
    """The shipped file (ref = pi, fingers on): EE at START within 1.5 mm of
    §8.5 (the 0.0016 rad ref difference on joints 1 and 2 times the ~0.5 m
    lever arm is ~0.8 mm, plus 4-decimal rounding)."""
    m = model("jaco2")
    np.testing.assert_allclose(m.field("qpos0").ravel(),
                               [0, PI, PI, 0, 0, 0, 1.1, 0, 1.1, 0, 1.1, 0], atol=0)
    m.forward(m.key_qpos("rest"))
    ee = m.site_xpos("EE")
    np.testing.assert_allclose(ee, ABR_EE_START, atol=1.5e-3)
    # the as-written pose points straight up: every link origin on the z axis
    # (up to the small y offsets of the body positions), EE at the top
    m.forward(m.field("qpos0").ravel())
    assert m.site_xpos("EE")[2] == pytest.approx(0.157 + 0.1186 + 0.410 + 0.2072 + 2 * 0.0641 + 0.12,
                                                 abs=1e-12)
    # ref = pi exactly vs 3.14: same pose when q differs by the ref difference
    m314 = jaco2_variant(tmp_path, ref314=True)
    q = m.key_qpos("rest")
    m314.forward(q)
    q2 = q.copy()
    q2[1:3] += PI - 3.14
    m.forward(q2)
    np.testing.assert_allclose(m.site_xpos("EE"), m314.site_xpos("EE"), atol=1e-12)
    # joint 4's axis is the normalised (0, -1.9, -1.1) in link5
    ax = m.field("jnt_axis")[m.id("joint", "joint4")]
    np.testing.assert_allclose(ax, np.array([0, -1.9, -1.1]) / np.hypot(1.9, 1.1), atol=1e-15)


def test_jaco2_limits_and_fingers():
    m = model("jaco2")
    lim = dict(zip(m.names("joint"), m.field("jnt_limited").ravel()))
    assert [lim["joint%d" % i] for i in range(6)] == [0, 1, 1, 0, 0, 0]
    np.testing.assert_array_equal(m.jnt_range("joint1"), [0.872665, 5.41052])
    np.testing.assert_array_equal(m.jnt_range("joint2"), [0.331613, 5.95157])
    names = m.names("body")
    parent = {n: names[m.body_parent(n)] for n in names[1:]}
    for f in ("thumb", "index", "pinky"):
        assert parent[f + "_proximal"] == "link6"
        assert parent[f + "_distal"] == f + "_proximal"
        assert 0.005 <= m.body_mass(f + "_proximal") <= 0.03
        assert 0.005 <= m.body_mass(f + "_distal") <= 0.03
        np.testing.assert_array_equal(m.jnt_range("joint_" + f), [-0.2, 1.1])
        np.testing.assert_array_equal(m.jnt_range("joint_%s_distal" % f), [-0.4, 0.4])
    stiff = dict(zip(m.names("joint"), m.field("jnt_stiffness").ravel()))
    damp = dict(zip(m.names("joint"), m.field("dof_damping").ravel()))
    for j in JACO2_FINGERS:
        assert stiff[j] == 5
        assert damp[j] == (0.5 if j.endswith("distal") else 0.35)
    spring = m.field("qpos_spring").ravel()
    np.testing.assert_array_equal(spring[6:], [0, -0.4, 0, -0.4, 0, 0.4])
