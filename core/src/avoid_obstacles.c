/* armctl_null AvoidObstacles (armctl/avoid.h): abr_control's potential
 * field around spheres, acting on the closest point of every link segment.
 *
 * The segments are the arm chain between consecutive joint anchors (the
 * "<joint>:anchor" frames, found by name once at init), the last one ending
 * at EE. A segment from joint i's anchor to the next anchor is rigid in the
 * body joint i moves, so the Jacobian of its closest point c is the offset
 * Jacobian of joint i's anchor frame at c (in that frame's coordinates):
 * the same point-fixed-in-the-link Jacobian abr_control builds from its
 * link COM frame and T_inv. M^-1 J_c^T comes from one Cholesky factor of M
 * per step (computed only when some segment is inside the threshold).
 * Obstacles and scratch live in the caller's workspace, carved at init. */
#include "armctl/avoid.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "armctl/la.h"
#include "ctrl_internal.h"

/* Doubles of workspace, in carving order (see armctl_null_obstacles). */
static size_t obst_doubles(int n)
{
    const size_t nn = (size_t)n * n;
    return 4 * ARMCTL_MAX_OBSTACLES + 16 * ((size_t)n + 1) + nn + 6 * (size_t)n + 3 * (size_t)n +
           armctl_la_pinv_work(3, 3) + nn;
}

size_t armctl_null_obstacles_worksize(const armctl_model *m)
{
    assert(m);
    if (m->ndof < 1 || m->ndof > ARMCTL_NMAX)
        return 0;
    return obst_doubles(m->ndof) * sizeof(double);
}

static int ofail(armctl_null *c, const char *arg, int rc)
{
    c->err_arg = arg;
    return rc;
}

/* Id of the frame "<joint>:anchor", or -1. */
static int anchor_frame(const armctl_model *m, const char *joint)
{
    const size_t len = strlen(joint);
    for (int f = 0; f < m->nframes; f++) {
        const char *s = m->frame_names[f];
        if (m->frame_kinds[f] == ARMCTL_FRAME_JOINT && strncmp(s, joint, len) == 0 &&
            strcmp(s + len, ":anchor") == 0)
            return f;
    }
    return -1;
}

/* u (ndof) = clip(gain sum over obstacles and segments, +-maximum); see avoid.h. */
static int obstacles_generate(const armctl_null *c, const double q[], const double dq[],
                              const double M[], double u[], double work[])
{
    (void)dq;
    (void)work;
    const armctl_model *m = c->m;
    const armctl_null_obstacles *o = &c->obst;
    const int n = m->ndof;
    double acc[ARMCTL_NMAX];
    for (int i = 0; i < n; i++)
        acc[i] = 0.0;
    if (o->n_obstacles > 0) {
        /* every segment end point: T of the anchors and of EE */
        for (int i = 0; i <= n; i++)
            if (m->T(q, o->seg_frame[i], o->P + 16 * (size_t)i))
                return ARMCTL_EINVAL;
        int factored = 0;
        const double thr = o->threshold, rho_min = thr / ARMCTL_OBSTACLE_RHO_MIN_DIV;
        for (int k = 0; k < o->n_obstacles; k++) {
            const double *v = o->obstacles + 4 * (size_t)k;
            for (int i = 0; i < n; i++) {
                const double *T1 = o->P + 16 * (size_t)i, *T2 = o->P + 16 * (size_t)(i + 1);
                const double p1[3] = {T1[3], T1[7], T1[11]}, p2[3] = {T2[3], T2[7], T2[11]};
                double d[3], w[3], cp[3], vc[3];
                for (int j = 0; j < 3; j++) {
                    d[j] = p2[j] - p1[j];
                    w[j] = v[j] - p1[j];
                }
                const double dd = armctl_la_dot(d, d, 3);
                /* projection onto the segment, clamped; a zero-length segment is its point */
                const double t = dd > 0.0 ? armctl_la_dot(w, d, 3) / dd : 0.0;
                for (int j = 0; j < 3; j++) {
                    cp[j] = t < 0.0 ? p1[j] : t > 1.0 ? p2[j] : p1[j] + t * d[j];
                    vc[j] = v[j] - cp[j];
                }
                const double dist = sqrt(armctl_la_dot(vc, vc, 3));
                const double rho = dist - v[3] > rho_min ? dist - v[3] : rho_min;
                if (!(rho < thr))
                    continue;
                if (!factored) {
                    if (!M) {
                        m->M(q, o->Mw);
                        armctl_add_armature_(m, c->use_armature, o->Mw);
                        M = o->Mw;
                    }
                    const int rc = armctl_la_chol(M, n, o->L);
                    if (rc)
                        return rc;
                    factored = 1;
                }
                const double s = ARMCTL_OBSTACLE_ETA * (1.0 / rho - 1.0 / thr) * (1.0 / pow(rho, 1.5));
                double F[3], off[3], A[9], Lam[9], f[3];
                for (int j = 0; j < 3; j++)
                    F[j] = s * (vc[j] / rho);
                /* c in the anchor frame's coordinates: R^T (c - p1) */
                for (int j = 0; j < 3; j++)
                    off[j] = T1[j] * (cp[0] - p1[0]) + T1[4 + j] * (cp[1] - p1[1]) +
                             T1[8 + j] * (cp[2] - p1[2]);
                if (m->J(q, o->seg_frame[i], off, o->J))
                    return ARMCTL_EINVAL;
                armctl_la_transpose(o->J, 3, n, o->X); /* J_c^T, n x 3 */
                int rc = armctl_la_chol_solve(o->L, n, o->X, 3, o->X); /* M^-1 J_c^T */
                if (rc)
                    return rc;
                armctl_la_mul(o->J, o->X, 3, n, 3, A);
                if ((rc = armctl_la_pinv(A, 3, 3, ARMCTL_OBSTACLE_RCOND, Lam, o->pw)))
                    return rc;
                armctl_la_mv(Lam, F, 3, 3, f);
                for (int r = 0; r < 3; r++)
                    armctl_la_axpy(acc, -f[r], o->J + (size_t)r * n, n, acc);
            }
        }
    }
    for (int i = 0; i < n; i++) {
        const double x = o->gain * acc[i];
        u[i] = x < -o->maximum ? -o->maximum : x > o->maximum ? o->maximum : x;
    }
    if (!armctl_la_all_finite(u, n))
        return ARMCTL_ENONFINITE;
    return ARMCTL_OK;
}

int armctl_null_obstacles_init(armctl_null *c, const armctl_model *m, double threshold,
                               double gain, double maximum, int use_armature, void *mem,
                               size_t size)
{
    assert(c && m);
    memset(c, 0, sizeof *c);
    c->m = m;
    c->kind = ARMCTL_NULL_OBSTACLES;
    c->use_armature = use_armature != 0;
    const int n = m->ndof;
    if (n < 1 || n > ARMCTL_NMAX)
        return ofail(c, "arm", ARMCTL_ESIZE);
    if (!isfinite(threshold))
        return ofail(c, "threshold", ARMCTL_ENONFINITE);
    if (!(threshold > 0.0))
        return ofail(c, "threshold", ARMCTL_EINVAL);
    if (!isfinite(gain))
        return ofail(c, "gain", ARMCTL_ENONFINITE);
    if (isnan(maximum)) /* +Inf: no clipping */
        return ofail(c, "maximum", ARMCTL_ENONFINITE);
    if (maximum < 0.0)
        return ofail(c, "maximum", ARMCTL_EINVAL);
    armctl_null_obstacles *o = &c->obst;
    for (int i = 0; i < n; i++)
        if ((o->seg_frame[i] = anchor_frame(m, m->joint_names[i])) < 0)
            return ofail(c, "arm", ARMCTL_EINVAL);
    o->seg_frame[n] = m->ee_frame;
    if (!mem || ((uintptr_t)mem & 7u) || size < armctl_null_obstacles_worksize(m))
        return ofail(c, "mem", ARMCTL_ESIZE);
    o->threshold = threshold;
    o->gain = gain;
    o->maximum = maximum;
    const size_t nn = (size_t)n * n;
    double *p = mem;
    o->obstacles = p; p += 4 * ARMCTL_MAX_OBSTACLES;
    o->P = p;         p += 16 * ((size_t)n + 1);
    o->L = p;         p += nn;
    o->J = p;         p += 6 * (size_t)n;
    o->X = p;         p += 3 * (size_t)n;
    o->pw = p;        p += armctl_la_pinv_work(3, 3);
    o->Mw = p;        p += nn;
    assert((size_t)(p - (double *)mem) == obst_doubles(n));
    memset(mem, 0, obst_doubles(n) * sizeof(double));
    c->generate_fn = obstacles_generate;
    return ARMCTL_OK;
}

int armctl_null_obstacles_set(armctl_null *c, const double obstacles[], int count)
{
    assert(c);
    if (c->kind != ARMCTL_NULL_OBSTACLES || !c->obst.obstacles)
        return ofail(c, "obstacles", ARMCTL_EINVAL);
    if (count < 0 || count > ARMCTL_MAX_OBSTACLES)
        return ofail(c, "obstacles", ARMCTL_ESIZE);
    assert(count == 0 || obstacles);
    for (int k = 0; k < count; k++) {
        if (!armctl_la_all_finite(obstacles + 4 * (size_t)k, 4))
            return ofail(c, "obstacles", ARMCTL_ENONFINITE);
        if (obstacles[4 * (size_t)k + 3] < 0.0)
            return ofail(c, "obstacles", ARMCTL_EINVAL);
    }
    if (count > 0)
        memcpy(c->obst.obstacles, obstacles, sizeof(double) * 4 * (size_t)count);
    c->obst.n_obstacles = count;
    c->err_arg = NULL;
    return ARMCTL_OK;
}
