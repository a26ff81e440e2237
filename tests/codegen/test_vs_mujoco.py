"""Proof (issue 3): generated T, J, M, g and C·dq equal MuJoCo 2.2's own results.

For every shipped arm and for the random arms of randarm.py, at N_STATES
random states each (seeded), with the joints off the chain (the Jaco2's
fingers, the random arms' side branches) held at their reference qpos0 with
zero velocity so MuJoCo's arm sub-block equals codegen's lumped model:

- T of every frame against MuJoCo's xpos/xmat (body), xipos/ximat (COM),
  xanchor + body xmat (joint), site_xpos/site_xmat (site);
- J of every frame, at its origin and at a random offset point (frame
  coordinates), against mj_jac of that world point on the frame's body,
  columns = the chain's dofs; Tx at the same offset against the world point;
- M against mj_fullM's arm block minus dof_armature (armature is plant, not M);
- g against qfrc_bias at dq = 0; Cdq, Cv(q, dq, dq) and C(q, dq) dq against
  qfrc_bias(q, dq) - qfrc_bias(q, 0); Cv(q, dq, v) against C(q, dq) v (1e-12) for a random v.
- The arms: every shipped one, randarm seeds 0..6 (2..8 joints) and two long random
  arms of 12 and 16 joints (cgcases.BIG_RANDOM, the staged formulation; 100 states).

Tolerance: |ours - MuJoCo| <= TOL * scale, scale = max(|MuJoCo's array|, 1),
TOL = 1e-9. Where the model uses `fullinertia`, MuJoCo eigen-decomposes it
(iteratively, ~1e-9 accurate), so M, Cdq and the COM frames of such models
use TOL_FULL = 1e-8.
"""
import zlib

import numpy as np
import pytest

import cgcases as _cf  # this folder's shared helpers (conftest puts the folder on sys.path)


RANDOM_SEEDS, SHIPPED, Worst, expected_frames = _cf.RANDOM_SEEDS, _cf.SHIPPED, _cf.Worst, _cf.expected_frames
_arm_frames, _frame_index = _cf.arm_frames, _cf.frame_index

N_STATES = 1000
TOL = 1e-9
TOL_FULL = 1e-8

ARMS = list(SHIPPED) + ["rand%d" % s for s in RANDOM_SEEDS] + ["randn%d" % n for _, n in _cf.BIG_RANDOM]
N_STATES_BIG = 100   # the 12- and 16-joint arms: ~70 frames each, fewer states


@pytest.mark.parametrize("arm_id", ARMS)
def test_frames_cover_model(case_for, arm_id):
    """Every chain body, its COM, every chain joint and every chain site is a frame; EE exists."""
    case = case_for(arm_id)
    have = {(k, n) for _, k, n in _arm_frames(case)}
    want = expected_frames(case.mj, case.chain_bodies, case.chain_joints)
    missing = [w for w in want if w not in have]
    assert not missing, "%s: frames missing from the generated arm: %s" % (case.path, missing)
    assert "EE" in case.arm.frames
    assert case.arm.ndof == case.n
    jn = case.mj.names("joint")
    assert list(case.arm.joint_names) == [jn[j] for j in case.chain_joints]


@pytest.mark.parametrize("arm_id", ARMS)
def test_vs_mujoco(case_for, arm_id):
    case = case_for(arm_id)
    arm, mjm = case.arm, case.mj
    full = "fullinertia" in case.path.read_text()
    tol_dyn = TOL_FULL if full else TOL
    frames = _arm_frames(case)
    dofs = case.dofs
    index = [(fname, kind) + _frame_index(mjm, kind, mjname) for fname, kind, mjname in frames]
    rng = np.random.default_rng(zlib.crc32(arm_id.encode()))
    worst = Worst(arm_id)
    states = []
    for k in range(N_STATES_BIG if arm_id.startswith("randn") else N_STATES):
        q, dq = case.sample(rng)
        states.append((q, dq))
        where = (k, "")
        case.forward(q)
        arrays = {}
        for f in ("xpos", "xmat", "xipos", "ximat", "xanchor", "site_xpos", "site_xmat"):
            arrays[f] = mjm.field(f)
        Mref = mjm.fullM()[np.ix_(dofs, dofs)] - np.diag(case.armature)
        gref = mjm.qfrc_bias()[dofs]
        worst.add("M", arm.M(q), Mref, tol_dyn, where)
        worst.add("g", arm.g(q), gref, TOL, where)
        for fname, kind, pf, pi, rf, ri, b in index:
            p = arrays[pf][pi]
            R = arrays[rf][ri].reshape(3, 3)
            tol_f = TOL_FULL if (full and kind == "com") else TOL
            Tref = np.eye(4)
            Tref[:3, :3] = R
            Tref[:3, 3] = p
            worst.add("T[%s]" % fname, arm.T(fname, q), Tref, tol_f, where)
            worst.add("J[%s]" % fname, arm.J(fname, q), case.jac(b, p), TOL, where)
            x = rng.uniform(-0.2, 0.2, 3)
            px = p + R @ x
            worst.add("Tx[%s,x]" % fname, arm.Tx(fname, q, x=x), px, tol_f, (k, x))
            worst.add("J[%s,x]" % fname, arm.J(fname, q, x=x), case.jac(b, px), tol_f,
                      (k, x))
        case.forward(q, dq)
        cref = mjm.qfrc_bias()[dofs] - gref
        worst.add("Cdq", arm.Cdq(q, dq), cref, tol_dyn, where)
        worst.add("Cv(dq)", arm.Cv(q, dq, dq), cref, tol_dyn, where)
        if k % 10 == 0:     # C v for another v: the matrix is checked by C dq above and test_codegen_smoke
            v = rng.normal(size=case.n)
            C = arm.C(q, dq)
            worst.add("C dq", C @ dq, cref, tol_dyn, where)
            worst.add("Cv", arm.Cv(q, dq, v), C @ v, 1e-12, (k, "v"))
    worst.check(states)


@pytest.mark.parametrize("arm_id", ARMS)
def test_orientation_accessors(case_for, arm_id):
    """R is T's rotation and quaternion is [w x y z] with w >= 0 of the same rotation.

    This checks the convention, not the conversion's precision (that is the
    rotation module's test): 1e-10 on the rebuilt rotation matrix."""
    case = case_for(arm_id)
    rng = np.random.default_rng(7)
    for _ in range(20):
        q, _ = case.sample(rng)
        for fname, _, _ in _arm_frames(case):
            T = np.asarray(case.arm.T(fname, q))
            R = np.asarray(case.arm.R(fname, q))
            np.testing.assert_allclose(R, T[:3, :3], atol=1e-14, rtol=0)
            w, x, y, z = np.asarray(case.arm.quaternion(fname, q))
            assert w >= 0
            Rq = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                           [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                           [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
            np.testing.assert_allclose(Rq, R, atol=1e-10, rtol=0)


@pytest.mark.parametrize("arm_id", ARMS)
def test_descriptor_matches_model(case_for, arm_id):
    """Gravity, joint types, limits (rad/m), armature and damping in the descriptor are MuJoCo's."""
    case = case_for(arm_id)
    arm, mjm = case.arm, case.mj
    if hasattr(arm, "gravity"):
        np.testing.assert_allclose(arm.gravity, mjm.field("opt_gravity").ravel(), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(arm.armature, mjm.field("dof_armature").ravel()[case.dofs])
    np.testing.assert_array_equal(arm.damping, mjm.field("dof_damping").ravel()[case.dofs])
    assert [t == "slide" for t in arm.joint_types] == list(case.jtype == 2)
    rng_ = mjm.field("jnt_range")
    lim = mjm.field("jnt_limited").ravel()
    for i, j in enumerate(case.chain_joints):
        if lim[j] and hasattr(arm, "q_min"):
            assert arm.q_min[i] == pytest.approx(rng_[j, 0], abs=1e-12)
            assert arm.q_max[i] == pytest.approx(rng_[j, 1], abs=1e-12)
    # Torque limits from MuJoCo's compiled actuators, summed per joint: |force| <= max|forcerange|
    # if force-limited, and <= max|ctrlrange| |gain| |gear| for a fixed gain without bias (motor).
    act_j = {(int(t), int(tid)) for t, tid in zip(mjm.field("actuator_trntype").ravel(),
                                                   mjm.field("actuator_trnid")[:, 0])}
    tau = np.zeros(case.n)
    have = np.zeros(case.n, dtype=bool)
    for a in range(mjm.nu):
        if int(mjm.field("actuator_trntype")[a, 0]) != 0 or int(mjm.field("actuator_trnid")[a, 0]) not in \
                case.chain_joints:
            continue
        i = case.chain_joints.index(int(mjm.field("actuator_trnid")[a, 0]))
        t = np.inf
        if mjm.field("actuator_forcelimited")[a, 0]:
            t = np.abs(mjm.field("actuator_forcerange")[a]).max()
        if mjm.field("actuator_ctrllimited")[a, 0] and mjm.field("actuator_gaintype")[a, 0] == 0 \
                and mjm.field("actuator_biastype")[a, 0] == 0:
            t = min(t, np.abs(mjm.field("actuator_ctrlrange")[a]).max() * abs(mjm.field("actuator_gainprm")[a, 0])
                    * abs(mjm.field("actuator_gear")[a, 0]))
        tau[i] += t
        have[i] = True
    assert act_j  # every arm here has actuators
    np.testing.assert_allclose(arm.tau_max, np.where(have, tau, np.inf), rtol=1e-15, atol=0)
    # Rest posture: keyframe "rest", else "home", else the first key, else qpos0 (codegen/README.md)
    keys = mjm.names("key") if mjm.nkey else []
    if mjm.nkey:
        k = keys.index("rest") if "rest" in keys else keys.index("home") if "home" in keys else 0
        rest = mjm.field("key_qpos")[k]
    else:
        rest = case.qpos0
    np.testing.assert_allclose(arm.q_rest, rest[case.qadr], rtol=0, atol=1e-12)  # degrees -> rad: ulps


def test_random_arms_cover_every_form():
    """The random arm set uses every MJCF form the generator claims to support."""
    import randarm
    feats = set()
    for s in RANDOM_SEEDS:
        feats |= randarm.make_arm(s)[1]
    need = {"orient:" + f for f in randarm.ORIENT_FORMS}
    need |= {"inertial_orient:" + f for f in randarm.ORIENT_FORMS}
    need |= {"site_orient:" + f for f in randarm.ORIENT_FORMS}
    need |= {"angle:radian", "angle:degree", "angle:default", "inertia:diag", "inertia:full",
             "joint:slide", "joint:hinge", "joint:ref", "joint:class", "joint:class_slide", "joint:nested_class",
             "joint:range", "joint:explicit", "joint:default_type",
             "joint:childclass", "childclass", "side_branch", "welded_body", "gravity:custom",
             "multi_joint_body", "side_ball_joint"} | {"actuator:%d" % k for k in range(5)}
    assert not need - feats, need - feats
    assert len({s for s in feats if s.startswith("eulerseq:")}) >= 6
    assert len({s for s in feats if s.startswith("euler_with_eulerseq:")}) >= 6  # euler really read with them
    assert {"angle_used:degree", "angle_used:radian"} <= feats  # angles written in both units
    ndofs = {randarm._Arm(s).ndof for s in RANDOM_SEEDS}
    assert ndofs == set(range(2, 9))
    # deterministic
    assert randarm.make_arm(3)[0] == randarm.make_arm(3)[0]


@pytest.mark.parametrize("arm_id", ARMS)
def test_osc_terms_equal_separate_functions(case_for, arm_id):
    """The fused osc_terms gives the separate (MuJoCo-proven) T, J, M, g, Cdq, for every frame
    with and without an offset, at 100 states: 1e-12 * scale (the same maths, differently shared)."""
    case = case_for(arm_id)
    arm = case.arm
    rng = np.random.default_rng(zlib.crc32(("osc" + arm_id).encode()))
    worst = Worst(arm_id)
    states = []
    for k in range(100):
        q, dq = case.sample(rng)
        states.append((q, dq))
        M, g, c = arm.M(q), arm.g(q), arm.Cdq(q, dq)
        for f in arm.frames:
            x = rng.uniform(-0.2, 0.2, 3) if k % 2 else None
            T, J, Mf, gf, cf = arm.osc_terms(f, q, dq, x=x)
            # model.h says "T and J of frame/offset"; the generator returns the
            # frame's own T and applies the offset to J only. Pinned here so a
            # change is noticed (and model.h's comment made exact with it).
            worst.add("osc T", T, arm.T(f, q), 1e-12, (k, x))
            worst.add("osc J", J, arm.J(f, q, x=x), 1e-12, (k, x))
            worst.add("osc M", Mf, M, 1e-12, (k, x))
            worst.add("osc g", gf, g, 1e-12, (k, x))
            worst.add("osc Cdq", cf, c, 1e-12, (k, x))
    worst.check(states)
