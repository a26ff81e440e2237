"""A test-only numpy transcription of abr_control's controllers, written from
the reference text (../shared/reference/abr_control.md section 2), never from
armctl's C. Used by test_oracle.py to check armctl.controllers; never
imported by the armctl package.

Arm quantities (J, M, g, C dq, T) come from armctl.arms (the generated
dynamics, checked against MuJoCo in tests/codegen); everything a controller
does with them is done here again, in numpy, with numpy's own inv / det /
pinv, and the orientation maths written out from the definitions.

Where armctl differs on purpose (README.md, "Differences from abr_control"),
this transcription follows armctl and says so at that line:
  [D1] g holds the arm: abr_control's `u -= g` is `u += g` here;
  [D2] C dq is added (abr_control subtracts its C dq, which has the textbook
       sign, so it would double the Coriolis torque instead of cancelling it);
  [D3] M is M + diag(armature) (zero for the shipped arms).
"""
import numpy as np


# ---- orientation maths from the definitions (Hamilton, [w x y z]) ----------

def quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def quat_conj(q):
    return np.array([q[0], -q[1], -q[2], -q[3]])


def _axis_quat(axis, angle):
    q = np.zeros(4)
    q[0] = np.cos(angle / 2)
    q[1 + axis] = np.sin(angle / 2)
    return q


def quat_from_euler_rxyz(a, b, c):
    """R = Rx(a) Ry(b) Rz(c) (rotating axes), as the product of axis quaternions."""
    q = quat_mul(quat_mul(_axis_quat(0, a), _axis_quat(1, b)), _axis_quat(2, c))
    return q / np.linalg.norm(q)


def _rot(axis, t):
    c, s = np.cos(t), np.sin(t)
    if axis == 0:
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 1:
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def euler_matrix_rxyz(a, b, c):
    return _rot(0, a) @ _rot(1, b) @ _rot(2, c)


def quat_from_matrix(R):
    """Unit quaternion of R with w >= 0: the dominant eigenvector of Bar-Itzhack's
    symmetric 4x4 K (the eigenvector method abr_control's transformations use)."""
    m00, m01, m02 = R[0]
    m10, m11, m12 = R[1]
    m20, m21, m22 = R[2]
    K = np.array([[m00 - m11 - m22, 0, 0, 0],
                  [m01 + m10, m11 - m00 - m22, 0, 0],
                  [m02 + m20, m12 + m21, m22 - m00 - m11, 0],
                  [m21 - m12, m02 - m20, m10 - m01, m00 + m11 + m22]]) / 3.0
    w, V = np.linalg.eigh(K)
    v = V[[3, 0, 1, 2], np.argmax(w)]
    if v[0] < 0:
        v = -v
    return v / np.linalg.norm(v)


def wrap(x):
    """abr_control's ((x + pi) mod 2 pi) - pi, numpy floor modulo."""
    return ((x + np.pi) % (np.pi * 2)) - np.pi


# ---- controllers -----------------------------------------------------------

def mass(arm, q, use_armature=True):
    M = arm.M(q)
    if use_armature:
        M = M + np.diag(arm.armature)  # [D3]
    return M


def Mx(M, J, threshold=1e-3, strict=False):
    """_Mx of 2.1 step 2 (strict=True: Floating's '>' comparison). Returns (Mx, Minv, singular)."""
    Minv = np.linalg.inv(M)
    Mx_inv = J @ Minv @ J.T
    d = abs(np.linalg.det(Mx_inv))
    ok = d > threshold if strict else d >= threshold
    if ok:
        return np.linalg.inv(Mx_inv), Minv, False
    return np.linalg.pinv(Mx_inv, rcond=threshold * 0.1), Minv, True


class OSC:
    def __init__(self, arm, kp=1, ko=None, kv=None, ki=0, vmax=None, ctrlr_dof=None,
                 null_controllers=None, use_g=True, use_C=False, orientation_algorithm=0):
        self.arm = arm
        self.kp = kp
        self.ko = kp if ko is None else ko
        self.kv = np.sqrt(self.kp + self.ko) if kv is None else kv
        self.ki = ki
        self.vmax = vmax
        self.ctrlr_dof = np.array([True, True, True, False, False, False] if ctrlr_dof is None
                                  else ctrlr_dof, dtype=bool)
        self.null = [] if null_controllers is None else null_controllers
        self.use_g, self.use_C, self.alg = use_g, use_C, orientation_algorithm
        self.K = np.array([self.kp] * 3 + [self.ko] * 3)
        if vmax is not None:
            self.sp = vmax[0] * self.kv / self.kp
            self.so = vmax[1] * self.kv / self.ko
        self.E = np.zeros(6)
        self.singular = None

    def reset_integrator(self):
        self.E = np.zeros(6)

    def orientation_error(self, abg, q, ref_frame):
        R = self.arm.R(ref_frame, q)
        if self.alg == 0:
            qd = quat_from_euler_rxyz(*abg)
            qe = quat_from_matrix(R)
            qr = quat_mul(qd, quat_conj(qe))
            return -np.sign(qr[0]) * qr[1:]
        Rd = euler_matrix_rxyz(*abg)
        qed = quat_from_matrix(R.T @ Rd)
        return -R @ qed[1:]

    def generate(self, q, dq, target, target_velocity=None, ref_frame="EE", xyz_offset=None):
        arm = self.arm
        tv = np.zeros(6) if target_velocity is None else np.asarray(target_velocity, float)
        J = arm.J(ref_frame, q, x=xyz_offset)[self.ctrlr_dof]
        M = mass(arm, q)
        Lam, Minv, self.singular = Mx(M, J)
        e = np.zeros(6)
        if self.ctrlr_dof[:3].any():
            e[:3] = arm.Tx(ref_frame, q, x=xyz_offset) - target[:3]
        if self.ctrlr_dof[3:].any():
            e[3:] = self.orientation_error(target[3:], q, ref_frame)
        if self.ki != 0:
            self.E = self.E + e
            e = e + self.ki * self.E
        if self.vmax is None:
            e = self.K * e
        else:
            n_p, n_o = np.linalg.norm(e[:3]), np.linalg.norm(e[3:])
            e[:3] = self.kp * e[:3] * (self.sp / n_p) if n_p > self.sp else self.kp * e[:3]
            e[3:] = self.ko * e[3:] * (self.so / n_o) if n_o > self.so else self.ko * e[3:]
        if np.all(tv == 0):
            u = -self.kv * (M @ dq)
        else:
            xd = np.zeros(6)
            xd[self.ctrlr_dof] = J @ dq
            e = e + self.kv * (xd - tv)
            u = np.zeros(arm.ndof)
        u = u - J.T @ (Lam @ e[self.ctrlr_dof])
        if self.use_C:
            u = u + arm.Cdq(q, dq)  # [D2]
        self.training_signal = u.copy()
        if self.use_g:
            u = u + arm.g(q)  # [D1]
        for c in self.null:
            uc = c.generate(q, dq)
            Jbar = Minv @ J.T @ Lam
            Nproj = np.eye(arm.ndof) - J.T @ Jbar.T
            u = u + Nproj @ uc
        return u


class Damping:
    def __init__(self, arm, kv):
        self.arm, self.kv = arm, kv

    def generate(self, q, dq):
        return -self.kv * (mass(self.arm, q) @ dq)


class RestingConfig:
    def __init__(self, arm, rest_angles, kp=1, kv=None):
        self.arm, self.rest = arm, list(rest_angles)
        self.kp = kp
        self.kv = np.sqrt(kp) if kv is None else kv

    def generate(self, q, dq):
        qe = np.array([0.0 if r is None else wrap(r - qi) for r, qi in zip(self.rest, q)])
        return mass(self.arm, q) @ (self.kp * qe - self.kv * dq)


class Joint:
    def __init__(self, arm, kp=1, kv=None, account_for_gravity=True):
        self.arm, self.kp = arm, kp
        self.kv = np.sqrt(kp) if kv is None else kv
        self.grav = account_for_gravity

    def generate(self, q, dq, target, target_velocity=None):
        tv = np.zeros(self.arm.ndof) if target_velocity is None else target_velocity
        qe = wrap(np.asarray(target) - q)
        u = mass(self.arm, q) @ (self.kp * qe + self.kv * (tv - dq))
        if self.grav:
            u = u + self.arm.g(q)  # [D1]
        return u


class Floating:
    def __init__(self, arm, dynamic=False, task_space=False):
        self.arm, self.dynamic, self.task_space = arm, dynamic, task_space

    def generate(self, q, dq=None):
        arm = self.arm
        g = arm.g(q)
        if self.task_space:
            J = arm.J("EE", q)[:3]
            M = mass(arm, q)
            Lam, Minv, self.singular = Mx(M, J, strict=True)
            Jbar = Minv @ J.T @ Lam
            u = J.T @ (Jbar.T @ g)  # [D1]: abr_control's J^T (-Jbar^T g_abr)
        else:
            u = g.copy()  # [D1]
        if self.dynamic:
            u = u - mass(arm, q) @ dq
        return u
