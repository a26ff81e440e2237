"""abr_control's force_osc_xy_integrated_error: a constant force pulls every
link (the plant's --external-force, 2 N along -y on each link's centre of
mass; abr_control adds 10 J^T [0 -9.81 0] per link, beyond this arm's
100 N.m motors). With kp 50 alone the hand settles off the target; with the
integral term (GAINS ki 1e-3) it reaches it. Bound: without ki at least 5 mm
short (the disturbance is real), with ki within 1 mm."""
from _run import run, settle

FORCE = (0.0, -2.0, 0.0)
X, Y = 1.5, 1.5


def body(c, arm):
    goal = [X, Y, 0.0]
    c.send_target(goal, ctrlr_dof="xy")
    without = settle(c, arm, goal, [0, 1], seconds=4.0)
    c.set_gains(ki=1e-3)
    with_ki = settle(c, arm, goal, [0, 1], seconds=8.0)
    return {"error_without_ki_m": without, "error_with_ki_m": with_ki,
            "final_error": with_ki if without >= 5e-3 else 1.0, "bound": 1e-3, "unit": "m"}


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xy_integrated_error", body,
                         plant_args=["--external-force", ",".join(str(f) for f in FORCE)]))
