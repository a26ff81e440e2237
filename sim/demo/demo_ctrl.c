/* demo_ctrl: joint-space PD + gravity compensation; see demo_ctrl.h. */
#include "demo_ctrl.h"

#include <assert.h>
#include <math.h>
#include <stddef.h>

#include "armctl/rot.h"   /* armctl_rot_wrap_angle */

int demo_pd_control(const armctl_model *m, const demo_pd_config *cfg, const double q[],
                    const double dq[], const double q_target[], double u[])
{
    double g[ARMCTL_NMAX];   /* holding torque g(q) */
    int i, n;

    assert(m != NULL && cfg != NULL && q != NULL && dq != NULL && q_target != NULL && u != NULL);
    n = m->ndof;
    assert(n > 0 && n <= ARMCTL_NMAX);
    assert(!cfg->gravity || m->g != NULL);

    for (i = 0; i < n; ++i)
        u[i] = 0.0;
    for (i = 0; i < n; ++i) {
        if (!isfinite(q[i]) || !isfinite(dq[i]) || !isfinite(q_target[i]))
            return ARMCTL_ENONFINITE;
        if (!(cfg->kp[i] >= 0.0) || !(cfg->kv[i] >= 0.0))
            return ARMCTL_EINVAL;
    }
    if (cfg->gravity)
        m->g(q, g);
    for (i = 0; i < n; ++i) {
        double e = armctl_rot_wrap_angle(q_target[i] - q[i]);   /* joint error, rad */
        double ui = cfg->kp[i] * e - cfg->kv[i] * dq[i] + (cfg->gravity ? g[i] : 0.0);
        if (!isfinite(ui)) {
            for (i = 0; i < n; ++i)
                u[i] = 0.0;
            return ARMCTL_ENONFINITE;
        }
        if (m->tau_max != NULL) {
            if (ui > m->tau_max[i])
                ui = m->tau_max[i];
            else if (ui < -m->tau_max[i])
                ui = -m->tau_max[i];
        }
        u[i] = ui;
    }
    return ARMCTL_OK;
}
