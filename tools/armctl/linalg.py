"""Small dense linear algebra (n <= ARMCTL_NMAX) from the armctl C core (armctl_la_*).

Thin ctypes bindings over libarmctl.so: every function copies its inputs to
contiguous float64, calls the C routine once and raises ValueError naming
the argument and the armctl status (e.g. "A: ARMCTL_ESINGULAR: ...") when
the C returns one.
The maths is in core/src/la.c; nothing here reimplements it. Shapes above
NMAX (ARMCTL_NMAX, read from the C) are rejected by the C with ARMCTL_ESIZE.
"""
import ctypes

import numpy as np

from armctl import _ffi
from armctl._ffi import D, I, IP, P, arr, ptr

_C = _ffi.Binding({
    "armctl_la_chol": ([P, I, P], I),
    "armctl_la_chol_solve": ([P, I, P, I, P], I),
    "armctl_la_inv_spd": ([P, I, P], I),
    "armctl_la_ldl": ([P, I, P, P], I),
    "armctl_la_ldl_solve": ([P, P, I, P, I, P], I),
    "armctl_la_lu": ([P, I, P, IP, IP], I),
    "armctl_la_lu_solve": ([P, IP, I, P, I, P], I),
    "armctl_la_det": ([P, I, ctypes.POINTER(D)], I),
    "armctl_la_inv": ([P, I, P], I),
    # svd and pinv (kept together: their signatures are about to take work memory)
    "armctl_la_svd": ([P, I, I, P, P, P], I),
    "armctl_la_pinv": ([P, I, I, D, P], I),
})
check_status = _ffi.check


def __getattr__(name):
    """NMAX, read from the C on first access (importing needs no build)."""
    if name == "NMAX":
        return _ffi.const("ARMCTL_NMAX")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _mat(A, name="A"):
    A = arr(A, name=name)
    if A.ndim != 2:
        raise ValueError(f"{name}: expected a 2-D matrix, got shape {A.shape}")
    return A


def _square(A, name="A"):
    A = _mat(A, name)
    if A.shape[0] != A.shape[1]:
        raise ValueError(f"{name}: expected a square matrix, got shape {A.shape}")
    return A


def _rhs(b, n):
    """b as (n, k) plus whether it was a vector."""
    b = arr(b, name="b")
    vec = b.ndim == 1
    if b.ndim not in (1, 2) or b.shape[0] != n:
        raise ValueError(f"b: shape {b.shape} does not match A's n={n}")
    return np.ascontiguousarray(b.reshape(n, 1) if vec else b), vec


def svd(A):
    """(U, s, Vt) with A = U @ diag(s) @ Vt, like numpy.linalg.svd(A, full_matrices=False):
    U is m x p, s (p,) descending, Vt p x n, p = min(m, n)."""
    A = _mat(A)
    m, n = A.shape
    p = min(m, n)
    U = np.zeros((m, p))
    s = np.zeros(p)
    V = np.zeros((n, p))
    check_status(_C.lib.armctl_la_svd(ptr(A), m, n, ptr(U), ptr(s), ptr(V)), "A")
    return U, s, V.T.copy()


def pinv(A, rcond=1e-15):
    """Moore-Penrose pseudo-inverse (n x m) with numpy.linalg.pinv's rcond: singular
    values <= rcond * max(s) are treated as zero."""
    A = _mat(A)
    m, n = A.shape
    X = np.zeros((n, m))
    rcond = float(rcond)
    rc = _C.lib.armctl_la_pinv(ptr(A), m, n, rcond, ptr(X))
    check_status(rc, "rcond" if rc == _ffi.const("ARMCTL_EINVAL") else "A")  # EINVAL: rcond < 0 or NaN
    return X


def cholesky(A):
    """Lower-triangular L with L @ L.T = A for symmetric positive definite A
    (only the lower triangle of A is read)."""
    A = _square(A)
    n = A.shape[0]
    L = np.zeros((n, n))
    check_status(_C.lib.armctl_la_chol(ptr(A), n, ptr(L)), "A")
    return L


def cholesky_solve(A, b):
    """Solve A x = b for SPD A (b: (n,) or (n, k)) by Cholesky factorisation."""
    A = _square(A)
    n = A.shape[0]
    B, vec = _rhs(b, n)
    k = B.shape[1]
    L = np.zeros((n, n))
    X = np.zeros((n, k))
    check_status(_C.lib.armctl_la_chol(ptr(A), n, ptr(L)), "A")
    check_status(_C.lib.armctl_la_chol_solve(ptr(L), n, ptr(B), k, ptr(X)), "b")
    return X.ravel() if vec else X


def inv_spd(A):
    """Inverse of a symmetric positive definite matrix (via Cholesky)."""
    A = _square(A)
    n = A.shape[0]
    X = np.zeros((n, n))
    check_status(_C.lib.armctl_la_inv_spd(ptr(A), n, ptr(X)), "A")
    return X


def ldl(A):
    """(L, d): unit lower-triangular L and diagonal d with A = L @ diag(d) @ L.T
    (no pivoting; symmetric A whose leading minors are non-singular)."""
    A = _square(A)
    n = A.shape[0]
    L = np.zeros((n, n))
    d = np.zeros(n)
    check_status(_C.lib.armctl_la_ldl(ptr(A), n, ptr(L), ptr(d)), "A")
    return L, d


def ldl_solve(A, b):
    """Solve A x = b for symmetric A by LDL^T factorisation."""
    L, d = ldl(A)
    n = L.shape[0]
    B, vec = _rhs(b, n)
    k = B.shape[1]
    X = np.zeros((n, k))
    check_status(_C.lib.armctl_la_ldl_solve(ptr(L), ptr(d), n, ptr(B), k, ptr(X)), "b")
    return X.ravel() if vec else X


def lu(A):
    """(P, L, U) with A = P @ L @ U, like scipy.linalg.lu (partial pivoting).
    A singular A is factorised too (as scipy does); only size/NaN errors raise."""
    A = _square(A)
    n = A.shape[0]
    LU = np.zeros((n, n))
    piv = (ctypes.c_int * n)()
    sign = ctypes.c_int(0)
    rc = _C.lib.armctl_la_lu(ptr(A), n, ptr(LU), piv, ctypes.byref(sign))
    if rc != _ffi.const("ARMCTL_ESINGULAR"):
        check_status(rc, "A")
    L = np.tril(LU, -1) + np.eye(n)
    U = np.triu(LU)
    # piv[i] = original row placed in row i: (P^T A)[i] = A[piv[i]]
    P = np.zeros((n, n))
    for i in range(n):
        P[piv[i], i] = 1.0
    return P, L, U


def lu_solve(A, b):
    """Solve A x = b by LU with partial pivoting (b: (n,) or (n, k))."""
    A = _square(A)
    n = A.shape[0]
    B, vec = _rhs(b, n)
    k = B.shape[1]
    LU = np.zeros((n, n))
    piv = (ctypes.c_int * n)()
    sign = ctypes.c_int(0)
    X = np.zeros((n, k))
    check_status(_C.lib.armctl_la_lu(ptr(A), n, ptr(LU), piv, ctypes.byref(sign)), "A")
    check_status(_C.lib.armctl_la_lu_solve(ptr(LU), piv, n, ptr(B), k, ptr(X)), "b")
    return X.ravel() if vec else X


solve = lu_solve


def det(A):
    """Determinant by LU with partial pivoting (0.0 for an exactly singular A)."""
    A = _square(A)
    n = A.shape[0]
    out = ctypes.c_double(0.0)
    check_status(_C.lib.armctl_la_det(ptr(A), n, ctypes.byref(out)), "A")
    return out.value


def inv(A):
    """Inverse of a square matrix by LU with partial pivoting."""
    A = _square(A)
    n = A.shape[0]
    X = np.zeros((n, n))
    check_status(_C.lib.armctl_la_inv(ptr(A), n, ptr(X)), "A")
    return X
