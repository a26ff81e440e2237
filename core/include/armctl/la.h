/* armctl_la: small dense linear algebra for arm control (n <= ARMCTL_NMAX = 16).
 *
 * Row-major doubles with explicit dimensions; the caller owns every buffer.
 * Nothing allocates. Small scratch (vectors of ARMCTL_NMAX, at most one
 * ARMCTL_NMAX x ARMCTL_NMAX factor in det / inv / inv_spd) is on the stack,
 * and no function's frame exceeds ARMCTL_LA_FRAME_MAX bytes (below). The SVD
 * and the pseudo-inverse need several matrices at once and take caller work
 * memory instead, sized by armctl_la_svd_work / armctl_la_pinv_work (in
 * doubles; acados/CasADi's *_work style). (Before, with stack scratch,
 * pinv's frame was 4.3 KB on top of svd's 6.3 KB: 10.6 KB for one call.)
 * Aliasing is stated per function; where it
 * says "must not alias" the output is written while the inputs are read.
 *
 * Products and element-wise helpers are void (sizes are the caller's
 * contract, asserted, any size). Factorisations and solvers return an
 * armctl_status: ARMCTL_ESIZE for a dimension outside 1..ARMCTL_NMAX,
 * ARMCTL_ENONFINITE for NaN/Inf input, ARMCTL_ESINGULAR for a matrix that is
 * singular (or, for Cholesky, not positive definite) to working precision,
 * ARMCTL_ENOCONV if the SVD fails to converge (not seen in practice). */
#ifndef ARMCTL_LA_H
#define ARMCTL_LA_H

#include <stddef.h>

#include "armctl/status.h"

/* Upper bound, in bytes, on the stack frame of every function in core/src
 * (gcc -fstack-usage at the build's flags, x86-64 -O2: the largest are
 * armctl_la_inv, armctl_la_inv_spd and armctl_la_det at 2.1-2.4 KB, one
 * 16 x 16 factor each; everything else is under 0.7 KB). The build writes
 * every frame to $(BUILD)/core/stack.txt (and each generated arm's to
 * $(BUILD)/arms/NAME/NAME.stack.txt) and tests/unit/test_stack.c fails if a
 * core frame exceeds this. A controller step nests at most one of those
 * inside its own small frame (its matrices live in its workspace). */
#define ARMCTL_LA_FRAME_MAX 2560

/* ---- products and helpers (void; any size >= 1) ---- */

/* C = A B. A m x k, B k x n, C m x n; C must not alias A or B. */
void armctl_la_mul(const double A[] /* m x k */, const double B[] /* k x n */,
                   int m, int k, int n, double C[] /* m x n */);
/* C = A^T B. A k x m, B k x n, C m x n; C must not alias A or B. */
void armctl_la_mul_tn(const double A[] /* k x m */, const double B[] /* k x n */,
                      int k, int m, int n, double C[] /* m x n */);
/* C = A B^T. A m x k, B n x k, C m x n; C must not alias A or B. */
void armctl_la_mul_nt(const double A[] /* m x k */, const double B[] /* n x k */,
                      int m, int k, int n, double C[] /* m x n */);
/* y = A x. y must not alias x. */
void armctl_la_mv(const double A[] /* m x n */, const double x[] /* n */, int m, int n,
                  double y[] /* m */);
/* y = A^T x. y must not alias x. */
void armctl_la_mtv(const double A[] /* m x n */, const double x[] /* m */, int m, int n,
                   double y[] /* n */);
/* C = A + s B, element-wise over len entries; C may alias A or B. */
void armctl_la_axpy(const double A[], double s, const double B[], int len, double C[]);
/* C = s A over len entries; C may alias A. */
void armctl_la_scale(const double A[], double s, int len, double C[]);
/* C = A over len entries (memmove: may overlap). */
void armctl_la_copy(const double A[], int len, double C[]);
/* A = I (n x n). */
void armctl_la_identity(int n, double A[] /* n x n */);
/* T = A^T. A m x n, T n x m; T must not alias A (use armctl_la_symmetrize for square in place). */
void armctl_la_transpose(const double A[] /* m x n */, int m, int n, double T[] /* n x m */);
/* A = (A + A^T) / 2 in place: removes rounding asymmetry from a symmetric result. */
void armctl_la_symmetrize(int n, double A[] /* n x n */);
/* Dot product of two len-vectors. */
double armctl_la_dot(const double a[], const double b[], int len);
/* Euclidean norm of a len-vector (scaled: no overflow for huge entries). */
double armctl_la_norm(const double a[], int len);
/* 1 if every one of the len entries is finite (no NaN, no Inf), else 0; 1 for len 0.
 * The one input check every module's ARMCTL_ENONFINITE rests on. */
int armctl_la_all_finite(const double a[], int len);

/* ---- symmetric positive definite: Cholesky ---- */

/* Lower-triangular L with L L^T = A (only A's lower triangle is read; L's
 * strict upper triangle is set to 0). ARMCTL_ESINGULAR if a pivot is
 * <= n*eps*A_jj (not positive definite to working precision). L may alias A. */
int armctl_la_chol(const double A[] /* n x n */, int n, double L[] /* n x n */);
/* Solve (L L^T) X = B for k right-hand sides (1 <= k <= ARMCTL_NMAX). X may alias B. */
int armctl_la_chol_solve(const double L[] /* n x n */, int n, const double B[] /* n x k */, int k,
                         double X[] /* n x k */);
/* X = A^{-1} for SPD A via Cholesky; X is exactly symmetric. X may alias A. */
int armctl_la_inv_spd(const double A[] /* n x n */, int n, double X[] /* n x n */);

/* ---- symmetric (possibly indefinite): LDL^T without pivoting ---- */

/* Unit lower-triangular L and diagonal d with A = L diag(d) L^T (lower triangle
 * of A read). ARMCTL_ESINGULAR if some |d_j| is at rounding level (a leading
 * minor is singular; no pivoting is done, so use it for SPD or quasi-definite
 * matrices such as inertia/KKT blocks). L may alias A. */
int armctl_la_ldl(const double A[] /* n x n */, int n, double L[] /* n x n */, double d[] /* n */);
/* Solve L diag(d) L^T X = B (1 <= k <= ARMCTL_NMAX). X may alias B. ARMCTL_ESINGULAR if a d_j is 0. */
int armctl_la_ldl_solve(const double L[] /* n x n */, const double d[] /* n */, int n,
                        const double B[] /* n x k */, int k, double X[] /* n x k */);

/* ---- general square: LU with partial pivoting ---- */

/* P A = L U with unit lower L and upper U packed into LU (L below the
 * diagonal). piv[i] is the row of A that became row i of P A (a
 * permutation, not LAPACK's swap list); *sign = det(P) = +-1. The
 * factorisation is always completed; ARMCTL_ESINGULAR (outputs still valid)
 * if a pivot is <= n*eps*max|A|. LU may alias A. */
int armctl_la_lu(const double A[] /* n x n */, int n, double LU[] /* n x n */, int piv[] /* n */,
                 int *sign);
/* Solve A X = B from armctl_la_lu's output (1 <= k <= ARMCTL_NMAX). X may alias B.
 * ARMCTL_ESINGULAR if a pivot is exactly 0 (check armctl_la_lu's status for near-singular). */
int armctl_la_lu_solve(const double LU[] /* n x n */, const int piv[] /* n */, int n,
                       const double B[] /* n x k */, int k, double X[] /* n x k */);
/* *det = det(A) by LU (0 for an exactly singular A; never ARMCTL_ESINGULAR). */
int armctl_la_det(const double A[] /* n x n */, int n, double *det);
/* X = A^{-1} by LU; ARMCTL_ESINGULAR as armctl_la_lu. X may alias A. */
int armctl_la_inv(const double A[] /* n x n */, int n, double X[] /* n x n */);

/* ---- SVD and pseudo-inverse (any m, n in 1..ARMCTL_NMAX, m < n allowed) ---- */

/* Doubles of work memory armctl_la_svd needs for an m x n A (m * n); 0 for a size outside 1..ARMCTL_NMAX. */
size_t armctl_la_svd_work(int m, int n);
/* Thin SVD A = U diag(s) V^T by one-sided (Hestenes) Jacobi, p = min(m, n):
 * s descending and >= 0, U (m x p) and V (n x p) with orthonormal columns
 * (completed to an orthonormal set where A is rank deficient). Small
 * singular values keep high relative accuracy when A = B D with B well
 * conditioned and D a column scaling (Demmel-Veselic), which is what a
 * relative cut-off needs. work: armctl_la_svd_work(m, n) doubles, overwritten.
 * U, s, V, work must not alias A or each other. */
int armctl_la_svd(const double A[] /* m x n */, int m, int n, double U[] /* m x p */,
                  double s[] /* p */, double V[] /* n x p */, double work[]);
/* Doubles of work memory armctl_la_pinv needs (m p + n p + p + m n, p = min(m, n)); 0 for a bad size. */
size_t armctl_la_pinv_work(int m, int n);
/* Moore-Penrose pseudo-inverse X (n x m) with numpy.linalg.pinv's cut-off:
 * singular values s_j <= rcond * max(s) are treated as zero (numpy default
 * rcond = 1e-15). work: armctl_la_pinv_work(m, n) doubles, overwritten.
 * ARMCTL_EINVAL if rcond < 0 or NaN. X and work must not alias A or each other. */
int armctl_la_pinv(const double A[] /* m x n */, int m, int n, double rcond, double X[] /* n x m */,
                   double work[]);

#endif
