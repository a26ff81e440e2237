"""abr_control's force_sliding_xy: sliding control to targets in the plane
(Cartesian mode: a position TARGET, ctrlr_dof xyz; z is the plane's normal,
where the planar arm cannot move and the target keeps z = 0). Bound: every
target within 1 mm."""
from _run import run, settle

TARGETS = [(1.5, 1.5), (-1.0, 2.0)]


def body(c, arm):
    errs = []
    for x, y in TARGETS:
        c.send_target([x, y, 0.0], ctrlr_dof="xyz")
        errs.append(settle(c, arm, [x, y, 0.0], [0, 1], seconds=8.0))
    return {"errors_m": errs, "final_error": max(errs), "bound": 1e-3, "unit": "m"}


if __name__ == "__main__":
    raise SystemExit(run("force_sliding_xy", body))
