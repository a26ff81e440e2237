"""Small dense linear algebra (n <= 16) from the armctl C core (armctl_la_*).

Thin ctypes bindings over libarmctl.so: every function copies its inputs to
contiguous float64, calls the C routine once and raises ValueError naming
the argument and the armctl status (e.g. "A: ARMCTL_ESINGULAR: ...") when
the C returns one.
The maths is in core/src/la.c; nothing here reimplements it. Shapes above
ARMCTL_NMAX = 16 are rejected by the C with ARMCTL_ESIZE.
"""
import ctypes

import numpy as np

from armctl import _lib

NMAX = 16
_EINVAL = -1  # ARMCTL_EINVAL (core/include/armctl/status.h)
_ESINGULAR = -3  # ARMCTL_ESINGULAR
_P = ctypes.POINTER(ctypes.c_double)
_I = ctypes.c_int
_D = ctypes.c_double
_protos_done = set()


def check_status(rc, what):
    """Raise ValueError "what: ARMCTL_...: ..." if rc < 0 (what: the argument at
    fault); return rc otherwise."""
    if rc < 0:
        lib = _lib.lib()
        lib.armctl_strerror.restype = ctypes.c_char_p
        lib.armctl_strerror.argtypes = [_I]
        raise ValueError(f"{what}: {lib.armctl_strerror(rc).decode()}")
    return rc


def cfunc(name, argtypes, restype=_I):
    """The C function `name` of libarmctl.so with its ctypes prototype set."""
    lib = _lib.lib()
    f = getattr(lib, name)
    if name not in _protos_done:
        f.argtypes = argtypes
        f.restype = restype
        _protos_done.add(name)
    return f


def arr(x, shape=None, name="argument"):
    """x as a C-contiguous float64 array (a copy the C may read), optionally
    shape-checked; ValueErrors name the argument."""
    try:
        a = np.ascontiguousarray(np.asarray(x, dtype=np.float64))
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be numbers, got {x!r}") from None
    if shape is not None and a.shape != shape:
        raise ValueError(f"{name}: expected shape {shape}, got {a.shape}")
    return a


def ptr(a):
    """ctypes double* into a C-contiguous float64 array."""
    return a.ctypes.data_as(_P)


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
    work = np.zeros(max(1, cfunc("armctl_la_svd_work", [_I, _I], ctypes.c_size_t)(m, n)))
    f = cfunc("armctl_la_svd", [_P, _I, _I, _P, _P, _P, _P])
    check_status(f(ptr(A), m, n, ptr(U), ptr(s), ptr(V), ptr(work)), "A")
    return U, s, V.T.copy()


def pinv(A, rcond=1e-15):
    """Moore-Penrose pseudo-inverse (n x m) with numpy.linalg.pinv's rcond: singular
    values <= rcond * max(s) are treated as zero."""
    A = _mat(A)
    m, n = A.shape
    X = np.zeros((n, m))
    rcond = float(rcond)
    work = np.zeros(max(1, cfunc("armctl_la_pinv_work", [_I, _I], ctypes.c_size_t)(m, n)))
    f = cfunc("armctl_la_pinv", [_P, _I, _I, _D, _P, _P])
    rc = f(ptr(A), m, n, rcond, ptr(X), ptr(work))
    check_status(rc, "rcond" if rc == _EINVAL else "A")  # EINVAL: rcond < 0 or NaN
    return X


def cholesky(A):
    """Lower-triangular L with L @ L.T = A for symmetric positive definite A
    (only the lower triangle of A is read)."""
    A = _square(A)
    n = A.shape[0]
    L = np.zeros((n, n))
    f = cfunc("armctl_la_chol", [_P, _I, _P])
    check_status(f(ptr(A), n, ptr(L)), "A")
    return L


def cholesky_solve(A, b):
    """Solve A x = b for SPD A (b: (n,) or (n, k)) by Cholesky factorisation."""
    A = _square(A)
    n = A.shape[0]
    B, vec = _rhs(b, n)
    k = B.shape[1]
    L = np.zeros((n, n))
    X = np.zeros((n, k))
    fc = cfunc("armctl_la_chol", [_P, _I, _P])
    fs = cfunc("armctl_la_chol_solve", [_P, _I, _P, _I, _P])
    check_status(fc(ptr(A), n, ptr(L)), "A")
    check_status(fs(ptr(L), n, ptr(B), k, ptr(X)), "b")
    return X.ravel() if vec else X


def inv_spd(A):
    """Inverse of a symmetric positive definite matrix (via Cholesky)."""
    A = _square(A)
    n = A.shape[0]
    X = np.zeros((n, n))
    f = cfunc("armctl_la_inv_spd", [_P, _I, _P])
    check_status(f(ptr(A), n, ptr(X)), "A")
    return X


def ldl(A):
    """(L, d): unit lower-triangular L and diagonal d with A = L @ diag(d) @ L.T
    (no pivoting; symmetric A whose leading minors are non-singular)."""
    A = _square(A)
    n = A.shape[0]
    L = np.zeros((n, n))
    d = np.zeros(n)
    f = cfunc("armctl_la_ldl", [_P, _I, _P, _P])
    check_status(f(ptr(A), n, ptr(L), ptr(d)), "A")
    return L, d


def ldl_solve(A, b):
    """Solve A x = b for symmetric A by LDL^T factorisation."""
    L, d = ldl(A)
    n = L.shape[0]
    B, vec = _rhs(b, n)
    k = B.shape[1]
    X = np.zeros((n, k))
    f = cfunc("armctl_la_ldl_solve", [_P, _P, _I, _P, _I, _P])
    check_status(f(ptr(L), ptr(d), n, ptr(B), k, ptr(X)), "b")
    return X.ravel() if vec else X


def lu(A):
    """(P, L, U) with A = P @ L @ U, like scipy.linalg.lu (partial pivoting).
    A singular A is factorised too (as scipy does); only size/NaN errors raise."""
    A = _square(A)
    n = A.shape[0]
    LU = np.zeros((n, n))
    piv = (ctypes.c_int * n)()
    sign = ctypes.c_int(0)
    f = cfunc("armctl_la_lu", [_P, _I, _P, ctypes.POINTER(_I), ctypes.POINTER(_I)])
    rc = f(ptr(A), n, ptr(LU), piv, ctypes.byref(sign))
    if rc != _ESINGULAR:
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
    fl = cfunc("armctl_la_lu", [_P, _I, _P, ctypes.POINTER(_I), ctypes.POINTER(_I)])
    fs = cfunc("armctl_la_lu_solve", [_P, ctypes.POINTER(_I), _I, _P, _I, _P])
    check_status(fl(ptr(A), n, ptr(LU), piv, ctypes.byref(sign)), "A")
    check_status(fs(ptr(LU), piv, n, ptr(B), k, ptr(X)), "b")
    return X.ravel() if vec else X


solve = lu_solve


def det(A):
    """Determinant by LU with partial pivoting (0.0 for an exactly singular A)."""
    A = _square(A)
    n = A.shape[0]
    out = ctypes.c_double(0.0)
    f = cfunc("armctl_la_det", [_P, _I, ctypes.POINTER(_D)])
    check_status(f(ptr(A), n, ctypes.byref(out)), "A")
    return out.value


def inv(A):
    """Inverse of a square matrix by LU with partial pivoting."""
    A = _square(A)
    n = A.shape[0]
    X = np.zeros((n, n))
    f = cfunc("armctl_la_inv", [_P, _I, _P])
    check_status(f(ptr(A), n, ptr(X)), "A")
    return X
