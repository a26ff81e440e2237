"""Path planning over the C core: abr_control's PathPlanner API.

    from armctl.path_planners import PathPlanner
    from armctl.path_planners import position_profiles as pp, velocity_profiles as vp
    planner = PathPlanner(pp.Linear(), vp.Gaussian(dt=0.001, acceleration=1))
    path = planner.generate_path([0, 0, 0], [0.3, -0.2, 0.4], max_velocity=1)

Differences from abr_control (all computed in core/src/path.c):
  * the last row is exactly the target at exactly target_velocity;
  * the cruise speed of a short path is solved for, not searched in
    0.1 m/s steps (`chosen_max_velocity` says what was chosen);
  * velocity is the analytic path velocity and columns 9..11 of a 12-column
    path are the true world-frame angular velocity omega (Euler-angle rates,
    abr_control's meaning, with `angular_velocity="euler_rates"`);
  * same start and target position with different orientations is a pure
    re-orientation: the speeds are then read as rad/s;
  * optional angular speed limit `max_angular_velocity` (rad/s, None or 0 =
    no limit, abr_control's behaviour). The orientation is SLERPed on the
    arc-length fraction, so omega = (theta / L) * speed for a turn theta over
    a path of length L: 90 degrees over 1 mm peaks at ~55 rad/s. With the
    limit the cruise speed is at most max_angular_velocity * L / theta, so
    |omega| <= max_angular_velocity everywhere (for a pure re-orientation it
    caps max_velocity, both in rad/s); start/target speeds above that lowered
    cruise limit raise ValueError naming start_velocity/target_velocity.
    A limit that does not bind leaves the path bit-identical;
  * orientations are Euler angles under `axes` (3 values) or quaternions
    [w, x, y, z] (4 values);
  * time_to_converge is the time of the last row (abr_control: n_timesteps*dt);
  * bad input raises ValueError naming the argument; every accepted value is
    bounded (core/include/armctl/path.h ARMCTL_PATH_MAX_*: positions 1e6 m,
    speeds 1e4 m/s or rad/s, acceleration in [1e-6, 1e6], shapes 1e4), and
    a value outside its bound raises ValueError "<name>: ARMCTL_ERANGE ...";
  * the whole path is materialised (generate_path returns it), so a plan of
    more than `max_rows` rows (default MAX_ROWS = 2_000_000, i.e. 2000 s at
    dt = 1 ms, 192 MB at 12 columns) raises ValueError("path: ... rows")
    before anything is allocated; pass PathPlanner(..., max_rows=N) for
    longer plans, or stream from C (armctl_path_next / armctl_path_sample
    allocate nothing). The planner keeps its previous plan on that error;
  * a Callback position profile whose step raises makes the call that ran it
    raise: ValueError("step: ...") for an Exception, KeyboardInterrupt and
    SystemExit unchanged;
  * next_at_n(n) refuses a negative n (abr_control's path[n] would return
    row n from the end: n = -1 is the target, a jump for a counter that
    went wrong).
"""
import ctypes
import operator
import os

import numpy as np

from . import _cpath
from .. import transformations

__all__ = ["PathPlanner"]


def _vec(x, name, n=(3,)):
    try:
        a = np.array(x, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be numbers, got {x!r}") from None
    if a.size not in n:
        raise ValueError(f"{name}: need {' or '.join(map(str, n))} values, got {a.size}")
    return a


_num = _cpath.num


MAX_ROWS = 2_000_000


def _max_rows(n):
    try:
        n = operator.index(n)
    except TypeError:
        raise ValueError(f"max_rows: must be an integer, got {n!r}") from None
    if n < 1:
        raise ValueError(f"max_rows: must be >= 1, got {n}")
    return n


class PathPlanner:
    """Velocity-limited path from a position profile and a velocity profile.

    max_rows caps the rows of a plan (and of its velocity ramps), which are
    all allocated: see the module docstring."""

    def __init__(self, pos_profile, vel_profile, axes="rxyz", verbose=False,
                 angular_velocity="omega", max_rows=MAX_ROWS):
        if not hasattr(pos_profile, "_c") or not hasattr(pos_profile, "n_sample_points"):
            raise ValueError(f"pos_profile: not an armctl position profile: {pos_profile!r}")
        if not hasattr(vel_profile, "_c") or not hasattr(vel_profile, "dt"):
            raise ValueError(f"vel_profile: not an armctl velocity profile: {vel_profile!r}")
        if angular_velocity not in ("omega", "euler_rates"):
            raise ValueError(f"angular_velocity: 'omega' or 'euler_rates', got {angular_velocity!r}")
        # the C parses the code with its length, so "rxyz\0junk" is refused here
        # rather than read as "rxyz" by armctl_path_init's C string
        transformations._axes_id(axes)
        self.max_rows = _max_rows(max_rows)
        L = _cpath.lib()
        self.pos_profile, self.vel_profile = pos_profile, vel_profile
        self.axes, self.verbose, self.angular_velocity = axes, verbose, angular_velocity
        self.n_sample_points = pos_profile.n_sample_points
        self.dt = vel_profile.dt
        self._p = _cpath.block(L.armctl_path_sizeof())
        self._mem = _cpath.block(L.armctl_path_worksize(_cpath.addr(pos_profile._c)))
        rc = L.armctl_path_init(_cpath.addr(self._p), _cpath.addr(pos_profile._c),
                                _cpath.addr(vel_profile._c), axes.encode(),
                                _cpath.addr(self._mem), ctypes.sizeof(self._mem))
        _cpath.check(rc, L.armctl_path_err_arg(_cpath.addr(self._p)), "pos_profile")
        self.target_counter = 0
        self.n = 0
        self.path = None
        self.n_timesteps = 0
        self.time_to_converge = 0.0
        self.chosen_max_velocity = None

    # ---- planning -------------------------------------------------------
    def generate_path(self, start_position, target_position, max_velocity,
                      start_orientation=None, target_orientation=None,
                      start_velocity=0, target_velocity=0, plot=False,
                      max_angular_velocity=None):
        """Plan and return the path: n_timesteps x 6 [pos, vel] or x 12
        [pos, vel, euler(axes), omega] when orientations are given.
        max_angular_velocity (rad/s, None or 0 = no limit) bounds |omega| by
        lowering the cruise speed (see the module docstring)."""
        L = _cpath.lib()
        req = _cpath.Request()
        req.start_position[:] = _vec(start_position, "start_position")
        req.target_position[:] = _vec(target_position, "target_position")
        req.max_velocity = _num(max_velocity, "max_velocity")
        req.start_velocity = _num(start_velocity, "start_velocity")
        req.target_velocity = _num(target_velocity, "target_velocity")
        if max_angular_velocity is not None:   # the C names NaN/Inf/negative values
            req.max_angular_velocity = _num(max_angular_velocity, "max_angular_velocity")
        if (start_orientation is None) != (target_orientation is None):
            missing = "target_orientation" if target_orientation is None else "start_orientation"
            raise ValueError(f"{missing}: give both start_orientation and target_orientation, or neither")
        if start_orientation is not None:
            q0 = _vec(start_orientation, "start_orientation", (3, 4))
            q1 = _vec(target_orientation, "target_orientation", (3, 4))
            if q0.size != q1.size:
                raise ValueError("target_orientation: both orientations must be Euler angles (3) "
                                 "or both quaternions (4)")
            req.orientation = _cpath.const("ORIENT_EULER" if q0.size == 3 else "ORIENT_QUAT")
            req.start_orientation[:q0.size] = q0
            req.target_orientation[:q1.size] = q1
        if self.angular_velocity == "euler_rates":
            req.flags = _cpath.const("ANGVEL_EULER_RATES")
        p = _cpath.addr(self._p)
        # the row count first (a dry run: the running plan is untouched), so an
        # oversized plan is refused before its rows are allocated
        nrows = _cpath._I(0)
        rc = L.armctl_path_plan_rows(p, req, ctypes.byref(nrows))
        self.pos_profile.raise_pending()
        _cpath.check(rc, L.armctl_path_err_arg(p), "start_position")
        if nrows.value > self.max_rows:
            raise ValueError(f"path: {nrows.value} rows (dt = {self.dt:g} s) is more than max_rows = "
                             f"{self.max_rows}; pass PathPlanner(..., max_rows=...) or use a larger dt")
        # (the ramps below have at most T_up/dt <= rows samples, so they fit too)
        rc = L.armctl_path_generate(p, req)
        self.pos_profile.raise_pending()
        _cpath.check(rc, L.armctl_path_err_arg(p), "start_position")

        n, width = L.armctl_path_n_timesteps(p), L.armctl_path_row_len(p)
        path = np.empty((n, width))
        _cpath.check(L.armctl_path_write(p, _cpath.dptr(path), n), None, "path")
        self.path = path
        self.position_path = path[:, 0:3]
        self.velocity_path = path[:, 3:6]
        self.orientation_path = path[:, 6:9] if width == 12 else None
        self.ang_velocity_path = path[:, 9:12] if width == 12 else None
        self.n_timesteps = n
        self.time_to_converge = L.armctl_path_time_to_converge(p)
        self.chosen_max_velocity = L.armctl_path_cruise_velocity(p)
        self.times = np.empty(n)   # row times: k*dt, the last one at time_to_converge
        _cpath.check(L.armctl_path_write_times(p, _cpath.dptr(self.times), n), None, "path")
        vc = self.chosen_max_velocity
        self.starting_vel_profile = self.vel_profile.generate(req.start_velocity, vc, self.max_rows)
        self.ending_vel_profile = self.vel_profile.generate(vc, req.target_velocity, self.max_rows)
        self.target_counter += 1
        self.n = 0
        L.armctl_path_reset(p)
        if self.verbose:
            wlim = f", max omega {req.max_angular_velocity:.6g}" if req.max_angular_velocity else ""
            print(f"PathPlanner: {n} steps, {self.time_to_converge:.4f} s, "
                  f"cruise {vc:.6g} (max {req.max_velocity:.6g}{wlim})")
        if plot:
            self._plot(req.max_velocity, plot)
        return path

    def _require_plan(self):
        if self.path is None:
            raise RuntimeError("PathPlanner: call generate_path first")

    def next(self):
        """The current row, then advance; holds the last row once reached."""
        self._require_plan()
        L = _cpath.lib()
        row = np.empty(self.path.shape[1])
        _cpath.check(L.armctl_path_next(_cpath.addr(self._p), _cpath.dptr(row)), None, "path")
        self.n = min(self.n + 1, self.n_timesteps - 1)
        return row

    def next_at_n(self, n):
        """Row min(n, n_timesteps - 1), as abr_control, for an integer n >= 0.
        A negative n raises ValueError (abr_control returns row n from the
        end, so -1 is the target: a jump to the end of the path)."""
        self._require_plan()
        try:
            k = operator.index(n)
        except TypeError:
            raise ValueError(f"n: must be an integer, got {n!r}") from None
        if k < 0:
            raise ValueError(f"n: must be >= 0, got {k}")
        return self.path[min(k, self.n_timesteps - 1)].copy()

    def sample(self, t):
        """The path row at time t (s), for a loop whose dt differs from the planning dt."""
        self._require_plan()
        L = _cpath.lib()
        row = np.empty(self.path.shape[1])
        rc = L.armctl_path_sample(_cpath.addr(self._p), _num(t, "t"), _cpath.dptr(row))
        _cpath.check(rc, None, "t")
        return row

    def sample_quaternion(self, t):
        """Orientation quaternion [w, x, y, z] at time t (s)."""
        self._require_plan()
        q = np.empty(4)
        rc = _cpath.lib().armctl_path_sample_quat(_cpath.addr(self._p), _num(t, "t"), _cpath.dptr(q))
        _cpath.check(rc, None, "t")
        return q

    # ---- plotting -------------------------------------------------------
    def _plot(self, max_velocity, plot):
        """Path components, speed against its limit, and the profile; saved to a
        file (plot if it is a path, else path_planner.png) when there is no display."""
        import matplotlib   # optional dependency, imported only here
        headless = not os.environ.get("DISPLAY") or isinstance(plot, (str, os.PathLike))
        if headless:
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t = self.times
        rows = 3 if self.orientation_path is None else 4
        fig, ax = plt.subplots(rows, 1, figsize=(8, 2.6 * rows), constrained_layout=True)
        for i, c in enumerate("xyz"):
            ax[0].plot(t, self.position_path[:, i], label=c)
        ax[0].set_ylabel("position (m)")
        ax[0].legend()
        speed = np.linalg.norm(self.velocity_path, axis=1)
        if self.ang_velocity_path is not None and not speed.any():
            speed = np.linalg.norm(self.ang_velocity_path, axis=1)
        ax[1].plot(t, speed, label="speed")
        ax[1].axhline(max_velocity, color="r", ls="--", label="max_velocity")
        ax[1].axhline(self.chosen_max_velocity, color="g", ls=":", label="chosen cruise")
        ax[1].set_ylabel("speed")
        ax[1].legend()
        ts = np.linspace(0, 1, 200)
        shape = self.pos_profile.step(ts)
        for i, c in enumerate("xyz"):
            ax[2].plot(ts, shape[:, i], label=f"step(t) {c}")
        ax[2].set_xlabel("t (profile) / time (s)")
        ax[2].legend()
        if rows == 4:
            for i in range(3):
                ax[3].plot(t, self.orientation_path[:, i], label=f"{self.axes} [{i}]")
            ax[3].set_ylabel("orientation (rad)")
            ax[3].set_xlabel("time (s)")
            ax[3].legend()
        if headless:
            out = os.fspath(plot) if isinstance(plot, (str, os.PathLike)) else "path_planner.png"
            fig.savefig(out)
            plt.close(fig)
            print(f"PathPlanner: plot saved to {out}")
            self.plot_file = out
        else:
            plt.show()
