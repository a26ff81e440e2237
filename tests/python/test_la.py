"""armctl.linalg (C core armctl_la_*) against numpy.linalg / scipy.linalg on random inputs.

Tolerances: for well-conditioned matrices (random Gaussian with the
condition number kept below 1e3, or shifted SPD) results agree to
1e-12 relative to the size of the result; for the ill-conditioned cases
the bound is c * eps * cond(A) (forward error of any backward-stable
method), with c = 10 * n.
"""
import numpy as np
import pytest
import scipy.linalg

from armctl import linalg as la

RNG = np.random.default_rng(7)
EPS = np.finfo(float).eps
SIZES = [(1, 1), (2, 2), (3, 3), (6, 6), (7, 7), (16, 16), (6, 3), (3, 6), (16, 5), (5, 16),
         (1, 16), (16, 1), (2, 9)]


def rand_well(m, n):
    while True:
        A = RNG.normal(size=(m, n))
        if np.linalg.cond(A) < 1e3:
            return A


def rand_spd(n):
    B = RNG.normal(size=(n, n))
    return B @ B.T + n * np.eye(n)


def rel(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


@pytest.mark.parametrize("m,n", SIZES)
def test_svd_matches_numpy(m, n):
    for _ in range(20):
        A = rand_well(m, n)
        U, s, Vt = la.svd(A)
        p = min(m, n)
        assert U.shape == (m, p) and s.shape == (p,) and Vt.shape == (p, n)
        assert np.all(np.diff(s) <= 0) and np.all(s >= 0)
        np.testing.assert_allclose(s, np.linalg.svd(A, compute_uv=False), rtol=0,
                                   atol=1e-12 * s[0])
        np.testing.assert_allclose(U @ np.diag(s) @ Vt, A, rtol=0, atol=1e-12 * s[0])
        np.testing.assert_allclose(U.T @ U, np.eye(p), rtol=0, atol=1e-12)
        np.testing.assert_allclose(Vt @ Vt.T, np.eye(p), rtol=0, atol=1e-12)


@pytest.mark.parametrize("m,n,r", [(6, 6, 3), (16, 16, 8), (6, 4, 1), (4, 9, 2), (16, 16, 0),
                                   (12, 5, 4)])
def test_svd_rank_deficient_orthonormal(m, n, r):
    A = RNG.normal(size=(m, r)) @ RNG.normal(size=(r, n)) if r else np.zeros((m, n))
    U, s, Vt = la.svd(A)
    p = min(m, n)
    np.testing.assert_allclose(U.T @ U, np.eye(p), rtol=0, atol=1e-12)
    np.testing.assert_allclose(Vt @ Vt.T, np.eye(p), rtol=0, atol=1e-12)
    scale = max(s[0], 1.0)
    np.testing.assert_allclose(U @ np.diag(s) @ Vt, A, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(s[r:], 0, atol=1e-13 * scale)
    np.testing.assert_allclose(s, np.linalg.svd(A, compute_uv=False), rtol=0, atol=1e-12 * scale)


def test_svd_graded_relative_accuracy():
    """A = B D with B well conditioned, D spanning 15 decades: every singular value to
    relative 1e-14 against a 60-digit mpmath SVD (an absolute-error method could
    only promise eps * s_max, i.e. nothing for the smallest)."""
    import mpmath as mp   # comes with the pinned sympy: missing must fail, not skip
    mp.mp.dps = 60
    for m, n in ((6, 4), (7, 7), (4, 9)):
        k = min(m, n)
        B = rand_well(m, n)
        D = np.diag(np.logspace(0, -15, n))
        A = B @ D
        ref = np.sort([float(x) for x in mp.svd_r(mp.matrix(A.tolist()), compute_uv=False)])[::-1]
        np.testing.assert_allclose(la.svd(A)[1], ref[:k], rtol=1e-14, atol=0)


@pytest.mark.parametrize("m,n", SIZES)
def test_pinv_matches_numpy_and_penrose(m, n):
    for _ in range(20):
        A = rand_well(m, n)
        X = la.pinv(A)
        ref = np.linalg.pinv(A)
        assert rel(X, ref) < 1e-11
        np.testing.assert_allclose(A @ X @ A, A, rtol=0, atol=1e-12 * np.abs(A).max())
        np.testing.assert_allclose(X @ A @ X, X, rtol=0, atol=1e-11 * np.abs(X).max())
        np.testing.assert_allclose((A @ X).T, A @ X, rtol=0, atol=1e-12)
        np.testing.assert_allclose((X @ A).T, X @ A, rtol=0, atol=1e-12)


def test_pinv_rcond_semantics_match_numpy():
    """Singular values <= rcond * s_max are zeroed, > are kept, exactly as numpy.pinv."""
    Q1, _ = np.linalg.qr(RNG.normal(size=(6, 6)))
    Q2, _ = np.linalg.qr(RNG.normal(size=(6, 6)))
    s = np.array([10.0, 1.0, 1e-2, 1e-4, 1e-6, 1e-9])
    A = Q1 @ np.diag(s) @ Q2.T
    s_c = la.svd(A)[1]  # our singular values of the rounded A
    for rcond in (1e-15, 1e-12, 3e-8, 3e-6, 3e-4, 0.5, 1.0, 0.0):  # cuts between the s values
        X = la.pinv(A, rcond=rcond)
        kept = s_c > rcond * s_c[0]
        ref = np.linalg.pinv(A, rcond=rcond)
        # same kept set as numpy (the s values are far from every cut)
        assert np.array_equal(kept, np.linalg.svd(A, compute_uv=False) > rcond * s[0])
        if not kept.any():
            np.testing.assert_array_equal(X, 0.0)
            continue
        kmin = s_c[kept].min()
        assert rel(X, ref) < 100 * EPS * s_c[0] / kmin  # eps * cond of the kept part
    # boundary: s_j == rcond * s_max exactly is cut (numpy uses s > cutoff)
    D = np.diag([4.0, 2.0, 1.0])
    np.testing.assert_array_equal(la.pinv(D, rcond=0.25), np.diag([0.25, 0.5, 0.0]))
    np.testing.assert_array_equal(la.pinv(D, rcond=0.2499), np.diag([0.25, 0.5, 1.0]))
    np.testing.assert_array_equal(la.pinv(np.zeros((3, 5))), np.zeros((5, 3)))
    with pytest.raises(ValueError, match="ARMCTL_EINVAL"):
        la.pinv(D, rcond=-1.0)


def test_pinv_hilbert_ill_conditioned():
    H = scipy.linalg.hilbert(10)
    X = la.pinv(H)
    kappa = np.linalg.cond(H)  # 1.6e13
    tol = 100 * EPS * kappa
    assert rel(X, np.linalg.pinv(H)) < tol
    # Penrose residuals: bounded by eps * cond (backward stability) and within 3x of numpy's
    Xn = np.linalg.pinv(H)
    assert rel(H @ X @ H, H) < min(EPS * kappa, 3 * rel(H @ Xn @ H, H))
    assert rel(X @ H @ X, X) < min(EPS * kappa, 10 * rel(Xn @ H @ Xn, Xn))
    s = la.svd(H)[1]
    np.testing.assert_allclose(s, np.linalg.svd(H, compute_uv=False), rtol=0, atol=10 * EPS * s[0])


@pytest.mark.parametrize("n", [1, 2, 3, 6, 7, 16])
def test_cholesky_and_solves_match_numpy(n):
    for _ in range(20):
        A = rand_spd(n)
        L = la.cholesky(A)
        np.testing.assert_allclose(L, np.linalg.cholesky(A), rtol=0, atol=1e-12 * np.abs(L).max())
        np.testing.assert_allclose(L @ L.T, A, rtol=0, atol=1e-12 * np.abs(A).max())
        assert np.all(np.triu(L, 1) == 0)
        b = RNG.normal(size=n)
        B = RNG.normal(size=(n, 3))
        ref = np.linalg.solve(A, b)
        assert rel(la.cholesky_solve(A, b), ref) < 1e-12
        assert rel(la.cholesky_solve(A, B), np.linalg.solve(A, B)) < 1e-12
        assert rel(la.ldl_solve(A, b), ref) < 1e-12
        assert rel(la.lu_solve(A, B), np.linalg.solve(A, B)) < 1e-12
        Ai = la.inv_spd(A)
        assert np.array_equal(Ai, Ai.T)
        assert rel(Ai, np.linalg.inv(A)) < 1e-12


@pytest.mark.parametrize("n", [1, 2, 3, 6, 16])
def test_ldl_indefinite(n):
    for _ in range(20):
        A = RNG.normal(size=(n, n))
        A = A + A.T + np.diag(RNG.choice([-1, 1], n) * 3 * n)
        L, d = la.ldl(A)
        np.testing.assert_allclose(L @ np.diag(d) @ L.T, A, rtol=0, atol=1e-12 * np.abs(A).max())
        np.testing.assert_array_equal(np.diag(L), 1.0)
        b = RNG.normal(size=n)
        kappa = np.linalg.cond(A)
        assert rel(la.ldl_solve(A, b), np.linalg.solve(A, b)) < 100 * EPS * kappa
    # [[0, 1], [1, 0]] needs pivoting: no-pivot LDL^T must refuse, not divide by zero
    with pytest.raises(ValueError, match="ARMCTL_ESINGULAR"):
        la.ldl(np.array([[0.0, 1.0], [1.0, 0.0]]))


@pytest.mark.parametrize("n", [1, 2, 3, 6, 7, 16])
def test_lu_det_inv_match_scipy_numpy(n):
    for _ in range(20):
        A = rand_well(n, n)
        P, L, U = la.lu(A)
        Ps, Ls, Us = scipy.linalg.lu(A)
        np.testing.assert_array_equal(P, Ps)  # same pivot choice (largest |entry|)
        np.testing.assert_allclose(L, Ls, rtol=0, atol=1e-12)
        np.testing.assert_allclose(U, Us, rtol=0, atol=1e-12 * np.abs(A).max())
        np.testing.assert_allclose(P.T @ A, L @ U, rtol=0, atol=1e-13 * np.abs(A).max())
        d = la.det(A)
        assert abs(d - np.linalg.det(A)) <= 1e-12 * abs(np.linalg.det(A))
        assert rel(la.inv(A), np.linalg.inv(A)) < 1e-12
        b = RNG.normal(size=n)
        assert rel(la.lu_solve(A, b), np.linalg.solve(A, b)) < 1e-12


def test_singular_and_ill_conditioned():
    S = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]])
    assert abs(la.det(S)) < 1e-14 * 9 ** 3
    assert la.det(np.zeros((4, 4))) == 0.0
    assert la.det(np.array([[1.0, 2.0], [2.0, 4.0]])) == 0.0
    for f in (la.inv, lambda A: la.lu_solve(A, np.ones(3))):
        with pytest.raises(ValueError, match="ARMCTL_ESINGULAR"):
            f(S)
    P, L, U = la.lu(S)  # factorised anyway, as scipy does
    np.testing.assert_allclose(P @ L @ U, S, rtol=0, atol=1e-14 * 9)
    with pytest.raises(ValueError, match="ARMCTL_ESINGULAR"):
        la.cholesky(np.array([[1.0, 2.0], [2.0, 1.0]]))  # indefinite
    with pytest.raises(ValueError, match="ARMCTL_ESINGULAR"):
        la.cholesky(np.array([[1.0, 1.0], [1.0, 1.0]]))  # PSD, singular
    with pytest.raises(ValueError, match="ARMCTL_ESINGULAR"):
        la.inv_spd(-np.eye(3))
    # Hilbert 10x10: cond 1.6e13, still SPD to working precision
    H = scipy.linalg.hilbert(10)
    kappa = np.linalg.cond(H)
    L = la.cholesky(H)
    np.testing.assert_allclose(L @ L.T, H, rtol=0, atol=10 * EPS)
    x = np.ones(10)
    b = H @ x
    for solve in (la.cholesky_solve, la.lu_solve, la.ldl_solve):
        assert rel(solve(H, b), np.linalg.solve(H, b)) < 100 * EPS * kappa
    assert rel(np.array([la.det(H)]), np.array([np.linalg.det(H)])) < 100 * EPS * kappa
    assert rel(la.inv_spd(H), np.linalg.inv(H)) < 100 * EPS * kappa


def test_errors_nonfinite_and_size():
    A = np.eye(3)
    A[1, 1] = np.nan
    for f in (la.svd, la.pinv, la.cholesky, la.inv_spd, la.det, la.inv, la.lu):
        with pytest.raises(ValueError, match="ARMCTL_ENONFINITE"):
            f(A)
    with pytest.raises(ValueError, match="ARMCTL_ENONFINITE"):
        la.cholesky_solve(np.eye(3), [1.0, np.inf, 0.0])
    big = np.eye(17)
    for f in (la.svd, la.pinv, la.cholesky, la.inv_spd, la.det, la.inv, la.lu):
        with pytest.raises(ValueError, match="ARMCTL_ESIZE"):
            f(big)
    with pytest.raises(ValueError, match="ARMCTL_ESIZE"):
        la.pinv(np.ones((3, 17)))
    with pytest.raises(ValueError, match="ARMCTL_ESIZE"):
        la.svd(np.ones((17, 2)))


def test_errors_name_the_argument():
    """ValueError messages start with the argument at fault."""
    with pytest.raises(ValueError, match=r"^b: ARMCTL_ENONFINITE"):
        la.cholesky_solve(np.eye(3), [1.0, np.inf, 0.0])
    with pytest.raises(ValueError, match=r"^b: ARMCTL_ENONFINITE"):
        la.lu_solve(np.eye(2), [np.nan, 0.0])
    with pytest.raises(ValueError, match=r"^A: ARMCTL_ENONFINITE"):
        la.lu_solve([[1.0, np.nan], [0.0, 1.0]], [1.0, 0.0])
    with pytest.raises(ValueError, match=r"^A: ARMCTL_ESINGULAR"):
        la.cholesky_solve(-np.eye(2), [1.0, 0.0])
    with pytest.raises(ValueError, match=r"^b: shape \(3,\) does not match"):
        la.ldl_solve(np.eye(2), [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"^rcond: ARMCTL_EINVAL"):
        la.pinv(np.eye(2), rcond=-1.0)
    with pytest.raises(ValueError, match=r"^rcond: ARMCTL_EINVAL"):
        la.pinv(np.eye(2), rcond=np.nan)
    with pytest.raises(ValueError, match=r"^A: expected a square matrix"):
        la.inv(np.ones((2, 3)))
    with pytest.raises(ValueError, match=r"^A: expected a 2-D matrix"):
        la.svd(np.ones(3))
    with pytest.raises(ValueError, match=r"^A: must be numbers"):
        la.det([["a", "b"], ["c", "d"]])
