"""armctl.transformations (C core armctl_rot_*) against scipy.spatial.transform and
products of elementary rotations computed in numpy here.

scipy quaternions are [x, y, z, w]; ours are [w, x, y, z]. scipy 'XYZ'
(upper case, intrinsic) is our 'rxyz' = Rx Ry Rz; scipy 'xyz' (lower case,
extrinsic) is our 'sxyz' = Rz Ry Rx. Tolerances: 1e-12 on entries of
matrices and unit quaternions built from angles of order 1 (a few ulps times
the dozen flops involved); Euler angles 1e-9 away from gimbal lock (the
atan2 of entries near 0 amplifies rounding by at most 1/cy, cy >= 1e-3 here).
"""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from armctl import transformations as tf

RNG = np.random.default_rng(20261214)
N = 200
TOL = 1e-12


def elem(axis, a):
    c, s = math.cos(a), math.sin(a)
    if axis == 'x':
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == 'y':
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def compose(code, e):
    """Independent reference: 'r' codes multiply left to right, 's' codes right to left."""
    Rs = [elem(ax, a) for ax, a in zip(code[1:], e)]
    return Rs[0] @ Rs[1] @ Rs[2] if code[0] == 'r' else Rs[2] @ Rs[1] @ Rs[0]


def scipy_seq(code):
    return code[1:].upper() if code[0] == 'r' else code[1:]


def to_scipy(q):
    return np.array([q[1], q[2], q[3], q[0]])


def from_scipy(q):
    return np.array([q[3], q[0], q[1], q[2]])


def same_rotation(qa, qb, tol):
    return min(np.max(np.abs(qa - qb)), np.max(np.abs(qa + qb))) < tol


def _odd(code):
    """True if the code's first two axes are in odd (anti-cyclic) order, e.g. x z or z y."""
    return code[1:3] in ('xz', 'zy', 'yx')


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def test_all_24_codes_listed():
    assert len(set(tf.AXES)) == 24
    for code in tf.AXES:
        assert code[0] in 'rs' and len(code) == 4
        assert code[1] != code[2] and code[2] != code[3]
    with pytest.raises(ValueError, match="ARMCTL_EINVAL"):
        tf.euler_matrix(0, 0, 0, 'rxxy')


@pytest.mark.parametrize("code", tf.AXES)
def test_euler_matrix_matches_composition_and_scipy(code):
    for _ in range(N // 4):
        e = RNG.uniform(-np.pi, np.pi, 3)
        M = tf.euler_matrix(*e, axes=code)
        assert M.shape == (4, 4)
        assert np.array_equal(M[3], [0, 0, 0, 1]) and np.array_equal(M[:3, 3], [0, 0, 0])
        R = M[:3, :3]
        np.testing.assert_allclose(R, compose(code, e), rtol=0, atol=TOL)
        np.testing.assert_allclose(R, Rotation.from_euler(scipy_seq(code), e).as_matrix(),
                                   rtol=0, atol=TOL)


@pytest.mark.parametrize("code", tf.AXES)
def test_euler_from_matrix_matches_scipy(code):
    seq = scipy_seq(code)
    for _ in range(N // 4):
        R = Rotation.random(random_state=RNG.integers(1 << 31))
        M = R.as_matrix()
        e = np.array(tf.euler_from_matrix(M, code))
        np.testing.assert_allclose(tf.euler_matrix(*e, axes=code)[:3, :3], M, rtol=0, atol=TOL)
        ref = R.as_euler(seq)
        if code[1] == code[3] and _odd(code):
            # transformations.py negates all angles of odd-parity proper-Euler codes, so
            # its middle angle is in [-pi, 0] where scipy's is in [0, pi]: (a, b, c) and
            # (a + pi, -b, c + pi) are the same rotation.
            ref = np.array([ref[0] + np.pi, -ref[1], ref[2] + np.pi])
        # otherwise the same principal ranges as scipy (middle in [-pi/2, pi/2] or [0, pi])
        np.testing.assert_allclose(wrap(e - ref), 0, atol=1e-9)
        q = from_scipy(R.as_quat())
        np.testing.assert_allclose(wrap(np.array(tf.euler_from_quaternion(q, code)) - ref),
                                   0, atol=1e-9)


@pytest.mark.parametrize("code", tf.AXES)
def test_quaternion_from_euler_matches_scipy(code):
    for _ in range(N // 4):
        e = RNG.uniform(-np.pi, np.pi, 3)
        q = tf.quaternion_from_euler(*e, axes=code)
        assert q[0] >= 0
        ref = from_scipy(Rotation.from_euler(scipy_seq(code), e).as_quat())
        assert same_rotation(q, ref, TOL)
        np.testing.assert_allclose(tf.quaternion_matrix(q)[:3, :3], compose(code, e),
                                   rtol=0, atol=TOL)


@pytest.mark.parametrize("code", tf.AXES)
def test_gimbal_lock_round_trip(code):
    """Middle angle at its degenerate value: the first/third axes coincide; the C puts
    everything into the first angle (third = 0) and the matrix is reproduced."""
    mid = 0.0 if code[1] == code[3] else np.pi / 2
    for sign in (1, -1):
        for _ in range(10):
            e = RNG.uniform(-np.pi, np.pi, 3)
            e[1] = sign * mid if mid else (0.0 if sign > 0 else np.pi)
            M = compose(code, e)
            out = np.array(tf.euler_from_matrix(M, code))
            np.testing.assert_allclose(tf.euler_matrix(*out, axes=code)[:3, :3], M,
                                       rtol=0, atol=1e-12)
            # transformations.py zeroes its third (static-form) angle: ours index 0 for 'r'
            assert out[0 if code[0] == 'r' else 2] == 0.0


def test_quaternion_from_matrix_matches_scipy_and_w_nonnegative():
    for _ in range(N):
        R = Rotation.random(random_state=RNG.integers(1 << 31))
        q = tf.quaternion_from_matrix(R.as_matrix())
        assert q[0] >= 0
        assert abs(np.linalg.norm(q) - 1) < 1e-15
        assert same_rotation(q, from_scipy(R.as_quat()), TOL)
        # 4x4 input reads the rotation part
        M = np.identity(4)
        M[:3, :3] = R.as_matrix()
        M[:3, 3] = [1, 2, 3]
        np.testing.assert_array_equal(tf.quaternion_from_matrix(M), q)


@pytest.mark.parametrize("axis", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -2, 3]])
def test_quaternion_from_matrix_near_half_turn(axis):
    """Rotations of (nearly) pi, where the trace branch would lose all accuracy."""
    axis = np.array(axis, float) / np.linalg.norm(axis)
    for ang in (np.pi, np.pi - 1e-9, np.pi - 1e-5, -np.pi + 1e-7):
        R = Rotation.from_rotvec(axis * ang)
        q = tf.quaternion_from_matrix(R.as_matrix())
        assert q[0] >= 0
        assert same_rotation(q, from_scipy(R.as_quat()), 1e-12)


def test_quaternion_matrix_matches_scipy():
    for _ in range(N):
        q = RNG.normal(size=4) * RNG.uniform(0.1, 10)  # non-unit: normalised in C
        M = tf.quaternion_matrix(q)
        np.testing.assert_allclose(M[:3, :3], Rotation.from_quat(to_scipy(q)).as_matrix(),
                                   rtol=0, atol=TOL)
        R = M[:3, :3]
        np.testing.assert_allclose(R @ R.T, np.eye(3), rtol=0, atol=TOL)
        assert abs(np.linalg.det(R) - 1) < TOL
    np.testing.assert_array_equal(tf.quaternion_matrix([0, 0, 0, 0]), np.identity(4))


def test_multiply_is_hamilton_and_composes_matrices():
    for _ in range(N):
        a = tf.random_quaternion(RNG.random(3))
        b = tf.random_quaternion(RNG.random(3))
        ab = tf.quaternion_multiply(a, b)
        ref = from_scipy((Rotation.from_quat(to_scipy(a)) * Rotation.from_quat(to_scipy(b)))
                         .as_quat())
        assert same_rotation(ab, ref, TOL)
        np.testing.assert_allclose(tf.quaternion_matrix(ab)[:3, :3],
                                   tf.quaternion_matrix(a)[:3, :3] @ tf.quaternion_matrix(b)[:3, :3],
                                   rtol=0, atol=TOL)
        one = tf.quaternion_multiply(a, tf.quaternion_conjugate(a))
        np.testing.assert_allclose(one, [1, 0, 0, 0], rtol=0, atol=TOL)
    # i * j = k exactly
    np.testing.assert_array_equal(tf.quaternion_multiply([0, 1, 0, 0], [0, 0, 1, 0]), [0, 0, 0, 1])


def test_slerp_against_scipy():
    from scipy.spatial.transform import Slerp
    for _ in range(N):
        q0 = tf.random_quaternion(RNG.random(3))
        q1 = tf.random_quaternion(RNG.random(3))
        f = RNG.random()
        out = tf.quaternion_slerp(q0, q1, f)
        s = Slerp([0, 1], Rotation.from_quat([to_scipy(q0), to_scipy(q1)]))
        assert same_rotation(out, from_scipy(s([f]).as_quat()[0]), 1e-12)
        assert abs(np.linalg.norm(out) - 1) < 1e-14


def test_slerp_edge_cases():
    q0 = tf.random_quaternion(RNG.random(3))
    q1 = tf.random_quaternion(RNG.random(3))
    # unit inputs come back bit for bit; others normalised
    np.testing.assert_array_equal(tf.quaternion_slerp(q0, q1, 0.0), q0)
    np.testing.assert_array_equal(tf.quaternion_slerp(q0, q1, 1.0), q1)
    np.testing.assert_allclose(tf.quaternion_slerp(3 * q0, q1, 0.0), q0, rtol=0, atol=2.3e-16)  # 1 ulp
    np.testing.assert_allclose(tf.quaternion_slerp(q0, 2 * q1, 1.0), q1, rtol=0, atol=2.3e-16)
    # antipodal representation: -q1 is the same rotation; the path is the short one
    mid = tf.quaternion_slerp(q0, -q1, 0.5)
    assert tf.quaternion_angle(q0, mid) == pytest.approx(tf.quaternion_angle(q0, q1) / 2,
                                                         abs=1e-12)
    # exactly antipodal: the same rotation, so the result is q0
    np.testing.assert_allclose(tf.quaternion_slerp(q0, -q0, 0.3), q0, rtol=0, atol=1e-15)
    # nearly equal: no 0/0
    q2 = q0 + 1e-13 * RNG.normal(size=4)
    out = tf.quaternion_slerp(q0, q2, 0.5)
    assert np.all(np.isfinite(out))
    np.testing.assert_allclose(out, q0, rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="ARMCTL_EINVAL"):
        tf.quaternion_slerp(q0, q1, 1.5)
    with pytest.raises(ValueError, match="ARMCTL_EINVAL"):
        tf.quaternion_slerp([0, 0, 0, 0], q1, 0.5)


def test_rotvec_and_axis_angle_against_scipy():
    for scale in (1e-12, 1e-7, 1e-3, 1.0, 3.0):
        for _ in range(40):
            v = RNG.normal(size=3)
            v *= scale / np.linalg.norm(v)  # angle = scale < pi
            q = tf.quaternion_from_rotvec(v)
            ref = from_scipy(Rotation.from_rotvec(v).as_quat())
            assert same_rotation(q, ref, 1e-15 + 1e-15 * scale)
            back = tf.quaternion_to_rotvec(q)
            np.testing.assert_allclose(back, Rotation.from_quat(to_scipy(q)).as_rotvec(),
                                       rtol=1e-13, atol=1e-28)
            ang = np.linalg.norm(v)
            qa = tf.quaternion_about_axis(ang, v)
            assert same_rotation(qa, q, 1e-15 + 1e-15 * scale)
    np.testing.assert_array_equal(tf.quaternion_from_rotvec([0, 0, 0]), [1, 0, 0, 0])
    np.testing.assert_array_equal(tf.quaternion_to_rotvec([1, 0, 0, 0]), [0, 0, 0])
    np.testing.assert_array_equal(tf.quaternion_about_axis(0.0, [0, 0, 0]), [1, 0, 0, 0])
    with pytest.raises(ValueError, match="ARMCTL_EINVAL"):
        tf.quaternion_about_axis(0.1, [0, 0, 0])


def test_quaternion_angle_small_and_large():
    q0 = tf.random_quaternion(RNG.random(3))
    for ang in (1e-10, 1e-4, 0.5, 3.0, np.pi):
        d = tf.quaternion_about_axis(ang, RNG.normal(size=3))
        q1 = tf.quaternion_multiply(d, q0)
        assert tf.quaternion_angle(q0, q1) == pytest.approx(ang, rel=1e-10, abs=1e-15)
        assert tf.quaternion_angle(q0, -q1) == pytest.approx(ang, rel=1e-10, abs=1e-15)


def test_nonfinite_raises():
    nan = float('nan')
    with pytest.raises(ValueError, match="ARMCTL_ENONFINITE"):
        tf.euler_matrix(nan, 0, 0, 'rxyz')
    with pytest.raises(ValueError, match="ARMCTL_ENONFINITE"):
        tf.quaternion_from_euler(0, float('inf'), 0, 'sxyz')
    with pytest.raises(ValueError, match="ARMCTL_ENONFINITE"):
        tf.quaternion_from_matrix(np.full((3, 3), nan))
    with pytest.raises(ValueError, match="ARMCTL_ENONFINITE"):
        tf.euler_from_matrix(np.full((3, 3), nan), 'rzyz')
    with pytest.raises(ValueError, match="ARMCTL_ENONFINITE"):
        tf.euler_from_quaternion([nan, 0, 0, 1], 'rzyz')
    with pytest.raises(ValueError, match="ARMCTL_ENONFINITE"):
        tf.quaternion_slerp([1, 0, 0, 0], [1, 0, 0, 0], nan)


def test_unit_vector():
    v = RNG.normal(size=(5, 4))
    np.testing.assert_allclose(tf.unit_vector(v[0]), v[0] / np.linalg.norm(v[0]), rtol=1e-15)
    np.testing.assert_allclose(tf.unit_vector(v, axis=1),
                               v / np.linalg.norm(v, axis=1, keepdims=True), rtol=1e-15)


def test_errors_name_the_argument():
    """ValueError messages start with the argument at fault."""
    q = [1.0, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"^axes: unknown code 'rxxy': ARMCTL_EINVAL"):
        tf.euler_matrix(0, 0, 0, 'rxxy')
    with pytest.raises(ValueError, match=r"^axes: must be an axis code string"):
        tf.quaternion_from_euler(0, 0, 0, axes=(0, 1, 0, 0))
    with pytest.raises(ValueError, match=r"^fraction: ARMCTL_EINVAL"):
        tf.quaternion_slerp(q, q, 1.5)
    with pytest.raises(ValueError, match=r"^fraction: ARMCTL_ENONFINITE"):
        tf.quaternion_slerp(q, q, float('nan'))
    with pytest.raises(ValueError, match=r"^quat1: ARMCTL_EINVAL"):
        tf.quaternion_slerp(q, [0, 0, 0, 0], 0.5)
    with pytest.raises(ValueError, match=r"^quat0: ARMCTL_ENONFINITE"):
        tf.quaternion_slerp([float('inf'), 0, 0, 0], q, 0.5)
    with pytest.raises(ValueError, match=r"^quaternion0: expected shape \(4,\), got \(3,\)"):
        tf.quaternion_multiply(q, [1, 0, 0])
    with pytest.raises(ValueError, match=r"^matrix: expected a 3x3 or 4x4 matrix"):
        tf.quaternion_from_matrix(np.eye(2))
    with pytest.raises(ValueError, match=r"^quaternion: ARMCTL_EINVAL"):
        tf.euler_from_quaternion([0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"^angle, axis: ARMCTL_EINVAL"):
        tf.quaternion_about_axis(0.3, [0, 0, 0])
    with pytest.raises(ValueError, match=r"^ai, aj, ak: ARMCTL_ENONFINITE"):
        tf.euler_matrix(float('nan'), 0, 0, 'rxyz')
