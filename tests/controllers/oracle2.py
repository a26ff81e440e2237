"""Test-only numpy transcription of abr_control's Sliding, AvoidJointLimits
and AvoidObstacles, written from the reference text
(../shared/reference/abr_control.md 2.3 and 2.5), never from armctl's C.
Part 1's oracle.py supplies the shared pieces (mass, the [D1]-[D3]
conventions) and is imported, not edited. Used by test_oracle2.py; never
imported by the armctl package.

Where armctl differs on purpose (README.md, "Differences from abr_control"),
this transcription follows armctl and says so at that line, besides
oracle.py's [D1] (+g), [D3] (armature):
  [D4] Sliding's pinv cut-off is rcond = 1e-15 (abr_control's numpy 1.x default);
  [D5] AvoidJointLimits works in the arm's own q convention: no -pi shift of
       q and of the limits (it cancels in every difference); None = NaN;
  [D6] AvoidObstacles' segments run between the joints' anchor frames (then
       EE) and the closest point's Jacobian is the anchor frame's offset
       Jacobian (abr_control: joint<i> frames, link<i+1>'s COM and T_inv:
       the same point fixed in the same link); a zero-length segment is its
       start point (abr_control's 0/0 skipped it).
"""
import numpy as np

import oracle

mass = oracle.mass


class Sliding:
    def __init__(self, arm, kd=160.0, lamb=30.0, cartesian=True):
        self.arm, self.kd, self.lamb, self.cartesian = arm, kd, lamb, cartesian

    def generate(self, q, dq, target, target_velocity=0, target_acc=0, ref_frame="EE", offset=None):
        arm, lamb = self.arm, self.lamb
        if self.cartesian:
            tv = np.broadcast_to(np.asarray(target_velocity, float), (3,))
            ta = np.broadcast_to(np.asarray(target_acc, float), (3,))
            J = arm.J(ref_frame, q, x=offset)[:3]
            xyz = arm.Tx(ref_frame, q, x=offset)
            dxyz = J @ dq
            J_inv = np.linalg.pinv(J, rcond=1e-15)  # [D4]
            dJ = arm.dJ(ref_frame, q, dq, x=offset)[:3]
            dq_r = J_inv @ (tv + lamb * (np.asarray(target) - xyz))
            ddq_r = J_inv @ (ta + lamb * (tv - dxyz) - dJ @ dq_r)
        else:
            n = arm.ndof
            tv = np.broadcast_to(np.asarray(target_velocity, float), (n,))
            ta = np.broadcast_to(np.asarray(target_acc, float), (n,))
            dq_r = tv - lamb * (q - np.asarray(target))
            ddq_r = ta - lamb * (dq - tv)
        self.s = dq - dq_r
        M = mass(arm, q)  # [D3]
        C = arm.C(q, dq)
        g = arm.g(q)  # [D1]: the holding torque; abr_control adds its own (opposite) g
        return M @ ddq_r + C @ dq_r + g - self.kd * self.s


class AvoidJointLimits:
    def __init__(self, arm, min_joint_angles=None, max_joint_angles=None, max_torque=None,
                 cross_zero=None, gradient=None):
        n = arm.ndof
        self.arm = arm

        def lim(x, model):
            if x is None:
                return np.where(arm.joint_limited, model, np.nan)
            return np.array([np.nan if v is None else float(v) for v in x])  # [D5] None = NaN

        mn, mx = lim(min_joint_angles, arm.q_min), lim(max_joint_angles, arm.q_max)  # [D5] no shift
        self.cross_zero = np.zeros(n, bool) if cross_zero is None else np.array(cross_zero, bool)
        self.gradient = np.zeros(n, bool) if gradient is None else np.array(gradient, bool)
        self.min, self.max = mn.copy(), mx.copy()
        self.max[self.cross_zero] = mn[self.cross_zero]  # swapped for cross_zero joints
        self.min[self.cross_zero] = mx[self.cross_zero]
        self.no_min, self.no_max = np.isnan(self.min), np.isnan(self.max)
        self.max_torque = np.ones(n) if max_torque is None else np.broadcast_to(
            np.asarray(max_torque, float), (n,)).copy()

    def generate(self, q, dq=None):
        n = self.arm.ndof
        mn, mx, tau, cz, gr = self.min, self.max, self.max_torque, self.cross_zero, self.gradient
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            closer_to_min_index = np.abs(q - mn) >= np.abs(q - mx)
            closer_to_max_index = np.abs(q - mn) <= np.abs(q - mx)
            a_min = np.zeros(n)
            a_max = np.zeros(n)
            a_min[gr] = np.minimum(np.exp(1.0 / (q[gr] - mn[gr])), tau[gr])
            a_max[gr] = -np.minimum(np.exp(-1.0 / (q[gr] - mx[gr])), tau[gr])
            min_index = (q - mn) < 0
            max_index = (q - mx) > 0
            min_index[cz] = min_index[cz] & ((q[cz] - mx[cz]) > 0) & closer_to_max_index[cz]
            max_index[cz] = max_index[cz] & ((q[cz] - mn[cz]) < 0) & closer_to_min_index[cz]
        a_min[min_index] = tau[min_index]
        a_min[self.no_min] = 0.0
        a_max[max_index] = -tau[max_index]
        a_max[self.no_max] = 0.0
        return a_min + a_max


class AvoidObstacles:
    def __init__(self, arm, obstacles=None, threshold=0.2, gain=1, maximum=500):
        self.arm, self.threshold, self.gain, self.maximum = arm, threshold, gain, maximum
        self.obstacles = np.zeros((0, 4)) if obstacles is None else np.array(obstacles, float)
        # [D6] segment i: anchor of joint i -> anchor of joint i+1 (or EE)
        self.frames = [j + ":anchor" for j in arm.joint_names] + [arm.ee_frame]

    def set_obstacles(self, obstacles):
        self.obstacles = np.array(obstacles, float)

    def generate(self, q, dq=None):
        arm = self.arm
        n = arm.ndof
        u_psp = np.zeros(n)
        self.term_scale = np.zeros(n)  # sum of |each obstacle-segment term| (for test tolerances)
        M = mass(arm, q)  # [D3]
        for obstacle in self.obstacles:
            v = np.array(obstacle[:3])
            for ii in range(n):
                p1 = arm.Tx(self.frames[ii], q)
                p2 = arm.Tx(self.frames[ii + 1], q)
                vec_line = p2 - p1
                vec_ob_line = v - p1
                den = np.sum(vec_line ** 2)
                projection = np.dot(vec_ob_line, vec_line) / den if den > 0 else 0.0  # [D6]
                if projection < 0:
                    closest = p1
                elif projection > 1:
                    closest = p2
                else:
                    closest = p1 + projection * vec_line
                dist = np.sqrt(np.sum((v - closest) ** 2))
                rho = max(dist - obstacle[3], self.threshold / 50)
                if rho < self.threshold:
                    eta = 0.02
                    drhodx = (v - closest) / rho
                    Fpsp = eta * (1.0 / rho - 1.0 / self.threshold) * 1.0 / rho ** 1.5 * drhodx
                    T = arm.T(self.frames[ii], q)
                    m = T[:3, :3].T @ (closest - T[:3, 3])  # [D6] T_inv of the anchor frame
                    Jpsp = arm.J(self.frames[ii], q, x=m)[:3]
                    Mxpsp_inv = Jpsp @ (np.linalg.inv(M) @ Jpsp.T)
                    Mxpsp = np.linalg.pinv(Mxpsp_inv, rcond=0.01)
                    term = -1 * (Jpsp.T @ (Mxpsp @ Fpsp))
                    u_psp += term
                    self.term_scale += np.abs(term) * abs(self.gain)
        return np.clip(u_psp * self.gain, -self.maximum, self.maximum)
