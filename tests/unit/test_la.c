/* armctl_la unit tests: identities checked in plain double arithmetic
 * (L L^T = A, P A = L U, U S V^T = A, A A+ A = A, A+ A A+ = A+, U/V
 * orthonormal), analytic cases, singular and ill-conditioned (Hilbert 10x10)
 * matrices, aliasing, and the error codes (NaN, size > 16, not SPD).
 * Tolerances: 1e-12 relative for random well-scaled matrices of size <= 16
 * (n * eps * growth, growth small for these); Hilbert bounds scale with its
 * condition number 1.6e13. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "armctl/la.h"
#include "testutil.h"

#define N ARMCTL_NMAX
#define TOL 1e-12
/* pinv's work at 16 x 16: U, V, s and svd's copy of A (armctl_la_pinv_work(16, 16) = 784) */
#define WORK_MAX (3 * N * N + N)

static void rand_mat(unsigned long long *s, int m, int n, double A[])
{
    for (int i = 0; i < m * n; i++)
        A[i] = 2 * urand(s) - 1;
}

/* B B^T + n I: SPD with condition number O(n) */
static void rand_spd(unsigned long long *s, int n, double A[])
{
    double B[N * N];
    rand_mat(s, n, n, B);
    armctl_la_mul_nt(B, B, n, n, n, A);
    for (int i = 0; i < n; i++)
        A[i * n + i] += n;
}

static void hilbert(int n, double H[])
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            H[i * n + j] = 1.0 / (i + j + 1);
}

static void test_products(void **state)
{
    (void)state;
    /* analytic 2x3 * 3x2 */
    const double A[6] = {1, 2, 3, 4, 5, 6}, B[6] = {7, 8, 9, 10, 11, 12};
    double C[9], ref[4] = {58, 64, 139, 154};
    armctl_la_mul(A, B, 2, 3, 2, C);
    assert_memory_equal(C, ref, sizeof ref);
    /* A^T B (A 2x3 as k x m, B 2x3): 3x3 */
    const double tn[9] = {1 * 7 + 4 * 10, 1 * 8 + 4 * 11, 1 * 9 + 4 * 12,
                          2 * 7 + 5 * 10, 2 * 8 + 5 * 11, 2 * 9 + 5 * 12,
                          3 * 7 + 6 * 10, 3 * 8 + 6 * 11, 3 * 9 + 6 * 12};
    armctl_la_mul_tn(A, B, 2, 3, 3, C);
    assert_memory_equal(C, tn, sizeof tn);
    /* A B^T (A 2x3, B 2x3): 2x2 */
    const double nt[4] = {1 * 7 + 2 * 8 + 3 * 9, 1 * 10 + 2 * 11 + 3 * 12,
                          4 * 7 + 5 * 8 + 6 * 9, 4 * 10 + 5 * 11 + 6 * 12};
    armctl_la_mul_nt(A, B, 2, 3, 2, C);
    assert_memory_equal(C, nt, sizeof nt);
    const double x[3] = {1, -1, 2}, xm[2] = {2, -1};
    double y[3];
    armctl_la_mv(A, x, 2, 3, y);
    assert_true(y[0] == 5 && y[1] == 11);
    armctl_la_mtv(A, xm, 2, 3, y);
    assert_true(y[0] == -2 && y[1] == -1 && y[2] == 0);

    /* random: the three product forms agree through explicit transposes */
    unsigned long long s = 1;
    double P[N * N], Q[N * N], PT[N * N], QT[N * N], R1[N * N], R2[N * N];
    for (int t = 0; t < 20; t++) {
        const int m = 1 + (int)(urand(&s) * N), k = 1 + (int)(urand(&s) * N);
        const int n = 1 + (int)(urand(&s) * N);
        rand_mat(&s, m, k, P);
        rand_mat(&s, k, n, Q);
        armctl_la_transpose(P, m, k, PT);
        armctl_la_transpose(Q, k, n, QT);
        armctl_la_mul(P, Q, m, k, n, R1);
        armctl_la_mul_tn(PT, Q, k, m, n, R2);
        assert_true(maxdiff(R1, R2, m * n) < TOL);
        armctl_la_mul_nt(P, QT, m, k, n, R2);
        assert_true(maxdiff(R1, R2, m * n) < TOL);
    }
    /* helpers */
    double I[9], Z[9];
    armctl_la_identity(3, I);
    armctl_la_axpy(I, -1.0, I, 9, Z);
    assert_true(maxabs(Z, 9) == 0.0);
    armctl_la_scale(I, 2.5, 9, Z);
    assert_true(Z[0] == 2.5 && Z[1] == 0 && Z[4] == 2.5);
    armctl_la_copy(Z, 9, I);
    assert_memory_equal(I, Z, sizeof Z);
    const double big[2] = {3e200, 4e200};
    assert_true(fabs(armctl_la_norm(big, 2) - 5e200) < 1e186);
    const double nanv[2] = {NAN, 1.0}, infv[2] = {1.0, -INFINITY};
    assert_true(isnan(armctl_la_norm(nanv, 2)) && isnan(armctl_la_norm(nanv, 1)));
    assert_true(armctl_la_norm(infv, 2) == INFINITY);
    assert_true(armctl_la_norm(big, 0) == 0.0);
    assert_true(armctl_la_all_finite(big, 2) && armctl_la_all_finite(nanv + 1, 1));
    assert_false(armctl_la_all_finite(nanv, 2) || armctl_la_all_finite(infv, 2));
    assert_true(armctl_la_all_finite(infv, 1) && armctl_la_all_finite(nanv, 0));
    const double huge[1] = {1.7976931348623157e308};   /* DBL_MAX is finite */
    assert_true(armctl_la_all_finite(huge, 1));
    double S[4] = {1, 2, 4, 1};
    armctl_la_symmetrize(2, S);
    assert_true(S[1] == 3 && S[2] == 3);
}

static void test_cholesky(void **state)
{
    (void)state;
    unsigned long long s = 2;
    for (int n = 1; n <= N; n++) {
        double A[N * N], L[N * N], LLT[N * N], X[N * N], B[N * N], AX[N * N], Ai[N * N];
        rand_spd(&s, n, A);
        assert_int_equal(armctl_la_chol(A, n, L), ARMCTL_OK);
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++)
                assert_true(L[i * n + j] == 0.0);
        armctl_la_mul_nt(L, L, n, n, n, LLT);
        assert_true(maxdiff(LLT, A, n * n) < TOL * maxabs(A, n * n));
        rand_mat(&s, n, 3, B);
        assert_int_equal(armctl_la_chol_solve(L, n, B, 3, X), ARMCTL_OK);
        armctl_la_mul(A, X, n, n, 3, AX);
        assert_true(maxdiff(AX, B, n * 3) < TOL * maxabs(A, n * n));
        /* X may alias B */
        assert_int_equal(armctl_la_chol_solve(L, n, B, 3, B), ARMCTL_OK);
        assert_true(maxdiff(B, X, n * 3) == 0.0);
        assert_int_equal(armctl_la_inv_spd(A, n, Ai), ARMCTL_OK);
        armctl_la_mul(A, Ai, n, n, n, AX);
        double I[N * N];
        armctl_la_identity(n, I);
        assert_true(maxdiff(AX, I, n * n) < TOL);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                assert_true(Ai[i * n + j] == Ai[j * n + i]);
        /* L may alias A */
        memcpy(LLT, A, sizeof(double) * n * n);
        assert_int_equal(armctl_la_chol(LLT, n, LLT), ARMCTL_OK);
        assert_true(maxdiff(LLT, L, n * n) == 0.0);
    }
    /* not SPD: indefinite, singular PSD, negative */
    const double ind[4] = {1, 2, 2, 1}, psd[4] = {1, 1, 1, 1}, neg[1] = {-1};
    double L[4];
    assert_int_equal(armctl_la_chol(ind, 2, L), ARMCTL_ESINGULAR);
    assert_int_equal(armctl_la_chol(psd, 2, L), ARMCTL_ESINGULAR);
    assert_int_equal(armctl_la_chol(neg, 1, L), ARMCTL_ESINGULAR);
    assert_int_equal(armctl_la_inv_spd(ind, 2, L), ARMCTL_ESINGULAR);
}

static void test_ldl(void **state)
{
    (void)state;
    unsigned long long s = 3;
    for (int n = 1; n <= N; n++) {
        double A[N * N], L[N * N], d[N], T[N * N], LD[N * N], B[N], X[N], AX[N];
        /* symmetric indefinite, diagonally dominant so no pivoting is needed */
        rand_mat(&s, n, n, A);
        armctl_la_symmetrize(n, A);
        for (int i = 0; i < n; i++)
            A[i * n + i] += (i % 2 ? -1.0 : 1.0) * 2.0 * n;
        assert_int_equal(armctl_la_ldl(A, n, L, d), ARMCTL_OK);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                LD[i * n + j] = L[i * n + j] * d[j];
        armctl_la_mul_nt(LD, L, n, n, n, T);
        assert_true(maxdiff(T, A, n * n) < TOL * maxabs(A, n * n));
        for (int i = 0; i < n; i++)
            assert_true(L[i * n + i] == 1.0);
        rand_mat(&s, n, 1, B);
        assert_int_equal(armctl_la_ldl_solve(L, d, n, B, 1, X), ARMCTL_OK);
        armctl_la_mv(A, X, n, n, AX);
        assert_true(maxdiff(AX, B, n) < TOL * maxabs(A, n * n));
    }
    const double swap[4] = {0, 1, 1, 0}; /* needs pivoting */
    double L[4], d[2];
    assert_int_equal(armctl_la_ldl(swap, 2, L, d), ARMCTL_ESINGULAR);
    const double kkt[4] = {1, 1, 1, 0}; /* quasi-definite-ish: d = [1, -1] */
    assert_int_equal(armctl_la_ldl(kkt, 2, L, d), ARMCTL_OK);
    assert_true(d[0] == 1 && d[1] == -1 && L[2] == 1);
}

static void test_lu_det_inv(void **state)
{
    (void)state;
    unsigned long long s = 4;
    for (int n = 1; n <= N; n++) {
        double A[N * N], LU[N * N], L[N * N], U[N * N], PA[N * N], LUp[N * N];
        double Ai[N * N], AAi[N * N], I[N * N];
        int piv[N], sign;
        rand_mat(&s, n, n, A);
        assert_int_equal(armctl_la_lu(A, n, LU, piv, &sign), ARMCTL_OK);
        /* piv is a permutation with parity sign */
        int seen[N] = {0}, par = 1, p2[N];
        for (int i = 0; i < n; i++) {
            assert_true(piv[i] >= 0 && piv[i] < n && !seen[piv[i]]);
            seen[piv[i]] = 1;
            p2[i] = piv[i];
        }
        for (int i = 0; i < n; i++)
            while (p2[i] != i) {
                const int j = p2[i];
                p2[i] = p2[j];
                p2[j] = j;
                par = -par;
            }
        assert_int_equal(par, sign);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                L[i * n + j] = i > j ? LU[i * n + j] : (i == j ? 1.0 : 0.0);
                U[i * n + j] = i <= j ? LU[i * n + j] : 0.0;
                PA[i * n + j] = A[piv[i] * n + j];
                if (i > j)
                    assert_true(fabs(LU[i * n + j]) <= 1.0); /* partial pivoting bound */
            }
        armctl_la_mul(L, U, n, n, n, LUp);
        assert_true(maxdiff(LUp, PA, n * n) < TOL);
        /* det = sign * prod(U_ii) and inverse */
        double det;
        assert_int_equal(armctl_la_det(A, n, &det), ARMCTL_OK);
        double pd = sign;
        for (int i = 0; i < n; i++)
            pd *= LU[i * n + i];
        assert_true(det == pd);
        assert_int_equal(armctl_la_inv(A, n, Ai), ARMCTL_OK);
        armctl_la_mul(A, Ai, n, n, n, AAi);
        armctl_la_identity(n, I);
        /* residual bound: n * eps * cond; random +-1 matrices here have cond < 1e4 */
        assert_true(maxdiff(AAi, I, n * n) < 1e-10);
        /* X may alias A */
        memcpy(LUp, A, sizeof(double) * n * n);
        assert_int_equal(armctl_la_inv(LUp, n, LUp), ARMCTL_OK);
        assert_true(maxdiff(LUp, Ai, n * n) == 0.0);
    }
    /* analytic determinants */
    const double D3[9] = {2, 0, 0, 0, 3, 0, 0, 0, 4}, P2[4] = {0, 1, 1, 0};
    double det;
    armctl_la_det(D3, 3, &det);
    assert_true(det == 24.0);
    armctl_la_det(P2, 2, &det);
    assert_true(det == -1.0);
    /* singular: det 0, lu flags it but completes, inv/solve refuse */
    const double S[9] = {1, 2, 3, 2, 4, 6, 1, 0, 1}, Z[4] = {0};
    double LU[9], X[9], b[3] = {1, 1, 1};
    int piv[3], sign;
    assert_int_equal(armctl_la_det(S, 3, &det), ARMCTL_OK);
    assert_true(det == 0.0);
    assert_int_equal(armctl_la_det(Z, 2, &det), ARMCTL_OK);
    assert_true(det == 0.0);
    assert_int_equal(armctl_la_lu(S, 3, LU, piv, &sign), ARMCTL_ESINGULAR);
    assert_int_equal(armctl_la_lu_solve(LU, piv, 3, b, 1, X), ARMCTL_ESINGULAR);
    assert_int_equal(armctl_la_inv(S, 3, X), ARMCTL_ESINGULAR);
}

/* U S V^T = A, U^T U = I, V^T V = I, s sorted, and the four Penrose identities */
static void check_svd_pinv(const double A[], int m, int n, double tol, double ptol)
{
    const int p = m < n ? m : n;
    double U[N * N], s[N], V[N * N], US[N * N], R[N * N], G[N * N], I[N * N], WK[WORK_MAX];
    assert_int_equal(armctl_la_svd(A, m, n, U, s, V, WK), ARMCTL_OK);
    const double scale = s[0] > 0 ? s[0] : 1.0;
    for (int j = 0; j < p; j++) {
        assert_true(s[j] >= 0);
        if (j)
            assert_true(s[j] <= s[j - 1]);
    }
    for (int i = 0; i < m; i++)
        for (int j = 0; j < p; j++)
            US[i * p + j] = U[i * p + j] * s[j];
    armctl_la_mul_nt(US, V, m, p, n, R);
    assert_true(maxdiff(R, A, m * n) < tol * scale);
    armctl_la_identity(p, I);
    armctl_la_mul_tn(U, U, m, p, p, G);
    assert_true(maxdiff(G, I, p * p) < tol);
    armctl_la_mul_tn(V, V, n, p, p, G);
    assert_true(maxdiff(G, I, p * p) < tol);

    double X[N * N], AX[N * N], AXA[N * N], XA[N * N], XAX[N * N], T[N * N];
    assert_int_equal(armctl_la_pinv(A, m, n, 1e-15, X, WK), ARMCTL_OK);
    armctl_la_mul(A, X, m, n, m, AX);
    armctl_la_mul(AX, A, m, m, n, AXA);
    assert_true(maxdiff(AXA, A, m * n) < ptol * scale);
    armctl_la_mul(X, A, n, m, n, XA);
    armctl_la_mul(XA, X, n, n, m, XAX);
    const double xs = maxabs(X, n * m) > 0 ? maxabs(X, n * m) : 1.0;
    assert_true(maxdiff(XAX, X, n * m) < ptol * xs);
    armctl_la_transpose(AX, m, m, T);
    assert_true(maxdiff(T, AX, m * m) < ptol);
    armctl_la_transpose(XA, n, n, T);
    assert_true(maxdiff(T, XA, n * n) < ptol);
}

static void test_svd_pinv(void **state)
{
    double WK[WORK_MAX];
    (void)state;
    unsigned long long s = 5;
    double A[N * N];
    const int shapes[][2] = {{1, 1}, {3, 3}, {6, 6}, {16, 16}, {6, 3}, {3, 6}, {16, 1},
                             {1, 16}, {16, 7}, {7, 16}, {2, 13}};
    for (size_t k = 0; k < sizeof shapes / sizeof shapes[0]; k++)
        for (int t = 0; t < 10; t++) {
            rand_mat(&s, shapes[k][0], shapes[k][1], A);
            check_svd_pinv(A, shapes[k][0], shapes[k][1], TOL, 1e-10);
        }
    /* rank deficient (rank 2 from an outer-product sum) and zero: U, V still orthonormal */
    double a[N], b[N], c[N], d[N];
    rand_mat(&s, 1, 9, a); rand_mat(&s, 1, 5, b); rand_mat(&s, 1, 9, c); rand_mat(&s, 1, 5, d);
    for (int i = 0; i < 9; i++)
        for (int j = 0; j < 5; j++)
            A[i * 5 + j] = a[i] * b[j] + c[i] * d[j];
    check_svd_pinv(A, 9, 5, TOL, 1e-10);
    check_svd_pinv(A, 5, 9, TOL, 1e-10); /* reading it as 5x9 is another rank-deficient matrix */
    memset(A, 0, sizeof A);
    check_svd_pinv(A, 4, 6, TOL, 1e-10);
    /* analytic: diag(3, -2) has singular values 3, 2 */
    const double D[4] = {3, 0, 0, -2};
    double U[4], sv[2], V[4];
    assert_int_equal(armctl_la_svd(D, 2, 2, U, sv, V, WK), ARMCTL_OK);
    assert_true(sv[0] == 3.0 && sv[1] == 2.0);
    /* rcond cut: s <= rcond * s_max is zeroed, exactly as numpy */
    const double D3[9] = {4, 0, 0, 0, 2, 0, 0, 0, 1};
    double X[9];
    assert_int_equal(armctl_la_pinv(D3, 3, 3, 0.25, X, WK), ARMCTL_OK);
    assert_true(X[0] == 0.25 && X[4] == 0.5 && X[8] == 0.0);
    assert_int_equal(armctl_la_pinv(D3, 3, 3, 0.2499, X, WK), ARMCTL_OK);
    assert_true(X[8] == 1.0);
    assert_int_equal(armctl_la_pinv(D3, 3, 3, -1.0, X, WK), ARMCTL_EINVAL);
    assert_int_equal(armctl_la_pinv(D3, 3, 3, NAN, X, WK), ARMCTL_EINVAL);
    /* huge and tiny scales: no overflow in squared column norms */
    double Hg[4] = {1e300, 2e300, 3e300, 4e300}, Tn[4] = {1e-300, 2e-300, 3e-300, 4e-300};
    assert_int_equal(armctl_la_svd(Hg, 2, 2, U, sv, V, WK), ARMCTL_OK);
    assert_true(fabs(sv[0] / 5.464985704219043e300 - 1) < 1e-14);
    assert_int_equal(armctl_la_svd(Tn, 2, 2, U, sv, V, WK), ARMCTL_OK);
    assert_true(fabs(sv[1] / 3.659661906262578e-301 - 1) < 1e-14);
}

/* Regression: a well-conditioned 6 x 6 UR5 Jacobian on which the Jacobi
 * sweeps cycled at rounding level (ARMCTL_ENOCONV) while the convergence
 * test was plain eps; singular values from numpy.linalg.svd (LAPACK). */
static void test_svd_ur5_jacobian(void **state)
{
    (void)state;
    const double A[36] = {
        -0.19372639143857937, 0.027072610229349557, 0.34527038820112627,
        0.088723255076478935, -0.020805831981969468, -6.0715321659188248e-18,
        -0.3615749457181634, -0.020551349666134932, -0.26210152686315158,
        -0.067351563929275701, -0.070857506456253494, 0,
        0, -0.40512887162305999, -0.26011616187003961,
        -0.036249945296885348, -0.036326589907945475, -6.9388939039072284e-18,
        0, -0.60463868774286256, -0.60463868774286256,
        -0.60463868774286256, -0.64540660354422874, 0.7207912790714488,
        0, -0.79649987902358721, -0.79649987902358721,
        -0.79649987902358721, 0.48994081744989693, 0.13673128690785957,
        1, 0, 0,
        0, -0.58601050459699899, -0.67953255050443717,
    };
    const double ref[6] = {1.91006392, 1.35928854, 0.92683629, 0.36223956, 0.28574573, 0.20423653};
    double U[36], s[6], V[36], WK[WORK_MAX];
    assert_int_equal(armctl_la_svd(A, 6, 6, U, s, V, WK), ARMCTL_OK);
    for (int j = 0; j < 6; j++)
        assert_true(fabs(s[j] - ref[j]) < 1e-8);
    check_svd_pinv(A, 6, 6, TOL, 1e-10);
}

static void test_hilbert(void **state)
{
    double WK[WORK_MAX];
    (void)state;
    const int n = 10;
    double H[N * N], L[N * N], LLT[N * N], x[N], b[N], X[N], Hi[N * N];
    const double kappa = 1.6025e13, eps = DBL_EPSILON;
    hilbert(n, H);
    /* still SPD to working precision: Cholesky works and reproduces H */
    assert_int_equal(armctl_la_chol(H, n, L), ARMCTL_OK);
    armctl_la_mul_nt(L, L, n, n, n, LLT);
    assert_true(maxdiff(LLT, H, n * n) < 10 * eps);
    for (int i = 0; i < n; i++)
        x[i] = 1.0;
    armctl_la_mv(H, x, n, n, b);
    /* forward error of a backward-stable solve: <= c * eps * cond */
    assert_int_equal(armctl_la_chol_solve(L, n, b, 1, X), ARMCTL_OK);
    assert_true(maxdiff(X, x, n) < 10 * n * eps * kappa);
    double LU[N * N];
    int piv[N], sign;
    assert_int_equal(armctl_la_lu(H, n, LU, piv, &sign), ARMCTL_OK);
    assert_int_equal(armctl_la_lu_solve(LU, piv, n, b, 1, X), ARMCTL_OK);
    assert_true(maxdiff(X, x, n) < 10 * n * eps * kappa);
    /* det(H10) = 2.1641792264314919e-53 (exact rational), relative error <= eps * cond */
    double det;
    assert_int_equal(armctl_la_det(H, n, &det), ARMCTL_OK);
    assert_true(fabs(det / 2.1641792264314919e-53 - 1) < 10 * eps * kappa);
    assert_int_equal(armctl_la_inv_spd(H, n, Hi), ARMCTL_OK);
    /* U, V orthonormal to 1e-12; Penrose identities with error growing like eps * cond */
    check_svd_pinv(H, n, n, TOL, eps * kappa);
    /* singular values: largest 1.7519, smallest 1.0930e-13 */
    double U[N * N], s[N], V[N * N];
    assert_int_equal(armctl_la_svd(H, n, n, U, s, V, WK), ARMCTL_OK);
    assert_true(fabs(s[0] - 1.7519196702651775) < 1e-14);
    assert_true(fabs(s[9] - 1.0931538193796658e-13) < 10 * eps * s[0]);
}

/* The work queries: documented formula, 0 for bad sizes, and the routines
 * touch exactly the first *_work doubles (a sentinel just past stays). */
static void test_work_sizes(void **state)
{
    (void)state;
    assert_int_equal(armctl_la_svd_work(6, 7), 42);
    assert_int_equal(armctl_la_pinv_work(6, 7), 6 * 6 + 7 * 6 + 6 + 42);
    assert_int_equal(armctl_la_pinv_work(N, N), WORK_MAX);
    assert_int_equal(armctl_la_svd_work(0, 3), 0);
    assert_int_equal(armctl_la_pinv_work(3, N + 1), 0);
    unsigned long long seed = 11;
    const int shapes[][2] = {{6, 7}, {7, 6}, {3, 3}, {1, 16}, {16, 16}};
    for (size_t k = 0; k < sizeof shapes / sizeof shapes[0]; k++) {
        const int m = shapes[k][0], n = shapes[k][1];
        double A[N * N], U[N * N], s[N], V[N * N], X[N * N], WK[WORK_MAX + 1];
        rand_mat(&seed, m, n, A);
        const size_t ws = armctl_la_svd_work(m, n), wp = armctl_la_pinv_work(m, n);
        assert_true(wp <= WORK_MAX);
        WK[ws] = 12345.0;
        assert_int_equal(armctl_la_svd(A, m, n, U, s, V, WK), ARMCTL_OK);
        assert_true(WK[ws] == 12345.0);
        WK[wp] = 12345.0;
        assert_int_equal(armctl_la_pinv(A, m, n, 1e-15, X, WK), ARMCTL_OK);
        assert_true(WK[wp] == 12345.0);
        /* and the answer is the one computed with a roomier buffer */
        double X2[N * N], WK2[2 * WORK_MAX];
        assert_int_equal(armctl_la_pinv(A, m, n, 1e-15, X2, WK2), ARMCTL_OK);
        assert_true(maxdiff(X, X2, m * n) == 0.0);
    }
}

static void test_errors(void **state)
{
    double WK[WORK_MAX];
    (void)state;
    double A[N * N * 2] = {0}, B[N * N * 2], X[N * N * 2], d[N + 1];
    int piv[N + 1], sign;
    /* sizes */
    assert_int_equal(armctl_la_chol(A, N + 1, B), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_chol(A, 0, B), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_ldl(A, N + 1, B, d), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_lu(A, N + 1, B, piv, &sign), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_det(A, N + 1, d), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_inv(A, N + 1, B), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_inv_spd(A, N + 1, B), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_svd(A, N + 1, 2, B, d, X, WK), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_svd(A, 2, N + 1, B, d, X, WK), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_pinv(A, 3, N + 1, 1e-15, X, WK), ARMCTL_ESIZE);
    armctl_la_identity(3, A);
    assert_int_equal(armctl_la_chol_solve(A, 3, B, N + 1, X), ARMCTL_ESIZE);
    assert_int_equal(armctl_la_chol_solve(A, 3, B, 0, X), ARMCTL_ESIZE);
    /* NaN / Inf */
    A[4] = NAN;
    assert_int_equal(armctl_la_chol(A, 3, B), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_la_ldl(A, 3, B, d), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_la_lu(A, 3, B, piv, &sign), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_la_det(A, 3, d), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_la_inv(A, 3, B), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_la_inv_spd(A, 3, B), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_la_svd(A, 3, 3, B, d, X, WK), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_la_pinv(A, 3, 3, 1e-15, X, WK), ARMCTL_ENONFINITE);
    A[4] = INFINITY;
    assert_int_equal(armctl_la_svd(A, 3, 3, B, d, X, WK), ARMCTL_ENONFINITE);
    armctl_la_identity(3, A);
    const double bn[3] = {1, NAN, 0};
    assert_int_equal(armctl_la_chol_solve(A, 3, bn, 1, X), ARMCTL_ENONFINITE);
    for (int i = 0; i < 3; i++)
        piv[i] = i;
    assert_int_equal(armctl_la_lu_solve(A, piv, 3, bn, 1, X), ARMCTL_ENONFINITE);
    d[0] = d[1] = d[2] = 1;
    assert_int_equal(armctl_la_ldl_solve(A, d, 3, bn, 1, X), ARMCTL_ENONFINITE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_products), cmocka_unit_test(test_cholesky),
        cmocka_unit_test(test_ldl),      cmocka_unit_test(test_lu_det_inv),
        cmocka_unit_test(test_svd_pinv), cmocka_unit_test(test_work_sizes),
        cmocka_unit_test(test_svd_ur5_jacobian), cmocka_unit_test(test_hilbert),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests_name("la", tests, NULL, NULL);
}
