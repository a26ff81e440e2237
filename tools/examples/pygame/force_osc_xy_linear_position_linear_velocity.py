"""abr_control's force_osc_xy_linear_position_linear_velocity: the daemon
plans and follows PathPlanner(Linear, LinearV(a=1)), max_v 1, to one target
and then the next (abr_control changes the target every n steps). The viewer
draws the planned line and the daemon's current row. Bound: each target within
1 mm, the hand never more than 2 cm off the planned line."""
from armctl.path_planners import position_profiles as pp, velocity_profiles as vp

from _run import path_example, run


def body(c, arm):
    return path_example(c, arm, [(1.0, 2.5), (2.5, 0.5)], 1.0, pp.Linear(),
                        vp.Linear(dt=0.001, acceleration=1.0), 0.02)


if __name__ == "__main__":
    raise SystemExit(run("force_osc_xy_linear_position_linear_velocity", body))
