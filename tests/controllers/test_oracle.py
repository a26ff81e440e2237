"""armctl.controllers (the C core) against oracle.py, an independent numpy
transcription of the reference's section 2, on seeded random states.

Per arm (threejoint, ur5, jaco2): 1000 OSC states drawing every option at
random (each ctrlr_dof subset the arm admits in turn, vmax on/off, ki with
ten consecutive calls and a reset, both orientation algorithms, zero and
non-zero target velocity, any frame with or without an offset, use_g/use_C,
no / each / both null-space controllers stacked in either order, singular
poses for the pinv branch), 300 Joint and 400 Floating states (all four
combinations). Agreement: max |u_C - u_oracle| <= 1e-12 max(1, |u|).

States whose branch is decided by rounding (|det Lambda^-1| within 1e-9
relative of 1e-3, or a singular value within 1e-6 relative of the rcond cut)
are not compared, since either answer would be right; they are counted and
must stay rare.

Conditioning: two correct inversions of Lambda^-1 differ by about
kappa eps, kappa its condition number over the singular values kept.
Random poses of a 6-DOF arm often come close to a singularity (kappa > 1e5
for 76 of the 1076 UR5 states drawn, 1 of 1001 Jaco2 states), where no two
implementations agree to 1e-12. So the OSC test draws states until 1000
with kappa <= 1e5 have been compared at 1e-12 (measured worst relative
difference over them: 1.5e-13 threejoint, 7.0e-13 ur5, 3.8e-13 jaco2);
the others are compared too, at max(1e-12, 1e-16 kappa), and counted.
"""
import itertools

import numpy as np

import armctl.controllers as ac
import oracle
from ctrlcases import ARMS, rand_q

N_OSC, N_JOINT, N_FLOAT = 1000, 300, 400
TOL = 1e-12


def _tol(u):
    return TOL * max(1.0, np.linalg.norm(u))


# singular poses per arm (elbow straight / wrist aligned): the pinv branch
SINGULAR = {"ur5": [(2, 0.0), (4, 0.0)], "jaco2": [(1, 0.0), (3, 0.0)], "threejoint": [(1, 0.0)]}


# and for Floating's 3-row (position) task space
SINGULAR_POS = {"ur5": {2: 0.0, 3: np.pi / 2, 4: 0.0}, "jaco2": {2: 0.0}, "threejoint": {}}


def subsets(n):
    return [list(s) for k in range(1, min(6, n) + 1)
            for s in itertools.product([False, True], repeat=6) if sum(s) == k]


KAPPA_STRICT = 1e5


def branch_info(arm, q, dof, ref_frame, off):
    """(ambiguous, kappa): whether the C and the oracle may legitimately take
    different branches here, and the condition number of Lambda^-1 over the
    singular values the branch keeps."""
    J = arm.J(ref_frame, q, x=off)[np.array(dof)]
    Mxi = J @ np.linalg.inv(oracle.mass(arm, q)) @ J.T
    d = abs(np.linalg.det(Mxi))
    s = np.linalg.svd(Mxi, compute_uv=False)
    if s[0] == 0:
        return False, 1.0
    if abs(d - 1e-3) <= 1e-9 * 1e-3:
        return True, np.inf
    if d < 1e-3:
        if np.any(np.abs(s / s[0] - 1e-4) < 1e-6 * 1e-4):
            return True, np.inf
        kept = s[s > 1e-4 * s[0]]
        return False, s[0] / kept[-1]
    return False, (s[0] / s[-1] if s[-1] > 0 else np.inf)


def ambiguous(arm, q, dof, ref_frame, off):
    return branch_info(arm, q, dof, ref_frame, off)[0]


def test_osc_matches_oracle(arm):
    rng = np.random.default_rng(1000 + ARMS.index(arm.name))
    n = arm.ndof
    subs = [s for s in subsets(n) if sum(s) <= n]
    stats = dict(strict=0, loose=0, pinv=0, inv=0, vmax_clip=0, ki=0, tv=0, off=0, frame=0, null=0,
                 skipped=0, alg1=0)
    seen_subsets = set()
    worst = 0.0
    i = -1
    while stats["strict"] < N_OSC:
        i += 1
        assert i < 3 * N_OSC, stats
        dof = subs[i % len(subs)]
        q = rand_q(rng, arm)
        if i % 7 == 3:
            j, v = SINGULAR[arm.name][(i // 7) % len(SINGULAR[arm.name])]
            q[j] = v
        dq = rng.normal(0, 0.7, n)
        target = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-np.pi, np.pi, 3)])
        kw = dict(kp=float(rng.uniform(1, 300)), ctrlr_dof=dof,
                  use_g=bool(rng.random() < 0.8), use_C=bool(rng.random() < 0.5),
                  orientation_algorithm=int(rng.random() < 0.5))
        if rng.random() < 0.5:
            kw["ko"] = float(rng.uniform(1, 300))
        if rng.random() < 0.3:
            kw["kv"] = float(rng.uniform(0, 40))
        if rng.random() < 0.4:
            kw["vmax"] = [float(rng.uniform(0.05, 1.0)), float(rng.uniform(0.05, 2.0))]
        ki = float(rng.uniform(0.01, 0.5)) if rng.random() < 0.2 else 0.0
        kw["ki"] = ki
        tv = rng.normal(0, 0.3, 6) if rng.random() < 0.5 else None
        ref = "EE" if rng.random() < 0.6 else arm.frames[rng.integers(len(arm.frames))]
        off = rng.normal(0, 0.1, 3) if rng.random() < 0.4 else None
        null_kind = rng.integers(5)  # none, damping, resting, damping+resting, resting+damping
        kvd = float(rng.uniform(0.5, 20))
        rest = [None if rng.random() < 0.3 else float(r) for r in rand_q(rng, arm)]
        kpr, kvr = float(rng.uniform(0.5, 20)), (None if rng.random() < 0.5 else float(rng.uniform(0, 10)))

        def nulls(mod):
            d = mod.Damping(arm, kvd)
            r = mod.RestingConfig(arm, rest, kp=kpr, kv=kvr)
            return [[], [d], [r], [d, r], [r, d]][null_kind]

        calls = 10 if ki else 1
        infos = [branch_info(arm, q + 1e-3 * k, dof, ref, off) for k in range(calls)]
        if any(a for a, _ in infos):
            stats["skipped"] += 1
            continue
        kappa = max(kp for _, kp in infos)
        strict = kappa <= KAPPA_STRICT
        rel = TOL if strict else max(TOL, 1e-16 * kappa)
        c = ac.OSC(arm, null_controllers=nulls(ac), **kw)
        o = oracle.OSC(arm, null_controllers=nulls(oracle), **kw)
        for k in range(calls):
            qk = q + 1e-3 * k
            uc = c.generate(qk, dq, target, target_velocity=tv, ref_frame=ref, xyz_offset=off)
            uo = o.generate(qk, dq, target, target_velocity=tv, ref_frame=ref, xyz_offset=off)
            scale = max(1.0, np.linalg.norm(uo))
            err = np.max(np.abs(uc - uo))
            if strict:
                worst = max(worst, err / scale)
            assert err <= rel * scale, (i, k, kappa, kw, ref, off, tv is None, null_kind, uc, uo)
            assert np.max(np.abs(c.training_signal - o.training_signal)) <= rel * scale
        if ki:
            stats["ki"] += 1
            c.reset_integrator()
            o.reset_integrator()
            uc = c.generate(q, dq, target, target_velocity=tv, ref_frame=ref, xyz_offset=off)
            uo = o.generate(q, dq, target, target_velocity=tv, ref_frame=ref, xyz_offset=off)
            assert np.max(np.abs(uc - uo)) <= rel * max(1.0, np.linalg.norm(uo))
        stats["strict" if strict else "loose"] += 1
        seen_subsets.add(tuple(dof))
        stats["pinv" if o.singular else "inv"] += 1
        stats["tv"] += tv is not None
        stats["off"] += off is not None
        stats["frame"] += ref != "EE"
        stats["null"] += null_kind > 0
        stats["alg1"] += kw["orientation_algorithm"]
        if "vmax" in kw:
            e = arm.Tx(ref, q, x=off) - target[:3]
            stats["vmax_clip"] += np.linalg.norm(e) > kw["vmax"][0] * o.kv / o.kp
    print(arm.name, stats, "worst relative (kappa <= 1e5)", worst)
    assert len(seen_subsets) == len(subs)
    assert stats["skipped"] <= N_OSC // 100
    for k in ("pinv", "inv", "vmax_clip", "ki", "tv", "off", "frame", "null", "alg1"):
        assert stats[k] >= 20, (k, stats)


def test_joint_matches_oracle(arm):
    rng = np.random.default_rng(2000 + ARMS.index(arm.name))
    n = arm.ndof
    for i in range(N_JOINT):
        q, dq = rand_q(rng, arm), rng.normal(0, 0.7, n)
        target = q + rng.uniform(-2 * np.pi, 2 * np.pi, n)  # exercises the wrap
        tv = rng.normal(0, 0.5, n) if i % 2 else None
        kw = dict(kp=float(rng.uniform(0.5, 400)), account_for_gravity=bool(i % 3))
        if i % 5:
            kw["kv"] = float(rng.uniform(0, 40))
        uc = ac.Joint(arm, **kw).generate(q, dq, target, target_velocity=tv)
        uo = oracle.Joint(arm, **kw).generate(q, dq, target, target_velocity=tv)
        assert np.max(np.abs(uc - uo)) <= _tol(uo), (i, kw)


def test_floating_matches_oracle(arm):
    rng = np.random.default_rng(3000 + ARMS.index(arm.name))
    n = arm.ndof
    branches = set()
    for i in range(N_FLOAT):
        q, dq = rand_q(rng, arm), rng.normal(0, 0.7, n)
        if i % 9 == 4:
            for j, v in SINGULAR_POS[arm.name].items():
                q[j] = v
        dynamic, task = bool(i & 1), bool(i & 2)
        if task and ambiguous(arm, q, [True, True, True, False, False, False], "EE", None):
            continue
        uc = ac.Floating(arm, dynamic=dynamic, task_space=task).generate(q, dq)
        o = oracle.Floating(arm, dynamic=dynamic, task_space=task)
        uo = o.generate(q, dq)
        assert np.max(np.abs(uc - uo)) <= _tol(uo), (i, dynamic, task)
        if task:
            branches.add(o.singular)
    # the planar threejoint cannot move its EE in z: Lambda^-1 is always singular
    assert branches == ({True} if arm.name == "threejoint" else {False, True}), branches
