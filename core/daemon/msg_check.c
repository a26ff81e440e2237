/* msg_check: validation of decoded armlcm messages (see msg_check.h).
 * Checks run from structure to values (enum/kind, joint count, finiteness,
 * ranges), so the reason reported is the most basic thing wrong. Each check
 * looks only at the fields the message's kind/mode uses. */
#include <math.h>
#include <stdint.h>
#include <string.h>
#include "msg_check.h"
#include "armctl/la.h"
#include "armctl/path.h"

/* Status that goes with each reason (msg_check.h table). */
static int reject(int *reason, int why)
{
    if (reason)
        *reason = why;
    switch (why) {
    case ARMCTL_MSG_JOINT_COUNT: return ARMCTL_ESIZE;
    case ARMCTL_MSG_NONFINITE:   return ARMCTL_ENONFINITE;
    case ARMCTL_MSG_RANGE:       return ARMCTL_ERANGE;
    case ARMCTL_MSG_SIZE:
    case ARMCTL_MSG_FINGERPRINT: return ARMCTL_EDECODE;
    default:                     return ARMCTL_EINVAL;
    }
}

static int accept(int *reason)
{
    if (reason)
        *reason = ARMCTL_MSG_OK;
    return ARMCTL_OK;
}

static int all_bool(const int8_t *b, int n)
{
    for (int i = 0; i < n; i++)
        if (b[i] != 0 && b[i] != 1)
            return 0;
    return 1;
}

/* n in 1..ARMCTL_NMAX, and == ndof when ndof > 0. */
static int joint_count_ok(int n, int ndof)
{
    if (n < 1 || n > ARMCTL_NMAX)
        return 0;
    return ndof <= 0 || n == ndof;
}

static int quat_ok(const double q[4])
{
    double nn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return fabs(nn - 1.0) <= ARMCTL_MSG_QUAT_TOL;
}

const char *armctl_msg_reason_name(int reason)
{
    switch (reason) {
    case ARMCTL_MSG_OK:          return "ok";
    case ARMCTL_MSG_SIZE:        return "size";
    case ARMCTL_MSG_FINGERPRINT: return "fingerprint";
    case ARMCTL_MSG_JOINT_COUNT: return "joint_count";
    case ARMCTL_MSG_NONFINITE:   return "nonfinite";
    case ARMCTL_MSG_RANGE:       return "range";
    case ARMCTL_MSG_STALE:       return "stale";
    case ARMCTL_MSG_INVALID:     return "invalid";
    case ARMCTL_MSG_ORDER:       return "order";
    case ARMCTL_MSG_AUTH:        return "auth";
    default:                     return "unknown";
    }
}

int armctl_msg_check_state(const armlcm_state_t *m, int ndof, int *reason)
{
    if (!all_bool(&m->has_tau, 1))
        return reject(reason, ARMCTL_MSG_INVALID);
    if (!joint_count_ok(m->n, ndof))
        return reject(reason, ARMCTL_MSG_JOINT_COUNT);
    if (!armctl_la_all_finite(m->q, m->n) || !armctl_la_all_finite(m->dq, m->n) ||
        (m->has_tau && !armctl_la_all_finite(m->tau, m->n)))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    return accept(reason);
}

int armctl_msg_check_command(const armlcm_command_t *m, int ndof, int *reason)
{
    if (m->mode != ARMLCM_COMMAND_T_MODE_HOLD && m->mode != ARMLCM_COMMAND_T_MODE_TORQUE)
        return reject(reason, ARMCTL_MSG_INVALID);
    if (!joint_count_ok(m->n, ndof))
        return reject(reason, ARMCTL_MSG_JOINT_COUNT);
    if (m->mode == ARMLCM_COMMAND_T_MODE_TORQUE && !armctl_la_all_finite(m->tau, m->n))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    return accept(reason);
}

/* Mask, frame and orientation shared by TARGET (task) and PATH.
 * quats/eulers: the orientations in use (1 for a target, 2 for a path). */
static int check_task_common(const int8_t ctrlr_dof[6], int32_t ref_frame, const double offset[3],
                             int orient_repr, int euler_axes,
                             const double *const quats[], const double *const eulers[], int norient,
                             int nframes, int *reason)
{
    int any = 0, any_orient = 0;
    if (!all_bool(ctrlr_dof, 6))
        return reject(reason, ARMCTL_MSG_INVALID);
    for (int i = 0; i < 6; i++) {
        any |= ctrlr_dof[i];
        if (i >= 3)
            any_orient |= ctrlr_dof[i];
    }
    if (!any)
        return reject(reason, ARMCTL_MSG_INVALID);
    switch (orient_repr) {
    case ARMLCM_TARGET_T_ORIENT_NONE:
        if (any_orient)
            return reject(reason, ARMCTL_MSG_INVALID);
        break;
    case ARMLCM_TARGET_T_ORIENT_QUAT:
        for (int k = 0; k < norient; k++)
            if (!armctl_la_all_finite(quats[k], 4))
                return reject(reason, ARMCTL_MSG_NONFINITE);
        for (int k = 0; k < norient; k++)
            if (!quat_ok(quats[k]))
                return reject(reason, ARMCTL_MSG_RANGE);
        break;
    case ARMLCM_TARGET_T_ORIENT_EULER:
        if (euler_axes < 0 || euler_axes >= ARMCTL_MSG_NAXES)
            return reject(reason, ARMCTL_MSG_INVALID);
        for (int k = 0; k < norient; k++)
            if (!armctl_la_all_finite(eulers[k], 3))
                return reject(reason, ARMCTL_MSG_NONFINITE);
        break;
    default:
        return reject(reason, ARMCTL_MSG_INVALID);
    }
    if (!armctl_la_all_finite(offset, 3))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    if (ref_frame < ARMLCM_TARGET_T_FRAME_EE || (nframes > 0 && ref_frame >= nframes))
        return reject(reason, ARMCTL_MSG_RANGE);
    return accept(reason);
}

int armctl_msg_check_target(const armlcm_target_t *m, int ndof, int nframes, int *reason)
{
    if (m->kind == ARMLCM_TARGET_T_KIND_JOINT) {
        if (!joint_count_ok(m->n, ndof))
            return reject(reason, ARMCTL_MSG_JOINT_COUNT);
        if (!armctl_la_all_finite(m->q, m->n) || !armctl_la_all_finite(m->dq, m->n))
            return reject(reason, ARMCTL_MSG_NONFINITE);
        return accept(reason);
    }
    if (m->kind != ARMLCM_TARGET_T_KIND_TASK)
        return reject(reason, ARMCTL_MSG_INVALID);
    {
        const double *quats[1], *eulers[1];
        int rc;
        quats[0] = m->quat;
        eulers[0] = m->euler;
        rc = check_task_common(m->ctrlr_dof, m->ref_frame, m->offset, m->orient_repr,
                               m->euler_axes, quats, eulers, 1, nframes, reason);
        if (rc)
            return rc;
    }
    if (!armctl_la_all_finite(m->position, 3) || !armctl_la_all_finite(m->velocity, 6))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    return accept(reason);
}

int armctl_msg_check_path_request(const armlcm_path_request_t *m, int nframes, int *reason)
{
    const double *quats[2], *eulers[2];
    int norient = m->start_from_current ? 1 : 2;  /* the start pose is measured, not sent */
    int rc;

    if (!all_bool(&m->start_from_current, 1) || !all_bool(m->sin_axes, 3))
        return reject(reason, ARMCTL_MSG_INVALID);
    /* the target orientation first, so norient = 1 checks just it */
    quats[0] = m->target_quat;
    quats[1] = m->start_quat;
    eulers[0] = m->target_euler;
    eulers[1] = m->start_euler;
    rc = check_task_common(m->ctrlr_dof, m->ref_frame, m->offset, m->orient_repr,
                           m->euler_axes, quats, eulers, norient, nframes, reason);
    if (rc)
        return rc;
    if (!armctl_la_all_finite(m->target_position, 3) ||
        (!m->start_from_current && !armctl_la_all_finite(m->start_position, 3)))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    /* the planner's bounds (path.h), so no intermediate of a plan can overflow */
    for (int i = 0; i < 3; i++)
        if (fabs(m->target_position[i]) > ARMCTL_PATH_MAX_POSITION ||
            (!m->start_from_current && fabs(m->start_position[i]) > ARMCTL_PATH_MAX_POSITION))
            return reject(reason, ARMCTL_MSG_RANGE);

    /* speeds; max_angular_velocity only with an orientation (else unused).
     * Whether the end speeds fit under the cruise limit it sets depends on
     * the path's length and turn, so that is the planner's check. */
    {
        int angv = m->orient_repr != ARMLCM_PATH_REQUEST_T_ORIENT_NONE;
        if (!isfinite(m->max_velocity) || !isfinite(m->start_velocity) ||
            !isfinite(m->target_velocity) || (angv && !isfinite(m->max_angular_velocity)))
            return reject(reason, ARMCTL_MSG_NONFINITE);
        if (!(m->max_velocity > 0) || m->start_velocity < 0 || m->target_velocity < 0 ||
            m->start_velocity > m->max_velocity || m->target_velocity > m->max_velocity ||
            (angv && m->max_angular_velocity < 0))
            return reject(reason, ARMCTL_MSG_RANGE);
        if (m->max_velocity > ARMCTL_PATH_MAX_SPEED || (angv && m->max_angular_velocity > ARMCTL_PATH_MAX_SPEED))
            return reject(reason, ARMCTL_MSG_RANGE);
    }

    /* position profile */
    switch (m->pos_profile) {
    case ARMLCM_PATH_REQUEST_T_POS_LINEAR:
        break;
    case ARMLCM_PATH_REQUEST_T_POS_SIN_CURVE:
        if (!armctl_la_all_finite(m->sin_cycles, 3))
            return reject(reason, ARMCTL_MSG_NONFINITE);
        break;
    case ARMLCM_PATH_REQUEST_T_POS_ELLIPSE:
        if (m->ellipse_plane[0] < 0 || m->ellipse_plane[0] > 2 || m->ellipse_plane[1] < 0 ||
            m->ellipse_plane[1] > 2 || m->ellipse_plane[0] == m->ellipse_plane[1])
            return reject(reason, ARMCTL_MSG_INVALID);
        if (!isfinite(m->ellipse_stretch))
            return reject(reason, ARMCTL_MSG_NONFINITE);
        break;
    case ARMLCM_PATH_REQUEST_T_POS_FROM_POINTS:
        if (m->points_n < 2 || m->points_n > ARMLCM_PATH_REQUEST_T_MAX_POINTS)
            return reject(reason, ARMCTL_MSG_RANGE);
        if (!armctl_la_all_finite(m->points_t, m->points_n) || !armctl_la_all_finite(&m->points[0][0], 3 * m->points_n))
            return reject(reason, ARMCTL_MSG_NONFINITE);
        for (int i = 0; i < m->points_n; i++)
            if (m->points_t[i] < 0 || m->points_t[i] > 1 || (i > 0 && !(m->points_t[i] > m->points_t[i - 1])))
                return reject(reason, ARMCTL_MSG_RANGE);
        break;
    default:
        return reject(reason, ARMCTL_MSG_INVALID);
    }
    if (m->n_sample_points < 2 || m->n_sample_points > ARMLCM_PATH_REQUEST_T_MAX_SAMPLE_POINTS)
        return reject(reason, ARMCTL_MSG_RANGE);

    /* velocity profile */
    if (m->vel_profile != ARMLCM_PATH_REQUEST_T_VEL_LINEAR && m->vel_profile != ARMLCM_PATH_REQUEST_T_VEL_GAUSSIAN)
        return reject(reason, ARMCTL_MSG_INVALID);
    if (!isfinite(m->acceleration) || !isfinite(m->dt) ||
        (m->vel_profile == ARMLCM_PATH_REQUEST_T_VEL_GAUSSIAN && !isfinite(m->gauss_n_sigma)))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    if (!(m->acceleration > 0) || !(m->dt > 0) ||
        (m->vel_profile == ARMLCM_PATH_REQUEST_T_VEL_GAUSSIAN && !(m->gauss_n_sigma > 0)))
        return reject(reason, ARMCTL_MSG_RANGE);
    /* The planner's constructors have the last word on what the checks above
     * cannot see (step(0) = 0 and step(1) = 1 of the points, integer sine
     * cycles, points_t covering [0, 1], n_sigma's upper bound), so an accepted
     * PATH always builds its profiles. */
    {
        armctl_path_pos_profile pos;
        armctl_path_vel_profile vel;
        if (armctl_msg_path_profiles(m, &pos, &vel))
            return reject(reason, ARMCTL_MSG_RANGE);
    }
    return accept(reason);
}

int armctl_msg_path_profiles(const armlcm_path_request_t *m, armctl_path_pos_profile *pos,
                             armctl_path_vel_profile *vel)
{
    static const char xyz[] = "xyz";
    int rc;
    switch (m->pos_profile) {
    case ARMLCM_PATH_REQUEST_T_POS_LINEAR:
        rc = armctl_path_pos_linear(pos, m->n_sample_points);
        break;
    case ARMLCM_PATH_REQUEST_T_POS_SIN_CURVE: {
        char axes[4];
        int n = 0;
        for (int i = 0; i < 3; i++)
            if (m->sin_axes[i])
                axes[n++] = xyz[i];
        axes[n] = '\0';
        rc = armctl_path_pos_sin(pos, axes, m->sin_cycles, m->n_sample_points);
        break;
    }
    case ARMLCM_PATH_REQUEST_T_POS_ELLIPSE: {
        if (m->ellipse_plane[0] < 0 || m->ellipse_plane[0] > 2 || m->ellipse_plane[1] < 0 ||
            m->ellipse_plane[1] > 2)
            return ARMCTL_EINVAL;
        const char plane[3] = { xyz[m->ellipse_plane[0]], xyz[m->ellipse_plane[1]], '\0' };
        rc = armctl_path_pos_ellipse(pos, m->ellipse_stretch, plane, m->n_sample_points);
        break;
    }
    case ARMLCM_PATH_REQUEST_T_POS_FROM_POINTS:
        if (m->points_n < 2 || m->points_n > ARMLCM_PATH_REQUEST_T_MAX_POINTS)
            return ARMCTL_EINVAL;
        rc = armctl_path_pos_points(pos, m->points_t, &m->points[0][0], m->points_n,
                                    m->n_sample_points);
        break;
    default:
        return ARMCTL_EINVAL;
    }
    if (rc)
        return rc;
    if (m->vel_profile == ARMLCM_PATH_REQUEST_T_VEL_GAUSSIAN)
        return armctl_path_vel_gaussian(vel, m->dt, m->acceleration, m->gauss_n_sigma);
    if (m->vel_profile == ARMLCM_PATH_REQUEST_T_VEL_LINEAR)
        return armctl_path_vel_linear(vel, m->dt, m->acceleration);
    return ARMCTL_EINVAL;
}

int armctl_msg_check_gains(const armlcm_gains_t *m, int ndof, int *reason)
{
    const double scalars[] = { m->kp, m->ko, m->kv, m->ki, m->vmax[0], m->vmax[1],
                               m->null_damping_kv, m->null_rest_kp, m->null_rest_kv,
                               m->joint_kp, m->joint_kv, m->sliding_kd, m->sliding_lambda };
    const int nscalars = (int)(sizeof scalars / sizeof scalars[0]);

    if (!all_bool(&m->use_vmax, 1))
        return reject(reason, ARMCTL_MSG_INVALID);
    if (!joint_count_ok(m->n, ndof))
        return reject(reason, ARMCTL_MSG_JOINT_COUNT);
    if (!all_bool(m->rest_mask, m->n))
        return reject(reason, ARMCTL_MSG_INVALID);
    if (!armctl_la_all_finite(scalars, nscalars) || !armctl_la_all_finite(m->rest_q, m->n))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    for (int i = 0; i < nscalars; i++)
        if (scalars[i] < 0)
            return reject(reason, ARMCTL_MSG_RANGE);
    /* velocity limiting divides by kp and ko (abr_control section 2.1) */
    if (m->use_vmax && !(m->vmax[0] > 0 && m->vmax[1] > 0 && m->kp > 0 && m->ko > 0 && m->kv > 0))
        return reject(reason, ARMCTL_MSG_RANGE);
    return accept(reason);
}

static int controller_ok(int c)
{
    return c == ARMLCM_CONTROL_T_CONTROLLER_FLOATING || c == ARMLCM_CONTROL_T_CONTROLLER_OSC ||
           c == ARMLCM_CONTROL_T_CONTROLLER_JOINT || c == ARMLCM_CONTROL_T_CONTROLLER_SLIDING;
}

int armctl_msg_check_control(const armlcm_control_t *m, int *reason)
{
    switch (m->op) {
    case ARMLCM_CONTROL_T_OP_STOP:
    case ARMLCM_CONTROL_T_OP_RESUME:
    case ARMLCM_CONTROL_T_OP_CLEAR_FAULT:
    case ARMLCM_CONTROL_T_OP_RESET_INTEGRATOR:
        return accept(reason);
    case ARMLCM_CONTROL_T_OP_SWITCH_CONTROLLER:
        return controller_ok(m->controller) ? accept(reason) : reject(reason, ARMCTL_MSG_INVALID);
    default:
        return reject(reason, ARMCTL_MSG_INVALID);
    }
}

static int mode_ok(int mode)
{
    return mode >= ARMLCM_STATUS_T_MODE_IDLE && mode <= ARMLCM_STATUS_T_MODE_STOPPED;
}

int armctl_msg_check_status(const armlcm_status_t *m, int *reason)
{
    const double stats[] = { m->period_us, m->period_mean_us, m->compute_median_us,
                             m->compute_max_us, m->jitter_median_us, m->jitter_max_us };
    const double tracking[] = { m->error_pos, m->error_orient, m->error_joint, m->ee_speed };
    if (!mode_ok(m->mode) || !mode_ok(m->prev_mode) || !controller_ok(m->controller) ||
        m->fault < ARMLCM_STATUS_T_FAULT_NONE || m->fault > ARMLCM_STATUS_T_FAULT_OVERRUN ||
        m->last_reject_reason < ARMLCM_STATUS_T_REASON_NONE ||
        m->last_reject_reason > ARMLCM_STATUS_T_REASON_ORDER ||
        m->last_reject_channel < ARMLCM_STATUS_T_CHANNEL_NONE ||
        m->last_reject_channel > ARMLCM_STATUS_T_CHANNEL_OBSTACLES)
        return reject(reason, ARMCTL_MSG_INVALID);
    if (!armctl_la_all_finite(stats, (int)(sizeof stats / sizeof stats[0])) ||
        !armctl_la_all_finite(tracking, (int)(sizeof tracking / sizeof tracking[0])) ||
        !armctl_la_all_finite(m->x, 3))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    for (size_t i = 0; i < sizeof tracking / sizeof tracking[0]; i++)
        if (tracking[i] < 0)
            return reject(reason, ARMCTL_MSG_RANGE);
    return accept(reason);
}

int armctl_msg_check_driver_status(const armlcm_driver_status_t *m, int *reason)
{
    const int64_t counters[] = { m->steps, m->commands_applied, m->commands_duplicate,
                                 m->rejected_size, m->rejected_fingerprint, m->rejected_joint_count,
                                 m->rejected_nonfinite, m->rejected_range, m->rejected_stale,
                                 m->rejected_invalid, m->rejected_order, m->aux_applied,
                                 m->aux_rejected, m->watchdog_trips, m->lockstep_timeouts,
                                 m->bus_replies_missing, m->bus_replies_duplicate,
                                 m->bus_replies_unknown_addr, m->bus_replies_invalid,
                                 m->bus_error_reports, m->torque_inits };
    int safe = m->mode == ARMLCM_DRIVER_STATUS_T_MODE_SAFE;
    if (m->clock != ARMLCM_DRIVER_STATUS_T_CLOCK_REALTIME &&
        m->clock != ARMLCM_DRIVER_STATUS_T_CLOCK_LOCKSTEP)
        return reject(reason, ARMCTL_MSG_INVALID);
    if (m->mode < ARMLCM_DRIVER_STATUS_T_MODE_SAFE || m->mode > ARMLCM_DRIVER_STATUS_T_MODE_POSITION ||
        m->safe_cause < ARMLCM_DRIVER_STATUS_T_CAUSE_NONE ||
        m->safe_cause > ARMLCM_DRIVER_STATUS_T_CAUSE_SHUTDOWN ||
        safe != (m->safe_cause != ARMLCM_DRIVER_STATUS_T_CAUSE_NONE) ||
        m->hand_mode < ARMLCM_DRIVER_STATUS_T_HAND_NONE ||
        m->hand_mode > ARMLCM_DRIVER_STATUS_T_HAND_COMMANDED ||
        (m->n_hand == 0) != (m->hand_mode == ARMLCM_DRIVER_STATUS_T_HAND_NONE) ||
        m->last_reject_reason < ARMLCM_STATUS_T_REASON_NONE ||
        m->last_reject_reason > ARMLCM_STATUS_T_REASON_ORDER)
        return reject(reason, ARMCTL_MSG_INVALID);
    if (!joint_count_ok(m->n, 0))
        return reject(reason, ARMCTL_MSG_JOINT_COUNT);
    if (m->n_hand < 0 || m->n_hand > ARMLCM_HAND_T_NMAX || m->period_us <= 0 || m->watchdog_us <= 0)
        return reject(reason, ARMCTL_MSG_RANGE);
    if (!armctl_la_all_finite(m->hand_q, m->n_hand))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    for (size_t i = 0; i < sizeof counters / sizeof counters[0]; i++)
        if (counters[i] < 0)
            return reject(reason, ARMCTL_MSG_RANGE);
    return accept(reason);
}

static int unit_interval_ok(const float *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!(v[i] >= 0.0f && v[i] <= 1.0f))  /* false for NaN too */
            return 0;
    return 1;
}

int armctl_msg_check_sim_command(const armlcm_sim_command_t *m, int nbody, int *reason)
{
    switch (m->op) {
    case ARMLCM_SIM_COMMAND_T_OP_MARKERS:
        if (m->n_markers < 0 || m->n_markers > ARMLCM_SIM_COMMAND_T_MAX_MARKERS)
            return reject(reason, ARMCTL_MSG_RANGE);
        for (int i = 0; i < m->n_markers; i++)
            if (m->marker_kind[i] != ARMLCM_SIM_COMMAND_T_MARKER_SPHERE &&
                m->marker_kind[i] != ARMLCM_SIM_COMMAND_T_MARKER_CAPSULE)
                return reject(reason, ARMCTL_MSG_INVALID);
        for (int i = 0; i < m->n_markers; i++) {
            float c[4];
            memcpy(c, m->marker_rgba[i], sizeof c);
            if (!armctl_la_all_finite(m->marker_pos[i], 3) || !isfinite(m->marker_radius[i]) ||
                (m->marker_kind[i] == ARMLCM_SIM_COMMAND_T_MARKER_CAPSULE &&
                 !armctl_la_all_finite(m->marker_to[i], 3)) ||
                !isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2]) || !isfinite(c[3]))
                return reject(reason, ARMCTL_MSG_NONFINITE);
            if (!(m->marker_radius[i] > 0) || !unit_interval_ok(c, 4))
                return reject(reason, ARMCTL_MSG_RANGE);
        }
        return accept(reason);
    case ARMLCM_SIM_COMMAND_T_OP_WRENCH:
        if (m->wrench_body != -1 && (m->wrench_body < 1 || (nbody > 0 && m->wrench_body >= nbody)))
            return reject(reason, ARMCTL_MSG_RANGE);
        if (!armctl_la_all_finite(m->wrench, 6))
            return reject(reason, ARMCTL_MSG_NONFINITE);
        return accept(reason);
    case ARMLCM_SIM_COMMAND_T_OP_RESET:
        return accept(reason);
    default:
        return reject(reason, ARMCTL_MSG_INVALID);
    }
}

int armctl_msg_check_hand(const armlcm_hand_t *m, int n_hand, const int *limited,
                          const double *q_min, const double *q_max, int *reason)
{
    switch (m->mode) {
    case ARMLCM_HAND_T_MODE_HOLD_REF:
    case ARMLCM_HAND_T_MODE_OPEN:
    case ARMLCM_HAND_T_MODE_CLOSE:
        return accept(reason);
    case ARMLCM_HAND_T_MODE_POSITION:
        break;
    default:
        return reject(reason, ARMCTL_MSG_INVALID);
    }
    if (m->n < 1 || m->n > ARMLCM_HAND_T_NMAX || (n_hand > 0 && m->n != n_hand))
        return reject(reason, ARMCTL_MSG_JOINT_COUNT);
    if (!armctl_la_all_finite(m->q, m->n))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    if (q_min && q_max)
        for (int i = 0; i < m->n; i++)
            if ((!limited || limited[i]) && (m->q[i] < q_min[i] || m->q[i] > q_max[i]))
                return reject(reason, ARMCTL_MSG_RANGE);
    return accept(reason);
}

int armctl_msg_check_obstacles(const armlcm_obstacles_t *m, int *reason)
{
    if (m->n < 0 || m->n > ARMLCM_OBSTACLES_T_MAX_OBSTACLES)
        return reject(reason, ARMCTL_MSG_RANGE);
    if (!armctl_la_all_finite(&m->center[0][0], 3 * m->n) || !armctl_la_all_finite(m->radius, m->n))
        return reject(reason, ARMCTL_MSG_NONFINITE);
    for (int i = 0; i < m->n; i++)
        if (!(m->radius[i] > 0))
            return reject(reason, ARMCTL_MSG_RANGE);
    return accept(reason);
}
