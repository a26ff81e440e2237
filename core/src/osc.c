/* armctl_osc: operational space control over the arm descriptor.
 *
 * Follows abr_control's OSC step by step (reference abr_control.md 2.1) so
 * an oracle transcription of that text agrees to rounding; the differences
 * are deliberate and listed in README.md (g's sign, C dq added rather than
 * subtracted, armature, errors as statuses). The fused osc_terms call gives
 * T, J, M, g and C dq with shared trigonometry; M^-1 comes from a Cholesky
 * factorisation (M is SPD), Lambda from LU (or the pseudo-inverse in the
 * singular branch). Every matrix lives in the caller's workspace, so the
 * step's own frame is a few hundred bytes. */
#include "armctl/osc.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "armctl/la.h"
#include "armctl/rot.h"
#include "ctrl_internal.h"

/* ---- Lambda ------------------------------------------------------------- */

size_t armctl_osc_lambda_work(int m, int n)
{
    if (m < 1 || m > ARMCTL_NMAX || n < 1 || n > ARMCTL_NMAX)
        return 0;
    return (size_t)m * n + 2 * (size_t)m * m + armctl_la_pinv_work(m, m);
}

/* The branch of 2.1 step 2 on a formed Lambda^-1 (Mxi, m x m): one LU gives
 * the determinant and, when it is large enough, the inverse. LU: m m
 * doubles, pw: armctl_la_pinv_work(m, m). */
static int lambda_of(const double Mxi[], int m, double det_threshold, int strict, double Mx[],
                     int *singular, double *det, double LU[], double pw[])
{
    int piv[ARMCTL_NMAX], sign;
    int rc = armctl_la_lu(Mxi, m, LU, piv, &sign);
    if (rc && rc != ARMCTL_ESINGULAR)
        return rc;
    double d = sign;
    for (int i = 0; i < m; i++)
        d *= LU[(size_t)i * m + i];
    *det = d;
    const int invert = strict ? fabs(d) > det_threshold : fabs(d) >= det_threshold;
    if (invert && rc == ARMCTL_OK) {
        /* column c of Lambda solves Lambda^-1 x = e_c */
        for (int c = 0; c < m; c++) {
            double x[ARMCTL_NMAX];
            for (int i = 0; i < m; i++) {
                const double *li = LU + (size_t)i * m;
                double t = (piv[i] == c) ? 1.0 : 0.0;
                for (int j = 0; j < i; j++)
                    t -= li[j] * x[j];
                x[i] = t;
            }
            for (int i = m - 1; i >= 0; i--) {
                const double *ui = LU + (size_t)i * m;
                double t = x[i];
                for (int j = i + 1; j < m; j++)
                    t -= ui[j] * x[j];
                x[i] = t / ui[i];
            }
            for (int i = 0; i < m; i++)
                Mx[(size_t)i * m + c] = x[i];
        }
        *singular = 0;
        return ARMCTL_OK;
    }
    /* below the threshold, or |det| above it yet singular to working
     * precision (a huge badly scaled matrix): the pseudo-inverse */
    *singular = 1;
    return armctl_la_pinv(Mxi, m, m, ARMCTL_OSC_PINV_RCOND, Mx, pw);
}

int armctl_osc_lambda(const double Js[], int m, int n, const double Minv[], double det_threshold,
                      int strict, double Mx[], int *singular, double *det, double work[])
{
    assert(Js && Minv && Mx && singular && det && work);
    if (m < 1 || m > ARMCTL_NMAX || n < 1 || n > ARMCTL_NMAX)
        return ARMCTL_ESIZE;
    double *JM = work;                        /* m x n: Js Minv */
    double *Mxi = JM + (size_t)m * n;         /* m x m: Lambda^-1 */
    double *LU = Mxi + (size_t)m * m;         /* m x m: its LU factors */
    double *pw = LU + (size_t)m * m;          /* pinv's work */
    armctl_la_mul(Js, Minv, m, n, n, JM);
    armctl_la_mul_nt(JM, Js, m, n, m, Mxi);
    return lambda_of(Mxi, m, det_threshold, strict, Mx, singular, det, LU, pw);
}

/* The OSC's own route to the same Lambda, cheaper than forming M^-1: with
 * M = L L^T (c->L, armctl_la_chol), W = L^-1 Js^T (n x m, c->W) gives
 * Lambda^-1 = W^T W, exactly symmetric; and Js M^-1 x = W^T (L^-1 x), which
 * is all the null-space projector needs (armctl_osc_project). c->rl gets
 * 1 / L_ii (n divisions instead of one per entry). work: the Lambda^-1
 * (m m), its LU (m m) and the pseudo-inverse's work. */
static int lambda_chol(armctl_osc *c, double *det, int *singular)
{
    const int m = c->ntask, n = c->n;
    const double *L = c->L, *Js = c->Js;
    double *W = c->W, *rl = c->rl, *Mx = c->Mx;
    double *Mxi = c->lw;
    double *LU = Mxi + (size_t)m * m;
    double *pw = LU + (size_t)m * m;
    for (int i = 0; i < n; i++)
        rl[i] = 1.0 / L[(size_t)i * n + i];
    for (int r = 0; r < m; r++) {                /* W[:, r] = L^-1 Js[r, :]^T */
        const double *bb = Js + (size_t)r * n;
        for (int i = 0; i < n; i++) {
            const double *li = L + (size_t)i * n;
            double t = bb[i];
            for (int j = 0; j < i; j++)
                t -= li[j] * W[(size_t)j * m + r];
            W[(size_t)i * m + r] = t * rl[i];
        }
    }
    for (int a = 0; a < m; a++)                  /* Lambda^-1 = W^T W */
        for (int b = 0; b <= a; b++) {
            double t = 0.0;
            for (int i = 0; i < n; i++)
                t += W[(size_t)i * m + a] * W[(size_t)i * m + b];
            Mxi[(size_t)a * m + b] = Mxi[(size_t)b * m + a] = t;
        }
    /* Lambda^-1 is SPD unless J_s is rank deficient: its Cholesky factor Lx
     * gives det = prod Lx_ii^2, and in the regular branch Lambda is never
     * formed: Lambda v is a solve with Lx (two per step instead of inverting
     * m columns). If the factorisation fails, or the determinant is below
     * the threshold, the general route decides (LU determinant, inverse or
     * pseudo-inverse) and Mx holds Lambda itself. */
    if (armctl_la_chol(Mxi, m, Mx) == ARMCTL_OK) {
        double d = 1.0;
        for (int i = 0; i < m; i++)
            d *= Mx[(size_t)i * m + i];
        d *= d;
        if (d >= ARMCTL_OSC_DET_THRESHOLD) {
            for (int i = 0; i < m; i++)
                c->rlx[i] = 1.0 / Mx[(size_t)i * m + i];
            *det = d;
            *singular = 0;
            c->lx_mode = 1;
            return ARMCTL_OK;
        }
    }
    c->lx_mode = 0;
    return lambda_of(Mxi, m, ARMCTL_OSC_DET_THRESHOLD, 0, Mx, singular, det, LU, pw);
}

/* y = Lambda x (m), from the step's form of Lambda (see lambda_chol). y may alias x. */
static void lambda_apply(const armctl_osc *c, const double x[], double y[])
{
    const int m = c->ntask;
    const double *A = c->Mx;
    if (!c->lx_mode) {
        double t[6];
        armctl_la_mv(A, x, m, m, t);
        memcpy(y, t, sizeof(double) * (size_t)m);
        return;
    }
    double z[6];
    for (int i = 0; i < m; i++) { /* Lx z = x */
        double t = x[i];
        for (int j = 0; j < i; j++)
            t -= A[(size_t)i * m + j] * z[j];
        z[i] = t * c->rlx[i];
    }
    for (int i = m - 1; i >= 0; i--) { /* Lx^T y = z */
        double t = z[i];
        for (int j = i + 1; j < m; j++)
            t -= A[(size_t)j * m + i] * z[j];
        z[i] = t * c->rlx[i];
    }
    memcpy(y, z, sizeof(double) * (size_t)m);
}

/* ---- configuration ------------------------------------------------------ */

void armctl_osc_config_default(armctl_osc_config *cfg)
{
    assert(cfg);
    memset(cfg, 0, sizeof *cfg);
    cfg->kp = 1.0;
    cfg->ko = -1.0;
    cfg->kv = -1.0;
    cfg->ki = 0.0;
    cfg->use_vmax = 0;
    cfg->ctrlr_dof[0] = cfg->ctrlr_dof[1] = cfg->ctrlr_dof[2] = 1;
    cfg->use_g = 1;
    cfg->use_C = 0;
    cfg->orientation_algorithm = 0;
    cfg->use_armature = 1;
    cfg->n_null = 0;
}

/* Doubles of workspace, in carving order (see armctl_osc). */
static size_t osc_doubles(int n)
{
    const size_t nn = (size_t)n * n;
    return 16 + 6 * (size_t)n + nn + nn + n + n     /* T J M Minv g cdq */
           + 6 * (size_t)n + 36                      /* Js Mx */
           + 3 * (size_t)n                           /* uc training tmp */
           + armctl_osc_lambda_work(6, n) + 6 * (size_t)n + n; /* lw, W, rl */
}

size_t armctl_osc_worksize(const armctl_model *m)
{
    assert(m);
    if (m->ndof < 1 || m->ndof > ARMCTL_NMAX)
        return 0;
    return osc_doubles(m->ndof) * sizeof(double);
}

static int fail(armctl_osc *c, const char *arg, int rc)
{
    c->err_arg = arg;
    return rc;
}

int armctl_osc_init(armctl_osc *c, const armctl_model *m, const armctl_osc_config *cfg,
                    void *mem, size_t size)
{
    assert(c && m && cfg);
    memset(c, 0, sizeof *c);
    c->m = m;
    const int n = m->ndof;
    if (n < 1 || n > ARMCTL_NMAX)
        return fail(c, "arm", ARMCTL_ESIZE);
    armctl_osc_config k = *cfg;
    const double gains[4] = {k.kp, k.ko, k.kv, k.ki};
    static const char *const gain_names[4] = {"kp", "ko", "kv", "ki"};
    for (int i = 0; i < 4; i++)
        if (!isfinite(gains[i]))
            return fail(c, gain_names[i], ARMCTL_ENONFINITE);
    if (k.kp < 0.0)
        return fail(c, "kp", ARMCTL_EINVAL);
    if (k.ko < 0.0)
        k.ko = k.kp;
    if (k.kv < 0.0)
        k.kv = sqrt(k.kp + k.ko);
    if (k.ki < 0.0)
        return fail(c, "ki", ARMCTL_EINVAL);
    if (k.use_vmax) {
        if (!isfinite(k.vmax[0]) || !isfinite(k.vmax[1]))
            return fail(c, "vmax", ARMCTL_ENONFINITE);
        if (k.vmax[0] < 0.0 || k.vmax[1] < 0.0)
            return fail(c, "vmax", ARMCTL_EINVAL);
        /* abr_control divides by both gains whenever vmax is given */
        if (!(k.kp > 0.0))
            return fail(c, "kp", ARMCTL_EINVAL);
        if (!(k.ko > 0.0))
            return fail(c, "ko", ARMCTL_EINVAL);
        c->sp = k.vmax[0] * k.kv / k.kp;
        c->so = k.vmax[1] * k.kv / k.ko;
    }
    int nt = 0;
    for (int i = 0; i < 6; i++) {
        if (k.ctrlr_dof[i] != 0 && k.ctrlr_dof[i] != 1)
            return fail(c, "ctrlr_dof", ARMCTL_EINVAL);
        if (k.ctrlr_dof[i])
            c->dof[nt++] = i;
    }
    if (nt == 0 || nt > n)
        return fail(c, "ctrlr_dof", ARMCTL_EINVAL);
    c->ntask = nt;
    c->has_pos = k.ctrlr_dof[0] || k.ctrlr_dof[1] || k.ctrlr_dof[2];
    c->has_ori = k.ctrlr_dof[3] || k.ctrlr_dof[4] || k.ctrlr_dof[5];
    if (k.orientation_algorithm != 0 && k.orientation_algorithm != 1)
        return fail(c, "orientation_algorithm", ARMCTL_EINVAL);
    if (k.n_null < 0 || k.n_null > ARMCTL_OSC_NULL_MAX)
        return fail(c, "null_controllers", ARMCTL_EINVAL);
    for (int i = 0; i < k.n_null; i++)
        if (!k.null_controllers[i] || k.null_controllers[i]->m != m)
            return fail(c, "null_controllers", ARMCTL_EINVAL);
    for (int i = k.n_null; i < ARMCTL_OSC_NULL_MAX; i++)
        k.null_controllers[i] = NULL;
    if (!mem || ((uintptr_t)mem & 7u) || size < armctl_osc_worksize(m))
        return fail(c, "mem", ARMCTL_ESIZE);
    c->axes = armctl_rot_axes_from_string("rxyz");
    assert(c->axes >= 0);
    c->cfg = k;
    c->n = n;

    const size_t nn = (size_t)n * n;
    double *p = mem;
    c->T = p;        p += 16;
    c->J = p;        p += 6 * (size_t)n;
    c->M = p;        p += nn;
    c->L = p;        p += nn;
    c->g = p;        p += n;
    c->cdq = p;      p += n;
    c->Js = p;       p += 6 * (size_t)n;
    c->Mx = p;       p += 36;
    c->uc = p;       p += n;
    c->training = p; p += n;
    c->tmp = p;      p += n;
    c->lw = p;       p += armctl_osc_lambda_work(6, n);
    c->W = p;        p += 6 * (size_t)n;
    c->rl = p;       p += n;
    assert((size_t)(p - (double *)mem) == osc_doubles(n));
    memset(mem, 0, osc_doubles(n) * sizeof(double));
    return ARMCTL_OK;
}

void armctl_osc_project(const armctl_osc *c, const double x[], double y[])
{
    assert(c && c->T && x && y && x != y);
    const int n = c->n, nt = c->ntask;
    double a[6], b[6], t[ARMCTL_NMAX];
    for (int i = 0; i < n; i++) {          /* t = L^-1 x */
        const double *li = c->L + (size_t)i * n;
        double s = x[i];
        for (int j = 0; j < i; j++)
            s -= li[j] * t[j];
        t[i] = s * c->rl[i];
    }
    for (int r = 0; r < nt; r++) {         /* a = W^T t = Js M^-1 x */
        double s = 0.0;
        for (int i = 0; i < n; i++)
            s += c->W[(size_t)i * nt + r] * t[i];
        a[r] = s;
    }
    if (c->lx_mode)
        lambda_apply(c, a, b);             /* Lambda symmetric */
    else
        armctl_la_mtv(c->Mx, a, nt, nt, b); /* Lambda^T a */
    armctl_la_mtv(c->Js, b, nt, n, y);     /* Js^T b */
    for (int i = 0; i < n; i++)
        y[i] = x[i] - y[i];
}

void armctl_osc_reset_integrator(armctl_osc *c)
{
    assert(c);
    for (int i = 0; i < 6; i++)
        c->E[i] = 0.0;
}

const double *armctl_osc_training_signal(const armctl_osc *c)
{
    assert(c);
    return c->training;
}

/* ---- orientation error -------------------------------------------------- */

static double sign0(double x)
{
    return (double)((x > 0.0) - (x < 0.0)); /* numpy.sign: sign(0) = 0 */
}

/* e_o (3, world axes) from the frame rotation R (row-major, from T) and the
 * 'rxyz' Euler target abg; algorithm 0 or 1 (see osc.h). */
static int orientation_error(const armctl_osc *c, const double T[16], const double abg[3],
                             double eo[3])
{
    const double R[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
    int rc;
    if (c->cfg.orientation_algorithm == 0) {
        double qd[4], qe[4], qr[4];
        if ((rc = armctl_rot_euler_to_quat(abg, c->axes, qd)))
            return rc;
        if ((rc = armctl_rot_mat_to_quat(R, qe)))
            return rc;
        armctl_rot_quat_conj(qe, qe);
        armctl_rot_quat_mul(qd, qe, qr);
        const double s = sign0(qr[0]);
        for (int i = 0; i < 3; i++)
            eo[i] = -s * qr[1 + i];
    } else {
        double Rd[9], Red[9], q[4];
        if ((rc = armctl_rot_euler_to_mat(abg, c->axes, Rd)))
            return rc;
        armctl_la_mul_tn(R, Rd, 3, 3, 3, Red); /* R_e^T R_d */
        if ((rc = armctl_rot_mat_to_quat(Red, q)))
            return rc;
        armctl_la_mv(R, q + 1, 3, 3, eo);
        for (int i = 0; i < 3; i++)
            eo[i] = -eo[i];
    }
    return ARMCTL_OK;
}

/* ---- the step ------------------------------------------------------------ */

int armctl_osc_generate(armctl_osc *c, const double q[], const double dq[], const double target[6],
                        const double target_vel[6], int frame, const double offset[3], double u[])
{
    assert(c && c->T && q && dq && target && u);
    const armctl_model *m = c->m;
    const int n = c->n, nt = c->ntask;
    const armctl_osc_config *k = &c->cfg;
    c->err_arg = NULL;
    if (!armctl_la_all_finite(q, n))
        return fail(c, "q", ARMCTL_ENONFINITE);
    if (!armctl_la_all_finite(dq, n))
        return fail(c, "dq", ARMCTL_ENONFINITE);
    if (!armctl_la_all_finite(target, 6))
        return fail(c, "target", ARMCTL_ENONFINITE);
    if (target_vel && !armctl_la_all_finite(target_vel, 6))
        return fail(c, "target_velocity", ARMCTL_ENONFINITE);
    if (offset && !armctl_la_all_finite(offset, 3))
        return fail(c, "xyz_offset", ARMCTL_ENONFINITE);
    if (frame < 0 || frame >= m->nframes)
        return fail(c, "ref_frame", ARMCTL_EINVAL);

    /* 1-2: kinematics and dynamics in one fused call; M^-1; Lambda */
    if (m->osc_terms(q, dq, frame, offset, c->T, c->J, c->M, c->g, k->use_C ? c->cdq : NULL))
        return fail(c, "ref_frame", ARMCTL_EINVAL);
    armctl_add_armature_(m, k->use_armature, c->M);
    int rc = armctl_la_chol(c->M, n, c->L);
    if (rc)
        return fail(c, "q", rc);
    for (int r = 0; r < nt; r++)
        armctl_la_copy(c->J + (size_t)c->dof[r] * n, n, c->Js + (size_t)r * n);
    int singular;
    double det;
    rc = lambda_chol(c, &det, &singular);
    if (rc)
        return fail(c, "q", rc);

    /* 3: error, current minus target, whole blocks */
    double e[6] = {0, 0, 0, 0, 0, 0};
    if (c->has_pos) {
        double x[3];
        for (int i = 0; i < 3; i++) {
            x[i] = c->T[4 * i + 3];
            if (offset)
                x[i] += c->T[4 * i] * offset[0] + c->T[4 * i + 1] * offset[1] +
                        c->T[4 * i + 2] * offset[2];
            e[i] = x[i] - target[i];
        }
    }
    if (c->has_ori && (rc = orientation_error(c, c->T, target + 3, e + 3)))
        return fail(c, "target", rc);

    /* 4: integral (before the gains, as abr_control: effective gain kp ki).
     * Committed only once the step cannot fail any more (below). */
    double E[6];
    memcpy(E, c->E, sizeof E);
    if (k->ki != 0.0)
        for (int i = 0; i < 6; i++) {
            E[i] += e[i];
            e[i] += k->ki * E[i];
        }

    /* 5: gains, or velocity limiting per block (norms over all three entries) */
    if (!k->use_vmax) {
        for (int i = 0; i < 3; i++) {
            e[i] *= k->kp;
            e[3 + i] *= k->ko;
        }
    } else {
        const double np = armctl_la_norm(e, 3), no = armctl_la_norm(e + 3, 3);
        for (int i = 0; i < 3; i++) {
            e[i] = np > c->sp ? k->kp * e[i] * (c->sp / np) : k->kp * e[i];
            e[3 + i] = no > c->so ? k->ko * e[3 + i] * (c->so / no) : k->ko * e[3 + i];
        }
    }

    /* 6: velocity term */
    int tv_zero = 1;
    if (target_vel)
        for (int i = 0; i < 6; i++)
            if (target_vel[i] != 0.0)
                tv_zero = 0;
    double *uu = c->tmp; /* u is written only at the end: unchanged on failure */
    if (tv_zero) {
        armctl_la_mv(c->M, dq, n, n, uu);
        armctl_la_scale(uu, -k->kv, n, uu);
    } else {
        double xd[6] = {0, 0, 0, 0, 0, 0}, xs[6];
        armctl_la_mv(c->Js, dq, nt, n, xs);
        for (int r = 0; r < nt; r++)
            xd[c->dof[r]] = xs[r];
        for (int i = 0; i < 6; i++)
            e[i] += k->kv * (xd[i] - target_vel[i]);
        for (int i = 0; i < n; i++)
            uu[i] = 0.0;
    }

    /* 7: u -= Js^T Lambda e_s */
    double es[6], f[6];
    for (int r = 0; r < nt; r++)
        es[r] = e[c->dof[r]];
    lambda_apply(c, es, f);
    for (int r = 0; r < nt; r++)
        armctl_la_axpy(uu, -f[r], c->Js + (size_t)r * n, n, uu);

    /* 8-9: Coriolis (added: C dq is what the arm needs, README) and the training signal */
    if (k->use_C)
        armctl_la_axpy(uu, 1.0, c->cdq, n, uu);
    armctl_la_copy(uu, n, c->uc); /* training signal candidate, committed below */

    /* 10: gravity, +g */
    if (k->use_g)
        armctl_la_axpy(uu, 1.0, c->g, n, uu);

    /* 11: null space, N = I - Js^T Jbar^T with Jbar = Minv Js^T Lambda, so
     * N x = x - Js^T (Lambda^T ((Js Minv) x)): applied to each u_c as three
     * small products (O(n m)) rather than by forming N (O(n^2 m)) */
    for (int j = 0; j < k->n_null; j++) {
        double ucj[ARMCTL_NMAX], un[ARMCTL_NMAX];
        rc = armctl_null_generate(k->null_controllers[j], q, dq, c->M, ucj, NULL);
        if (rc)
            return fail(c, "null_controllers", rc);
        armctl_osc_project(c, ucj, un);
        armctl_la_axpy(uu, 1.0, un, n, uu);
    }
    if (!armctl_la_all_finite(uu, n))
        return fail(c, "q", ARMCTL_ENONFINITE);

    memcpy(c->E, E, sizeof E);
    armctl_la_copy(c->uc, n, c->training);
    armctl_la_copy(uu, n, u);
    c->singular = singular;
    c->det = det;
    return ARMCTL_OK;
}

size_t armctl_osc_sizeof(void)
{
    return sizeof(armctl_osc);
}

size_t armctl_osc_config_sizeof(void)
{
    return sizeof(armctl_osc_config);
}

const char *armctl_osc_err_arg(const armctl_osc *c)
{
    assert(c);
    return c->err_arg;
}
