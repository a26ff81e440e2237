/* armctl_la: dense linear algebra for matrices of at most ARMCTL_NMAX = 16.
 *
 * Plain triple loops, no blocking: at this size they are as fast as anything
 * and easy to audit. Singularity thresholds are relative to the rounding error the
 * factorisation itself commits (n * eps * scale), so a matrix is called
 * singular exactly when its answer would be rounding noise. The SVD is
 * one-sided Jacobi: slower than Golub-Kahan for big matrices but at 16 x 16
 * it costs microseconds and gives small singular values to high relative
 * accuracy, which the pseudo-inverse's cut-off depends on.
 *
 * Stack: the small fixed arrays (vectors of NMAX, one NMAX x NMAX factor in
 * det / inv / inv_spd) keep every frame under ARMCTL_LA_FRAME_MAX bytes
 * (la.h; the build's $(BUILD)/core/stack.txt lists each function's frame and
 * tests/unit/test_stack.c holds the bound). The SVD and the pseudo-inverse
 * need several matrices at once, so they take caller work memory sized by
 * armctl_la_svd_work / armctl_la_pinv_work (acados' *_work style) instead of
 * putting ~10 KB on the stack. */
#include "armctl/la.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#define NMAX ARMCTL_NMAX
#define SVD_MAX_SWEEPS 80

static int bad_size(int n)
{
    return n < 1 || n > NMAX;
}

/* Internal copies of armctl_la_dot / armctl_la_all_finite: calls to the
 * exported functions from inside the library cannot be inlined (with -fPIC
 * they may be interposed), and at n <= 16 the call is a large part of the
 * cost (perf: a fifth of an OSC step was armctl_la_dot calls). */
static inline double dot_(const double a[], const double b[], int len)
{
    double s = 0.0;
    for (int i = 0; i < len; i++)
        s += a[i] * b[i];
    return s;
}

static inline int all_finite_(const double a[], int len)
{
    for (int i = 0; i < len; i++)
        if (!isfinite(a[i]))
            return 0;
    return 1;
}

int armctl_la_all_finite(const double a[], int len)
{
    assert(a || len == 0);
    return all_finite_(a, len);
}

/* ---- products and helpers ---------------------------------------------- */

void armctl_la_mul(const double A[], const double B[], int m, int k, int n, double C[])
{
    assert(A && B && C && m >= 0 && k >= 0 && n >= 0);
    assert(C != A && C != B);
    for (int i = 0; i < m; i++) {
        double *c = C + (size_t)i * n;
        for (int j = 0; j < n; j++)
            c[j] = 0.0;
        for (int l = 0; l < k; l++) { /* i-l-j order: B and C are walked along rows */
            const double a = A[(size_t)i * k + l];
            const double *b = B + (size_t)l * n;
            for (int j = 0; j < n; j++)
                c[j] += a * b[j];
        }
    }
}

void armctl_la_mul_tn(const double A[], const double B[], int k, int m, int n, double C[])
{
    assert(A && B && C && m >= 0 && k >= 0 && n >= 0);
    assert(C != A && C != B);
    for (int i = 0; i < m * n; i++)
        C[i] = 0.0;
    for (int l = 0; l < k; l++) {
        const double *a = A + (size_t)l * m, *b = B + (size_t)l * n;
        for (int i = 0; i < m; i++) {
            double *c = C + (size_t)i * n;
            for (int j = 0; j < n; j++)
                c[j] += a[i] * b[j];
        }
    }
}

void armctl_la_mul_nt(const double A[], const double B[], int m, int k, int n, double C[])
{
    assert(A && B && C && m >= 0 && k >= 0 && n >= 0);
    assert(C != A && C != B);
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++)
            C[(size_t)i * n + j] = dot_(A + (size_t)i * k, B + (size_t)j * k, k);
}

void armctl_la_mv(const double A[], const double x[], int m, int n, double y[])
{
    assert(A && x && y && m >= 0 && n >= 0 && y != x);
    for (int i = 0; i < m; i++)
        y[i] = dot_(A + (size_t)i * n, x, n);
}

void armctl_la_mtv(const double A[], const double x[], int m, int n, double y[])
{
    assert(A && x && y && m >= 0 && n >= 0 && y != x);
    for (int j = 0; j < n; j++)
        y[j] = 0.0;
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++)
            y[j] += A[(size_t)i * n + j] * x[i];
}

void armctl_la_axpy(const double A[], double s, const double B[], int len, double C[])
{
    assert(A && B && C && len >= 0);
    for (int i = 0; i < len; i++)
        C[i] = A[i] + s * B[i];
}

void armctl_la_scale(const double A[], double s, int len, double C[])
{
    assert(A && C && len >= 0);
    for (int i = 0; i < len; i++)
        C[i] = s * A[i];
}

void armctl_la_copy(const double A[], int len, double C[])
{
    assert(A && C && len >= 0);
    if (len > 0 && A != C)
        memmove(C, A, (size_t)len * sizeof *C);
}

void armctl_la_identity(int n, double A[])
{
    assert(A && n >= 0);
    for (int i = 0; i < n * n; i++)
        A[i] = 0.0;
    for (int i = 0; i < n; i++)
        A[(size_t)i * n + i] = 1.0;
}

void armctl_la_transpose(const double A[], int m, int n, double T[])
{
    assert(A && T && m >= 0 && n >= 0 && A != T);
    for (int i = 0; i < m; i++)
        for (int j = 0; j < n; j++)
            T[(size_t)j * m + i] = A[(size_t)i * n + j];
}

void armctl_la_symmetrize(int n, double A[])
{
    assert(A && n >= 0);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++) {
            const double v = 0.5 * (A[(size_t)i * n + j] + A[(size_t)j * n + i]);
            A[(size_t)i * n + j] = A[(size_t)j * n + i] = v;
        }
}

double armctl_la_dot(const double a[], const double b[], int len)
{
    assert(a && b && len >= 0);
    return dot_(a, b, len);
}

double armctl_la_norm(const double a[], int len)
{
    assert(a && len >= 0);
    double m = 0.0;
    for (int i = 0; i < len; i++) {
        if (isnan(a[i]))
            return a[i];
        if (fabs(a[i]) > m)
            m = fabs(a[i]);
    }
    if (m == 0.0 || isinf(m))
        return m;
    double s = 0.0;
    for (int i = 0; i < len; i++) {
        const double t = a[i] / m;
        s += t * t;
    }
    return m * sqrt(s);
}

/* 1 if the lower triangle (diagonal included) of the n x n A is finite: the
 * symmetric factorisations read only that half, so only it is input. */
static int lower_finite(const double A[], int n)
{
    for (int i = 0; i < n; i++)
        if (!all_finite_(A + (size_t)i * n, i + 1))
            return 0;
    return 1;
}

/* ---- Cholesky ------------------------------------------------------------ */

int armctl_la_chol(const double A[], int n, double L[])
{
    assert(A && L);
    if (bad_size(n))
        return ARMCTL_ESIZE;
    if (!lower_finite(A, n))
        return ARMCTL_ENONFINITE;
    /* Row-by-row Cholesky-Crout: each L_ij overwrites only A_ij, read just
     * before, so L may alias A. The off-diagonal entries multiply by the
     * pivots' reciprocals (n divisions, not n(n-1)/2 in the dependency
     * chain: a third of the time of a 6 x 6 factorisation). */
    double rinv[NMAX];
    for (int i = 0; i < n; i++) {
        double *li = L + (size_t)i * n;
        for (int j = 0; j < i; j++) {
            const double *lj = L + (size_t)j * n;
            li[j] = (A[(size_t)i * n + j] - dot_(li, lj, j)) * rinv[j];
        }
        const double aii = A[(size_t)i * n + i];
        const double d = aii - dot_(li, li, i);
        /* d carries rounding of about n*eps*aii (the subtracted sum is <= aii) */
        if (!(d > n * DBL_EPSILON * fabs(aii)))
            return ARMCTL_ESINGULAR;
        li[i] = sqrt(d);
        rinv[i] = 1.0 / li[i];
        for (int j = i + 1; j < n; j++)
            li[j] = 0.0;
    }
    return ARMCTL_OK;
}

/* Column c of B (stride k) solved in place in x (length n). */
static void chol_solve1(const double L[], int n, double x[])
{
    for (int i = 0; i < n; i++) { /* L y = b */
        const double *li = L + (size_t)i * n;
        x[i] = (x[i] - dot_(li, x, i)) / li[i];
    }
    for (int i = n - 1; i >= 0; i--) { /* L^T x = y */
        double s = x[i];
        for (int j = i + 1; j < n; j++)
            s -= L[(size_t)j * n + i] * x[j];
        x[i] = s / L[(size_t)i * n + i];
    }
}

int armctl_la_chol_solve(const double L[], int n, const double B[], int k, double X[])
{
    assert(L && B && X);
    if (bad_size(n) || bad_size(k))
        return ARMCTL_ESIZE;
    if (!all_finite_(B, n * k))
        return ARMCTL_ENONFINITE;
    for (int i = 0; i < n; i++)
        if (L[(size_t)i * n + i] == 0.0 || !isfinite(L[(size_t)i * n + i]))
            return ARMCTL_ESINGULAR;
    double x[NMAX];
    for (int c = 0; c < k; c++) {
        for (int i = 0; i < n; i++)
            x[i] = B[(size_t)i * k + c];
        chol_solve1(L, n, x);
        for (int i = 0; i < n; i++)
            X[(size_t)i * k + c] = x[i];
    }
    return ARMCTL_OK;
}

int armctl_la_inv_spd(const double A[], int n, double X[])
{
    assert(A && X);
    double L[NMAX * NMAX];
    const int rc = armctl_la_chol(A, n, L);
    if (rc)
        return rc;
    double x[NMAX];
    for (int c = 0; c < n; c++) {
        for (int i = 0; i < n; i++)
            x[i] = (i == c) ? 1.0 : 0.0;
        chol_solve1(L, n, x);
        for (int i = 0; i < n; i++)
            X[(size_t)i * n + c] = x[i];
    }
    armctl_la_symmetrize(n, X);
    return ARMCTL_OK;
}

/* ---- LDL^T ---------------------------------------------------------------- */

int armctl_la_ldl(const double A[], int n, double L[], double d[])
{
    assert(A && L && d);
    if (bad_size(n))
        return ARMCTL_ESIZE;
    if (!lower_finite(A, n))
        return ARMCTL_ENONFINITE;
    for (int i = 0; i < n; i++) {
        double *li = L + (size_t)i * n;
        for (int j = 0; j < i; j++) {
            const double *lj = L + (size_t)j * n;
            double s = A[(size_t)i * n + j];
            for (int l = 0; l < j; l++)
                s -= li[l] * lj[l] * d[l];
            li[j] = s / d[j];
        }
        double s = A[(size_t)i * n + i], mag = fabs(s);
        for (int l = 0; l < i; l++) {
            const double t = li[l] * li[l] * d[l];
            s -= t;
            mag += fabs(t);
        }
        /* rounding in s is about n*eps*(|A_ii| + sum |L_il^2 d_l|) */
        if (!(fabs(s) > n * DBL_EPSILON * mag))
            return ARMCTL_ESINGULAR;
        d[i] = s;
        li[i] = 1.0;
        for (int j = i + 1; j < n; j++)
            li[j] = 0.0;
    }
    return ARMCTL_OK;
}

int armctl_la_ldl_solve(const double L[], const double d[], int n, const double B[], int k,
                        double X[])
{
    assert(L && d && B && X);
    if (bad_size(n) || bad_size(k))
        return ARMCTL_ESIZE;
    if (!all_finite_(B, n * k))
        return ARMCTL_ENONFINITE;
    for (int i = 0; i < n; i++)
        if (d[i] == 0.0 || !isfinite(d[i]))
            return ARMCTL_ESINGULAR;
    double x[NMAX];
    for (int c = 0; c < k; c++) {
        for (int i = 0; i < n; i++)
            x[i] = B[(size_t)i * k + c];
        for (int i = 0; i < n; i++) /* unit L */
            x[i] -= dot_(L + (size_t)i * n, x, i);
        for (int i = 0; i < n; i++)
            x[i] /= d[i];
        for (int i = n - 1; i >= 0; i--)
            for (int j = i + 1; j < n; j++)
                x[i] -= L[(size_t)j * n + i] * x[j];
        for (int i = 0; i < n; i++)
            X[(size_t)i * k + c] = x[i];
    }
    return ARMCTL_OK;
}

/* ---- LU with partial pivoting ------------------------------------------- */

int armctl_la_lu(const double A[], int n, double LU[], int piv[], int *sign)
{
    assert(A && LU && piv && sign);
    if (bad_size(n))
        return ARMCTL_ESIZE;
    if (!all_finite_(A, n * n))
        return ARMCTL_ENONFINITE;
    double amax = 0.0;
    for (int i = 0; i < n * n; i++)
        if (fabs(A[i]) > amax)
            amax = fabs(A[i]);
    armctl_la_copy(A, n * n, LU);
    for (int i = 0; i < n; i++)
        piv[i] = i;
    const double tol = n * DBL_EPSILON * amax;
    int s = 1, singular = 0;
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(LU[(size_t)r * n + c]) > fabs(LU[(size_t)p * n + c]))
                p = r;
        if (p != c) {
            for (int j = 0; j < n; j++) {
                const double t = LU[(size_t)c * n + j];
                LU[(size_t)c * n + j] = LU[(size_t)p * n + j];
                LU[(size_t)p * n + j] = t;
            }
            const int t = piv[c]; piv[c] = piv[p]; piv[p] = t;
            s = -s;
        }
        const double pv = LU[(size_t)c * n + c];
        if (!(fabs(pv) > tol))
            singular = 1;
        if (pv == 0.0) /* whole column below is zero: nothing to eliminate */
            continue;
        for (int r = c + 1; r < n; r++) {
            double *lr = LU + (size_t)r * n;
            const double f = lr[c] / pv;
            lr[c] = f;
            const double *uc = LU + (size_t)c * n;
            for (int j = c + 1; j < n; j++)
                lr[j] -= f * uc[j];
        }
    }
    *sign = s;
    return singular ? ARMCTL_ESINGULAR : ARMCTL_OK;
}

/* x <- U^-1 L^-1 x in place for a packed LU factor (unit lower L): the two
 * triangular solves that armctl_la_lu_solve and armctl_la_inv share. */
static void lu_subst(const double *LU, int n, double *x)
{
    for (int i = 0; i < n; i++)
        x[i] -= dot_(LU + (size_t)i * n, x, i);
    for (int i = n - 1; i >= 0; i--) {
        const double *ui = LU + (size_t)i * n;
        double t = x[i];
        for (int j = i + 1; j < n; j++)
            t -= ui[j] * x[j];
        x[i] = t / ui[i];
    }
}

int armctl_la_lu_solve(const double LU[], const int piv[], int n, const double B[], int k,
                       double X[])
{
    assert(LU && piv && B && X);
    if (bad_size(n) || bad_size(k))
        return ARMCTL_ESIZE;
    if (!all_finite_(B, n * k))
        return ARMCTL_ENONFINITE;
    for (int i = 0; i < n; i++) {
        assert(piv[i] >= 0 && piv[i] < n);
        if (LU[(size_t)i * n + i] == 0.0)
            return ARMCTL_ESINGULAR;
    }
    double x[NMAX];
    for (int c = 0; c < k; c++) {
        for (int i = 0; i < n; i++)
            x[i] = B[(size_t)piv[i] * k + c];
        lu_subst(LU, n, x);
        for (int i = 0; i < n; i++)
            X[(size_t)i * k + c] = x[i];
    }
    return ARMCTL_OK;
}

int armctl_la_det(const double A[], int n, double *det)
{
    assert(A && det);
    double LU[NMAX * NMAX];
    int piv[NMAX], sign;
    const int rc = armctl_la_lu(A, n, LU, piv, &sign);
    if (rc && rc != ARMCTL_ESINGULAR)
        return rc;
    double d = sign;
    for (int i = 0; i < n; i++)
        d *= LU[(size_t)i * n + i];
    *det = d;
    return ARMCTL_OK;
}

int armctl_la_inv(const double A[], int n, double X[])
{
    assert(A && X);
    double LU[NMAX * NMAX];
    int piv[NMAX], sign;
    const int rc = armctl_la_lu(A, n, LU, piv, &sign);
    if (rc)
        return rc;
    /* column c of A^{-1} solves A x = e_c; one column at a time keeps the
     * frame to one factor (no identity matrix on the stack) */
    double x[NMAX];
    for (int c = 0; c < n; c++) {
        for (int i = 0; i < n; i++)
            x[i] = (piv[i] == c) ? 1.0 : 0.0;
        lu_subst(LU, n, x);
        for (int i = 0; i < n; i++)
            X[(size_t)i * n + c] = x[i];
    }
    return ARMCTL_OK;
}

/* ---- SVD (one-sided Jacobi) ---------------------------------------------- */

/* SVD of W (m x n, m >= n, overwritten): on return W's columns are U diag(s)
 * normalised into U (m x n), V (n x n) accumulated, s sorted descending. */
static int jacobi_svd_tall(double W[], int m, int n, double U[], double s[], double V[])
{
    armctl_la_identity(n, V);
    const double tol = m * DBL_EPSILON;
    /* A column whose squared norm is below (eps |W|_F)^2 is rounding noise
     * (rotations keep |W|_F): rotating it against a real column only makes
     * new noise of arbitrary direction, so a rank-deficient W (a planar arm's
     * 3 x n Jacobian with its zero row) would cycle until the sweeps run out. */
    double frob2 = 0.0;
    for (int i = 0; i < m * n; i++)
        frob2 += W[i] * W[i];
    const double noise2 = DBL_EPSILON * DBL_EPSILON * frob2;
    int converged = 0;
    for (int sweep = 0; sweep < SVD_MAX_SWEEPS && !converged; sweep++) {
        converged = 1;
        for (int p = 0; p < n - 1; p++)
            for (int q = p + 1; q < n; q++) {
                double a = 0.0, b = 0.0, g = 0.0; /* |w_p|^2, |w_q|^2, w_p . w_q */
                for (int i = 0; i < m; i++) {
                    const double wp = W[(size_t)i * n + p], wq = W[(size_t)i * n + q];
                    a += wp * wp;
                    b += wq * wq;
                    g += wp * wq;
                }
                /* columns already orthogonal to working precision (or one is
                 * zero). The dot product g itself carries rounding of about
                 * m eps |w_p| |w_q|, so a tighter test can cycle forever on
                 * rotations that only move rounding noise (seen: a 6 x 6
                 * UR5 Jacobian that never converged with plain eps). */
                if (!(fabs(g) > tol * sqrt(a) * sqrt(b)) || a <= noise2 || b <= noise2)
                    continue;
                converged = 0;
                /* rotation zeroing the (p,q) entry of the 2x2 Gram matrix */
                const double zeta = (b - a) / (2.0 * g);
                const double t = (zeta >= 0.0 ? 1.0 : -1.0) /
                                 (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                const double c = 1.0 / sqrt(1.0 + t * t), sn = c * t;
                for (int i = 0; i < m; i++) {
                    double *r = W + (size_t)i * n;
                    const double wp = r[p], wq = r[q];
                    r[p] = c * wp - sn * wq;
                    r[q] = sn * wp + c * wq;
                }
                for (int i = 0; i < n; i++) {
                    double *r = V + (size_t)i * n;
                    const double vp = r[p], vq = r[q];
                    r[p] = c * vp - sn * vq;
                    r[q] = sn * vp + c * vq;
                }
            }
    }
    if (!converged)
        return ARMCTL_ENOCONV;
    for (int j = 0; j < n; j++) {
        double col[NMAX];
        for (int i = 0; i < m; i++)
            col[i] = W[(size_t)i * n + j];
        s[j] = armctl_la_norm(col, m);
    }
    /* selection sort, descending, permuting columns of W and V with s */
    for (int j = 0; j < n - 1; j++) {
        int b = j;
        for (int l = j + 1; l < n; l++)
            if (s[l] > s[b])
                b = l;
        if (b == j)
            continue;
        const double ts = s[j]; s[j] = s[b]; s[b] = ts;
        for (int i = 0; i < m; i++) {
            const double t = W[(size_t)i * n + j];
            W[(size_t)i * n + j] = W[(size_t)i * n + b];
            W[(size_t)i * n + b] = t;
        }
        for (int i = 0; i < n; i++) {
            const double t = V[(size_t)i * n + j];
            V[(size_t)i * n + j] = V[(size_t)i * n + b];
            V[(size_t)i * n + b] = t;
        }
    }
    /* U_j = w_j / s_j, then modified Gram-Schmidt in order of decreasing s:
     * a no-op (to rounding) for well-separated columns; for zero or noise-level
     * s_j it completes U to an orthonormal set using unit vectors. */
    for (int j = 0; j < n; j++) {
        double u[NMAX];
        for (int i = 0; i < m; i++)
            u[i] = s[j] > 0.0 ? W[(size_t)i * n + j] / s[j] : 0.0;
        int e = 0; /* next unit vector to try if u is degenerate */
        for (;;) {
            for (int pass = 0; pass < 2; pass++)
                for (int l = 0; l < j; l++) {
                    double d = 0.0;
                    for (int i = 0; i < m; i++)
                        d += U[(size_t)i * n + l] * u[i];
                    for (int i = 0; i < m; i++)
                        u[i] -= d * U[(size_t)i * n + l];
                }
            const double nu = armctl_la_norm(u, m);
            if (nu > 0.5) { /* kept most of its length: genuinely new direction */
                for (int i = 0; i < m; i++)
                    U[(size_t)i * n + j] = u[i] / nu;
                break;
            }
            assert(e < m); /* m >= n unit vectors always complete the set */
            for (int i = 0; i < m; i++)
                u[i] = (i == e) ? 1.0 : 0.0;
            e++;
        }
    }
    return ARMCTL_OK;
}

size_t armctl_la_svd_work(int m, int n)
{
    if (bad_size(m) || bad_size(n))
        return 0;
    return (size_t)m * (size_t)n; /* the scaled copy of A (or A^T) Jacobi rotates */
}

int armctl_la_svd(const double A[], int m, int n, double U[], double s[], double V[],
                  double work[])
{
    assert(A && U && s && V && work);
    if (bad_size(m) || bad_size(n))
        return ARMCTL_ESIZE;
    if (!all_finite_(A, m * n))
        return ARMCTL_ENONFINITE;
    /* Scale by a power of two (exact) so squared column norms cannot overflow
     * or underflow; undone on s at the end. */
    double amax = 0.0;
    for (int i = 0; i < m * n; i++)
        if (fabs(A[i]) > amax)
            amax = fabs(A[i]);
    int ex = 0;
    if (amax > 0.0)
        frexp(amax, &ex);
    double *W = work; /* m x n (or n x m), armctl_la_svd_work doubles */
    int rc;
    if (m >= n) {
        for (int i = 0; i < m * n; i++)
            W[i] = ldexp(A[i], -ex);
        rc = jacobi_svd_tall(W, m, n, U, s, V); /* U m x n, V n x n */
    } else {
        /* A^T = U' S V'^T (n x m, tall) gives A = V' S U'^T: U = V' (m x m), V = U' (n x m) */
        for (int i = 0; i < m; i++)
            for (int j = 0; j < n; j++)
                W[(size_t)j * m + i] = ldexp(A[(size_t)i * n + j], -ex);
        rc = jacobi_svd_tall(W, n, m, V, s, U);
    }
    if (rc)
        return rc;
    const int p = m < n ? m : n;
    for (int j = 0; j < p; j++)
        s[j] = ldexp(s[j], ex);
    return ARMCTL_OK;
}

size_t armctl_la_pinv_work(int m, int n)
{
    if (bad_size(m) || bad_size(n))
        return 0;
    const size_t p = (size_t)(m < n ? m : n);
    return (size_t)m * p + (size_t)n * p + p + armctl_la_svd_work(m, n); /* U, V, s, svd's */
}

int armctl_la_pinv(const double A[], int m, int n, double rcond, double X[], double work[])
{
    assert(A && X && work);
    if (bad_size(m) || bad_size(n))
        return ARMCTL_ESIZE;
    if (!(rcond >= 0.0))
        return ARMCTL_EINVAL;
    const int p = m < n ? m : n;
    double *U = work;                       /* m x p */
    double *V = U + (size_t)m * p;          /* n x p */
    double *s = V + (size_t)n * p;          /* p */
    double *sw = s + p;                     /* armctl_la_svd_work(m, n) */
    const int rc = armctl_la_svd(A, m, n, U, s, V, sw);
    if (rc)
        return rc;
    const double cut = rcond * s[0]; /* s[0] = max(s) */
    /* X = sum over kept j of v_j u_j^T / s_j */
    for (int i = 0; i < n * m; i++)
        X[i] = 0.0;
    for (int j = 0; j < p; j++) {
        if (!(s[j] > cut))
            break; /* sorted: the rest are cut too */
        const double inv = 1.0 / s[j];
        for (int r = 0; r < n; r++) {
            const double v = V[(size_t)r * p + j] * inv;
            for (int c = 0; c < m; c++)
                X[(size_t)r * m + c] += v * U[(size_t)c * p + j];
        }
    }
    return ARMCTL_OK;
}
