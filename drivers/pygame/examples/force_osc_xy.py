"""abr_control's force_osc_xy: the three-link arm's hand to a few targets in
the plane, OSC on [x y] (the daemon), in the pygame plant."""
from _run import run, settle

TARGETS = [(1.5, 1.5), (-1.0, 2.0), (2.0, -0.5)]


def body(c, arm):
    errs = []
    for x, y in TARGETS:
        c.send_target([x, y, 0.0], ctrlr_dof="xy")
        errs.append(settle(c, arm, [x, y, 0.0], [0, 1]))
    return {"errors_m": errs, "final_error_m": errs[-1], "ok": max(errs) < 1e-3}


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xy", "threejoint", body))
