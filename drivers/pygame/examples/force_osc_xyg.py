"""abr_control's force_osc_xyg: position [x y] and the hand's angle gamma about
the plane's normal (z), OSC with ctrlr_dof [x y g]."""
import numpy as np

from _run import run, settle


def body(c, arm):
    x, y, g = 1.2, 1.6, 1.0
    c.send_target([x, y, 0.0], abg=[0.0, 0.0, g], ctrlr_dof="xyg")
    err = settle(c, arm, [x, y, 0.0], [0, 1])
    s = c.state()
    R = arm.R("EE", s.q)
    gamma = float(np.arctan2(R[1, 0], R[0, 0]))
    eg = abs((gamma - g + np.pi) % (2 * np.pi) - np.pi)
    return {"final_error_m": err, "gamma_error_rad": eg, "ok": err < 1e-3 and eg < 1e-2}


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xyg", "threejoint", body))
