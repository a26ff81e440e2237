"""armctl.controllers.Sliding: abr_control's Sliding over the C core
(core/include/armctl/sliding.h). A thin binding: shapes are checked here,
every number comes from core/src/sliding.c.

The one difference in the law: gravity enters as armctl's +g (the holding
torque); abr_control adds its own g, which has the opposite sign, so its
Sliding fights gravity twice over on any arm that has some (README.md).
"""
import ctypes

import numpy as np

from armctl import _ffi
from armctl._ffi import CS, D, I, S, V

from . import _Base, _cctrl, _num, _vec


class SlidingConfig(ctypes.Structure):
    """Mirror of armctl_sliding_config."""
    _fields_ = [("kd", D), ("lamb", D), ("cartesian", I), ("use_armature", I)]


_C = _ffi.Binding({
    "armctl_sliding_config_default": ([ctypes.POINTER(SlidingConfig)], None),
    "armctl_sliding_config_sizeof": ([], S),
    "armctl_sliding_sizeof": ([], S),
    "armctl_sliding_worksize": ([V], S),
    "armctl_sliding_init": ([V, V, ctypes.POINTER(SlidingConfig), V, S], I),
    # q, dq, target, target_vel, target_acc, frame, offset, u: double * as addresses
    "armctl_sliding_generate": ([V, V, V, V, V, V, I, V, V], I),
    "armctl_sliding_s": ([V], ctypes.POINTER(D)),
    "armctl_sliding_err_arg": ([V], CS),
})


def _lib():
    L = _C.lib
    if L.armctl_sliding_config_sizeof() != ctypes.sizeof(SlidingConfig):
        raise RuntimeError("armctl: armctl_sliding_config layout differs from _sliding.SlidingConfig")
    return L


def _vec_or_scalar(x, n, name):
    """x as n float64 entries (a scalar is broadcast, as abr_control's defaults of 0 are);
    None when it is all zeros (the C's NULL)."""
    if np.ndim(x) == 0:
        v = _num(x, name)
        return None if v == 0.0 else np.full(n, v)
    return _vec(x, n, name)


class Sliding(_Base):
    """Sliding control (Slotine & Li; abr_control Sliding, same arguments and defaults).

    cartesian=True: `target` is the 3-D position of ref_frame's point `offset`
    (frame coordinates); otherwise a joint-space target (ndof). `.s` is
    dq - dq_r of the last call (the adaptation error signal)."""

    def __init__(self, arm, kd=160.0, lamb=30.0, cartesian=True):
        super().__init__(arm)
        L = self._S = _lib()
        cfg = SlidingConfig()
        L.armctl_sliding_config_default(ctypes.byref(cfg))
        cfg.kd = self.kd = _num(kd, "kd")
        cfg.lamb = self.lamb = _num(lamb, "lamb")
        cfg.cartesian = int(bool(cartesian))
        self.cartesian = bool(cartesian)
        self._c = _cctrl.block(L.armctl_sliding_sizeof())
        self._mem = _cctrl.block(L.armctl_sliding_worksize(self._m))
        self._ca = _cctrl.addr(self._c)
        rc = L.armctl_sliding_init(self._ca, self._m, ctypes.byref(cfg), _cctrl.addr(self._mem),
                                   ctypes.sizeof(self._mem))
        _cctrl.check(rc, L.armctl_sliding_err_arg(self._ca), "Sliding")
        self._s = np.ctypeslib.as_array(L.armctl_sliding_s(self._ca), (self.n,))
        self._frames = {"EE": arm.frame_id("EE") if "EE" in arm.frames else arm._d.ee_frame}

    @property
    def s(self):
        """dq - dq_r of the last successful generate (ndof,), a copy."""
        return self._s.copy()

    def generate(self, q, dq, target, target_velocity=0, target_acc=0, ref_frame="EE", offset=None):
        """Joint torques (ndof,). Cartesian: target, target_velocity, target_acc are 3-D
        (m, m/s, m/s^2); joint space: ndof each. Velocities/accelerations may be scalars."""
        n = self.n
        nt = 3 if self.cartesian else n
        q = _vec(q, n, "q")
        dq = _vec(dq, n, "dq")
        target = _vec(target, nt, "target")
        tv = _vec_or_scalar(target_velocity, nt, "target_velocity")
        ta = _vec_or_scalar(target_acc, nt, "target_acc")
        f, off = 0, None
        if self.cartesian:
            f = self._frames.get(ref_frame)
            if f is None:
                f = self._frames[ref_frame] = self.arm.frame_id(ref_frame)  # KeyError lists the frames
            off = None if offset is None else _vec(offset, 3, "offset")
        u = np.empty(n)
        rc = self._S.armctl_sliding_generate(self._ca, q.ctypes.data, dq.ctypes.data, target.ctypes.data,
                                             None if tv is None else tv.ctypes.data,
                                             None if ta is None else ta.ctypes.data, f,
                                             None if off is None else off.ctypes.data, u.ctypes.data)
        if rc < 0:
            _cctrl.check(rc, self._S.armctl_sliding_err_arg(self._ca), "q")
        return u
