"""abr_control's force_osc_xy_linear_position_gaussian_velocity: the daemon
plans and follows PathPlanner(Linear, Gaussian(a=2)), max_v 3 (the planner
lowers the cruise speed where the path is too short to reach it). Bound: the
target within 1 mm, the hand never more than 2 cm off the planned line."""
from armctl.path_planners import position_profiles as pp, velocity_profiles as vp

from _run import path_example, run


def body(c, arm):
    return path_example(c, arm, [(-1.0, 2.2)], 3.0, pp.Linear(),
                        vp.Gaussian(dt=0.001, acceleration=2.0), 0.02)


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xy_linear_position_gaussian_velocity", body))
