"""abr_control's force_osc_xyg: position [x y] and the hand's angle gamma about
the plane's normal (z), OSC with ctrlr_dof [x y g]; gamma changes in steps as
the arrow keys change it there. Bound: [x y] within 1 mm and gamma within
0.01 rad after each step (final_error: the position's, m)."""
import numpy as np

from _run import angle_error, hand_angle, run

X, Y = 1.2, 1.6
GAMMAS = [1.0, 0.6]


def settle_pose(c, arm, g, seconds=10.0):
    """(position error m, gamma error rad) once both are in bounds and the arm is still, or after
    `seconds` of simulated time."""
    s = c.state(timeout=2.0)
    t_end = s.utime / 1e6 + seconds
    while True:
        e = float(np.linalg.norm(arm.Tx("EE", s.q)[:2] - [X, Y]))
        eg = angle_error(hand_angle(arm, s.q), g)
        if (e < 1e-3 and eg < 1e-2 and abs(s.dq).max() < 1e-2) or s.utime / 1e6 >= t_end:
            return e, eg
        s = c.state(timeout=2.0)


def body(c, arm):
    errs, gerrs = [], []
    for g in GAMMAS:
        c.send_target([X, Y, 0.0], abg=[0.0, 0.0, g], ctrlr_dof="xyg")
        e, eg = settle_pose(c, arm, g)
        errs.append(e)
        gerrs.append(eg)
    ok = max(gerrs) < 1e-2
    return {"errors_m": errs, "gamma_errors_rad": gerrs, "final_error": max(errs) if ok else 1.0,
            "bound": 1e-3, "unit": "m"}


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xyg", body))
