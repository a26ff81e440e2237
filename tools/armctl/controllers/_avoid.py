"""armctl.controllers.AvoidJointLimits and AvoidObstacles: abr_control's
null-space controllers over the C core (core/include/armctl/avoid.h).

Both are armctl_null controllers, like Damping and RestingConfig: run
alone, `generate(q, dq)` is their raw torque; given to an OSC as
null_controllers, the OSC filters it through its null-space projector (in
C). They derive from Damping only because that class is the package's
null-space base (OSC accepts its subclasses, and its generate is the C's
armctl_null_generate for every kind); they do no damping.

Differences from abr_control (README.md): AvoidJointLimits takes limits in
the arm's own q convention (no -pi shift), never modifies the caller's
lists, accepts None as well as NaN for "no limit" and defaults omitted
limits to the model's; AvoidObstacles treats a zero-length segment as a
point (abr_control's 0/0 silently skipped it) and holds at most
ARMCTL_MAX_OBSTACLES (16) obstacles.
"""
import ctypes

import numpy as np

from armctl import _ffi
from armctl._ffi import D, I, S, V

from . import Damping, _Base, _cctrl, _num, _vec

_C = _ffi.Binding({
    # c, m, lo, hi, tau, cross_zero, gradient (arrays as addresses, NULL = defaults)
    "armctl_null_limits_init": ([V, V, V, V, V, V, V], I),
    "armctl_null_obstacles_worksize": ([V], S),
    "armctl_null_obstacles_init": ([V, V, D, D, D, I, V, S], I),
    "armctl_null_obstacles_set": ([V, V, I], I),
    "armctl_null_err_arg": ([V], ctypes.c_char_p),
})


def _limits(x, n, name):
    """None -> None (the model's limits); else n floats, None entries as NaN (no limit)."""
    if x is None:
        return None
    try:
        xs = list(x)
    except TypeError:
        raise ValueError("%s: must be None or a sequence of %d numbers / None" % (name, n)) from None
    if len(xs) != n:
        raise ValueError("%s: has %d entries, needs %d" % (name, len(xs), n))
    return np.array([np.nan if v is None else _num(v, name) for v in xs])


def _flags(x, n, name):
    if x is None:
        return None
    try:
        xs = list(x)
    except TypeError:
        raise ValueError("%s: must be None or %d booleans" % (name, n)) from None
    if len(xs) != n or not all(isinstance(v, (bool, np.bool_, int, np.integer)) and v in (0, 1) for v in xs):
        raise ValueError("%s: must be None or %d booleans, got %r" % (name, n, x))
    return (ctypes.c_int * n)(*[int(bool(v)) for v in xs])


class _Null(Damping):
    """Shared by the two: the C block, standalone work memory, generate(q, dq=None)."""

    def __init__(self, arm):
        _Base.__init__(self, arm)
        self._A = _C.lib
        self._c = _cctrl.block(self._L.armctl_null_sizeof())
        self._work = np.zeros(max(1, self._L.armctl_null_work(self._m)))

    def _check(self, rc, default):
        _cctrl.check(rc, self._A.armctl_null_err_arg(_cctrl.addr(self._c)), default)

    def generate(self, q, dq=None):
        """Torque (ndof,) at q (dq is not used, as in abr_control)."""
        return Damping.generate(self, q, np.zeros(self.n) if dq is None else dq)


class AvoidJointLimits(_Null):
    """Push joints back inside their limits (abr_control AvoidJointLimits, same arguments).

    Limits are in the arm's own q convention (rad; no -pi shift), None or NaN
    for no limit; omitted lists default to the model's q_min / q_max where the
    joint is limited. max_torque defaults to ones; cross_zero and gradient to
    all False. The output is a raw torque (not multiplied by M)."""

    def __init__(self, arm, min_joint_angles=None, max_joint_angles=None, max_torque=None,
                 cross_zero=None, gradient=None):
        super().__init__(arm)
        n = self.n
        lo = _limits(min_joint_angles, n, "min_joint_angles")
        hi = _limits(max_joint_angles, n, "max_joint_angles")
        if max_torque is None:
            tau = None
        elif np.ndim(max_torque) == 0:
            tau = np.full(n, _num(max_torque, "max_torque"))
        else:
            tau = _vec(max_torque, n, "max_torque")
        cz = _flags(cross_zero, n, "cross_zero")
        gr = _flags(gradient, n, "gradient")
        rc = self._A.armctl_null_limits_init(
            _cctrl.addr(self._c), self._m, None if lo is None else lo.ctypes.data,
            None if hi is None else hi.ctypes.data, None if tau is None else tau.ctypes.data,
            None if cz is None else ctypes.addressof(cz), None if gr is None else ctypes.addressof(gr))
        self._check(rc, "min_joint_angles")
        self.min_joint_angles = lo
        self.max_joint_angles = hi
        self.max_torque = np.ones(n) if tau is None else tau
        self.cross_zero = np.zeros(n, bool) if cz is None else np.array(list(cz), bool)
        self.gradient = np.zeros(n, bool) if gr is None else np.array(list(gr), bool)


class AvoidObstacles(_Null):
    """Potential-field push of every link segment away from spheres (abr_control
    AvoidObstacles, same arguments and defaults). obstacles: [[x, y, z, r], ...]
    (m), at most 16; threshold (m): the distance beyond which nothing acts;
    gain scales and maximum clips the torque."""

    def __init__(self, arm, obstacles=None, threshold=0.2, gain=1, maximum=500):
        super().__init__(arm)
        self.threshold = _num(threshold, "threshold")
        self.gain = _num(gain, "gain")
        self.maximum = _num(maximum, "maximum")
        self._mem = _cctrl.block(self._A.armctl_null_obstacles_worksize(self._m))
        rc = self._A.armctl_null_obstacles_init(_cctrl.addr(self._c), self._m, self.threshold, self.gain,
                                                self.maximum, 1, _cctrl.addr(self._mem),
                                                ctypes.sizeof(self._mem))
        self._check(rc, "threshold")
        self.obstacles = np.zeros((0, 4))
        self.set_obstacles([] if obstacles is None else obstacles)

    def set_obstacles(self, obstacles):
        """Replace the obstacles: [[x, y, z, r], ...] (m), at most ARMCTL_MAX_OBSTACLES
        (16; more is a ValueError from the C's ARMCTL_ESIZE)."""
        try:
            ob = np.ascontiguousarray(obstacles, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError("obstacles: must be rows [x, y, z, r], got %r" % (obstacles,)) from None
        if ob.size == 0:
            ob = np.zeros((0, 4))
        if ob.ndim != 2 or ob.shape[1] != 4:
            raise ValueError("obstacles: must be rows [x, y, z, r], got shape %s" % (ob.shape,))
        rc = self._A.armctl_null_obstacles_set(_cctrl.addr(self._c), ob.ctypes.data if len(ob) else None,
                                               len(ob))
        self._check(rc, "obstacles")
        self.obstacles = ob.copy()
