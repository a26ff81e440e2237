"""Velocity profiles (speed ramps) over the C core, named as in abr_control.

A ramp from v0 to v1 takes T = |v1 - v0| / acceleration: `acceleration` is
the ramp's mean acceleration. Linear's is constant; Gaussian's peaks at
n_sigma e^-1/2 / (1 - e^(-n_sigma^2/2)) times it (about 1.84 a for
n_sigma = 3). The shapes and their closed-form distances are in
core/src/path_profiles.c.
"""
import numpy as np

from . import _cpath


class VelProf:
    """Base: owns the C armctl_path_vel_profile block."""

    def __init__(self, dt):
        self.dt = dt
        self._c = _cpath.block(_cpath.lib().armctl_path_vel_profile_sizeof())

    def _check(self, rc, default_arg):
        _cpath.check(rc, _cpath.lib().armctl_path_vel_err_arg(_cpath.addr(self._c)), default_arg)

    def generate_rows(self, start_velocity, target_velocity):
        """The number of samples generate() would return (nothing allocated)."""
        L = _cpath.lib()
        v0, v1 = _num(start_velocity, "start_velocity"), _num(target_velocity, "target_velocity")
        n = _cpath._I(0)
        rc = L.armctl_path_vel_ramp(_cpath.addr(self._c), v0, v1, None, 0, n)
        _cpath.check(rc, None, "start_velocity" if (v0 < 0 or not np.isfinite(v0)) else "target_velocity")
        return n.value

    def generate(self, start_velocity, target_velocity, max_rows=None):
        """abr_control's discrete ramp: int(T/dt) speeds from start to target velocity
        (empty when they are equal; a falling ramp is the mirror of a rising one).
        More than max_rows samples (default armctl.path_planners.MAX_ROWS) raises
        ValueError before anything is allocated."""
        from . import MAX_ROWS
        L = _cpath.lib()
        v0, v1 = _num(start_velocity, "start_velocity"), _num(target_velocity, "target_velocity")
        n = _cpath._I(self.generate_rows(v0, v1))
        cap = MAX_ROWS if max_rows is None else max_rows
        if n.value > cap:
            raise ValueError(f"path: the ramp {v0:g} -> {v1:g} at dt = {self.dt:g} s has {n.value} "
                             f"samples, more than max_rows = {cap}")
        out = np.empty(n.value)
        rc = L.armctl_path_vel_ramp(_cpath.addr(self._c), v0, v1, _cpath.dptr(out), out.size, n)
        _cpath.check(rc, None, "target_velocity")
        return out

    def ramp_time(self, start_velocity, target_velocity):
        """Duration |dv| / acceleration (s) of the continuous ramp."""
        return _cpath.lib().armctl_path_vel_ramp_time(_cpath.addr(self._c), float(start_velocity),
                                                      float(target_velocity))

    def ramp_distance(self, start_velocity, target_velocity):
        """Distance covered by the continuous ramp (closed form)."""
        return _cpath.lib().armctl_path_vel_ramp_distance(_cpath.addr(self._c), float(start_velocity),
                                                          float(target_velocity))

    def shape(self, tau):
        """Normalised shape g(tau) in [0, 1] (scalar or array)."""
        L = _cpath.lib()
        f = np.vectorize(lambda x: L.armctl_path_vel_shape(_cpath.addr(self._c), float(x)))
        return f(tau) if np.ndim(tau) else float(f(tau))


_num = _cpath.num


class Linear(VelProf):
    """Constant acceleration ramp."""

    def __init__(self, dt=0.001, acceleration=1.0):
        super().__init__(_num(dt, "dt"))
        self.acceleration = _num(acceleration, "acceleration")
        self._check(_cpath.lib().armctl_path_vel_linear(_cpath.addr(self._c), self.dt,
                                                        self.acceleration), "acceleration")


class Gaussian(VelProf):
    """Left half of a Gaussian, n_sigma wide: acceleration rises from ~0 and falls back to 0."""

    def __init__(self, dt=0.001, acceleration=1.0, n_sigma=3):
        super().__init__(_num(dt, "dt"))
        self.acceleration = _num(acceleration, "acceleration")
        self.n_sigma = _num(n_sigma, "n_sigma")
        self._check(_cpath.lib().armctl_path_vel_gaussian(_cpath.addr(self._c), self.dt,
                                                          self.acceleration, self.n_sigma),
                    "acceleration")
