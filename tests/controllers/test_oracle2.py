"""armctl.controllers' Sliding, AvoidJointLimits and AvoidObstacles (the C
core) against oracle2.py, an independent numpy transcription of the
reference's sections 2.3 and 2.5, on seeded random states of threejoint,
ur5 and jaco2. Agreement: max |u_C - u_oracle| <= 1e-12 max(1, |u|).

- Sliding, both modes, N_SLIDING states each: random gains, targets, scalar
  zero / scalar / vector target velocity and acceleration, any frame with or
  without an offset (Cartesian); s compared too.
- AvoidJointLimits, N_LIMITS states: every option drawn per state (limits
  given or the model's, None and NaN sides, max_torque scalar / vector /
  default, cross_zero, gradient), q inside, near and past the limits.
- AvoidObstacles, N_OBST states: 0, 1 or several (up to 16) obstacles
  placed near random link segments, inside and outside the threshold
  (both counted), random threshold / gain / maximum (clipping counted).
  Its torque is a sum of obstacle-segment terms that can cancel (near the
  rho floor each term is ~1e4 N m, the sum ~10): there the bound is 1e-12
  times the larger of |u| and |sum of |terms||.
- Both avoiders stacked in an OSC (oracle.OSC with oracle2's controllers).

Conditioning, as in test_oracle.py: Sliding applies pinv(J) (3 x n) twice;
two correct pseudo-inverses differ by about kappa(J) eps, so states with
kappa(J) > KAPPA_STRICT are compared at max(1e-12, 1e-16 kappa^2) and
counted (they must stay few). AvoidObstacles cuts singular values of a
3 x 3 matrix at 0.01 sigma_max: a state with one within 1e-6 relative of
the cut is decided by rounding and is not compared (counted; rare).
"""
import copy

import numpy as np
import pytest

import armctl.controllers as ac
import oracle
import oracle2
from ctrlcases import ARMS, rand_q

N_SLIDING, N_LIMITS, N_OBST, N_STACK = 400, 400, 300, 100
TOL = 1e-12
KAPPA_STRICT = 1e3


def close(uc, uo, rel=TOL):
    return np.max(np.abs(uc - uo)) <= rel * max(1.0, np.linalg.norm(uo))


def vel_arg(rng, k):
    """0 (abr_control's default), a scalar, or a vector of k."""
    r = rng.integers(3)
    return 0 if r == 0 else float(rng.normal()) if r == 1 else rng.normal(0, 0.5, k)


@pytest.mark.parametrize("cartesian", [True, False])
def test_sliding_matches_oracle(arm, cartesian):
    rng = np.random.default_rng(5000 + 10 * ARMS.index(arm.name) + cartesian)
    n = arm.ndof
    stats = dict(strict=0, loose=0, frame=0, off=0, tv=0, ta=0)
    worst = 0.0
    while stats["strict"] < N_SLIDING:
        q, dq = rand_q(rng, arm), rng.normal(0, 0.7, n)
        kw = dict(kd=float(rng.uniform(0, 300)), lamb=float(rng.uniform(0, 60)), cartesian=cartesian)
        k = 3 if cartesian else n
        target = rng.uniform(-1, 1, 3) if cartesian else q + rng.uniform(-1, 1, n)
        tv, ta = vel_arg(rng, k), vel_arg(rng, k)
        gen = dict(target_velocity=tv, target_acc=ta)
        kappa = 1.0
        if cartesian:
            ref = "EE" if rng.random() < 0.6 else arm.frames[rng.integers(len(arm.frames))]
            off = rng.normal(0, 0.1, 3) if rng.random() < 0.4 else None
            gen.update(ref_frame=ref, offset=off)
            sv = np.linalg.svd(arm.J(ref, q, x=off)[:3], compute_uv=False)
            kept = sv[sv > 1e-15 * sv[0]] if sv[0] > 0 else np.ones(1)
            kappa = kept[0] / kept[-1]
            stats["frame"] += ref != "EE"
            stats["off"] += off is not None
        stats["tv"] += np.ndim(tv) > 0 or tv != 0
        stats["ta"] += np.ndim(ta) > 0 or ta != 0
        strict = kappa <= KAPPA_STRICT
        rel = TOL if strict else max(TOL, 1e-16 * kappa ** 2)
        c, o = ac.Sliding(arm, **kw), oracle2.Sliding(arm, **kw)
        uc, uo = c.generate(q, dq, target, **gen), o.generate(q, dq, target, **gen)
        assert close(uc, uo, rel), (kw, gen, kappa, uc, uo)
        assert close(c.s, o.s, rel), (kw, gen, c.s, o.s)
        if strict:
            worst = max(worst, np.max(np.abs(uc - uo)) / max(1.0, np.linalg.norm(uo)))
        stats["strict" if strict else "loose"] += 1
    print(arm.name, "cartesian" if cartesian else "joint", stats, "worst relative", worst)
    assert stats["loose"] <= N_SLIDING // 4, stats
    for key in (("frame", "off") if cartesian else ()) + ("tv", "ta"):
        assert stats[key] >= 20, (key, stats)


def random_limits(rng, arm):
    n = arm.ndof
    kw = {}
    if rng.random() < 0.8:
        lo = rng.uniform(-2.5, 0.5, n)
        hi = lo + rng.uniform(0.2, 3.0, n)
        lo, hi = list(lo), list(hi)
        for i in range(n):
            r = rng.random()
            if r < 0.15:
                lo[i] = None
            elif r < 0.3:
                hi[i] = np.nan
        kw["min_joint_angles"], kw["max_joint_angles"] = lo, hi
    r = rng.integers(3)
    if r == 1:
        kw["max_torque"] = float(rng.uniform(0.5, 200))
    elif r == 2:
        kw["max_torque"] = list(rng.uniform(0.5, 200, n))
    if rng.random() < 0.5:
        kw["cross_zero"] = list(rng.random(n) < 0.4)
        if "min_joint_angles" in kw:  # a wrapping range: "lo" is the upper end of the low part
            for i in np.flatnonzero(kw["cross_zero"]):
                a, b = kw["min_joint_angles"][i], kw["max_joint_angles"][i]
                if a is not None and not np.isnan(b) and a > b:
                    kw["min_joint_angles"][i], kw["max_joint_angles"][i] = b, a
    if rng.random() < 0.6:
        kw["gradient"] = list(rng.random(n) < 0.6)
    return kw


def test_avoid_joint_limits_matches_oracle(arm):
    rng = np.random.default_rng(6000 + ARMS.index(arm.name))
    n = arm.ndof
    seen = dict(wall=0, gradient=0, cross_zero=0, nan=0, default=0, zero=0)
    for i in range(N_LIMITS):
        kw = random_limits(rng, arm)
        given = copy.deepcopy(kw)
        c, o = ac.AvoidJointLimits(arm, **kw), oracle2.AvoidJointLimits(arm, **kw)
        assert repr(kw) == repr(given)  # the caller's lists are never modified (abr_control shifts them)
        for _ in range(4):
            q = rng.uniform(-3.5, 3.5, n)
            uc, uo = c.generate(q, np.zeros(n)), o.generate(q)
            assert close(uc, uo), (i, kw, q, uc, uo)
            walls = (q < o.min) | (q > o.max)
            seen["wall"] += bool(np.any(walls & (uo != 0)))
            seen["gradient"] += bool(np.any(o.gradient & (uo != 0)))
            seen["cross_zero"] += bool(np.any(o.cross_zero & (uo != 0)))
            seen["zero"] += bool(np.all(uo == 0))
        seen["nan"] += bool(np.any(o.no_min | o.no_max))
        seen["default"] += "min_joint_angles" not in kw
    print(arm.name, seen)
    for k, v in seen.items():
        assert v >= 20, (k, seen)


def near_segment_obstacles(rng, arm, q, count):
    frames = [j + ":anchor" for j in arm.joint_names] + [arm.ee_frame]
    ob = []
    for _ in range(count):
        i = rng.integers(arm.ndof)
        p1, p2 = arm.Tx(frames[i], q), arm.Tx(frames[i + 1], q)
        c = p1 + rng.uniform(-0.2, 1.2) * (p2 - p1) + rng.normal(0, 0.12, 3)
        ob.append(list(c) + [float(rng.uniform(0, 0.08))])
    return ob


def obstacle_ambiguous(arm, q, ob, thr):
    """Whether some active segment's 3 x 3 Lambda^-1 has a singular value within 1e-6 of the cut."""
    o = oracle2.AvoidObstacles(arm, ob, threshold=thr)
    M = oracle.mass(arm, q)
    for v in o.obstacles:
        for ii in range(arm.ndof):
            p1, p2 = arm.Tx(o.frames[ii], q), arm.Tx(o.frames[ii + 1], q)
            d = p2 - p1
            den = d @ d
            t = np.clip((v[:3] - p1) @ d / den if den > 0 else 0.0, 0, 1)
            c = p1 + t * d
            rho = max(np.linalg.norm(v[:3] - c) - v[3], thr / 50)
            if rho >= thr:
                continue
            T = arm.T(o.frames[ii], q)
            J = arm.J(o.frames[ii], q, x=T[:3, :3].T @ (c - T[:3, 3]))[:3]
            s = np.linalg.svd(J @ np.linalg.inv(M) @ J.T, compute_uv=False)
            if s[0] > 0 and np.any(np.abs(s / s[0] - 0.01) < 1e-6 * 0.01):
                return True
    return False


def test_avoid_obstacles_matches_oracle(arm):
    rng = np.random.default_rng(7000 + ARMS.index(arm.name))
    n = arm.ndof
    seen = dict(none=0, one=0, several=0, inside=0, outside=0, clipped=0, skipped=0, set=0)
    for i in range(N_OBST):
        q = rand_q(rng, arm)
        count = [0, 1, int(rng.integers(2, 17))][i % 3]
        ob = near_segment_obstacles(rng, arm, q, count)
        kw = dict(threshold=float(rng.uniform(0.05, 0.4)), gain=float(rng.uniform(0.2, 5)),
                  maximum=float(rng.choice([500.0, rng.uniform(1, 50)])))
        if count and obstacle_ambiguous(arm, q, ob, kw["threshold"]):
            seen["skipped"] += 1
            continue
        if i % 5 == 4:  # through set_obstacles
            c, o = ac.AvoidObstacles(arm, **kw), oracle2.AvoidObstacles(arm, **kw)
            c.set_obstacles(ob)
            o.set_obstacles(ob if ob else np.zeros((0, 4)))
            seen["set"] += 1
        else:
            c, o = ac.AvoidObstacles(arm, ob or None, **kw), oracle2.AvoidObstacles(arm, ob or None, **kw)
        uc, uo = c.generate(q), o.generate(q)
        # relative to the larger of |u| and the summed terms (u can cancel to much less than them)
        assert np.max(np.abs(uc - uo)) <= TOL * max(1.0, np.linalg.norm(uo), np.linalg.norm(o.term_scale)), \
            (i, count, kw, uc, uo)
        seen[["none", "one", "several"][min(count, 2)]] += 1
        if count:
            seen["inside" if np.any(uo != 0) else "outside"] += 1
            seen["clipped"] += bool(np.any(np.abs(uo) == kw["maximum"]))
    print(arm.name, seen)
    assert seen["skipped"] <= N_OBST // 50, seen
    for k in ("none", "one", "several", "inside", "outside", "clipped", "set"):
        assert seen[k] >= 10, (k, seen)


def test_avoiders_in_osc_match_oracle(arm):
    rng = np.random.default_rng(8000 + ARMS.index(arm.name))
    n = arm.ndof
    dof = [True, True, False, False, False, False] if n == 3 else [True, True, True, False, False, False]
    compared = 0
    for i in range(N_STACK):
        q, dq = rand_q(rng, arm), rng.normal(0, 0.5, n)
        target = np.r_[rng.uniform(-0.5, 0.5, 3), 0, 0, 0]
        lim = random_limits(rng, arm)
        ob = near_segment_obstacles(rng, arm, q, 3)
        if obstacle_ambiguous(arm, q, ob, 0.2) or oracle_ambiguous_lambda(arm, q, dof):
            continue
        kp = float(rng.uniform(10, 200))
        c = ac.OSC(arm, kp=kp, ctrlr_dof=dof, null_controllers=[
            ac.AvoidJointLimits(arm, **lim), ac.AvoidObstacles(arm, ob), ac.Damping(arm, 2.0)])
        nulls = [oracle2.AvoidJointLimits(arm, **lim), oracle2.AvoidObstacles(arm, ob), oracle.Damping(arm, 2.0)]
        o = oracle.OSC(arm, kp=kp, ctrlr_dof=dof, null_controllers=nulls)
        uc, uo = c.generate(q, dq, target), o.generate(q, dq, target)
        scale = max(1.0, np.linalg.norm(uo), np.linalg.norm(nulls[1].term_scale))
        assert np.max(np.abs(uc - uo)) <= TOL * scale, (i, uc, uo)
        compared += 1
    assert compared >= N_STACK * 0.8


def oracle_ambiguous_lambda(arm, q, dof):
    J = arm.J("EE", q)[np.array(dof)]
    Mxi = J @ np.linalg.inv(oracle.mass(arm, q)) @ J.T
    d = abs(np.linalg.det(Mxi))
    return abs(d - 1e-3) <= 1e-9 * 1e-3 or d < 1e-3
