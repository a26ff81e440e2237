/* armctl_sliding: sliding control over the arm descriptor, step for step as
 * abr_control's Sliding (reference abr_control.md 2.3) with the holding
 * torque +g. The Cartesian mode takes T, J, M and g from one fused
 * osc_terms call and dJ from the descriptor; the Coriolis term is the
 * descriptor's Cv(q, dq, dq_r), so C is never formed.
 *
 * pinv(J) (3 x n): numpy's SVD pseudo-inverse with rcond 1e-15 is, for a J
 * whose condition number is far below 1e15, exactly J^T (J J^T)^-1, which a
 * Householder QR of J^T = Q R gives as Q R^-T, applied to a vector by one
 * triangular solve and three reflections (no SVD, no n x 3 matrix). The QR
 * path is taken only when the Frobenius condition estimate |R|_F |R^-1|_F
 * (>= kappa_2) is at most PINV_QR_KAPPA, so no singular value can be near
 * the cut; otherwise (rank-deficient J, the planar arm, singular poses, n <
 * 3) the SVD pinv of la is used, with numpy's cut. Both agree with numpy to
 * about kappa eps. */
#include "armctl/sliding.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "armctl/la.h"
#include "ctrl_internal.h"

void armctl_sliding_config_default(armctl_sliding_config *cfg)
{
    assert(cfg);
    memset(cfg, 0, sizeof *cfg);
    cfg->kd = 160.0;
    cfg->lamb = 30.0;
    cfg->cartesian = 1;
    cfg->use_armature = 1;
}

/* Doubles of workspace, in carving order (see armctl_sliding). */
static size_t sliding_doubles(int n)
{
    const size_t nn = (size_t)n * n;
    return 16 + 6 * (size_t)n + 6 * (size_t)n + nn + n + 3 * (size_t)n +
           armctl_la_pinv_work(3, n);
}

size_t armctl_sliding_worksize(const armctl_model *m)
{
    assert(m);
    if (m->ndof < 1 || m->ndof > ARMCTL_NMAX)
        return 0;
    return sliding_doubles(m->ndof) * sizeof(double);
}

static int sfail(armctl_sliding *c, const char *arg, int rc)
{
    c->err_arg = arg;
    return rc;
}

int armctl_sliding_init(armctl_sliding *c, const armctl_model *m,
                        const armctl_sliding_config *cfg, void *mem, size_t size)
{
    assert(c && m && cfg);
    memset(c, 0, sizeof *c);
    c->m = m;
    const int n = m->ndof;
    if (n < 1 || n > ARMCTL_NMAX)
        return sfail(c, "arm", ARMCTL_ESIZE);
    if (!m->Cv)   /* every generated descriptor has it (ABI 2) */
        return sfail(c, "arm", ARMCTL_EINVAL);
    if (!isfinite(cfg->kd))
        return sfail(c, "kd", ARMCTL_ENONFINITE);
    if (cfg->kd < 0.0)
        return sfail(c, "kd", ARMCTL_EINVAL);
    if (!isfinite(cfg->lamb))
        return sfail(c, "lamb", ARMCTL_ENONFINITE);
    if (cfg->lamb < 0.0)
        return sfail(c, "lamb", ARMCTL_EINVAL);
    if (cfg->cartesian != 0 && cfg->cartesian != 1)
        return sfail(c, "cartesian", ARMCTL_EINVAL);
    if (!mem || ((uintptr_t)mem & 7u) || size < armctl_sliding_worksize(m))
        return sfail(c, "mem", ARMCTL_ESIZE);
    c->cfg = *cfg;
    c->n = n;
    const size_t nn = (size_t)n * n;
    double *p = mem;
    c->T = p;  p += 16;
    c->J = p;  p += 6 * (size_t)n;
    c->dJ = p; p += 6 * (size_t)n;
    c->M = p;  p += nn;
    c->g = p;  p += n;
    c->Jp = p; p += 3 * (size_t)n;
    c->pw = p; p += armctl_la_pinv_work(3, n);
    assert((size_t)(p - (double *)mem) == sliding_doubles(n));
    memset(mem, 0, sliding_doubles(n) * sizeof(double));
    return ARMCTL_OK;
}

/* Largest Frobenius condition estimate for which pinv(J) takes the QR path. */
#define PINV_QR_KAPPA 1e8

/* Householder QR of J^T (n x 3, n >= 3) into A (n x 3, reflectors below and
 * on the diagonal, R's strict upper triangle above) and r (3: R's diagonal,
 * then 3 betas). Returns 1 if R is well conditioned enough for the QR path. */
static int qr_jt(const double J[] /* 3 x n */, int n, double A[] /* n x 3 */, double r[6])
{
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++)
            A[3 * i + k] = J[(size_t)k * n + i];
    for (int k = 0; k < 3; k++) {
        double nx = 0.0;
        for (int i = k; i < n; i++)
            nx += A[3 * i + k] * A[3 * i + k];
        nx = sqrt(nx);
        const double alpha = A[3 * k + k] > 0.0 ? -nx : nx;
        A[3 * k + k] -= alpha; /* v = x - alpha e1, kept in A[k:n, k] */
        double vv = 0.0;
        for (int i = k; i < n; i++)
            vv += A[3 * i + k] * A[3 * i + k];
        const double beta = vv > 0.0 ? 2.0 / vv : 0.0;
        for (int j = k + 1; j < 3; j++) {
            double d = 0.0;
            for (int i = k; i < n; i++)
                d += A[3 * i + k] * A[3 * i + j];
            d *= beta;
            for (int i = k; i < n; i++)
                A[3 * i + j] -= d * A[3 * i + k];
        }
        r[k] = alpha;
        r[3 + k] = beta;
    }
    if (!(r[0] != 0.0 && r[1] != 0.0 && r[2] != 0.0))
        return 0;
    /* |R|_F |R^-1|_F with R^-1 upper triangular, written out */
    const double r01 = A[1], r02 = A[2], r12 = A[5];
    const double i00 = 1.0 / r[0], i11 = 1.0 / r[1], i22 = 1.0 / r[2];
    const double i01 = -r01 * i00 * i11, i12 = -r12 * i11 * i22;
    const double i02 = -(r01 * i12 + r02 * i22) * i00;
    const double nr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r01 * r01 + r02 * r02 + r12 * r12;
    const double ni = i00 * i00 + i11 * i11 + i22 * i22 + i01 * i01 + i02 * i02 + i12 * i12;
    return nr * ni <= PINV_QR_KAPPA * PINV_QR_KAPPA;
}

/* x (n) = Q R^-T a = pinv(J) a from qr_jt's factors. */
static void qr_pinv_apply(const double A[], const double r[6], int n, const double a[3], double x[])
{
    const double y0 = a[0] / r[0];
    const double y1 = (a[1] - A[1] * y0) / r[1];
    const double y2 = (a[2] - A[2] * y0 - A[5] * y1) / r[2];
    for (int i = 0; i < n; i++)
        x[i] = 0.0;
    x[0] = y0;
    x[1] = y1;
    x[2] = y2;
    for (int k = 2; k >= 0; k--) { /* Q = H0 H1 H2 */
        double d = 0.0;
        for (int i = k; i < n; i++)
            d += A[3 * i + k] * x[i];
        d *= r[3 + k];
        for (int i = k; i < n; i++)
            x[i] -= d * A[3 * i + k];
    }
}


int armctl_sliding_generate(armctl_sliding *c, const double q[], const double dq[],
                            const double target[], const double target_vel[],
                            const double target_acc[], int frame, const double offset[3],
                            double u[])
{
    assert(c && c->T && q && dq && target && u);
    const armctl_model *m = c->m;
    const int n = c->n, cart = c->cfg.cartesian;
    const int nt = cart ? 3 : n; /* entries of target, target_vel, target_acc */
    const double lamb = c->cfg.lamb;
    c->err_arg = NULL;
    if (!armctl_la_all_finite(q, n))
        return sfail(c, "q", ARMCTL_ENONFINITE);
    if (!armctl_la_all_finite(dq, n))
        return sfail(c, "dq", ARMCTL_ENONFINITE);
    if (!armctl_la_all_finite(target, nt))
        return sfail(c, "target", ARMCTL_ENONFINITE);
    if (target_vel && !armctl_la_all_finite(target_vel, nt))
        return sfail(c, "target_velocity", ARMCTL_ENONFINITE);
    if (target_acc && !armctl_la_all_finite(target_acc, nt))
        return sfail(c, "target_acc", ARMCTL_ENONFINITE);
    double dqr[ARMCTL_NMAX], ddqr[ARMCTL_NMAX];
    if (cart) {
        if (offset && !armctl_la_all_finite(offset, 3))
            return sfail(c, "offset", ARMCTL_ENONFINITE);
        if (frame < 0 || frame >= m->nframes)
            return sfail(c, "ref_frame", ARMCTL_EINVAL);
        if (m->osc_terms(q, dq, frame, offset, c->T, c->J, c->M, c->g, NULL) ||
            m->dJ(q, dq, frame, offset, c->dJ))
            return sfail(c, "ref_frame", ARMCTL_EINVAL);
        double x[3], xd[3], a[3], b[3], jd[3];
        for (int i = 0; i < 3; i++) {
            x[i] = c->T[4 * i + 3];
            if (offset)
                x[i] += c->T[4 * i] * offset[0] + c->T[4 * i + 1] * offset[1] +
                        c->T[4 * i + 2] * offset[2];
        }
        armctl_la_mv(c->J, dq, 3, n, xd); /* rows 0-2: linear */
        double qr[6];
        const int use_qr = n >= 3 && qr_jt(c->J, n, c->Jp, qr);
        if (!use_qr) {
            const int rc = armctl_la_pinv(c->J, 3, n, ARMCTL_SLIDING_PINV_RCOND, c->Jp, c->pw);
            if (rc)
                return sfail(c, "q", rc);
        }
        for (int i = 0; i < 3; i++) {
            const double vd = target_vel ? target_vel[i] : 0.0;
            a[i] = vd + lamb * (target[i] - x[i]);
        }
        if (use_qr)
            qr_pinv_apply(c->Jp, qr, n, a, dqr);
        else
            armctl_la_mv(c->Jp, a, n, 3, dqr);
        armctl_la_mv(c->dJ, dqr, 3, n, jd);
        for (int i = 0; i < 3; i++) {
            const double vd = target_vel ? target_vel[i] : 0.0;
            const double ad = target_acc ? target_acc[i] : 0.0;
            b[i] = ad + lamb * (vd - xd[i]) - jd[i];
        }
        if (use_qr)
            qr_pinv_apply(c->Jp, qr, n, b, ddqr);
        else
            armctl_la_mv(c->Jp, b, n, 3, ddqr);
    } else {
        m->M(q, c->M);
        m->g(q, c->g);
        for (int i = 0; i < n; i++) {
            const double vd = target_vel ? target_vel[i] : 0.0;
            const double ad = target_acc ? target_acc[i] : 0.0;
            dqr[i] = vd - lamb * (q[i] - target[i]);
            ddqr[i] = ad - lamb * (dq[i] - vd);
        }
    }
    armctl_add_armature_(m, c->cfg.use_armature, c->M);
    double s[ARMCTL_NMAX], w[ARMCTL_NMAX], cv[ARMCTL_NMAX];
    for (int i = 0; i < n; i++)
        s[i] = dq[i] - dqr[i];
    armctl_la_mv(c->M, ddqr, n, n, w);
    m->Cv(q, dq, dqr, cv);   /* C(q, dq) dq_r, without forming C */
    for (int i = 0; i < n; i++)
        w[i] = w[i] + cv[i] + c->g[i] - c->cfg.kd * s[i];
    if (!armctl_la_all_finite(w, n))
        return sfail(c, "q", ARMCTL_ENONFINITE);
    armctl_la_copy(s, n, c->s);
    armctl_la_copy(w, n, u);
    return ARMCTL_OK;
}

const double *armctl_sliding_s(const armctl_sliding *c)
{
    assert(c);
    return c->s;
}

size_t armctl_sliding_sizeof(void)
{
    return sizeof(armctl_sliding);
}

size_t armctl_sliding_config_sizeof(void)
{
    return sizeof(armctl_sliding_config);
}

const char *armctl_sliding_err_arg(const armctl_sliding *c)
{
    assert(c);
    return c->err_arg;
}
