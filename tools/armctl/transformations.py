"""Orientation maths with abr_control's (Gohlke transformations.py) names and conventions.

Thin ctypes bindings over the armctl C core (core/src/rot.c, armctl_rot_*):
quaternions are [w, x, y, z] with the Hamilton product; Euler axis codes are
the 24 strings 'sxyz' ... 'rzyz' ('rxyz' = Rx Ry Rz, 'sxyz' = Rz Ry Rx);
matrices returned by euler_matrix / quaternion_matrix are 4x4 homogeneous,
as in transformations.py. Errors from the C (NaN input, unknown axis code,
zero quaternion) raise ValueError naming the argument and the armctl status.

Differences from transformations.py, on purpose:
  * quaternion_from_matrix uses Shepperd's method on the 3x3 part (the C
    core's); `isprecise` is accepted and ignored. For a rotation matrix the
    result equals the eigenvector method's (w >= 0); for a non-orthonormal
    matrix it is not the least-squares fit.
  * quaternion_from_euler returns w >= 0 (transformations.py may return -q,
    the same rotation).
  * axes must be one of the 24 strings (no tuple form); quaternion_slerp
    supports only spin=0, shortestpath=True, fraction in [0, 1].
"""
import numpy as np

from armctl import _ffi
from armctl._ffi import CS, D, I, P, S, arr, check, ptr

_C = _ffi.Binding({
    "armctl_rot_axes_from_chars": ([CS, S], I),
    "armctl_rot_axes_name": ([I], CS),
    "armctl_rot_quat_mul": ([P, P, P], None),
    "armctl_rot_quat_conj": ([P, P], None),
    "armctl_rot_quat_to_mat": ([P, P], None),
    "armctl_rot_mat_to_quat": ([P, P], I),
    "armctl_rot_euler_to_mat": ([P, I, P], I),
    "armctl_rot_mat_to_euler": ([P, I, P], I),
    "armctl_rot_euler_to_quat": ([P, I, P], I),
    "armctl_rot_quat_to_euler": ([P, I, P], I),
    "armctl_rot_slerp": ([P, P, D, P], I),
    "armctl_rot_quat_from_axis_angle": ([P, D, P], I),
    "armctl_rot_quat_from_rotvec": ([P, P], I),
    "armctl_rot_quat_to_rotvec": ([P, P], I),
    "armctl_rot_quat_angle": ([P, P], D),
})
_axes = None


def __getattr__(name):
    """AXES: the 24 axis codes in the order of the C ids, read from the C
    (armctl_rot_axes_name; listed once in core/include/armctl/xmacro.h) on first use."""
    global _axes
    if name == "AXES":
        if _axes is None:
            _axes = tuple(_C.lib.armctl_rot_axes_name(i).decode()
                          for i in range(_ffi.const("ARMCTL_ROT_NAXES")))
        return _axes
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _axes_id(axes):
    """C id of an axis code string; the C sees its length, so "rxyz\0junk" is rejected."""
    if not isinstance(axes, str):
        raise ValueError(f"axes: must be an axis code string such as 'rxyz', got {axes!r}")
    b = axes.encode()
    return check(_C.lib.armctl_rot_axes_from_chars(b, len(b)), f"axes: unknown code {axes!r}")


def _mat3(matrix):
    M = arr(matrix, name="matrix")
    if M.shape not in ((3, 3), (4, 4)):
        raise ValueError(f"matrix: expected a 3x3 or 4x4 matrix, got shape {M.shape}")
    return np.ascontiguousarray(M[:3, :3])


def _hom(R):
    M = np.identity(4)
    M[:3, :3] = R
    return M


def quaternion_multiply(quaternion1, quaternion0):
    """Hamilton product quaternion1 (x) quaternion0, so R(q1 (x) q0) = R(q1) R(q0)."""
    a = arr(quaternion1, (4,), "quaternion1")
    b = arr(quaternion0, (4,), "quaternion0")
    out = np.zeros(4)
    _C.lib.armctl_rot_quat_mul(ptr(a), ptr(b), ptr(out))
    return out


def quaternion_conjugate(quaternion):
    """[w, -x, -y, -z]."""
    q = arr(quaternion, (4,), "quaternion")
    out = np.zeros(4)
    _C.lib.armctl_rot_quat_conj(ptr(q), ptr(out))
    return out


def quaternion_inverse(quaternion):
    """Inverse conj(q) / |q|^2 (equals the conjugate for a unit quaternion)."""
    q = arr(quaternion, (4,), "quaternion")
    return quaternion_conjugate(q) / np.dot(q, q)


def quaternion_matrix(quaternion):
    """4x4 homogeneous rotation matrix of a quaternion (normalised first; zero gives I)."""
    q = arr(quaternion, (4,), "quaternion")
    R = np.zeros(9)
    _C.lib.armctl_rot_quat_to_mat(ptr(q), ptr(R))
    return _hom(R.reshape(3, 3))


def quaternion_from_matrix(matrix, isprecise=False):
    """Unit quaternion [w, x, y, z] with w >= 0 of the rotation part of a 3x3 or 4x4 matrix."""
    del isprecise  # Shepperd's method is used either way (see module doc)
    R = _mat3(matrix)
    q = np.zeros(4)
    check(_C.lib.armctl_rot_mat_to_quat(ptr(R), ptr(q)), "matrix")
    return q


def euler_matrix(ai, aj, ak, axes='sxyz'):
    """4x4 homogeneous rotation matrix of Euler angles (rad) under an axis code."""
    a = _axes_id(axes)
    e = arr([ai, aj, ak], name="ai, aj, ak")
    R = np.zeros(9)
    check(_C.lib.armctl_rot_euler_to_mat(ptr(e), a, ptr(R)), "ai, aj, ak")
    return _hom(R.reshape(3, 3))


def euler_from_matrix(matrix, axes='sxyz'):
    """Euler angles (ai, aj, ak) in rad of a 3x3/4x4 rotation matrix under an axis code."""
    a = _axes_id(axes)
    R = _mat3(matrix)
    e = np.zeros(3)
    check(_C.lib.armctl_rot_mat_to_euler(ptr(R), a, ptr(e)), "matrix")
    return float(e[0]), float(e[1]), float(e[2])


def quaternion_from_euler(ai, aj, ak, axes='sxyz'):
    """Quaternion [w, x, y, z] (w >= 0) of Euler angles (rad) under an axis code."""
    a = _axes_id(axes)
    e = arr([ai, aj, ak], name="ai, aj, ak")
    q = np.zeros(4)
    check(_C.lib.armctl_rot_euler_to_quat(ptr(e), a, ptr(q)), "ai, aj, ak")
    return q


def euler_from_quaternion(quaternion, axes='sxyz'):
    """Euler angles (ai, aj, ak) in rad of a quaternion under an axis code."""
    a = _axes_id(axes)
    q = arr(quaternion, (4,), "quaternion")
    e = np.zeros(3)
    check(_C.lib.armctl_rot_quat_to_euler(ptr(q), a, ptr(e)), "quaternion")
    return float(e[0]), float(e[1]), float(e[2])


def quaternion_slerp(quat0, quat1, fraction, spin=0, shortestpath=True):
    """Spherical linear interpolation along the shorter arc; fraction in [0, 1]."""
    if spin != 0 or not shortestpath:
        raise ValueError("spin, shortestpath: only spin=0, shortestpath=True are supported")
    a = arr(quat0, (4,), "quat0")
    b = arr(quat1, (4,), "quat1")
    out = np.zeros(4)
    fraction = float(fraction)
    rc = _C.lib.armctl_rot_slerp(ptr(a), ptr(b), fraction, ptr(out))
    # EINVAL/ENONFINITE come from the fraction unless a quaternion is zero or not finite
    bad_q = [n for n, q in (("quat0", a), ("quat1", b))
             if not np.all(np.isfinite(q)) or not q.any()]
    check(rc, bad_q[0] if bad_q else "fraction")
    return out


def quaternion_about_axis(angle, axis):
    """Quaternion of a rotation by `angle` rad about `axis` (normalised)."""
    v = arr(axis, (3,), "axis")
    q = np.zeros(4)
    check(_C.lib.armctl_rot_quat_from_axis_angle(ptr(v), float(angle), ptr(q)), "angle, axis")
    return q


def quaternion_from_rotvec(rotvec):
    """Quaternion of a rotation vector (axis * angle, rad); exact near zero."""
    v = arr(rotvec, (3,), "rotvec")
    q = np.zeros(4)
    check(_C.lib.armctl_rot_quat_from_rotvec(ptr(v), ptr(q)), "rotvec")
    return q


def quaternion_to_rotvec(quaternion):
    """Rotation vector (axis * angle, angle in [0, pi]) of a quaternion."""
    q = arr(quaternion, (4,), "quaternion")
    v = np.zeros(3)
    check(_C.lib.armctl_rot_quat_to_rotvec(ptr(q), ptr(v)), "quaternion")
    return v


def quaternion_angle(quat0, quat1):
    """Angle (rad, in [0, pi]) of the rotation taking quat0 to quat1."""
    a = arr(quat0, (4,), "quat0")
    b = arr(quat1, (4,), "quat1")
    return float(_C.lib.armctl_rot_quat_angle(ptr(a), ptr(b)))


def unit_vector(data, axis=None, out=None):
    """data divided by its Euclidean norm along `axis` (all elements if None), as in
    transformations.py. Generic numpy array handling, not core maths, so it stays here."""
    data = np.array(data, dtype=np.float64, copy=True)
    if out is not None:
        out[...] = data
        data = out
    if axis is None:
        if data.ndim == 1:
            data /= np.sqrt(np.dot(data, data))
            return data if out is None else None
        data /= np.sqrt(np.sum(data * data))
    else:
        n = np.sqrt(np.sum(data * data, axis=axis, keepdims=True))
        data /= n
    return data if out is None else None


def random_quaternion(rand=None):
    """Uniformly distributed unit quaternion (Shoemake's subgroup method); `rand` is
    three numbers in [0, 1) or None for numpy's global generator."""
    r = np.random.rand(3) if rand is None else np.asarray(rand, dtype=np.float64)
    r1, r2 = np.sqrt(1.0 - r[0]), np.sqrt(r[0])
    t1, t2 = 2.0 * np.pi * r[1], 2.0 * np.pi * r[2]
    return np.array([np.cos(t2) * r2, np.sin(t1) * r1, np.cos(t1) * r1, np.sin(t2) * r2])
