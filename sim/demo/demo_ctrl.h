/* demo_ctrl: joint-space PD control with optional gravity compensation.
 *
 * The control law of `make demo`, written against the armctl_model
 * descriptor codegen generates (it uses only m->ndof, m->g and m->tau_max).
 * Simpler than abr_control's Joint controller on purpose: u = kp (q* - q)
 * - kv dq + g(q) with no M(q) scaling, the smallest law that shows what
 * gravity compensation does; the real joint controller belongs in core/.
 * The joint error is wrapped to [-pi, pi) as in abr_control (armctl_rot_wrap_angle). */
#ifndef DEMO_CTRL_H
#define DEMO_CTRL_H

#include "armctl/model.h"
#include "armctl/status.h"

typedef struct demo_pd_config {
    double kp[ARMCTL_NMAX];   /* position gain per joint, N.m/rad, >= 0 */
    double kv[ARMCTL_NMAX];   /* velocity gain per joint, N.m.s/rad, >= 0 */
    int gravity;              /* 1: add +g(q) (hold the arm), 0: plain PD */
} demo_pd_config;

/* u = kp (wrap(q_target - q)) - kv dq [+ g(q)], each entry clipped to
 * +-m->tau_max (when m->tau_max is not NULL). Returns ARMCTL_OK,
 * ARMCTL_ENONFINITE if an input or the result is not finite (u is then all
 * zero), or ARMCTL_EINVAL for a negative gain. */
int demo_pd_control(const armctl_model *m, const demo_pd_config *cfg,
                    const double q[] /* ndof */, const double dq[] /* ndof */,
                    const double q_target[] /* ndof */, double u[] /* ndof */);

#endif
