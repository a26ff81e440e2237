"""abr_control's force_osc_xy_avoid_joint_limits: OSC on [x y] of a
three-link arm whose joints are limited to [pi/5, pi/2]
(threejoint_limited.xml); AvoidJointLimits in the null space keeps every
joint inside while the hand goes to targets that the arm reaches within its
limits (each the hand of a pose inside them). The OSC alone takes joint 0
0.03 and 0.34 rad past its upper limit on the way to them; AvoidJointLimits'
hard wall alone (abr_control's default) still 0.01 and 0.18 rad; with its
gradient term, used here, 0 and 0.009 (in-process armctl.controllers with the
pygame plant, 3 s each, measured). Bound: every target within 1 mm, and no
joint ever beyond its limits by more than 0.02 rad (the daemon's HOLD would
come at 0.05)."""
import numpy as np

from _run import run, settle, track

TARGETS = [(-0.35, 3.04), (-0.72, 2.88)]


def body(c, arm):
    errs, over = [], [0.0]

    def each(s):
        q = np.asarray(s.q)
        over[0] = max(over[0], float(np.max(np.maximum(arm.q_min - q, q - arm.q_max))))
    for x, y in TARGETS:
        c.send_target([x, y, 0.0], ctrlr_dof="xy")
        track(c, arm, 3.0, each)
        errs.append(settle(c, arm, [x, y, 0.0], [0, 1]))
        each(c.state())
    return {"errors_m": errs, "max_beyond_limits_rad": over[0],
            "final_error": max(errs) if over[0] <= 0.02 else 1.0, "bound": 1e-3, "unit": "m"}


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xy_avoid_joint_limits", body))
