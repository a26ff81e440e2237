"""abr_control's force_osc_xy_ellipse_position_linear_velocity: the daemon
plans and follows PathPlanner(Ellipse(horz_stretch 0.5), LinearV(a=1)),
max_v 1: half an ellipse in the xy plane, bulging off the straight line.
Bound: the target within 1 mm, the hand never more than 2 cm off the planned
curve."""
from armctl.path_planners import position_profiles as pp, velocity_profiles as vp

from _run import path_example, run


def body(c, arm):
    return path_example(c, arm, [(2.5, 0.5)], 1.0, pp.Ellipse(horz_stretch=0.5, plane="xy"),
                        vp.Linear(dt=0.001, acceleration=1.0), 0.02)


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xy_ellipse_position_linear_velocity", body))
