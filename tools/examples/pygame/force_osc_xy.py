"""abr_control's force_osc_xy: the three-link arm's hand to a few targets in
the plane (as clicks would set them), OSC on [x y] with Damping
(force_osc_xy.conf) in the null space, in the pygame plant.
Bound: every target reached within 1 mm."""
from _run import run, settle

TARGETS = [(1.5, 1.5), (-1.0, 2.0)]


def body(c, arm):
    errs = []
    for x, y in TARGETS:
        c.send_target([x, y, 0.0], ctrlr_dof="xy")
        errs.append(settle(c, arm, [x, y, 0.0], [0, 1]))
    return {"errors_m": errs, "final_error": max(errs), "bound": 1e-3, "unit": "m"}


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xy", body))
