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
- g against qfrc_bias at dq = 0; Cdq against qfrc_bias(q, dq) - qfrc_bias(q, 0).

Tolerance: |ours - MuJoCo| <= TOL * scale, scale = max(|MuJoCo's array|, 1),
TOL = 1e-9. Where the model uses `fullinertia`, MuJoCo eigen-decomposes it
(iteratively, ~1e-9 accurate), so M, Cdq and the COM frames of such models
use TOL_FULL = 1e-8.
"""
import zlib

import numpy as np
import pytest

from conftest import RANDOM_SEEDS, SHIPPED, expected_frames, frame_target, scale

N_STATES = 1000
TOL = 1e-9
TOL_FULL = 1e-8

ARMS = list(SHIPPED) + ["rand%d" % s for s in RANDOM_SEEDS]


class Worst:
    """Collects (ours, MuJoCo) pairs per quantity; check() finds the worst relative error."""

    def __init__(self):
        self.pairs = {}

    def add(self, key, ours, ref, tol, where):
        self.pairs.setdefault(key, (tol, [], [], []))
        _, o, r, w = self.pairs[key]
        o.append(ours)
        r.append(ref)
        w.append(where)

    def check(self, states=None):
        """Fail listing every quantity over tolerance; `where` = (state index, offset or None)."""
        def fmt(w):
            k, extra = w
            if states is None:
                return "state %d" % k
            return "state %d (q; dq) %s offset %s" % (k, "; ".join(
                np.array2string(a, precision=17, separator=",") for a in states[k]), extra)
        bad = []
        for key, (tol, o, r, w) in sorted(self.pairs.items()):
            ours = np.array(o, dtype=float)
            ref = np.array(r, dtype=float)
            assert ours.shape == ref.shape, "%s: shape %s, MuJoCo %s" % (key, ours.shape[1:], ref.shape[1:])
            axes = tuple(range(1, ref.ndim))
            sc = np.maximum(1.0, np.max(np.abs(ref), axis=axes)) if axes else np.maximum(1.0, np.abs(ref))
            err = (np.max(np.abs(ours - ref), axis=axes) if axes else np.abs(ours - ref)) / sc
            err = np.where(np.isfinite(err), err, np.inf)
            i = int(np.argmax(err))
            if not err[i] <= tol:
                bad.append("%s: rel err %.3g > %.1g at %s" % (key, err[i], tol, fmt(w[i])))
        assert not bad, "\n".join(bad)


# Which MuJoCo arrays hold a frame of each kind: (position, rotation, id kind).
_REF_FIELDS = {"body": ("xpos", "xmat", "body"), "com": ("xipos", "ximat", "body"),
               "joint": ("xanchor", "xmat", "joint"), "site": ("site_xpos", "site_xmat", "site")}


def _frame_index(mjm, kind, name):
    """(position field, row, rotation field, row, body id) locating a frame in MuJoCo's data."""
    pf, rf, idkind = _REF_FIELDS[kind]
    i = mjm.id(idkind, name)
    if kind == "joint":
        b = int(mjm.field("jnt_bodyid")[i, 0])
        return pf, i, rf, b, b
    if kind == "site":
        b = int(mjm.field("site_bodyid")[i, 0])
        return pf, i, rf, i, b
    return pf, i, rf, i, i


def _arm_frames(case):
    """[(frame name, kind, MuJoCo name)] for every frame the arm exposes."""
    arm = case.arm
    kinds = getattr(arm, "frame_kinds", None)
    out = []
    for i, f in enumerate(arm.frames):
        kind, mjname = frame_target(f, None if kinds is None else kinds[i])
        out.append((f, kind, mjname))
    return out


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
    worst = Worst()
    states = []
    for k in range(N_STATES):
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
        worst.add("Cdq", arm.Cdq(q, dq), mjm.qfrc_bias()[dofs] - gref, tol_dyn, where)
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
    """Gravity, joint limits and types in the descriptor are MuJoCo's (ranges in rad/m)."""
    case = case_for(arm_id)
    arm, mjm = case.arm, case.mj
    if hasattr(arm, "gravity"):
        np.testing.assert_allclose(arm.gravity, mjm.field("opt_gravity").ravel(), rtol=0, atol=1e-12)
    rng_ = mjm.field("jnt_range")
    lim = mjm.field("jnt_limited").ravel()
    for i, j in enumerate(case.chain_joints):
        if lim[j] and hasattr(arm, "q_min"):
            assert arm.q_min[i] == pytest.approx(rng_[j, 0], abs=1e-12)
            assert arm.q_max[i] == pytest.approx(rng_[j, 1], abs=1e-12)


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
             "joint:slide", "joint:hinge", "joint:ref", "joint:class", "joint:class_slide",
             "joint:childclass", "childclass", "side_branch", "welded_body", "gravity:custom"}
    assert not need - feats, need - feats
    assert len({s for s in feats if s.startswith("eulerseq:")}) >= 6
    ndofs = {randarm._Arm(s).ndof for s in RANDOM_SEEDS}
    assert ndofs == set(range(2, 9))
    # deterministic
    assert randarm.make_arm(3)[0] == randarm.make_arm(3)[0]
