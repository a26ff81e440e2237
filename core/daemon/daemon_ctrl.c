/* daemon_ctrl: the daemon's use of the core controllers: which controller
 * runs, what it is driven to (a TARGET, or the current row of a PATH the
 * daemon planned itself), and the tracking figures STATUS reports.
 *
 * The controllers' workspaces and both path tables are allocated once, at
 * start (armctld_ctrl_init); everything after that re-initialises the core
 * structs inside that memory (armctl_*_init carve, they do not allocate), so
 * a new target mask, new gains or a controller switch in a tick allocates
 * nothing. Two path slots: a new PATH is planned into the spare one, so a
 * request that fails to plan leaves the path being followed untouched.
 *
 * Orientation: the OSC takes Euler 'rxyz' targets; TARGET and PATH give
 * quaternions or Euler angles under any axis code, converted here once per
 * message (targets) or per tick from the planner's SLERPed quaternion (paths). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armctl/la.h"
#include "armctl/rot.h"
#include "daemon.h"

#define ALIGN8(x) (((x) + 7u) & ~(size_t)7u)

static int axes_rxyz(void)
{
    return armctl_rot_axes_from_string("rxyz");
}

/* OSC config from gains g and task mask dof. */
static void osc_config(armctld *d, const armlcm_gains_t *g, const int dof[6], armctl_osc_config *oc)
{
    armctl_osc_config_default(oc);
    oc->kp = g->kp;
    oc->ko = g->ko;
    oc->kv = g->kv;
    oc->ki = g->ki;
    oc->use_vmax = g->use_vmax;
    oc->vmax[0] = g->vmax[0];
    oc->vmax[1] = g->vmax[1];
    memcpy(oc->ctrlr_dof, dof, sizeof oc->ctrlr_dof);
    oc->n_null = 0;
    if (g->null_damping_kv > 0)
        oc->null_controllers[oc->n_null++] = &d->null_damping;
    if (g->null_rest_kp > 0)
        oc->null_controllers[oc->n_null++] = &d->null_rest;
}

static size_t osc_size(const armctld *d)
{
    return ALIGN8(armctl_osc_worksize(d->m));
}

static size_t joint_size(const armctld *d)
{
    return ALIGN8(armctl_joint_worksize(d->m));
}

static int init_osc(armctld *d, const int dof[6])
{
    armctl_osc_config oc;
    osc_config(d, &d->gains, dof, &oc);
    d->osc_cfg = oc;
    return armctl_osc_init(&d->osc, d->m, &oc, d->ws, osc_size(d));
}

int armctld_ctrl_set_gains(armctld *d, const armlcm_gains_t *g)
{
    int rc, mask[ARMCTL_NMAX];
    armctl_joint_config jc;
    armctl_floating_config fc;
    unsigned char *ws = d->ws;
    int dof[6];
    for (int i = 0; i < d->n; i++)
        mask[i] = g->rest_mask[i] ? 1 : 0;
    rc = armctl_null_damping_init(&d->null_damping, d->m, g->null_damping_kv, 1);
    if (!rc)
        rc = armctl_null_resting_init(&d->null_rest, d->m, g->rest_q, mask, g->null_rest_kp,
                                      g->null_rest_kv, 1);
    if (rc)
        return rc;
    d->gains = *g;
    memcpy(dof, d->osc_cfg.ctrlr_dof, sizeof dof);
    rc = init_osc(d, dof);
    if (rc)
        return rc;
    armctl_joint_config_default(&jc);
    jc.kp = g->joint_kp;
    jc.kv = g->joint_kv;
    rc = armctl_joint_init(&d->joint, d->m, &jc, ws + osc_size(d), joint_size(d));
    if (rc)
        return rc;
    armctl_floating_config_default(&fc);
    return armctl_floating_init(&d->floating, d->m, &fc, ws + osc_size(d) + joint_size(d),
                                ALIGN8(armctl_floating_worksize(d->m)));
}

int armctld_ctrl_init(armctld *d, char *err, size_t errlen)
{
    const armctld_config *c = &d->cfg;
    armlcm_gains_t *g = &d->gains;
    armctl_path_pos_profile big;
    size_t ws = osc_size(d) + joint_size(d) + ALIGN8(armctl_floating_worksize(d->m));
    int rc;
    if (posix_memalign(&d->ws, 8, ws))
        d->ws = NULL;
    d->nwork = malloc(sizeof(double) * armctl_null_work(d->m));
    if (!d->ws || !d->nwork) {
        snprintf(err, errlen, "out of memory for the controllers");
        return ARMCTL_ESIZE;
    }
    memset(d->ws, 0, ws);
    /* path tables for the largest request a PATH may make */
    armctl_path_pos_linear(&big, ARMCTLD_PATH_POINTS_MAX);
    for (int k = 0; k < 2; k++) {
        d->paths[k].size = armctl_path_worksize(&big);
        if (posix_memalign(&d->paths[k].mem, 8, ALIGN8(d->paths[k].size))) {
            snprintf(err, errlen, "out of memory for the path tables");
            return ARMCTL_ESIZE;
        }
        memset(d->paths[k].mem, 0, d->paths[k].size);
    }
    d->path_active = -1;
    /* the configured gains as a GAINS message would carry them */
    memset(g, 0, sizeof *g);
    g->seq = -1;
    g->kp = c->kp;
    g->ko = c->ko;
    g->kv = c->kv;
    g->ki = c->ki;
    g->use_vmax = c->use_vmax;
    g->vmax[0] = c->vmax[0];
    g->vmax[1] = c->vmax[1];
    g->null_damping_kv = c->null_damping_kv;
    g->null_rest_kp = c->null_rest_kp;
    g->null_rest_kv = c->null_rest_kv;
    g->n = (int8_t)d->n;
    if (c->rest_set && c->rest_n != d->n) {
        snprintf(err, errlen, "--rest-q has %d angles, %s has %d joints", c->rest_n, d->m->name, d->n);
        return ARMCTL_EINVAL;
    }
    for (int i = 0; i < d->n; i++) {
        g->rest_q[i] = c->rest_set ? c->rest_q[i] : d->m->q_rest[i];
        g->rest_mask[i] = c->rest_set ? c->rest_mask[i] : 1;
    }
    g->joint_kp = c->joint_kp;
    g->joint_kv = c->joint_kv;
    g->sliding_kd = 160;     /* abr_control's defaults; no Sliding controller yet */
    g->sliding_lambda = 30;
    /* the OSC starts with the position DOF the daemon may control (or all it may) */
    {
        int dof[6], any = 0;
        for (int i = 0; i < 6; i++) {
            dof[i] = i < 3 ? c->ctrlr_dof[i] : 0;
            any |= dof[i];
        }
        if (!any)
            memcpy(dof, c->ctrlr_dof, sizeof dof);
        memcpy(d->osc_cfg.ctrlr_dof, dof, sizeof dof);
    }
    rc = armctld_ctrl_set_gains(d, g);
    if (rc) {
        snprintf(err, errlen, "the configured gains do not make a controller for %s: %s (%s)",
                 d->m->name, armctl_strerror(rc),
                 d->osc.err_arg ? d->osc.err_arg : d->joint.err_arg ? d->joint.err_arg : "?");
        return rc;
    }
    d->controller = c->controller;
    memset(&d->target, 0, sizeof d->target);
    return ARMCTL_OK;
}

void armctld_ctrl_free(armctld *d)
{
    free(d->ws);
    free(d->nwork);
    for (int k = 0; k < 2; k++)
        free(d->paths[k].mem);
    d->ws = NULL;
    d->nwork = NULL;
}

int armctld_ctrl_accepts(const armctld *d, int kind)
{
    if (d->controller == ARMCTLD_OSC)
        return kind == ARMLCM_TARGET_T_KIND_TASK;
    if (d->controller == ARMCTLD_JOINT)
        return kind == ARMLCM_TARGET_T_KIND_JOINT;
    return 0;   /* Floating takes no target */
}

/* The current pose of point offset on frame: position p (3) and quaternion (4). */
static void point_pose(armctld *d, const double *q, int frame, const double off[3], double p[3],
                       double quat[4])
{
    double R[9];
    d->m->T(q, frame, d->T);
    for (int r = 0; r < 3; r++) {
        p[r] = d->T[4 * r + 3];
        for (int k = 0; k < 3; k++) {
            R[3 * r + k] = d->T[4 * r + k];
            p[r] += d->T[4 * r + k] * off[k];
        }
    }
    if (quat)
        armctl_rot_mat_to_quat(R, quat);
}

/* A task mask the OSC can run on this arm and the daemon allows. */
static int mask_ok(const armctld *d, const int dof[6])
{
    int k = 0;
    for (int i = 0; i < 6; i++) {
        if (dof[i] && !d->cfg.ctrlr_dof[i])
            return 0;
        k += dof[i] != 0;
    }
    return k >= 1 && k <= d->n;
}

static int set_mask(armctld *d, const int dof[6])
{
    if (!memcmp(dof, d->osc_cfg.ctrlr_dof, sizeof(int) * 6))
        return ARMCTL_OK;
    return init_osc(d, dof);
}

/* Orientation (repr, quat or euler + axes) to a unit quaternion. */
static int orient_quat(int repr, const double quat[4], const double euler[3], int axes, double out[4])
{
    if (repr == ARMLCM_TARGET_T_ORIENT_QUAT)
        return armctl_rot_quat_normalize(quat, out);
    return armctl_rot_euler_to_quat(euler, axes, out);
}

/* A new set point: the tracking figures are against it from now on, so a
 * STATUS sent before the next tick (the mode change) does not report the
 * old one's. */
static void retrack(armctld *d, const double xt[6])
{
    memcpy(d->xt, xt, sizeof d->xt);
    if (d->have_state)
        armctld_ctrl_track(d);
}

int armctld_ctrl_set_target(armctld *d, const armlcm_target_t *t, int *reason)
{
    armctld_target nt;
    memset(&nt, 0, sizeof nt);
    *reason = ARMCTL_MSG_INVALID;
    if (!armctld_ctrl_accepts(d, t->kind))
        return ARMCTL_EINVAL;
    nt.kind = t->kind;
    if (t->kind == ARMLCM_TARGET_T_KIND_JOINT) {
        memcpy(nt.q, t->q, sizeof(double) * (size_t)d->n);
        memcpy(nt.dq, t->dq, sizeof(double) * (size_t)d->n);
    } else {
        for (int i = 0; i < 6; i++)
            nt.dof[i] = t->ctrlr_dof[i] ? 1 : 0;
        if (!mask_ok(d, nt.dof))
            return ARMCTL_EINVAL;
        nt.frame = t->ref_frame == ARMLCM_TARGET_T_FRAME_EE ? d->m->ee_frame : t->ref_frame;
        memcpy(nt.offset, t->offset, sizeof nt.offset);
        memcpy(nt.x, t->position, sizeof(double) * 3);
        memcpy(nt.xd, t->velocity, sizeof nt.xd);
        if (t->orient_repr != ARMLCM_TARGET_T_ORIENT_NONE) {
            if (orient_quat(t->orient_repr, t->quat, t->euler, t->euler_axes, nt.quat) ||
                armctl_rot_quat_to_euler(nt.quat, axes_rxyz(), nt.x + 3)) {
                *reason = ARMCTL_MSG_RANGE;
                return ARMCTL_ERANGE;
            }
            nt.has_orient = 1;
        }
        if (set_mask(d, nt.dof))
            return ARMCTL_EINVAL;
    }
    d->target = nt;
    d->path_active = -1;
    d->path_step = d->path_steps = 0;
    retrack(d, nt.x);
    *reason = ARMCTL_MSG_OK;
    return ARMCTL_OK;
}

int armctld_ctrl_set_path(armctld *d, const armlcm_path_request_t *r, int64_t now_us, int *reason)
{
    int k = d->path_active == 0 ? 1 : 0;
    armctld_path_slot *s = &d->paths[k];
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    armctl_path_request req;
    armctld_target nt;
    int rc;
    *reason = ARMCTL_MSG_INVALID;
    if (d->controller != ARMCTLD_OSC)
        return ARMCTL_EINVAL;
    memset(&nt, 0, sizeof nt);
    nt.kind = ARMLCM_TARGET_T_KIND_TASK;
    for (int i = 0; i < 6; i++)
        nt.dof[i] = r->ctrlr_dof[i] ? 1 : 0;
    if (!mask_ok(d, nt.dof))
        return ARMCTL_EINVAL;
    nt.frame = r->ref_frame == ARMLCM_TARGET_T_FRAME_EE ? d->m->ee_frame : r->ref_frame;
    memcpy(nt.offset, r->offset, sizeof nt.offset);
    nt.has_orient = r->orient_repr != ARMLCM_PATH_REQUEST_T_ORIENT_NONE;
    if (r->start_from_current && !d->have_state)
        return ARMCTL_ESTATE;   /* nothing to start from yet: invalid now */
    s->req = *r;
    *reason = ARMCTL_MSG_RANGE;
    if (armctl_msg_path_profiles(&s->req, &pos, &vel))
        return ARMCTL_ERANGE;
    if (armctl_path_worksize(&pos) > s->size)
        return ARMCTL_ESIZE;
    rc = armctl_path_init(&s->p, &pos, &vel, armctl_rot_axes_name(r->euler_axes), s->mem, s->size);
    if (rc)
        return rc;
    armctl_path_request_default(&req);
    memcpy(req.start_position, r->start_position, sizeof req.start_position);
    memcpy(req.target_position, r->target_position, sizeof req.target_position);
    req.max_velocity = r->max_velocity;
    req.start_velocity = r->start_velocity;
    req.target_velocity = r->target_velocity;
    req.max_angular_velocity = r->max_angular_velocity;
    if (nt.has_orient) {
        req.orientation = ARMCTL_PATH_ORIENT_QUAT;
        if (orient_quat(r->orient_repr, r->start_quat, r->start_euler, r->euler_axes, req.start_orientation) ||
            orient_quat(r->orient_repr, r->target_quat, r->target_euler, r->euler_axes, req.target_orientation))
            return ARMCTL_ERANGE;
    }
    if (r->start_from_current) {
        double qt[4];
        point_pose(d, d->state.q, nt.frame, nt.offset, req.start_position, qt);
        if (nt.has_orient)
            memcpy(req.start_orientation, qt, sizeof qt);
    }
    rc = armctl_path_generate(&s->p, &req);
    if (rc)
        return rc;
    *reason = ARMCTL_MSG_INVALID;
    if (set_mask(d, nt.dof))
        return ARMCTL_EINVAL;
    d->target = nt;
    d->path_active = k;
    d->path_t0_us = now_us;
    d->path_steps = armctl_path_n_timesteps(&s->p);
    d->path_step = 0;
    {
        double row[12], xt[6] = {0, 0, 0, 0, 0, 0};
        armctl_path_sample(&s->p, 0, row);
        memcpy(xt, row, sizeof(double) * 3);
        if (nt.has_orient) {
            double qq[4];
            armctl_path_sample_quat(&s->p, 0, qq);
            armctl_rot_quat_to_euler(qq, axes_rxyz(), xt + 3);
        }
        retrack(d, xt);
    }
    *reason = ARMCTL_MSG_OK;
    return ARMCTL_OK;
}

int armctld_ctrl_switch(armctld *d, int controller)
{
    armctld_target nt;
    memset(&nt, 0, sizeof nt);
    d->controller = controller;
    d->path_active = -1;
    d->path_step = d->path_steps = 0;
    armctl_osc_reset_integrator(&d->osc);
    /* the new controller holds where the arm is: no jump in the set point */
    if (d->have_state && controller == ARMCTLD_JOINT) {
        nt.kind = ARMLCM_TARGET_T_KIND_JOINT;
        memcpy(nt.q, d->state.q, sizeof(double) * (size_t)d->n);
    } else if (d->have_state && controller == ARMCTLD_OSC) {
        int dof[6];
        memcpy(dof, d->osc_cfg.ctrlr_dof, sizeof dof);
        nt.kind = ARMLCM_TARGET_T_KIND_TASK;
        memcpy(nt.dof, dof, sizeof dof);
        nt.frame = d->m->ee_frame;
        point_pose(d, d->state.q, nt.frame, nt.offset, nt.x, nt.quat);
        nt.has_orient = 1;
        armctl_rot_quat_to_euler(nt.quat, axes_rxyz(), nt.x + 3);
    }
    d->target = nt;
    retrack(d, nt.x);
    return ARMCTL_OK;
}

/* Tracking figures of the newest state against the set point in use. */
void armctld_ctrl_track(armctld *d)
{
    const double *xt = d->xt;
    const double *q = d->state.q, *dq = d->state.dq;
    const armctld_target *t = &d->target;
    int frame = t->kind == ARMLCM_TARGET_T_KIND_TASK ? t->frame : d->m->ee_frame;
    const double zero[3] = {0, 0, 0};
    const double *off = t->kind == ARMLCM_TARGET_T_KIND_TASK ? t->offset : zero;
    double quat[4], v[3], e2 = 0;
    point_pose(d, q, frame, off, d->x, quat);
    d->m->J(q, frame, off, d->J);
    armctl_la_mv(d->J, dq, 3, d->n, v);
    d->ee_speed = armctl_la_norm(v, 3);
    d->error_pos = d->error_orient = d->error_joint = 0;
    if (t->kind == ARMLCM_TARGET_T_KIND_TASK) {
        for (int i = 0; i < 3; i++)
            if (t->dof[i])
                e2 += (xt[i] - d->x[i]) * (xt[i] - d->x[i]);
        d->error_pos = sqrt(e2);
        if (t->has_orient && (t->dof[3] || t->dof[4] || t->dof[5])) {
            double qt[4];
            armctl_rot_euler_to_quat(xt + 3, axes_rxyz(), qt);
            d->error_orient = armctl_rot_quat_angle(qt, quat);
        }
    } else if (t->kind == ARMLCM_TARGET_T_KIND_JOINT) {
        for (int i = 0; i < d->n; i++) {
            double e = t->q[i] - q[i];
            if (d->m->joint_types[i] == ARMCTL_JOINT_HINGE)
                e = armctl_rot_wrap_angle(e);
            if (fabs(e) > d->error_joint)
                d->error_joint = fabs(e);
        }
    }
}

int armctld_ctrl_compute(armctld *d, int64_t now_us)
{
    const double *q = d->state.q, *dq = d->state.dq;
    armctld_target *t = &d->target;
    double xt[6], xd[6];
    int rc;
    memcpy(xt, t->x, sizeof xt);
    memcpy(xd, t->xd, sizeof xd);
    if (d->path_active >= 0) {
        const armctl_path *p = &d->paths[d->path_active].p;
        double row[12], tt = (double)(now_us - d->path_t0_us) * 1e-6;
        if (tt < 0)
            tt = 0;
        armctl_path_sample(p, tt, row);
        memcpy(xt, row, sizeof(double) * 3);
        memcpy(xd, row + 3, sizeof(double) * 3);
        xd[3] = xd[4] = xd[5] = 0;
        if (t->has_orient) {
            double qq[4];
            armctl_path_sample_quat(p, tt, qq);
            armctl_rot_quat_to_euler(qq, axes_rxyz(), xt + 3);
            memcpy(xd + 3, row + 9, sizeof(double) * 3);
        }
        d->path_step = (int)(tt / p->vel.dt);
        if (d->path_step > d->path_steps - 1)
            d->path_step = d->path_steps - 1;
        /* the end of the path is its target: keep it as the target (no velocity) */
        if (tt >= armctl_path_time_to_converge(p)) {
            memcpy(t->x, xt, sizeof xt);
            memset(t->xd, 0, sizeof t->xd);
        }
    }
    memcpy(d->xt, xt, sizeof d->xt);   /* the set point of this tick, for armctld_ctrl_track */
    if (d->mode == ARMLCM_STATUS_T_MODE_RUNNING && t->kind == ARMLCM_TARGET_T_KIND_TASK &&
        d->controller == ARMCTLD_OSC) {
        rc = armctl_osc_generate(&d->osc, q, dq, xt, xd, t->frame, t->offset, d->u);
    } else if (d->mode == ARMLCM_STATUS_T_MODE_RUNNING && t->kind == ARMLCM_TARGET_T_KIND_JOINT &&
               d->controller == ARMCTLD_JOINT) {
        rc = armctl_joint_generate(&d->joint, q, dq, t->q, t->dq, d->u);
    } else {
        /* IDLE: gravity compensation plus the Damping task's damping */
        double ud[ARMCTL_NMAX];
        rc = armctl_floating_generate(&d->floating, q, dq, d->u);
        if (!rc && d->gains.null_damping_kv > 0) {
            rc = armctl_null_generate(&d->null_damping, q, dq, NULL, ud, d->nwork);
            for (int i = 0; !rc && i < d->n; i++)
                d->u[i] += ud[i];
        }
    }
    return rc;
}
