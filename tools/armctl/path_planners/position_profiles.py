"""Position profiles (path shapes) over the C core, named as in abr_control.

Each profile is a shape step(t): [0, 1] -> R^3 with step(0) = [0, 0, 0] and
step(1) = [1, 1, 1] (checked by the C at construction, to 1e-6). The shapes
are evaluated in core/src/path_profiles.c; these classes only hold the C
struct and the arrays it points to.
"""
import ctypes

import numpy as np

from . import _cpath


class PosProf:
    """Base: owns the C armctl_path_pos_profile block.

    A Callback's step may raise; the exception is kept here while the C call
    that evaluated it unwinds (the trampoline returns a failure status) and
    raised by raise_pending() once the call is back in Python: an ordinary
    Exception as ValueError("step: ...") chained to it (the project's "bad
    input names the argument"), KeyboardInterrupt, SystemExit and other
    non-Exception BaseExceptions unchanged, so Ctrl-C and sys.exit() work."""

    _pending = None

    def __init__(self, n_sample_points):
        try:
            n = int(n_sample_points)
            ok = not isinstance(n_sample_points, bool) and n == n_sample_points
        except (TypeError, ValueError, OverflowError):
            ok = False
        if not ok:
            raise ValueError(f"n_sample_points: must be an integer, got {n_sample_points!r}")
        if n > 2**31 - 1:   # a C int: ctypes would silently keep only the low 32 bits
            raise ValueError(f"n_sample_points: {n} does not fit a C int")
        self.n_sample_points = n
        L = _cpath.lib()
        self._c = _cpath.block(L.armctl_path_pos_profile_sizeof())

    def raise_pending(self):
        """Re-raise (once) an exception a user step raised inside the last C call."""
        exc, self._pending = self._pending, None
        if exc is None:
            return
        if isinstance(exc, Exception):
            raise ValueError(f"step: raised {type(exc).__name__}: {exc}") from exc
        raise exc

    def _check(self, rc, default_arg):
        L = _cpath.lib()
        self.raise_pending()
        _cpath.check(rc, L.armctl_path_pos_err_arg(_cpath.addr(self._c)), default_arg)

    def step(self, t):
        """step(t) for a scalar t (-> shape (3,)) or an array of t (-> shape (len, 3))."""
        L = _cpath.lib()
        ts = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty((ts.size, 3))
        for i, ti in enumerate(ts.ravel()):
            rc = L.armctl_path_pos_step(_cpath.addr(self._c), float(ti), _cpath.dptr(out[i]))
            self.raise_pending()
            _cpath.check(rc, None, "t")
        return out[0] if np.ndim(t) == 0 else out


class Linear(PosProf):
    """Straight line: step(t) = [t, t, t]. abr_control's default n_sample_points is 10."""

    def __init__(self, n_sample_points=10):
        super().__init__(n_sample_points)
        self._check(_cpath.lib().armctl_path_pos_linear(_cpath.addr(self._c), self.n_sample_points),
                    "n_sample_points")


class SinCurve(PosProf):
    """Sine along `axes` (subset of 'x','y','z'): sin(c' t pi/2), c' = 4(c - 1) + 1.

    `cycles` (one per x, y, z) is not modified (abr_control remaps the
    caller's list in place); self.cycles keeps the given values."""

    def __init__(self, axes=("x",), cycles=(1, 1, 1), n_sample_points=1000):
        super().__init__(n_sample_points)
        if isinstance(axes, str):
            axes = list(axes)
        try:
            code = "".join(str(a) for a in axes)
        except TypeError:
            raise ValueError(f"axes: must be a list of 'x', 'y', 'z', got {axes!r}") from None
        cyc = np.array(cycles, dtype=float).ravel()
        if cyc.size != 3:
            raise ValueError(f"cycles: need 3 values (x, y, z), got {cycles!r}")
        self.axes, self.cycles = list(axes), cyc.copy()
        self._check(_cpath.lib().armctl_path_pos_sin(_cpath.addr(self._c), code.encode(),
                                                     _cpath.dptr(cyc), self.n_sample_points),
                    "cycles")


class Ellipse(PosProf):
    """Half ellipse in `plane` with horizontal stretch b (negative bulges the other way).

    The warped path bulges b*sqrt(2/3)*distance from the straight line at its middle."""

    def __init__(self, horz_stretch=0.5, plane="xy", n_sample_points=1000):
        super().__init__(n_sample_points)
        b = _cpath.num(horz_stretch, "horz_stretch")
        if not isinstance(plane, str):
            raise ValueError(f"plane: must be a string such as 'xy', got {plane!r}")
        self.horz_stretch, self.plane = b, plane
        self._check(_cpath.lib().armctl_path_pos_ellipse(_cpath.addr(self._c), b, plane.encode(),
                                                         self.n_sample_points),
                    "horz_stretch")


class FromPoints(PosProf):
    """Linear interpolation through points y (3 x N, or N x 3) at times x (N, covering [0, 1]).

    x and y are copied: the C profile points into private, read-only copies
    (self.x, self.y are read-only views of them), so changing the caller's
    arrays afterwards changes nothing (abr_control keeps the caller's)."""

    def __init__(self, x, y, n_sample_points=1000):
        super().__init__(n_sample_points)
        xs = np.array(x, dtype=float).ravel()   # np.array copies: never the caller's memory
        ys = np.array(y, dtype=float)
        if ys.ndim != 2 or 3 not in ys.shape:
            raise ValueError(f"y: need a 3 x N or N x 3 array, got shape {ys.shape}")
        if ys.shape[0] == 3 and ys.shape[1] != 3:
            ys = ys.T
        elif ys.shape == (3, 3):
            ys = ys.T   # abr_control's convention: rows are x, y, z
        ys = np.ascontiguousarray(ys)
        if ys.shape[0] != xs.size:
            raise ValueError(f"x: {xs.size} times for {ys.shape[0]} points")
        xs.setflags(write=False)
        ys.setflags(write=False)
        self._x, self._y = xs, ys   # the C keeps pointers to these
        self.x, self.y = xs, ys.T
        self._check(_cpath.lib().armctl_path_pos_points(_cpath.addr(self._c), _cpath.dptr(xs),
                                                        _cpath.dptr(ys), xs.size,
                                                        self.n_sample_points),
                    "y")


class Callback(PosProf):
    """A user shape: step(t) -> 3 values, with step(0) = [0,0,0] and step(1) = [1,1,1]."""

    def __init__(self, step, n_sample_points=1000):
        super().__init__(n_sample_points)
        if not callable(step):
            raise ValueError(f"step: must be callable, got {step!r}")
        self._user_step = step

        fail = _cpath._ffi.const("ARMCTL_EINVAL")

        def trampoline(user, t, out):
            # Nothing may escape into ctypes (it would print and return 0 with
            # out unwritten): every exception, KeyboardInterrupt and
            # SystemExit included, is kept for raise_pending and the C is
            # told the step failed.
            try:
                if self._pending is not None:
                    return fail   # (C stops at the first failure; belt and braces)
                v = np.asarray(step(t), dtype=float).ravel()
                if v.size != 3:
                    raise ValueError(f"must return 3 values, got {v.size} at t={t!r}")
                out[0], out[1], out[2] = v[0], v[1], v[2]
                return 0
            except BaseException as e:   # noqa: B036 - re-raised by raise_pending
                self._pending = e
                return fail

        self._cb = _cpath.STEP_FN(trampoline)   # kept alive with the profile
        self._check(_cpath.lib().armctl_path_pos_user(_cpath.addr(self._c), self._cb, None,
                                                      self.n_sample_points),
                    "step")
