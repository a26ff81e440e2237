"""bench_osc: one OSC step (6-DOF control of the EE, kp = 100, one Damping
null-space controller, singular branch not taken), three ways, in one run.

  <arm>_osc_step_c       the C core (tools/bench/bench_osc.c, bench_osc_<arm>)
  <arm>_osc_step_python  armctl.controllers.OSC.generate (ctypes over the same C)
  <arm>_osc_step_numpy   BASELINE, fixed by issue 10 and never changed to move
                         the ratio: one call each of arm.J("EE", q), arm.M(q),
                         arm.g(q), arm.Tx("EE", q), arm.quaternion("EE", q)
                         (armctl.arms: generated C through ctypes);
                         Minv = inv(M), Mx_inv = J Minv J^T, det then inv (or
                         pinv(rcond=1e-4) below 1e-3); reference 2.1's error
                         and gain terms; Jbar = Minv J^T Mx, N = I - J^T Jbar^T,
                         u += N (-kv M dq). It lives only here.

Prints `bench: NAME median_us=X p99_us=Y [vs=<arm>_osc_step_numpy ratio=R]`,
R = numpy median / ours. Run by `make bench` (bench-osc).
"""
import sys

import numpy as np

import benchpy

KP, KVD, NSTATES = 100.0, 10.0, 64


def _qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def _quat_rxyz(a, b, c):
    """quaternion_from_euler(a, b, c, 'rxyz') = qx(a) qy(b) qz(c)."""
    ca, sa, cb, sb, cc, sc = np.cos(a / 2), np.sin(a / 2), np.cos(b / 2), np.sin(b / 2), np.cos(c / 2), np.sin(c / 2)
    return _qmul(_qmul([ca, sa, 0, 0], [cb, 0, sb, 0]), [cc, 0, 0, sc])


def numpy_step(arm, q, dq, target, kp=KP, kvd=KVD):
    """The fixed baseline: abr_control's OSC step (6 DOF, Damping null controller) in numpy."""
    ko = kp
    kv = np.sqrt(kp + ko)
    J = arm.J("EE", q)
    M = arm.M(q)
    g = arm.g(q)
    x = arm.Tx("EE", q)
    qe = arm.quaternion("EE", q)
    Minv = np.linalg.inv(M)
    Mx_inv = J @ Minv @ J.T
    if abs(np.linalg.det(Mx_inv)) >= 1e-3:
        Mx = np.linalg.inv(Mx_inv)
    else:
        Mx = np.linalg.pinv(Mx_inv, rcond=1e-4)
    e = np.zeros(6)
    e[:3] = x - target[:3]
    qd = _quat_rxyz(*target[3:])
    qd /= np.linalg.norm(qd)
    qr = _qmul(qd, qe * np.array([1, -1, -1, -1]))
    e[3:] = -np.sign(qr[0]) * qr[1:]
    e *= np.array([kp] * 3 + [ko] * 3)
    u = -kv * (M @ dq)
    u -= J.T @ (Mx @ e)
    u += g  # armctl's +g (abr_control: u -= its g)
    Jbar = Minv @ J.T @ Mx
    N = np.eye(arm.ndof) - J.T @ Jbar.T
    u += N @ (-kvd * (M @ dq))
    return u


def states(arm, rng):
    """NSTATES (q, dq, target) of the regular branch (|det Lambda^-1| >= 1e-3)."""
    out = []
    while len(out) < NSTATES:
        q, dq, qt = rng.uniform(-np.pi, np.pi, arm.ndof), rng.uniform(-1, 1, arm.ndof), rng.uniform(-np.pi, np.pi, arm.ndof)
        J = arm.J("EE", q)
        if abs(np.linalg.det(J @ np.linalg.inv(arm.M(q)) @ J.T)) < 1e-3:
            continue
        from armctl import transformations
        target = np.r_[arm.Tx("EE", qt), transformations.euler_from_matrix(arm.R("EE", qt), "rxyz")]
        out.append((q, dq, target))
    return out


def main(arms):
    import armctl.arms
    import armctl.controllers as ac
    for name in arms:
        arm = armctl.arms.load(name)
        ctrl = ac.OSC(arm, kp=KP, ctrlr_dof=[True] * 6, null_controllers=[ac.Damping(arm, KVD)])
        benchpy.report(name, "osc", lambda *s: numpy_step(arm, *s), lambda s: ctrl.generate(*s),
                       states(arm, np.random.default_rng(7)))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["ur5", "jaco2"]))
