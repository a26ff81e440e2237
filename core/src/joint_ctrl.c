/* armctl_joint: joint-space PD with optional gravity compensation
 * (reference abr_control.md 2.2); the angle wrap is numpy's, bit for bit. */
#include "armctl/joint.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "armctl/la.h"
#include "ctrl_internal.h"

void armctl_joint_config_default(armctl_joint_config *cfg)
{
    assert(cfg);
    memset(cfg, 0, sizeof *cfg);
    cfg->kp = 1.0;
    cfg->kv = -1.0;
    cfg->account_for_gravity = 1;
    cfg->use_armature = 1;
}

size_t armctl_joint_worksize(const armctl_model *m)
{
    assert(m);
    if (m->ndof < 1 || m->ndof > ARMCTL_NMAX)
        return 0;
    return ((size_t)m->ndof * m->ndof + m->ndof) * sizeof(double);
}

static int jfail(armctl_joint *c, const char *arg, int rc)
{
    c->err_arg = arg;
    return rc;
}

int armctl_joint_init(armctl_joint *c, const armctl_model *m, const armctl_joint_config *cfg,
                      void *mem, size_t size)
{
    assert(c && m && cfg);
    memset(c, 0, sizeof *c);
    c->m = m;
    if (m->ndof < 1 || m->ndof > ARMCTL_NMAX)
        return jfail(c, "arm", ARMCTL_ESIZE);
    armctl_joint_config k = *cfg;
    if (!isfinite(k.kp))
        return jfail(c, "kp", ARMCTL_ENONFINITE);
    if (k.kp < 0.0)
        return jfail(c, "kp", ARMCTL_EINVAL);
    if (isnan(k.kv) || k.kv == INFINITY)
        return jfail(c, "kv", ARMCTL_ENONFINITE);
    if (k.kv < 0.0)
        k.kv = sqrt(k.kp);
    if (!mem || ((uintptr_t)mem & 7u) || size < armctl_joint_worksize(m))
        return jfail(c, "mem", ARMCTL_ESIZE);
    c->cfg = k;
    c->M = mem;
    c->g = c->M + (size_t)m->ndof * m->ndof;
    return ARMCTL_OK;
}

int armctl_joint_generate(armctl_joint *c, const double q[], const double dq[],
                          const double target[], const double target_vel[], double u[])
{
    assert(c && c->M && q && dq && target && u);
    const armctl_model *m = c->m;
    const int n = m->ndof;
    c->err_arg = NULL;
    if (!armctl_la_all_finite(q, n))
        return jfail(c, "q", ARMCTL_ENONFINITE);
    if (!armctl_la_all_finite(dq, n))
        return jfail(c, "dq", ARMCTL_ENONFINITE);
    if (!armctl_la_all_finite(target, n))
        return jfail(c, "target", ARMCTL_ENONFINITE);
    if (target_vel && !armctl_la_all_finite(target_vel, n))
        return jfail(c, "target_velocity", ARMCTL_ENONFINITE);
    m->M(q, c->M);
    armctl_add_armature_(m, c->cfg.use_armature, c->M);
    double v[ARMCTL_NMAX], w[ARMCTL_NMAX];
    for (int i = 0; i < n; i++) {
        const double qe = armctl_wrap_angle_(target[i] - q[i]);
        v[i] = c->cfg.kp * qe + c->cfg.kv * ((target_vel ? target_vel[i] : 0.0) - dq[i]);
    }
    armctl_la_mv(c->M, v, n, n, w);
    if (c->cfg.account_for_gravity) {
        m->g(q, c->g);
        armctl_la_axpy(w, 1.0, c->g, n, w);
    }
    armctl_la_copy(w, n, u);
    return ARMCTL_OK;
}

size_t armctl_joint_sizeof(void)
{
    return sizeof(armctl_joint);
}

size_t armctl_joint_config_sizeof(void)
{
    return sizeof(armctl_joint_config);
}

const char *armctl_joint_err_arg(const armctl_joint *c)
{
    assert(c);
    return c->err_arg;
}
