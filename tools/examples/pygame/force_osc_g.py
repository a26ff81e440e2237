"""abr_control's force_osc_g: only the hand's angle gamma is controlled; the
arrow keys change the target angle there, a few steps of it here (the viewer
draws the target angle as a short line). Bound: gamma within 0.01 rad after
every step (final_error in rad)."""
from _run import angle_error, hand_angle, run

GAMMAS = [1.5, 0.0]


def settle_angle(c, arm, g, seconds=6.0, tol=1e-3):
    s = c.state(timeout=2.0)
    t_end = s.utime / 1e6 + seconds
    while True:
        err = angle_error(hand_angle(arm, s.q), g)
        if (err < tol and abs(s.dq).max() < 1e-2) or s.utime / 1e6 >= t_end:
            return err
        s = c.state(timeout=2.0)


def body(c, arm):
    errs = []
    for g in GAMMAS:
        c.send_target([0.0, 0.0, 0.0], abg=[0.0, 0.0, g], ctrlr_dof="g")
        errs.append(settle_angle(c, arm, g))
    return {"errors_rad": errs, "target_gamma": GAMMAS[-1], "final_error": max(errs), "bound": 1e-2, "unit": "rad"}


if __name__ == "__main__":
    raise SystemExit(run("force_osc_g", body))
