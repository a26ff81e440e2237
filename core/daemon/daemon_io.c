/* daemon_io: everything armctld says and hears on LCM.
 *
 * Inputs (<P>_STATE, _TARGET, _PATH, _GAINS, _CONTROL, _OBSTACLES) are
 * decoded into scratch with the checked decoders (msg_decode.h), validated
 * (msg_check.h, plus the checks that need the arm: joint limits of a joint
 * target, absurd magnitudes), put through the contract's sequence rules
 * (lcmtypes/README.md) and only then applied. A rejected message is counted
 * per reason and changes nothing else: no mode change, the last valid target
 * stays. Handlers run on the tick thread (inside lcm_handle), so the state
 * they touch needs no lock.
 *
 * Outputs are encoded into buffers owned by the daemon struct and sent with
 * lcm_publish (lcm-gen's _publish mallocs on every call). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "daemon.h"
#include "msg_decode.h"

/* Magnitudes no arm reaches: a message carrying them is dropped (RANGE)
 * rather than faulting the arm (a state past the joint limits by a little
 * is a real fault; 1e3 rad is a corrupted message). */
#define ABSURD_Q      1e3     /* rad or m */
#define ABSURD_DQ     1e4     /* rad/s */
#define ABSURD_POS    1e2     /* m */
#define ABSURD_VEL    1e3     /* m/s, rad/s */
#define ABSURD_GAIN   1e7

void armctld_io_reject(armctld *d, int channel, int reason)
{
    if (reason <= 0 || reason >= ARMCTL_MSG_NREASONS)
        reason = ARMCTL_MSG_INVALID;
    d->rejected[reason]++;
    d->last_reject_reason = reason;
    d->last_reject_channel = channel;
}

static int over(const double *a, int n, double lim)
{
    for (int i = 0; i < n; i++)
        if (fabs(a[i]) > lim)
            return 1;
    return 0;
}

/* Client rule: a seq not above the last accepted on the channel is old. */
static int client_order_ok(int64_t seq, int64_t last)
{
    return last < 0 || seq > last;
}

/* With a key, a message is authenticated before anything else reads it
 * (the MAC covers the whole buffer): 1 = go on, 0 = rejected (AUTH). */
static int authentic(armctld *d, const lcm_recv_buf_t *rb, const char *ch, int channel)
{
    int reason = 0;
    if (armctl_auth_verify(&d->auth, ch, rb->data, rb->data_size, armctl_auth_now_us(), &reason)) {
        armctld_io_reject(d, channel, reason);
        return 0;
    }
    return 1;
}

/* Sign buf (a no-op without a key) and publish it. */
static void publish(armctld *d, const char *ch, unsigned char *buf, int len)
{
    if (len <= 0 || armctl_auth_sign(&d->auth, ch, buf, (size_t)len, armctl_auth_now_us()))
        return;
    lcm_publish(d->lc, ch, buf, (unsigned)len);
}

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    armctld *d = user;
    armlcm_state_t s;
    int reason = 0;
    int64_t wall = armctld_wall_us();
    if (!authentic(d, rb, ch, ARMLCM_STATUS_T_CHANNEL_STATE))
        return;
    if (armctl_msg_decode_state(rb->data, rb->data_size, &s, &reason) ||
        armctl_msg_check_state(&s, d->n, &reason)) {
        armctld_io_reject(d, ARMLCM_STATUS_T_CHANNEL_STATE, reason);
        return;
    }
    if (over(s.q, d->n, ABSURD_Q) || over(s.dq, d->n, ABSURD_DQ)) {
        armctld_io_reject(d, ARMLCM_STATUS_T_CHANNEL_STATE, ARMCTL_MSG_RANGE);
        return;
    }
    if (d->have_state) {
        const armlcm_state_t *o = &d->state;
        if (s.seq == o->seq && s.utime == o->utime) {
            /* a duplicate: lockstep re-publish (answer again), realtime ignore */
            if (d->cfg.lockstep)
                d->dup_pending = 1;
            return;
        }
        if (s.seq <= o->seq || s.utime < o->utime) {
            /* a new driver session, only after the stale timeout of silence */
            if (wall - d->state_last_accept_us < d->stale_us) {
                armctld_io_reject(d, ARMLCM_STATUS_T_CHANNEL_STATE, ARMCTL_MSG_ORDER);
                return;
            }
        }
    }
    d->state = s;
    d->have_state = 1;
    d->state_new = 1;
    d->dup_pending = 0;
    d->state_recv_us = d->state_last_accept_us = wall;
}

/* Control-clock time for messages applied outside a tick. */
static int64_t control_now(const armctld *d)
{
    return d->cfg.lockstep ? (d->have_state ? d->state.utime : 0) : armctld_wall_us();
}

static void after_target(armctld *d)
{
    if (d->mode == ARMLCM_STATUS_T_MODE_IDLE)
        armctld_safety_set_mode(d, ARMLCM_STATUS_T_MODE_RUNNING, control_now(d), armctld_wall_us());
}

static void on_target(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    armctld *d = user;
    armlcm_target_t t;
    int reason = 0;
    if (!authentic(d, rb, ch, ARMLCM_STATUS_T_CHANNEL_TARGET))
        return;
    if (armctl_msg_decode_target(rb->data, rb->data_size, &t, &reason) ||
        armctl_msg_check_target(&t, d->n, d->m->nframes, &reason))
        goto reject;
    reason = ARMCTL_MSG_RANGE;
    if (t.kind == ARMLCM_TARGET_T_KIND_TASK &&
        (over(t.position, 3, ABSURD_POS) || over(t.offset, 3, ABSURD_POS) ||
         over(t.velocity, 6, ABSURD_VEL)))
        goto reject;
    if (t.kind == ARMLCM_TARGET_T_KIND_JOINT) {
        for (int i = 0; i < d->n; i++)
            if ((d->m->joint_limited[i] && (t.q[i] < d->m->q_min[i] || t.q[i] > d->m->q_max[i])) ||
                fabs(t.q[i]) > ABSURD_Q || fabs(t.dq[i]) > ABSURD_DQ)
                goto reject;
    }
    reason = ARMCTL_MSG_ORDER;
    if (!client_order_ok(t.seq, d->target_seq))
        goto reject;
    if (armctld_ctrl_set_target(d, &t, &reason))
        goto reject;
    d->target_seq = t.seq;
    after_target(d);
    return;
reject:
    armctld_io_reject(d, ARMLCM_STATUS_T_CHANNEL_TARGET, reason);
}

static void on_path(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    armctld *d = user;
    armlcm_path_request_t p;
    int reason = 0;
    if (!authentic(d, rb, ch, ARMLCM_STATUS_T_CHANNEL_PATH))
        return;
    if (armctl_msg_decode_path_request(rb->data, rb->data_size, &p, &reason) ||
        armctl_msg_check_path_request(&p, d->m->nframes, &reason))
        goto reject;
    reason = ARMCTL_MSG_RANGE;
    if (over(p.start_position, 3, ABSURD_POS) || over(p.target_position, 3, ABSURD_POS) ||
        over(p.offset, 3, ABSURD_POS) || p.max_velocity > ABSURD_VEL)
        goto reject;
    reason = ARMCTL_MSG_ORDER;
    if (!client_order_ok(p.seq, d->path_seq))
        goto reject;
    if (armctld_ctrl_set_path(d, &p, control_now(d), &reason))
        goto reject;
    d->path_seq = p.seq;
    after_target(d);
    return;
reject:
    armctld_io_reject(d, ARMLCM_STATUS_T_CHANNEL_PATH, reason);
}

static void on_gains(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    armctld *d = user;
    armlcm_gains_t g, old = d->gains;
    int reason = 0;
    double all[11];
    if (!authentic(d, rb, ch, ARMLCM_STATUS_T_CHANNEL_GAINS))
        return;
    if (armctl_msg_decode_gains(rb->data, rb->data_size, &g, &reason) ||
        armctl_msg_check_gains(&g, d->n, &reason))
        goto reject;
    all[0] = g.kp; all[1] = g.ko; all[2] = g.kv; all[3] = g.ki; all[4] = g.null_damping_kv;
    all[5] = g.null_rest_kp; all[6] = g.null_rest_kv; all[7] = g.joint_kp; all[8] = g.joint_kv;
    all[9] = g.sliding_kd; all[10] = g.sliding_lambda;
    reason = ARMCTL_MSG_RANGE;
    if (over(all, 11, ABSURD_GAIN) || over(g.rest_q, d->n, ABSURD_Q))
        goto reject;
    reason = ARMCTL_MSG_ORDER;
    if (!client_order_ok(g.seq, d->gains_seq))
        goto reject;
    if (armctld_ctrl_set_gains(d, &g)) {
        armctld_ctrl_set_gains(d, &old);   /* the core refused them: keep the old set */
        reason = ARMCTL_MSG_INVALID;
        goto reject;
    }
    d->gains_seq = g.seq;
    d->info_dirty = 1;
    return;
reject:
    armctld_io_reject(d, ARMLCM_STATUS_T_CHANNEL_GAINS, reason);
}

static void on_control(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    armctld *d = user;
    armlcm_control_t c;
    int reason = 0;
    if (!authentic(d, rb, ch, ARMLCM_STATUS_T_CHANNEL_CONTROL))
        return;
    if (armctl_msg_decode_control(rb->data, rb->data_size, &c, &reason) ||
        armctl_msg_check_control(&c, &reason))
        goto reject;
    reason = ARMCTL_MSG_ORDER;
    if (!client_order_ok(c.seq, d->control_seq))
        goto reject;
    if (armctld_safety_control(d, &c, control_now(d), armctld_wall_us(), &reason))
        goto reject;
    d->control_seq = c.seq;
    d->status_now = 1;   /* every request is acknowledged through STATUS */
    return;
reject:
    armctld_io_reject(d, ARMLCM_STATUS_T_CHANNEL_CONTROL, reason);
}

static void on_obstacles(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    armctld *d = user;
    armlcm_obstacles_t o;
    int reason = 0;
    if (!authentic(d, rb, ch, ARMLCM_STATUS_T_CHANNEL_OBSTACLES))
        return;
    if (armctl_msg_decode_obstacles(rb->data, rb->data_size, &o, &reason) ||
        armctl_msg_check_obstacles(&o, &reason))
        goto reject;
    reason = ARMCTL_MSG_RANGE;
    for (int i = 0; i < o.n; i++)
        if (over(o.center[i], 3, ABSURD_POS) || o.radius[i] > ABSURD_POS)
            goto reject;
    reason = ARMCTL_MSG_ORDER;
    if (!client_order_ok(o.seq, d->obstacles_seq))
        goto reject;
    reason = ARMCTL_MSG_INVALID;
    if (armctld_ctrl_set_obstacles(d, &o))
        goto reject;
    d->obstacles = o;
    d->obstacles_seq = o.seq;
    d->info_dirty = 1;
    return;
reject:
    armctld_io_reject(d, ARMLCM_STATUS_T_CHANNEL_OBSTACLES, reason);
}

int armctld_io_open(armctld *d, char *err, size_t errlen)
{
    const char *url = d->cfg.lcm_url[0] ? d->cfg.lcm_url : getenv("LCM_DEFAULT_URL");
    const char *p = d->cfg.prefix;
    snprintf(d->ch_state, sizeof d->ch_state, "%s_STATE", p);
    snprintf(d->ch_command, sizeof d->ch_command, "%s_COMMAND", p);
    snprintf(d->ch_target, sizeof d->ch_target, "%s_TARGET", p);
    snprintf(d->ch_path, sizeof d->ch_path, "%s_PATH", p);
    snprintf(d->ch_gains, sizeof d->ch_gains, "%s_GAINS", p);
    snprintf(d->ch_control, sizeof d->ch_control, "%s_CONTROL", p);
    snprintf(d->ch_obstacles, sizeof d->ch_obstacles, "%s_OBSTACLES", p);
    snprintf(d->ch_status, sizeof d->ch_status, "%s_STATUS", p);
    snprintf(d->ch_info, sizeof d->ch_info, "%s_INFO", p);
    armctl_auth_off(&d->auth);
    if (d->cfg.key_file[0]) {
        int rc = armctl_auth_load_key(&d->auth, d->cfg.key_file, err, errlen);
        if (rc != ARMCTL_OK)
            return rc;
    }
    /* lcm_create runs udpm's self-test: before the first tick, on purpose */
    d->lc = lcm_create(url);
    if (!d->lc) {
        snprintf(err, errlen, "lcm_create(%s) failed", url ? url : "(LCM's default)");
        return ARMCTL_EIO;
    }
    if (!lcm_subscribe(d->lc, d->ch_state, on_state, d) ||
        !lcm_subscribe(d->lc, d->ch_target, on_target, d) ||
        !lcm_subscribe(d->lc, d->ch_path, on_path, d) ||
        !lcm_subscribe(d->lc, d->ch_gains, on_gains, d) ||
        !lcm_subscribe(d->lc, d->ch_control, on_control, d) ||
        !lcm_subscribe(d->lc, d->ch_obstacles, on_obstacles, d)) {
        snprintf(err, errlen, "lcm_subscribe failed");
        return ARMCTL_EIO;
    }
    d->target_seq = d->path_seq = d->gains_seq = d->control_seq = d->obstacles_seq = -1;
    d->obstacles.seq = -1;
    return ARMCTL_OK;
}

void armctld_io_close(armctld *d)
{
    if (d->lc)
        lcm_destroy(d->lc);
    d->lc = NULL;
}

void armctld_io_publish_command(armctld *d, int mode, const double tau[], int64_t utime)
{
    armlcm_command_t c;
    memset(&c, 0, sizeof c);
    c.utime = utime;
    c.seq = d->cmd_seq++;
    c.state_seq = d->have_state ? d->state.seq : -1;
    c.state_utime = d->have_state ? d->state.utime : -1;
    c.mode = (int8_t)mode;
    c.n = (int8_t)d->n;
    if (mode == ARMLCM_COMMAND_T_MODE_TORQUE)
        memcpy(c.tau, tau, sizeof(double) * (size_t)d->n);
    d->cmd_len = armlcm_command_t_encode(d->cmd_buf, 0, (int)sizeof d->cmd_buf, &c);
    publish(d, d->ch_command, d->cmd_buf, d->cmd_len);
    d->cmd_state_seq = c.state_seq;
    d->cmd_state_utime = c.state_utime;
}

void armctld_io_republish_command(armctld *d)
{
    publish(d, d->ch_command, d->cmd_buf, d->cmd_len);   /* re-signed: a new counter */
}

/* Median of the window's values (copied to scratch: nothing allocated). */
static double median(armctld_stats *st, const double *v)
{
    int n = st->n, k = n / 2, lo = 0, hi = n - 1;
    double *a = st->scratch;
    if (n == 0)
        return 0;
    memcpy(a, v, sizeof(double) * (size_t)n);
    /* quickselect */
    while (lo < hi) {
        double pivot = a[(lo + hi) / 2];
        int i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot) i++;
            while (a[j] > pivot) j--;
            if (i <= j) {
                double t = a[i]; a[i] = a[j]; a[j] = t;
                i++; j--;
            }
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else break;
    }
    return a[k];
}

static double vmax(const double *v, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        if (v[i] > m)
            m = v[i];
    return m;
}

static double vmean(const double *v, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += v[i];
    return n ? s / n : 0;
}

void armctld_io_publish_status(armctld *d, int64_t now_us, int64_t wall_us)
{
    armlcm_status_t s;
    armctld_stats *st = &d->stats;
    int len;
    memset(&s, 0, sizeof s);
    s.utime = now_us;
    s.seq = d->status_seq++;
    s.mode = (int8_t)d->mode;
    s.prev_mode = (int8_t)d->prev_mode;
    s.controller = (int8_t)d->controller;
    s.fault = d->fault;
    s.fault_status = d->fault_status;
    s.transition_tick = d->transition_tick;
    s.transition_utime = d->transition_utime;
    s.transition_state_age_us = d->transition_state_age_us;
    s.state_seq = d->have_state ? d->state.seq : -1;
    s.state_utime = d->have_state ? d->state.utime : -1;
    s.state_age_us = d->have_state ? wall_us - d->state_recv_us : -1;
    s.target_seq = d->target_seq;
    s.path_seq = d->path_seq;
    s.gains_seq = d->gains_seq;
    s.control_seq = d->control_seq;
    s.path_step = d->path_active >= 0 ? d->path_step : 0;
    s.path_steps = d->path_active >= 0 ? d->path_steps : 0;
    s.error_pos = d->error_pos;
    s.error_orient = d->error_orient;
    s.error_joint = d->error_joint;
    memcpy(s.x, d->x, sizeof s.x);
    s.ee_speed = d->ee_speed;
    s.ticks = d->ticks;
    s.overruns = d->overruns;
    s.period_us = (double)d->period_us;
    s.period_mean_us = st->n ? vmean(st->period_us, st->n) : (double)d->period_us;
    s.compute_median_us = median(st, st->compute_us);
    s.compute_max_us = vmax(st->compute_us, st->n);
    s.jitter_median_us = median(st, st->jitter_us);
    s.jitter_max_us = vmax(st->jitter_us, st->n);
    s.stats_window_ticks = st->n;
    s.rejected_size = d->rejected[ARMCTL_MSG_SIZE];
    s.rejected_fingerprint = d->rejected[ARMCTL_MSG_FINGERPRINT];
    s.rejected_joint_count = d->rejected[ARMCTL_MSG_JOINT_COUNT];
    s.rejected_nonfinite = d->rejected[ARMCTL_MSG_NONFINITE];
    s.rejected_range = d->rejected[ARMCTL_MSG_RANGE];
    s.rejected_stale = d->rejected[ARMCTL_MSG_STALE];
    s.rejected_invalid = d->rejected[ARMCTL_MSG_INVALID];
    s.rejected_order = d->rejected[ARMCTL_MSG_ORDER];
    s.rejected_auth = d->rejected[ARMCTL_MSG_AUTH];
    s.last_reject_reason = (int8_t)d->last_reject_reason;
    s.last_reject_channel = (int8_t)d->last_reject_channel;
    len = armlcm_status_t_encode(d->status_buf, 0, (int)sizeof d->status_buf, &s);
    publish(d, d->ch_status, d->status_buf, len);
    d->last_status_us = now_us;
    d->status_now = 0;
}

void armctld_io_publish_info(armctld *d, int64_t now_us)
{
    char empty[1] = "";   /* unused name slots */
    const armctl_model *m = d->m;
    armlcm_arm_info_t a;
    int len, nf = m->nframes < ARMLCM_ARM_INFO_T_MAX_FRAMES ? m->nframes : ARMLCM_ARM_INFO_T_MAX_FRAMES;
    memset(&a, 0, sizeof a);
    a.utime = now_us;
    a.seq = d->info_seq++;
    /* lcm-gen's char * fields; encoding only reads them */
    a.arm_name = (char *)m->name;
    a.model_path = (char *)m->source;
    a.model_hash = (char *)m->source_hash;
    a.ndof = (int8_t)d->n;
    for (int i = 0; i < ARMLCM_ARM_INFO_T_NMAX; i++) {
        a.joint_names[i] = i < d->n ? (char *)m->joint_names[i] : empty;
        if (i < d->n) {
            a.limited[i] = m->joint_limited[i] ? 1 : 0;
            a.q_min[i] = m->q_min[i];
            a.q_max[i] = m->q_max[i];
            a.tau_max[i] = d->tau_max[i];
            a.q_rest[i] = m->q_rest[i];
            a.tau_rate_max[i] = d->cfg.tau_rate_max;
        }
    }
    a.nframes = nf;
    for (int f = 0; f < ARMLCM_ARM_INFO_T_MAX_FRAMES; f++)
        a.frame_names[f] = f < nf ? (char *)m->frame_names[f] : empty;
    a.ee_frame = m->ee_frame;
    a.clock = d->cfg.lockstep ? ARMLCM_DRIVER_STATUS_T_CLOCK_LOCKSTEP : ARMLCM_DRIVER_STATUS_T_CLOCK_REALTIME;
    a.rate_hz = d->cfg.rate_hz;
    a.controller = (int8_t)d->controller;
    a.mode = (int8_t)d->mode;
    a.stale_timeout_us = d->stale_us;
    a.recovery_ticks = d->cfg.recovery_ticks;
    a.ramp_ticks = d->cfg.ramp_ticks;
    a.gains = d->gains;
    a.gains.seq = d->gains_seq;
    a.obstacles = d->obstacles;
    a.obstacles.seq = d->obstacles_seq;
    /* the nested copies are not messages: do not re-publish the MACs they arrived with */
    a.gains.auth_sender = a.gains.auth_counter = a.obstacles.auth_sender = a.obstacles.auth_counter = 0;
    memset(a.gains.mac, 0, sizeof a.gains.mac);
    memset(a.obstacles.mac, 0, sizeof a.obstacles.mac);
    len = armlcm_arm_info_t_encode(d->info_buf, 0, (int)d->info_cap, &a);
    if (len > 0)
        lcm_publish(d->lc, d->ch_info, d->info_buf, (unsigned)len);
    d->last_info_us = now_us;
    d->info_dirty = 0;
}
