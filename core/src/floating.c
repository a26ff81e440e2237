/* armctl_floating: gravity compensation, in joint space or through the EE's
 * linear task space, optionally with -M dq damping (reference
 * abr_control.md 2.4, with armctl's +g). Shares Lambda's computation (and
 * its singular branch) with the OSC: armctl_osc_lambda. */
#include "armctl/joint.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "armctl/la.h"
#include "armctl/osc.h"
#include "ctrl_internal.h"

void armctl_floating_config_default(armctl_floating_config *cfg)
{
    assert(cfg);
    memset(cfg, 0, sizeof *cfg);
    cfg->use_armature = 1;
}

static size_t floating_doubles(int n)
{
    const size_t nn = (size_t)n * n;
    return 6 * (size_t)n + nn + nn + n + 9 + 3 * (size_t)n + armctl_osc_lambda_work(3, n);
}

size_t armctl_floating_worksize(const armctl_model *m)
{
    assert(m);
    if (m->ndof < 1 || m->ndof > ARMCTL_NMAX)
        return 0;
    return floating_doubles(m->ndof) * sizeof(double);
}

int armctl_floating_init(armctl_floating *c, const armctl_model *m,
                         const armctl_floating_config *cfg, void *mem, size_t size)
{
    assert(c && m && cfg);
    memset(c, 0, sizeof *c);
    c->m = m;
    const int n = m->ndof;
    if (n < 1 || n > ARMCTL_NMAX) {
        c->err_arg = "arm";
        return ARMCTL_ESIZE;
    }
    if (!mem || ((uintptr_t)mem & 7u) || size < armctl_floating_worksize(m)) {
        c->err_arg = "mem";
        return ARMCTL_ESIZE;
    }
    c->cfg = *cfg;
    const size_t nn = (size_t)n * n;
    double *p = mem;
    c->J = p;     p += 6 * (size_t)n;
    c->M = p;     p += nn;
    c->Minv = p;  p += nn;
    c->g = p;     p += n;
    c->Mx = p;    p += 9;
    c->JbarT = p; p += 3 * (size_t)n;
    c->lw = p;    p += armctl_osc_lambda_work(3, n);
    assert((size_t)(p - (double *)mem) == floating_doubles(n));
    return ARMCTL_OK;
}

int armctl_floating_generate(armctl_floating *c, const double q[], const double dq[], double u[])
{
    assert(c && c->M && q && u);
    const armctl_model *m = c->m;
    const int n = m->ndof;
    c->err_arg = NULL;
    if (!armctl_la_all_finite(q, n)) {
        c->err_arg = "q";
        return ARMCTL_ENONFINITE;
    }
    if (c->cfg.dynamic && (!dq || !armctl_la_all_finite(dq, n))) {
        c->err_arg = "dq";
        return dq ? ARMCTL_ENONFINITE : ARMCTL_EINVAL;
    }
    double w[ARMCTL_NMAX];
    m->g(q, c->g);
    if (c->cfg.dynamic || c->cfg.task_space) {
        m->M(q, c->M);
        armctl_add_armature_(m, c->cfg.use_armature, c->M);
    }
    if (!c->cfg.task_space) {
        armctl_la_copy(c->g, n, w);
    } else {
        const int rc0 = m->J(q, m->ee_frame, NULL, c->J); /* rows 0-2: linear */
        assert(rc0 == 0);
        (void)rc0;
        int rc = armctl_la_inv_spd(c->M, n, c->Minv);
        if (rc) {
            c->err_arg = "q";
            return rc;
        }
        double det;
        rc = armctl_osc_lambda(c->J, 3, n, c->Minv, ARMCTL_OSC_DET_THRESHOLD, 1, c->Mx,
                               &c->singular, &det, c->lw);
        if (rc) {
            c->err_arg = "q";
            return rc;
        }
        /* Jbar^T = Lambda^T (J Minv); u = J^T (Jbar^T g) */
        armctl_la_mul_tn(c->Mx, c->lw, 3, 3, n, c->JbarT);
        double f[3];
        armctl_la_mv(c->JbarT, c->g, 3, n, f);
        armctl_la_mtv(c->J, f, 3, n, w);
    }
    if (c->cfg.dynamic) {
        double md[ARMCTL_NMAX];
        armctl_la_mv(c->M, dq, n, n, md);
        armctl_la_axpy(w, -1.0, md, n, w);
    }
    if (!armctl_la_all_finite(w, n)) {
        c->err_arg = "q";
        return ARMCTL_ENONFINITE;
    }
    armctl_la_copy(w, n, u);
    return ARMCTL_OK;
}

size_t armctl_floating_sizeof(void)
{
    return sizeof(armctl_floating);
}

size_t armctl_floating_config_sizeof(void)
{
    return sizeof(armctl_floating_config);
}

const char *armctl_floating_err_arg(const armctl_floating *c)
{
    assert(c);
    return c->err_arg;
}
