"""The daemon's planned path, as far as the viewer can know it.

armctld publishes no path rows: STATUS carries only path_seq, path_step and
path_steps, INFO nothing of a path. So the viewer re-plans the PATH request
it sees on <PREFIX>_PATH with the same C planner the daemon runs
(armctl.path_planners over core/src/path.c) and indexes it with STATUS's
path_step. With an explicit start_position that is the daemon's path row for
row. With start_from_current the daemon starts from the controlled point it
measures when it accepts the request; the viewer takes that point from the
newest STATE it has when the request arrives (in lockstep the very same
state, since the plant does not step until the daemon answers; in realtime at
most a few ms of motion earlier). A PATH sent before the viewer subscribed is
unknown to it; the viewer then shows only STATUS's step count."""
import numpy as np

from armctl import msgs, transformations
from armctl.path_planners import PathPlanner, position_profiles as pp, velocity_profiles as vp

R = msgs.path_request_t


def profiles(r):
    """(position profile, velocity profile) of a path_request_t, as armctl.client built it."""
    n = int(r.n_sample_points)
    if r.pos_profile == R.POS_LINEAR:
        pos = pp.Linear(n_sample_points=n)
    elif r.pos_profile == R.POS_SIN_CURVE:
        pos = pp.SinCurve(axes=[a for a, on in zip("xyz", r.sin_axes) if on], cycles=list(r.sin_cycles),
                          n_sample_points=n)
    elif r.pos_profile == R.POS_ELLIPSE:
        pos = pp.Ellipse(horz_stretch=r.ellipse_stretch, plane="".join("xyz"[i] for i in r.ellipse_plane),
                         n_sample_points=n)
    elif r.pos_profile == R.POS_FROM_POINTS:
        k = int(r.points_n)
        pos = pp.FromPoints(np.array(r.points_t[:k]), np.array(r.points[:k]).T, n_sample_points=n)  # 3 x N
    else:
        raise ValueError(f"pos_profile {r.pos_profile}")
    if r.vel_profile == R.VEL_GAUSSIAN:
        vel = vp.Gaussian(dt=r.dt, acceleration=r.acceleration, n_sigma=r.gauss_n_sigma)
    elif r.vel_profile == R.VEL_LINEAR:
        vel = vp.Linear(dt=r.dt, acceleration=r.acceleration)
    else:
        raise ValueError(f"vel_profile {r.vel_profile}")
    return pos, vel


def plan(r, arm, q):
    """The rows' positions (n x 3) of the path the daemon plans for request r,
    starting (start_from_current) from the controlled point at joint angles q."""
    pos, vel = profiles(r)
    axes = msgs.EULER_AXES[r.euler_axes]
    frame = arm.ee_frame if r.ref_frame < 0 else arm.frames[r.ref_frame]
    o0 = o1 = None
    if r.orient_repr != R.ORIENT_NONE:
        # orientation changes the row timing only through max_angular_velocity
        quat = r.orient_repr == R.ORIENT_QUAT
        o1 = np.array(r.target_quat if quat else transformations.quaternion_from_euler(*r.target_euler, axes=axes))
        if r.start_from_current:
            o0 = arm.quaternion(frame, q)
        else:
            o0 = np.array(r.start_quat if quat else transformations.quaternion_from_euler(*r.start_euler, axes=axes))
    start = arm.Tx(frame, q, x=np.array(r.offset)) if r.start_from_current else np.array(r.start_position)
    p = PathPlanner(pos, vel, axes=axes)
    p.generate_path(start, np.array(r.target_position), r.max_velocity, start_orientation=o0,
                    target_orientation=o1, start_velocity=r.start_velocity,
                    target_velocity=r.target_velocity,
                    max_angular_velocity=r.max_angular_velocity or None)
    return p.position_path.copy()
