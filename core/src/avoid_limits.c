/* armctl_null AvoidJointLimits (armctl/avoid.h): abr_control's joint-limit
 * push, in the arm's own q convention. abr_control shifts q and both limits
 * by -pi (and writes the shifted limits back into the caller's lists); the
 * shift cancels in every difference the law takes, so armctl drops it and
 * never touches the caller's arrays. Plain data: no workspace. */
#include "armctl/avoid.h"

#include <assert.h>
#include <math.h>
#include <string.h>

static int lfail(armctl_null *c, const char *arg, int rc)
{
    c->err_arg = arg;
    return rc;
}

/* u = a_lo + a_hi per joint (see avoid.h); M and work are not used. */
static int limits_generate(const armctl_null *c, const double q[], const double dq[],
                           const double M[], double u[], double work[])
{
    (void)dq;
    (void)M;
    (void)work;
    const armctl_null_limits *L = &c->limits;
    for (int i = 0; i < c->m->ndof; i++) {
        const double lo = L->lo[i], hi = L->hi[i], tau = L->tau[i];
        const double dlo = q[i] - lo, dhi = q[i] - hi; /* NaN where that side has no limit */
        double alo = 0.0, ahi = 0.0;
        if (L->gradient[i]) {
            const double elo = exp(1.0 / dlo), ehi = exp(-1.0 / dhi);
            alo = elo < tau ? elo : tau;   /* numpy.minimum; exp(+inf) = inf -> tau */
            ahi = -(ehi < tau ? ehi : tau);
        }
        int wall_lo = dlo < 0.0, wall_hi = dhi > 0.0;
        if (L->cross_zero[i]) {
            wall_lo = wall_lo && dhi > 0.0 && fabs(dlo) <= fabs(dhi);
            wall_hi = wall_hi && dlo < 0.0 && fabs(dlo) >= fabs(dhi);
        }
        if (wall_lo)
            alo = tau;
        if (wall_hi)
            ahi = -tau;
        if (isnan(lo))
            alo = 0.0;
        if (isnan(hi))
            ahi = 0.0;
        u[i] = alo + ahi;
    }
    return ARMCTL_OK;
}

int armctl_null_limits_init(armctl_null *c, const armctl_model *m, const double lo[],
                            const double hi[], const double tau[], const int cross_zero[],
                            const int gradient[])
{
    assert(c && m);
    memset(c, 0, sizeof *c);
    c->m = m;
    c->kind = ARMCTL_NULL_JOINT_LIMITS;
    const int n = m->ndof;
    if (n < 1 || n > ARMCTL_NMAX)
        return lfail(c, "arm", ARMCTL_ESIZE);
    armctl_null_limits *L = &c->limits;
    for (int i = 0; i < n; i++) {
        const int lim = m->joint_limited && m->joint_limited[i];
        const double a = lo ? lo[i] : (lim ? m->q_min[i] : NAN);
        const double b = hi ? hi[i] : (lim ? m->q_max[i] : NAN);
        if (isinf(a))
            return lfail(c, "min_joint_angles", ARMCTL_ENONFINITE);
        if (isinf(b))
            return lfail(c, "max_joint_angles", ARMCTL_ENONFINITE);
        const double t = tau ? tau[i] : 1.0;
        if (!isfinite(t))
            return lfail(c, "max_torque", ARMCTL_ENONFINITE);
        if (t < 0.0)
            return lfail(c, "max_torque", ARMCTL_EINVAL);
        const int cz = cross_zero ? cross_zero[i] : 0, gr = gradient ? gradient[i] : 0;
        if (cz != 0 && cz != 1)
            return lfail(c, "cross_zero", ARMCTL_EINVAL);
        if (gr != 0 && gr != 1)
            return lfail(c, "gradient", ARMCTL_EINVAL);
        if (!cz && a > b) /* (false when either is NaN) */
            return lfail(c, "max_joint_angles", ARMCTL_EINVAL);
        /* abr_control swaps a cross_zero joint's limits "so the maths matches the normal case" */
        L->lo[i] = cz ? b : a;
        L->hi[i] = cz ? a : b;
        L->tau[i] = t;
        L->cross_zero[i] = cz;
        L->gradient[i] = gr;
    }
    c->generate_fn = limits_generate;
    return ARMCTL_OK;
}
