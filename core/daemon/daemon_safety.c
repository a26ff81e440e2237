/* daemon_safety: the daemon's modes and what it lets out (DESIGN.md "Safety").
 *
 *   IDLE     no target yet: gravity compensation plus damping
 *   RUNNING  following a target or a path
 *   HOLD     a fault: HOLD commands (the driver's own safe action). A HOLD
 *            caused by a stale state ends by itself after recovery_ticks
 *            fresh valid ticks; any other only after CONTROL clear_fault and
 *            then those ticks. `fault` keeps the latched code until
 *            clear_fault in both cases, so a client sees that it happened.
 *   STOPPED  asked for on CONTROL: HOLD commands until resume. Faults seen
 *            while stopped are latched; resume then goes to HOLD if one is
 *            still active (a stopped arm never restarts by itself).
 * Leaving HOLD (or STOPPED) ramps the torque in from zero over ramp_ticks
 * (the driver applied zero torque while holding); every torque is finite,
 * saturated to the limits and rate-limited against the last one sent. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "daemon.h"

#define MODE_IDLE ARMLCM_STATUS_T_MODE_IDLE
#define MODE_RUNNING ARMLCM_STATUS_T_MODE_RUNNING
#define MODE_HOLD ARMLCM_STATUS_T_MODE_HOLD
#define MODE_STOPPED ARMLCM_STATUS_T_MODE_STOPPED

int armctld_safety_init(armctld *d, char *err, size_t errlen)
{
    const armctld_config *c = &d->cfg;
    if (c->tau_max_n > 1 && c->tau_max_n != d->n) {
        snprintf(err, errlen, "--tau-max has %d values, %s has %d joints", c->tau_max_n, d->m->name, d->n);
        return ARMCTL_EINVAL;
    }
    for (int i = 0; i < d->n; i++) {
        double t = c->tau_max_n == 0 ? d->m->tau_max[i] : c->tau_max[c->tau_max_n == 1 ? 0 : i];
        if (t > d->m->tau_max[i]) {
            snprintf(err, errlen, "--tau-max %g for joint %s is above the model's limit %g", t,
                     d->m->joint_names[i], d->m->tau_max[i]);
            return ARMCTL_EINVAL;
        }
        d->tau_max[i] = t;
        d->tau_prev[i] = 0;
    }
    d->mode = d->prev_mode = MODE_IDLE;
    d->fault = ARMLCM_STATUS_T_FAULT_NONE;
    d->transition_tick = 0;
    d->transition_utime = 0;
    d->transition_state_age_us = -1;
    return ARMCTL_OK;
}

void armctld_safety_set_mode(armctld *d, int mode, int64_t now_us, int64_t wall_us)
{
    if (mode == d->mode)
        return;
    d->prev_mode = d->mode;
    d->mode = mode;
    d->transition_tick = d->ticks;
    d->transition_utime = now_us;
    d->transition_state_age_us = d->have_state ? wall_us - d->state_recv_us : -1;
    d->status_now = 1;
    d->info_dirty = 1;
    if (mode == MODE_HOLD || mode == MODE_STOPPED) {
        /* the driver holds with zero torque: the ramp starts from there */
        memset(d->tau_prev, 0, sizeof d->tau_prev);
        d->fresh_ticks = 0;
    } else if (d->prev_mode == MODE_HOLD || d->prev_mode == MODE_STOPPED) {
        d->ramp_left = d->cfg.ramp_ticks;
        armctl_osc_reset_integrator(&d->osc);
    }
}

/* RUNNING with a target, IDLE without. */
static int active_mode(const armctld *d)
{
    return d->target.kind ? MODE_RUNNING : MODE_IDLE;
}

void armctld_safety_fault(armctld *d, int f, int status, int64_t now_us, int64_t wall_us)
{
    d->fault = f;
    d->fault_status = status;
    d->hold_cause = f;
    d->fault_active = f != ARMLCM_STATUS_T_FAULT_STATE_STALE;
    d->fresh_ticks = 0;
    d->status_now = 1;
    if (d->mode != MODE_STOPPED)
        armctld_safety_set_mode(d, MODE_HOLD, now_us, wall_us);
}

int armctld_safety_watchdog(armctld *d, int64_t now_us, int64_t wall_us)
{
    int stale = d->have_state && wall_us - d->state_recv_us > d->stale_us;
    if (!stale)
        return 0;
    d->fresh_ticks = 0;
    if (d->mode == MODE_HOLD)
        return 1;   /* holding already (for this or another cause): recovery restarts */
    if (d->mode == MODE_STOPPED) {
        /* latched, but a stopped arm stays stopped; an active fault keeps its code */
        if (!d->fault_active && d->fault != ARMLCM_STATUS_T_FAULT_STATE_STALE) {
            d->fault = d->hold_cause = ARMLCM_STATUS_T_FAULT_STATE_STALE;
            d->status_now = 1;
        }
        return 1;
    }
    armctld_safety_fault(d, ARMLCM_STATUS_T_FAULT_STATE_STALE, 0, now_us, wall_us);
    return 1;
}

int armctld_safety_state_ok(const armctld *d, const armlcm_state_t *s)
{
    const armctl_model *m = d->m;
    for (int i = 0; i < d->n; i++)
        if (m->joint_limited[i] && (s->q[i] < m->q_min[i] - d->cfg.limit_margin ||
                                    s->q[i] > m->q_max[i] + d->cfg.limit_margin))
            return 0;
    return 1;
}

void armctld_safety_fresh_tick(armctld *d, int64_t now_us, int64_t wall_us)
{
    if (d->mode != MODE_HOLD)
        return;
    if (d->fault_active) {
        d->fresh_ticks = 0;
        return;
    }
    if (++d->fresh_ticks >= d->cfg.recovery_ticks)
        armctld_safety_set_mode(d, active_mode(d), now_us, wall_us);
}

int armctld_safety_shape(armctld *d, double tau[], double period_s)
{
    double ramp = 1, dmax = d->cfg.tau_rate_max * period_s;
    for (int i = 0; i < d->n; i++)
        if (!isfinite(d->u[i]))
            return ARMCTL_ENONFINITE;
    if (d->ramp_left > 0) {
        ramp = (double)(d->cfg.ramp_ticks - d->ramp_left + 1) / (double)d->cfg.ramp_ticks;
        d->ramp_left--;
    }
    for (int i = 0; i < d->n; i++) {
        double t = d->u[i] * ramp, lo, hi;
        if (t > d->tau_max[i])
            t = d->tau_max[i];
        if (t < -d->tau_max[i])
            t = -d->tau_max[i];
        lo = d->tau_prev[i] - dmax;
        hi = d->tau_prev[i] + dmax;
        if (t < lo)
            t = lo;
        if (t > hi)
            t = hi;
        tau[i] = t;
        d->tau_prev[i] = t;
    }
    return ARMCTL_OK;
}

int armctld_safety_control(armctld *d, const armlcm_control_t *c, int64_t now_us, int64_t wall_us,
                           int *reason)
{
    *reason = ARMCTL_MSG_OK;
    switch (c->op) {
    case ARMLCM_CONTROL_T_OP_STOP:
        armctld_safety_set_mode(d, MODE_STOPPED, now_us, wall_us);
        break;
    case ARMLCM_CONTROL_T_OP_RESUME:
        if (d->mode != MODE_STOPPED)
            break;
        if (d->fault_active || armctld_safety_watchdog(d, now_us, wall_us)) {
            if (!d->fault_active)
                d->hold_cause = ARMLCM_STATUS_T_FAULT_STATE_STALE;
            armctld_safety_set_mode(d, MODE_HOLD, now_us, wall_us);
        } else {
            armctld_safety_set_mode(d, active_mode(d), now_us, wall_us);
        }
        break;
    case ARMLCM_CONTROL_T_OP_CLEAR_FAULT:
        d->fault = ARMLCM_STATUS_T_FAULT_NONE;
        d->fault_status = 0;
        d->fault_active = 0;
        d->fresh_ticks = 0;
        d->status_now = 1;
        break;
    case ARMLCM_CONTROL_T_OP_SWITCH_CONTROLLER:
        if (c->controller == ARMCTLD_SLIDING) {
            *reason = ARMCTL_MSG_INVALID;   /* not in the core yet */
            return ARMCTL_EINVAL;
        }
        armctld_ctrl_switch(d, c->controller);
        d->info_dirty = 1;
        d->status_now = 1;
        if (d->mode == MODE_IDLE || d->mode == MODE_RUNNING)
            armctld_safety_set_mode(d, active_mode(d), now_us, wall_us);
        break;
    case ARMLCM_CONTROL_T_OP_RESET_INTEGRATOR:
        armctl_osc_reset_integrator(&d->osc);
        break;
    default:
        *reason = ARMCTL_MSG_INVALID;
        return ARMCTL_EINVAL;
    }
    return ARMCTL_OK;
}
