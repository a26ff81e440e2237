"""Proof (issue 4): the generated dJ and Christoffel C are right.

For every shipped arm and every random arm (conftest.RANDOM_SEEDS), at
N_STATES seeded random states, off-chain joints at qpos0 and at rest:

- dJ of every frame, at its origin and at a random offset point, equals the
  central difference of our J along dq, (J(q + h dq) - J(q - h dq)) / 2h,
  h = 1e-6: |err| <= 1e-6 * scale (scale = max(|reference|, 1));
- J q'' + dJ dq equals the frame's acceleration from MuJoCo for a random
  q'', checked two independent ways: (a) mj_objectAcceleration after
  mj_rnePostConstraint with qacc = q'' (body, COM and site frames; MuJoCo's
  cacc starts from -gravity at the world, so gravity is added back to the
  linear part), and (b) for every frame and offset point, the central
  difference in time of the MuJoCo velocity mj_jac(q(t)) q'(t) along
  q(t) = q + dq t + q'' t^2 / 2 (h = 1e-6); both to 1e-6 * scale;
- C dq = Cdq to 1e-10 * scale;
- dM/dt - 2C is skew-symmetric to 1e-9 * scale (scale = max(|dM/dt|, |C|, 1)),
  dM/dt by the 4th-order central difference of M along dq with step
  h = 1e-3 / max(|dq|, 1). (A 2-point difference at h = 1e-6 is limited by
  rounding to ~eps |M| / h, 2e-9 for twojoint, which is above 1e-9; the
  4th-order one has truncation ~h^4 and rounding ~1e-13 here.)
- C is linear in dq: C(q, a dq1 + b dq2) = a C(q, dq1) + b C(q, dq2), 1e-10.
"""
import ctypes
import zlib

import numpy as np
import pytest

import cgcases as _cf  # this folder's shared helpers (conftest puts the folder on sys.path)


RANDOM_SEEDS, SHIPPED, Worst, arm_frames, frame_index = (_cf.RANDOM_SEEDS, _cf.SHIPPED, _cf.Worst,
                                                      _cf.arm_frames, _cf.frame_index)

N_STATES = 200
H = 1e-6
H_M = 1e-3   # step of the 4th-order difference for dM/dt (see module docstring)
TOL_FD = 1e-6
TOL_SKEW = 1e-9
TOL_EXACT = 1e-10
ARMS = list(SHIPPED) + ["rand%d" % s for s in RANDOM_SEEDS]
_OBJ = {"body": 2, "com": 1, "site": 6}   # mjOBJ_XBODY (xpos frame), mjOBJ_BODY (inertial frame), mjOBJ_SITE


def _need_derivs(arm):
    if not getattr(arm, "has_derivatives", True):
        pytest.fail("%s was generated without dJ/C" % arm.name)


class _Acc:
    """MuJoCo's own frame acceleration: qacc given, mj_rnePostConstraint, mj_objectAcceleration."""

    def __init__(self, case):
        mjm = case.mj
        self.case = case
        self.lib = mjm._mj
        self.lib.mj_rnePostConstraint.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        self.lib.mj_objectAcceleration.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int,
                                                   ctypes.POINTER(ctypes.c_double), ctypes.c_int]
        self.res = np.zeros(6)
        self.grav = mjm.field("opt_gravity").ravel()

    def set(self, q, dq, ddq):
        c = self.case
        c.forward(q, dq)
        qacc = np.zeros(c.mj.nv)
        qacc[c.dofs] = ddq
        c.mj._set("qacc", qacc)
        self.lib.mj_rnePostConstraint(c.mj._m, c.mj._d)

    def frame(self, kind, obj_id):
        """[v'; w'] (world axes) of a body/COM/site frame origin, classical acceleration, gravity removed."""
        self.lib.mj_objectAcceleration(self.case.mj._m, self.case.mj._d, _OBJ[kind], obj_id,
                                       self.res.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), 0)
        # res = [rot; lin]; cacc carries -gravity from the world body
        return np.concatenate([self.res[3:] + self.grav, self.res[:3]])


@pytest.mark.parametrize("arm_id", ARMS)
def test_dJ(case_for, arm_id):
    case = case_for(arm_id)
    arm, mjm = case.arm, case.mj
    _need_derivs(arm)
    frames = arm_frames(case)
    index = [(f, kind, mjname) + frame_index(mjm, kind, mjname) for f, kind, mjname in frames]
    acc = _Acc(case)
    rng = np.random.default_rng(zlib.crc32(("dJ" + arm_id).encode()))
    worst = Worst(arm_id)
    states = []
    for k in range(N_STATES):
        q, dq = case.sample(rng)
        ddq = rng.normal(0.0, 3.0, case.n)
        states.append((q, dq, ddq))
        offsets = {f: rng.uniform(-0.2, 0.2, 3) for f, _, _ in frames}
        # MuJoCo velocities of every frame point at q(+-h) along the trajectory
        vel = {}
        for sgn in (1.0, -1.0):
            t = sgn * H
            qt = q + dq * t + 0.5 * ddq * t * t
            dqt = dq + ddq * t
            case.forward(qt)
            arrays = {fld: mjm.field(fld) for fld in ("xpos", "xmat", "xipos", "ximat", "xanchor",
                                                      "site_xpos", "site_xmat")}
            for f, kind, mjname, pf, pi, rf, ri, b in index:
                p = arrays[pf][pi]
                R = arrays[rf][ri].reshape(3, 3)
                vel[(f, 0, sgn)] = case.jac(b, p) @ dqt
                vel[(f, 1, sgn)] = case.jac(b, p + R @ offsets[f]) @ dqt
        acc.set(q, dq, ddq)
        for f, kind, mjname, pf, pi, rf, ri, b in index:
            x = offsets[f]
            origin = None
            for which, xx in ((0, None), (1, x)):
                J = arm.J(f, q, x=xx)
                dJ = arm.dJ(f, q, dq, x=xx)
                if which == 0:
                    origin = (J, dJ)
                fd = (arm.J(f, q + H * dq, x=xx) - arm.J(f, q - H * dq, x=xx)) / (2 * H)
                worst.add("dJ-vs-FD(J)[%s%s]" % (f, ",x" if which else ""), dJ, fd, TOL_FD, (k, xx))
                a_ours = J @ ddq + dJ @ dq
                a_fd = (vel[(f, which, 1.0)] - vel[(f, which, -1.0)]) / (2 * H)
                worst.add("Jddq+dJdq-vs-FD(MuJoCo v)[%s%s]" % (f, ",x" if which else ""), a_ours, a_fd, TOL_FD,
                          (k, xx))
            if kind in _OBJ:
                a_mj = acc.frame(kind, mjm.id("site" if kind == "site" else "body", mjname))
                worst.add("Jddq+dJdq-vs-mj_objectAcceleration[%s]" % f, origin[0] @ ddq + origin[1] @ dq,
                          a_mj, TOL_FD, (k, None))
    worst.check(states)


@pytest.mark.parametrize("arm_id", ARMS)
def test_C(case_for, arm_id):
    case = case_for(arm_id)
    arm = case.arm
    _need_derivs(arm)
    rng = np.random.default_rng(zlib.crc32(("C" + arm_id).encode()))
    worst = Worst(arm_id)
    states = []
    for k in range(N_STATES):
        q, dq = case.sample(rng)
        _, dq2 = case.sample(rng)
        a, b = rng.normal(size=2)
        states.append((q, dq, dq2))
        C = arm.C(q, dq)
        worst.add("C dq = Cdq", C @ dq, arm.Cdq(q, dq), TOL_EXACT, (k, None))
        h = H_M / max(1.0, np.abs(dq).max())
        Mdot = (-arm.M(q + 2 * h * dq) + 8 * arm.M(q + h * dq) - 8 * arm.M(q - h * dq)
                + arm.M(q - 2 * h * dq)) / (12 * h)
        S = Mdot - 2 * C
        # skew-symmetry: S + S^T = 0, measured against the scale of Mdot and C
        sc = max(1.0, np.abs(Mdot).max(), np.abs(C).max())
        worst.add("Mdot - 2C skew", (S + S.T) / sc, np.zeros_like(S), TOL_SKEW, (k, None))
        worst.add("C linear in dq", arm.C(q, a * dq + b * dq2), a * C + b * arm.C(q, dq2), TOL_EXACT, (k, (a, b)))
    worst.check(states)
