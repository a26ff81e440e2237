"""Rotation maths, once for all of codegen: quaternions [w x y z] and 3x3 matrices.

Two families on purpose, because each must reproduce someone's rounding:
- plain-Python tuples/lists that replay MuJoCo 2.2's own routines (quat2mat =
  mju_quat2Mat, mat2quat = mju_mat2Quat, eig3 = mju_eig3), used by the MJCF
  reader so frames and inertias match the simulator to the last bit;
- numpy versions used by the URDF/DH converters (quat_from_mat = Shepperd with
  w >= 0, rpy_matrix, rx, rz), whose %.17g output is committed
  (sim/models/ur5e.xml), so their arithmetic must not change either.
"""
import math

import numpy as np


def qmul(a, b):
    """Hamilton product a (x) b, [w x y z]."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def qnorm(q):
    n = math.sqrt(sum(x * x for x in q))
    return tuple(x / n for x in q)


def quat2mat(q):
    """Row-major 3x3 rotation of a unit quaternion (as mju_quat2Mat)."""
    w, x, y, z = q
    return [[w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z]]


def mat2quat(R):
    """Unit quaternion of a rotation matrix (as mju_mat2Quat)."""
    tr = R[0][0] + R[1][1] + R[2][2]
    if tr > 0:
        w = 0.5 * math.sqrt(1 + tr)
        q = (w, (R[2][1] - R[1][2]) / (4 * w), (R[0][2] - R[2][0]) / (4 * w), (R[1][0] - R[0][1]) / (4 * w))
    elif R[0][0] > R[1][1] and R[0][0] > R[2][2]:
        x = 0.5 * math.sqrt(1 + R[0][0] - R[1][1] - R[2][2])
        q = ((R[2][1] - R[1][2]) / (4 * x), x, (R[0][1] + R[1][0]) / (4 * x), (R[0][2] + R[2][0]) / (4 * x))
    elif R[1][1] > R[2][2]:
        y = 0.5 * math.sqrt(1 - R[0][0] + R[1][1] - R[2][2])
        q = ((R[0][2] - R[2][0]) / (4 * y), (R[0][1] + R[1][0]) / (4 * y), y, (R[1][2] + R[2][1]) / (4 * y))
    else:
        z = 0.5 * math.sqrt(1 - R[0][0] - R[1][1] + R[2][2])
        q = ((R[1][0] - R[0][1]) / (4 * z), (R[0][2] + R[2][0]) / (4 * z), (R[1][2] + R[2][1]) / (4 * z), z)
    return qnorm(q)


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(A):
    return [[A[j][i] for j in range(3)] for i in range(3)]


def matvec(A, v):
    return tuple(sum(A[i][k] * v[k] for k in range(3)) for i in range(3))


def vadd(a, b):
    return tuple(x + y for x, y in zip(a, b))


def eig3(mat):
    """MuJoCo 2.2's mju_eig3: Jacobi rotations accumulated in a quaternion,
    eigenvalues sorted decreasing. Returns (eigval[3], quat) so that
    mat = R(quat) diag(eigval) R(quat)^T."""
    eps = 1e-12
    quat = (1.0, 0.0, 0.0, 0.0)
    ev = [0.0, 0.0, 0.0]
    for _ in range(500):
        V = quat2mat(quat)
        D = matmul(matmul(transpose(V), mat), V)
        ev = [D[0][0], D[1][1], D[2][2]]
        d = [D[0][0], D[0][1], D[0][2], D[1][0], D[1][1], D[1][2], D[2][0], D[2][1], D[2][2]]
        if abs(d[1]) > abs(d[2]) and abs(d[1]) > abs(d[5]):
            rk, ck, rotk = 0, 1, 2
        elif abs(d[2]) > abs(d[5]):
            rk, ck, rotk = 0, 2, 1
        else:
            rk, ck, rotk = 1, 2, 0
        off = d[3 * rk + ck]
        if abs(off) < eps:
            break
        tau = (d[4 * ck] - d[4 * rk]) / (2 * off)
        if tau >= 0:
            t = 1.0 / (tau + math.sqrt(1 + tau * tau))
        else:
            t = -1.0 / (-tau + math.sqrt(1 + tau * tau))
        c = 1.0 / math.sqrt(1 + t * t)
        if c > 1.0 - eps:
            break
        tmp = [0.0, 0.0, 0.0, 0.0]
        tmp[rotk + 1] = -math.sqrt(0.5 - 0.5 * c) if tau >= 0 else math.sqrt(0.5 - 0.5 * c)
        if rotk == 1:
            tmp[rotk + 1] = -tmp[rotk + 1]
        tmp[0] = math.sqrt(1.0 - tmp[rotk + 1] ** 2)
        quat = qnorm(qmul(quat, qnorm(tmp)))
    for j in range(3):
        j1 = j % 2
        if ev[j1] < ev[j1 + 1]:
            ev[j1], ev[j1 + 1] = ev[j1 + 1], ev[j1]
            tmp = [0.707106781186548, 0.0, 0.0, 0.0]
            tmp[(j1 + 2) % 3 + 1] = tmp[0]
            quat = qnorm(qmul(quat, tmp))
    return ev, quat


def quat_from_mat(R):
    """Unit quaternion [w x y z] (w >= 0) of a 3x3 rotation matrix (Shepperd's method)."""
    R = np.asarray(R, dtype=float)
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0:
        s = 2.0 * np.sqrt(1.0 + tr)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    if q[0] < 0:
        q = -q
    return q


def rpy_matrix(rpy):
    """URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    Rx = np.array([[1.0, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1.0, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1.0]])
    return Rz @ Ry @ Rx


def rx(a):
    """Rotation by angle a about x (numpy)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def rz(a):
    """Rotation by angle a about z (numpy)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
