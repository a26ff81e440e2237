"""bench_sliding: one Cartesian Sliding step (abr_control's defaults, kd = 160,
lamb = 30; EE position, target velocity and acceleration given), three ways,
in one run.

  <arm>_sliding_step_c       the C core (tools/bench/bench_sliding.c, bench_sliding_<arm>)
  <arm>_sliding_step_python  armctl.controllers.Sliding.generate (ctypes over the same C)
  <arm>_sliding_step_numpy   BASELINE, fixed here and never changed to move the
                             ratio: reference 2.3 in numpy with one call each of
                             arm.J("EE", q), arm.Tx("EE", q), arm.dJ("EE", q, dq),
                             arm.M(q), arm.C(q, dq), arm.g(q) (armctl.arms:
                             generated C through ctypes) and np.linalg.pinv(J)
                             (rcond 1e-15). It lives only here.

Prints `bench: NAME median_us=X p99_us=Y [vs=<arm>_sliding_step_numpy ratio=R]`,
R = numpy median / ours. Run by `make bench` (bench-sliding).
"""
import sys

import numpy as np

import benchpy

KD, LAMB, NSTATES = 160.0, 30.0, 64


def numpy_step(arm, q, dq, target, tv, ta, kd=KD, lamb=LAMB):
    """The fixed baseline: abr_control's Cartesian Sliding step in numpy (armctl's +g)."""
    J = arm.J("EE", q)[:3]
    xyz = arm.Tx("EE", q)
    dxyz = J @ dq
    J_inv = np.linalg.pinv(J, rcond=1e-15)
    dJ = arm.dJ("EE", q, dq)[:3]
    dq_r = J_inv @ (tv + lamb * (target - xyz))
    ddq_r = J_inv @ (ta + lamb * (tv - dxyz) - dJ @ dq_r)
    s = dq - dq_r
    M = arm.M(q)
    C = arm.C(q, dq)
    g = arm.g(q)
    return M @ ddq_r + C @ dq_r + g - kd * s


def states(arm, rng):
    out = []
    for _ in range(NSTATES):
        q, dq, qt = rng.uniform(-np.pi, np.pi, arm.ndof), rng.uniform(-1, 1, arm.ndof), rng.uniform(-np.pi, np.pi, arm.ndof)
        out.append((q, dq, arm.Tx("EE", qt), rng.uniform(-0.5, 0.5, 3), rng.uniform(-0.5, 0.5, 3)))
    return out


def main(arms):
    import armctl.arms
    import armctl.controllers as ac
    for name in arms:
        arm = armctl.arms.load(name)
        ctrl = ac.Sliding(arm, kd=KD, lamb=LAMB)
        benchpy.report(name, "sliding", lambda *s: numpy_step(arm, *s),
                       lambda s: ctrl.generate(s[0], s[1], s[2], target_velocity=s[3], target_acc=s[4]),
                       states(arm, np.random.default_rng(7)))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ["ur5", "jaco2"]))
