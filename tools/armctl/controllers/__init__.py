"""armctl.controllers: abr_control's controllers over the C core.

    from armctl.controllers import OSC, Damping, RestingConfig, Joint, Floating
    arm = armctl.arms.load("ur5")
    ctrlr = OSC(arm, kp=100, ctrlr_dof=[True] * 6, null_controllers=[Damping(arm, kv=10)])
    u = ctrlr.generate(q, dq, target=[x, y, z, a, b, g])   # joint torques, float64 (ndof,)

Names, argument order and defaults are abr_control's. Every torque is
computed by the C core (core/include/armctl/osc.h, nullspace.h, joint.h):
this module validates shapes, carries the C structs and their workspaces,
and turns C statuses into exceptions. Differences from abr_control are in
README.md ("Differences from abr_control"); the first is that gravity is
compensated with armctl's +g, so the torques are the same physical torques.

Bad arguments raise ValueError naming the argument; an unknown ref_frame
raises KeyError listing the frames (as armctl.arms does).
"""
import ctypes
import math

import numpy as np

from . import _cctrl

__all__ = ["OSC", "Joint", "Floating", "Damping", "RestingConfig"]


def _num(x, name):
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ValueError("%s: must be a number, got %r" % (name, x)) from None
    return v


def _vec(x, n, name):
    """x as a C-contiguous float64 vector of n entries (finiteness is the C's check)."""
    try:
        a = np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("%s: must be %d numbers, got %r" % (name, n, x)) from None
    if a.ndim != 1:
        a = a.reshape(-1)
    if a.shape[0] != n:
        raise ValueError("%s: has %d entries, needs %d" % (name, a.shape[0], n))
    return a


class _Base:
    """The C struct (opaque block) and workspace of one controller."""

    def __init__(self, arm):
        if not hasattr(arm, "_d") or not hasattr(arm, "frame_id"):
            raise ValueError("arm: must be an armctl.arms.Arm (armctl.arms.load), got %r" % (arm,))
        self._L = _cctrl.lib()
        self.arm = arm
        self.robot_config = arm  # abr_control's attribute name
        self.n = arm.ndof
        self._m = _cctrl.model_addr(arm)


class Damping(_Base):
    """Null-space damping u = -kv M dq (abr_control Damping(robot_config, kv))."""

    def __init__(self, arm, kv):
        super().__init__(arm)
        self.kv = _num(kv, "kv")
        self._c = _cctrl.block(self._L.armctl_null_sizeof())
        self._work = np.zeros(max(1, self._L.armctl_null_work(self._m)))
        rc = self._L.armctl_null_damping_init(_cctrl.addr(self._c), self._m, self.kv, 1)
        _cctrl.check(rc, self._L.armctl_null_err_arg(_cctrl.addr(self._c)), "kv")

    def generate(self, q, dq):
        """Torque (ndof,) at (q, dq)."""
        q = _vec(q, self.n, "q")
        dq = _vec(dq, self.n, "dq")
        u = np.empty(self.n)
        rc = self._L.armctl_null_generate(_cctrl.addr(self._c), q.ctypes.data, dq.ctypes.data, None,
                                          u.ctypes.data, self._work.ctypes.data)
        if rc < 0:
            bad = "q" if not np.isfinite(q).all() else "dq"
            raise ValueError("%s: %s" % (bad, _cctrl.strerror(rc)))
        return u


class RestingConfig(Damping):
    """Null-space pull to rest angles u = M (kp wrap(rest - q) - kv dq); entries
    of rest_angles may be None (no position term for that joint). kv defaults
    to sqrt(kp) (abr_control RestingConfig(robot_config, rest_angles, kp, kv))."""

    def __init__(self, arm, rest_angles, kp=1, kv=None):
        _Base.__init__(self, arm)
        try:
            ra = list(rest_angles)
        except TypeError:
            raise ValueError("rest_angles: must be a sequence of %d numbers or None" % self.n) from None
        if len(ra) != self.n:
            raise ValueError("rest_angles: has %d entries, needs %d" % (len(ra), self.n))
        mask = (ctypes.c_int * self.n)(*[0 if r is None else 1 for r in ra])
        rest = np.array([0.0 if r is None else _num(r, "rest_angles") for r in ra])
        self.rest_angles = ra
        self.kp = _num(kp, "kp")
        self.kv = None if kv is None else _num(kv, "kv")
        self._c = _cctrl.block(self._L.armctl_null_sizeof())
        self._work = np.zeros(max(1, self._L.armctl_null_work(self._m)))
        rc = self._L.armctl_null_resting_init(_cctrl.addr(self._c), self._m, rest.ctypes.data,
                                              ctypes.addressof(mask), self.kp,
                                              -1.0 if self.kv is None else self.kv, 1)
        _cctrl.check(rc, self._L.armctl_null_err_arg(_cctrl.addr(self._c)), "rest_angles")
        if self.kv is None:
            self.kv = math.sqrt(self.kp)  # informative; the C resolves it


class OSC(_Base):
    """Operational space control (abr_control OSC, same arguments and defaults).

    ctrlr_dof: 6 booleans over [x y z a b g] (default position only); vmax:
    None or [m/s, rad/s]; null_controllers: Damping / RestingConfig of the
    same arm, applied in order through the null-space projector."""

    def __init__(self, arm, kp=1, ko=None, kv=None, ki=0, vmax=None, ctrlr_dof=None,
                 null_controllers=None, use_g=True, use_C=False, orientation_algorithm=0):
        super().__init__(arm)
        L = self._L
        cfg = _cctrl.OscConfig()
        L.armctl_osc_config_default(ctypes.byref(cfg))
        cfg.kp = self.kp = _num(kp, "kp")
        self.ko = self.kp if ko is None else _num(ko, "ko")
        cfg.ko = -1.0 if ko is None else self.ko
        cfg.kv = -1.0 if kv is None else _num(kv, "kv")
        cfg.ki = self.ki = _num(ki, "ki")
        if vmax is not None:
            v = np.asarray(vmax, dtype=object).reshape(-1)
            if v.shape[0] != 2:
                raise ValueError("vmax: must be None or [linear m/s, angular rad/s], got %r" % (vmax,))
            cfg.use_vmax = 1
            cfg.vmax[0] = _num(v[0], "vmax")
            cfg.vmax[1] = _num(v[1], "vmax")
        self.vmax = vmax
        dof = [True, True, True, False, False, False] if ctrlr_dof is None else list(ctrlr_dof)
        if len(dof) != 6 or not all(isinstance(d, (bool, np.bool_, int, np.integer)) and d in (0, 1)
                                    for d in dof):
            raise ValueError("ctrlr_dof: must be 6 booleans over [x y z a b g], got %r" % (ctrlr_dof,))
        self.ctrlr_dof = np.array([bool(d) for d in dof])
        self.n_ctrlr_dof = int(self.ctrlr_dof.sum())
        for i, d in enumerate(self.ctrlr_dof):
            cfg.ctrlr_dof[i] = int(d)
        cfg.use_g = self.use_g = int(bool(use_g))
        cfg.use_C = self.use_C = int(bool(use_C))
        if orientation_algorithm not in (0, 1) or isinstance(orientation_algorithm, bool):
            raise ValueError("orientation_algorithm: must be 0 or 1, got %r" % (orientation_algorithm,))
        cfg.orientation_algorithm = self.orientation_algorithm = int(orientation_algorithm)
        nulls = [] if null_controllers is None else list(null_controllers)
        if len(nulls) > _cctrl.OSC_NULL_MAX:
            raise ValueError("null_controllers: at most %d" % _cctrl.OSC_NULL_MAX)
        for c in nulls:
            if not isinstance(c, Damping):
                raise ValueError("null_controllers: each must be a Damping or RestingConfig, got %r" % (c,))
            if _cctrl.model_addr(c.arm) != self._m:
                raise ValueError("null_controllers: %r was built for another arm" % (c,))
        self.null_controllers = nulls  # kept alive: the C holds pointers to them
        cfg.n_null = len(nulls)
        for i, c in enumerate(nulls):
            cfg.null_controllers[i] = _cctrl.addr(c._c)
        self._cfg = cfg
        self._c = _cctrl.block(L.armctl_osc_sizeof())
        self._mem = _cctrl.block(L.armctl_osc_worksize(self._m))
        rc = L.armctl_osc_init(_cctrl.addr(self._c), self._m, ctypes.byref(cfg), _cctrl.addr(self._mem),
                               ctypes.sizeof(self._mem))
        _cctrl.check(rc, L.armctl_osc_err_arg(_cctrl.addr(self._c)), "OSC")
        self.kv = math.sqrt(self.kp + self.ko) if kv is None else cfg.kv  # informative; the C resolves it
        self._ca = _cctrl.addr(self._c)
        self._gen = L.armctl_osc_generate
        self._ts = np.ctypeslib.as_array(L.armctl_osc_training_signal(self._ca), (self.n,))
        self._frames = {"EE": arm.frame_id("EE") if "EE" in arm.frames else arm._d.ee_frame}

    @property
    def training_signal(self):
        """u of the last generate before gravity and the null space (ndof,), a copy."""
        return self._ts.copy()

    def reset_integrator(self):
        """Zero the integrated error (ki)."""
        self._L.armctl_osc_reset_integrator(self._ca)

    def generate(self, q, dq, target, target_velocity=None, ref_frame="EE", xyz_offset=None):
        """Joint torques (ndof,) driving ref_frame (at xyz_offset, frame coordinates)
        to target [x y z a b g] (Euler 'rxyz'; uncontrolled entries ignored)."""
        n = self.n
        q = _vec(q, n, "q")
        dq = _vec(dq, n, "dq")
        target = _vec(target, 6, "target")
        tv = None if target_velocity is None else _vec(target_velocity, 6, "target_velocity")
        off = None if xyz_offset is None else _vec(xyz_offset, 3, "xyz_offset")
        f = self._frames.get(ref_frame)
        if f is None:
            f = self._frames[ref_frame] = self.arm.frame_id(ref_frame)  # KeyError lists the frames
        u = np.empty(n)
        rc = self._gen(self._ca, q.ctypes.data, dq.ctypes.data, target.ctypes.data,
                       None if tv is None else tv.ctypes.data, f,
                       None if off is None else off.ctypes.data, u.ctypes.data)
        if rc < 0:
            _cctrl.check(rc, self._L.armctl_osc_err_arg(self._ca), "q")
        return u


class Joint(_Base):
    """Joint-space PD u = M (kp wrap(target - q) + kv (target_velocity - dq)) + g
    (abr_control Joint; kv defaults to sqrt(kp)). armctl arms have no ball
    joints: quaternions must be None or all False."""

    def __init__(self, arm, kp=1, kv=None, quaternions=None, account_for_gravity=True):
        super().__init__(arm)
        if quaternions is not None and any(bool(x) for x in quaternions):
            raise ValueError("quaternions: armctl arms have no ball joints (hinge and slide only)")
        L = self._L
        cfg = _cctrl.JointConfig()
        L.armctl_joint_config_default(ctypes.byref(cfg))
        cfg.kp = self.kp = _num(kp, "kp")
        cfg.kv = -1.0 if kv is None else _num(kv, "kv")
        cfg.account_for_gravity = self.account_for_gravity = int(bool(account_for_gravity))
        self._c = _cctrl.block(L.armctl_joint_sizeof())
        self._mem = _cctrl.block(L.armctl_joint_worksize(self._m))
        rc = L.armctl_joint_init(_cctrl.addr(self._c), self._m, ctypes.byref(cfg), _cctrl.addr(self._mem),
                                 ctypes.sizeof(self._mem))
        _cctrl.check(rc, L.armctl_joint_err_arg(_cctrl.addr(self._c)), "Joint")
        self.kv = math.sqrt(self.kp) if kv is None else cfg.kv  # informative; the C resolves it
        self._ca = _cctrl.addr(self._c)

    def generate(self, q, dq, target, target_velocity=None):
        """Joint torques (ndof,) driving q to target (rad)."""
        n = self.n
        q = _vec(q, n, "q")
        dq = _vec(dq, n, "dq")
        target = _vec(target, n, "target")
        tv = None if target_velocity is None else _vec(target_velocity, n, "target_velocity")
        u = np.empty(n)
        rc = self._L.armctl_joint_generate(self._ca, q.ctypes.data, dq.ctypes.data, target.ctypes.data,
                                           None if tv is None else tv.ctypes.data, u.ctypes.data)
        if rc < 0:
            _cctrl.check(rc, self._L.armctl_joint_err_arg(self._ca), "q")
        return u


class Floating(_Base):
    """Gravity compensation u = g, through the EE's task space if task_space,
    minus M dq if dynamic (abr_control Floating)."""

    def __init__(self, arm, dynamic=False, task_space=False):
        super().__init__(arm)
        L = self._L
        cfg = _cctrl.FloatingConfig()
        L.armctl_floating_config_default(ctypes.byref(cfg))
        cfg.dynamic = self.dynamic = int(bool(dynamic))
        cfg.task_space = self.task_space = int(bool(task_space))
        self._c = _cctrl.block(L.armctl_floating_sizeof())
        self._mem = _cctrl.block(L.armctl_floating_worksize(self._m))
        rc = L.armctl_floating_init(_cctrl.addr(self._c), self._m, ctypes.byref(cfg),
                                    _cctrl.addr(self._mem), ctypes.sizeof(self._mem))
        _cctrl.check(rc, L.armctl_floating_err_arg(_cctrl.addr(self._c)), "Floating")
        self._ca = _cctrl.addr(self._c)

    def generate(self, q, dq=None):
        """Joint torques (ndof,); dq is needed only when dynamic."""
        n = self.n
        q = _vec(q, n, "q")
        if dq is None:
            if self.dynamic:
                raise ValueError("dq: needed when dynamic=True")
        else:
            dq = _vec(dq, n, "dq")
        u = np.empty(n)
        rc = self._L.armctl_floating_generate(self._ca, q.ctypes.data, None if dq is None else dq.ctypes.data,
                                              u.ctypes.data)
        if rc < 0:
            _cctrl.check(rc, self._L.armctl_floating_err_arg(self._ca), "q")
        return u


# controllers part 2 (their own modules; they import the helpers above)
from ._sliding import Sliding  # noqa: E402
from ._avoid import AvoidJointLimits, AvoidObstacles  # noqa: E402

__all__ += ["Sliding", "AvoidJointLimits", "AvoidObstacles"]
