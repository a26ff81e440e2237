/* armctl_null: Damping and RestingConfig null-space controllers
 * (reference abr_control.md 2.5). Plain data, no workspace of their own: the
 * OSC hands them its inertia; a standalone call computes M into the
 * caller's work memory. */
#include "armctl/nullspace.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include "armctl/la.h"
#include "ctrl_internal.h"

static int nfail(armctl_null *c, const char *arg, int rc)
{
    c->err_arg = arg;
    return rc;
}

int armctl_null_damping_init(armctl_null *c, const armctl_model *m, double kv, int use_armature)
{
    assert(c && m);
    memset(c, 0, sizeof *c);
    c->m = m;
    c->kind = ARMCTL_NULL_DAMPING;
    c->use_armature = use_armature != 0;
    if (m->ndof < 1 || m->ndof > ARMCTL_NMAX)
        return nfail(c, "arm", ARMCTL_ESIZE);
    if (!isfinite(kv))
        return nfail(c, "kv", ARMCTL_ENONFINITE);
    if (kv < 0.0)
        return nfail(c, "kv", ARMCTL_EINVAL);
    c->kv = kv;
    return ARMCTL_OK;
}

int armctl_null_resting_init(armctl_null *c, const armctl_model *m, const double rest[],
                             const int mask[], double kp, double kv, int use_armature)
{
    assert(c && m && rest);
    memset(c, 0, sizeof *c);
    c->m = m;
    c->kind = ARMCTL_NULL_RESTING;
    c->use_armature = use_armature != 0;
    const int n = m->ndof;
    if (n < 1 || n > ARMCTL_NMAX)
        return nfail(c, "arm", ARMCTL_ESIZE);
    if (!isfinite(kp))
        return nfail(c, "kp", ARMCTL_ENONFINITE);
    if (kp < 0.0)
        return nfail(c, "kp", ARMCTL_EINVAL);
    if (isnan(kv) || kv == INFINITY)
        return nfail(c, "kv", ARMCTL_ENONFINITE);
    c->kp = kp;
    c->kv = kv < 0.0 ? sqrt(kp) : kv;
    for (int i = 0; i < n; i++) {
        c->mask[i] = mask ? mask[i] != 0 : 1;
        if (c->mask[i]) {
            if (!isfinite(rest[i]))
                return nfail(c, "rest_angles", ARMCTL_ENONFINITE);
            c->rest[i] = rest[i];
        }
    }
    return ARMCTL_OK;
}

size_t armctl_null_work(const armctl_model *m)
{
    assert(m);
    return (size_t)m->ndof * (size_t)m->ndof;
}

int armctl_null_generate(const armctl_null *c, const double q[], const double dq[],
                         const double M[], double u[], double work[])
{
    assert(c && c->m && q && dq && u);
    const armctl_model *m = c->m;
    const int n = m->ndof;
    if (!armctl_la_all_finite(q, n) || !armctl_la_all_finite(dq, n))
        return ARMCTL_ENONFINITE;
    if (c->generate_fn) /* a kind of another module (armctl/avoid.h) */
        return c->generate_fn(c, q, dq, M, u, work);
    if (!M) {
        assert(work);
        m->M(q, work);
        armctl_add_armature_(m, c->use_armature, work);
        M = work;
    }
    double v[ARMCTL_NMAX];
    switch (c->kind) {
    case ARMCTL_NULL_DAMPING:
        for (int i = 0; i < n; i++)
            v[i] = -c->kv * dq[i];
        break;
    case ARMCTL_NULL_RESTING:
        for (int i = 0; i < n; i++) {
            const double qe = c->mask[i] ? armctl_wrap_angle_(c->rest[i] - q[i]) : 0.0;
            v[i] = c->kp * qe - c->kv * dq[i];
        }
        break;
    default:
        assert(0 && "armctl_null not initialised");
        return ARMCTL_EINVAL;
    }
    armctl_la_mv(M, v, n, n, u);
    return ARMCTL_OK;
}

size_t armctl_null_sizeof(void)
{
    return sizeof(armctl_null);
}

const char *armctl_null_err_arg(const armctl_null *c)
{
    assert(c);
    return c->err_arg;
}
