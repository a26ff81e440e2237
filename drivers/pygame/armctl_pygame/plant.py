"""The planar plant of armctl-pygame: integrates q'' = M^-1 (tau - C dq - g)
with the generated dynamics (armctl.arms, the C; nothing re-derived here).

Plant model (what MuJoCo 2.2 simulates for the same MJCF, minus contacts and
joint-limit constraints, which the planar models do not rely on):
    (M(q) + diag(armature)) q'' = clamp(tau) - Cdq(q, dq) - g(q) - diag(damping) dq
Torque is clamped to the model's tau_max (MuJoCo's ctrlrange with gear 1).
The safe action is zero torque plus `safe_damping` on every joint, as armsim.
An optional external force (N, world frame, the same on every link's centre of
mass: abr_control's "fake gravity" disturbance of force_osc_xy_integrated_error)
adds sum_i J_com_i(q)^T F to the torque, unclamped (it is not the motors'),
evaluated at the start of each period and held over it.

Integrators:
  euler  MuJoCo's mj_Euler: semi-implicit (dq first, then q with the new dq)
         with the damping implicit, (M + A + h D) qacc = f_without_damping -
         D dq; with one substep it follows armsim step for step.
  rk4    classical Runge-Kutta 4 on (q, dq), damping explicit.
"""
import numpy as np

from armctl import linalg


class Plant:
    """One arm's state and step. `arm` is an armctl.arms.Arm."""

    def __init__(self, arm, dt=0.001, integrator="rk4", substeps=1, safe_damping=20.0,
                 external_force=None):
        if integrator not in ("rk4", "euler"):
            raise ValueError(f"unknown integrator {integrator!r}; expected rk4 or euler")
        if substeps < 1:
            raise ValueError(f"substeps must be >= 1, not {substeps}")
        self.arm = arm
        self.n = arm.ndof
        self.dt = dt
        self.integrator = integrator
        self.substeps = substeps
        self.safe_damping = safe_damping
        f = np.zeros(3) if external_force is None else np.asarray(external_force, dtype=float)
        if f.shape != (3,) or not np.all(np.isfinite(f)):
            raise ValueError(f"external_force: 3 finite numbers (N), not {external_force!r}")
        self.external_force = f
        self._coms = [fr for fr, k in zip(arm.frames, arm.frame_kinds) if k == "com"]
        self.frame = arm.ee_frame
        # the generated osc_terms (Arm.osc_terms_into, unchecked) into buffers
        # allocated once: Arm.osc_terms validates and allocates on every call,
        # which at 4 calls per RK4 step is most of a 1 ms period on a loaded
        # machine (the plant's own q, dq are always finite)
        n = arm.ndof
        self._fid = arm.frame_id(arm.ee_frame)
        self._buf = [np.zeros(16), np.zeros(6 * n), np.zeros(n * n), np.zeros(n), np.zeros(n)]
        self._qb, self._dqb = np.zeros(n), np.zeros(n)
        self.tau_max = np.where(np.isfinite(arm.tau_max) & (arm.tau_max > 0), arm.tau_max, np.inf)
        self.reset()

    def reset(self, q=None, dq=None):
        self.q = np.array(self.arm.q_rest if q is None else q, dtype=float)
        self.dq = np.zeros(self.n) if dq is None else np.array(dq, dtype=float)
        self.tau_applied = np.zeros(self.n)
        self.t = 0.0

    def _terms(self, q, dq):
        n = self.n
        self._qb[:] = q
        self._dqb[:] = dq
        self.arm.osc_terms_into(self._fid, self._qb, self._dqb, *self._buf)
        M = self._buf[2].reshape(n, n).copy()
        M[np.diag_indices(n)] += self.arm.armature
        return M, self._buf[3].copy(), self._buf[4].copy()

    def _acc(self, q, dq, tau, damp):
        M, g, c = self._terms(q, dq)
        return linalg.cholesky_solve(M, tau - c - g - damp * dq)

    def step(self, tau):
        """One period with joint torque tau (None: the safe action). Returns the applied torque."""
        if tau is None:
            u = np.zeros(self.n)
            damp = self.arm.damping + self.safe_damping
        else:
            u = np.clip(np.asarray(tau[:self.n], dtype=float), -self.tau_max, self.tau_max)
            damp = self.arm.damping
        f = u + self.external_torque(self.q)
        h = self.dt / self.substeps
        q, dq = self.q, self.dq
        for _ in range(self.substeps):
            if self.integrator == "euler":
                M, g, c = self._terms(q, dq)
                M[np.diag_indices(self.n)] += h * damp
                a = linalg.cholesky_solve(M, f - c - g - damp * dq)
                dq = dq + h * a
                q = q + h * dq
            else:
                k1q, k1v = dq, self._acc(q, dq, f, damp)
                k2q = dq + 0.5 * h * k1v
                k2v = self._acc(q + 0.5 * h * k1q, k2q, f, damp)
                k3q = dq + 0.5 * h * k2v
                k3v = self._acc(q + 0.5 * h * k2q, k3q, f, damp)
                k4q = dq + h * k3v
                k4v = self._acc(q + h * k3q, k4q, f, damp)
                q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
                dq = dq + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        self.q, self.dq = q, dq
        self.tau_applied = u   # the motors' torque (STATE's tau), without the external force
        self.t += self.dt
        return u

    def external_torque(self, q):
        """sum over links of J_com(q)^T F (zeros without an external force)."""
        if not self.external_force.any():
            return np.zeros(self.n)
        return sum(self.arm.J(c, q)[:3].T @ self.external_force for c in self._coms)

    def energy(self):
        """Kinetic energy 1/2 dq' (M + A) dq (for the physics tests; no potential term)."""
        M, _, _ = self._terms(self.q, self.dq)
        return 0.5 * float(self.dq @ M @ self.dq)
