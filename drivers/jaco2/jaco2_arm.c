/* jaco2_arm: connect, mode switches, the torque-mode init and the control
 * cycle (see jaco2_arm.h). */
#include <stdio.h>
#include <math.h>
#include <string.h>
#include "jaco2_arm.h"

void j2_arm_init(j2_arm *a, j2_bus *bus, const volatile sig_atomic_t *stop)
{
    memset(a, 0, sizeof *a);
    a->bus = bus;
    a->stop = stop;
}

static int stopped(const j2_arm *a)
{
    return a->stop && *a->stop;
}

/* Record error reports and queue their clears (one per address). */
static void handle_errors(j2_arm *a, const j2_replies *r)
{
    int n = r->nerrors < J2_MAX_ERR_REPORTS ? r->nerrors : J2_MAX_ERR_REPORTS;
    for (int k = 0; k < n; k++) {
        const j2_error_report *e = &r->errors[k];
        int dup = 0;
        a->err[a->nerr % J2_ERR_RING] = *e;
        a->err_us[a->nerr % J2_ERR_RING] = j2_now_us();
        a->nerr++;
        for (int j = 0; j < a->nclear; j++)
            dup |= a->clear[j].dest == e->addr;
        if (!dup && a->nclear < J2_NJOINTS + J2_NFINGERS)
            j2_build_clear_error(&a->clear[a->nclear++], e->addr, e->flags);
    }
}

/* The reading of joint i is physically possible (J2_PLAUSIBLE_*): finite, not
 * too fast, and its move since the last accepted reading (wrapped to +-180
 * deg) what the two readings' speeds say. The first only needs finite and slow. */
static int plausible(const j2_arm *a, int i, const j2_joint_reply *j, int64_t now)
{
    double d, dt, want;
    if (!isfinite(j->pos_deg) || !isfinite(j->vel_deg_s) || !isfinite(j->torque_wire) ||
        fabs(j->vel_deg_s) > J2_PLAUSIBLE_SPEED_DEG_S)
        return 0;
    if (!a->have_pos[i])
        return 1;
    dt = (double)(now - a->pos_us[i]) * 1e-6;
    want = 0.5 * ((double)j->vel_deg_s + a->vel_deg_s[i]) * dt;
    d = fmod((double)j->pos_deg - a->pos_deg[i] - want, 360.0);
    if (d > 180.0)
        d -= 360.0;
    else if (d < -180.0)
        d += 360.0;
    return fabs(d) <= J2_PLAUSIBLE_SLACK_DEG + 0.5 * J2_PLAUSIBLE_ACC_DEG_S2 * dt * dt;
}

static void take_joints(j2_arm *a, const j2_replies *r)
{
    int64_t now = j2_now_us();
    for (int i = 0; i < J2_NJOINTS; i++)
        if (r->joint[i].feedback) {   /* switch replies and acks carry no measurement */
            if (!plausible(a, i, &r->joint[i], now)) {
                a->bus->st.invalid++;
                continue;
            }
            a->have_pos[i] = 1;
            a->pos_us[i] = now;
            a->pos_deg[i] = r->joint[i].pos_deg;
            a->vel_deg_s[i] = r->joint[i].vel_deg_s;
            a->torque_wire[i] = r->joint[i].torque_wire;
        }
    for (int k = 0; k < J2_NFINGERS; k++)
        if (r->finger[k].feedback) {
            a->finger_deg[k] = r->finger[k].pos_deg;
            a->have_fingers = 1;
        }
}

/* Which joints lack an awaited reply (or, for the switch, the right value),
 * written as "joint 2 (0x12), joint 4 (0x14)". */
static void name_joints(unsigned missing, char *out, size_t n)
{
    size_t k = 0;
    out[0] = '\0';
    for (int i = 0; i < J2_NJOINTS && k < n; i++)
        if (missing >> i & 1u)
            k += (size_t)snprintf(out + k, n - k, "%sjoint %d (0x%02x)", k ? ", " : "", i,
                                  J2_ADDR_JOINT0 + i);
}

/* Exchange msgs until every joint has answered with `awaited` (and, if
 * want_word0 >= 0, word 0 equal to it) at least once over the tries. */
static int step(j2_arm *a, const char *what, const j2_msg msgs[J2_NJOINTS], unsigned awaited,
                long want_word0, int tries, char *err, size_t errlen)
{
    unsigned ok = 0;
    j2_replies r;
    char who[160];
    for (int t = 0; t < tries && ok != J2_ASK_JOINTS; t++) {
        if (stopped(a)) {
            snprintf(err, errlen, "%s: interrupted", what);
            return J2_ESTOP;
        }
        if (j2_bus_exchange(a->bus, msgs, J2_NJOINTS, awaited, 0, J2_ASK_JOINTS & ~ok, &r) != J2_OK) {
            snprintf(err, errlen, "%s: the bus failed (RS485_Write/Read did not return 1)", what);
            return J2_EIO;
        }
        handle_errors(a, &r);
        take_joints(a, &r);
        for (int i = 0; i < J2_NJOINTS; i++)
            if (r.joint[i].got && (want_word0 < 0 || r.joint[i].word0 == (uint32_t)want_word0))
                ok |= 1u << i;
    }
    if (ok == J2_ASK_JOINTS)
        return J2_OK;
    name_joints(J2_ASK_JOINTS & ~ok, who, sizeof who);
    snprintf(err, errlen, "%s: no %s from %s after %d tries", what,
             want_word0 < 0 ? "answer" : "acknowledgement", who, tries);
    return J2_ENOREPLY;
}

int j2_arm_connect(j2_arm *a, char *err, size_t errlen)
{
    j2_msg m[J2_NJOINTS];
    int rc = j2_bus_connect(a->bus, err, errlen);
    if (rc != J2_OK)
        return rc;
    j2_build_get_position(m);
    rc = step(a, "connect: reading the positions (0x0001)", m, J2_SEND_ACTUAL_POSITION, -1,
              J2_CONNECT_TRIES, err, errlen);
    if (rc == J2_OK)
        a->sample_us = j2_now_us();
    return rc;
}

int j2_arm_position_mode(j2_arm *a, char *err, size_t errlen)
{
    j2_msg m[J2_NJOINTS];
    int rc;
    j2_build_switch_mode(m, J2_MODE_WORD_POSITION);
    rc = step(a, "switch to position mode (0x0203, 0)", m, J2_SWITCH_CONTROL_MODE_REPLY,
              (long)J2_SWITCHED_POSITION, J2_INIT_TRIES, err, errlen);
    if (rc == J2_OK) {
        a->torque_mode = 0;
        a->position_switches++;
    }
    return rc;
}

int j2_arm_torque_init(j2_arm *a, char *err, size_t errlen)
{
    j2_msg m[J2_NJOINTS];
    int rc;
    a->torque_inits++;
    a->torque_mode = 0;
    /* 1. the current position */
    j2_build_get_position(m);
    rc = step(a, "torque init step 1/8 (get position 0x0001)", m, J2_SEND_ACTUAL_POSITION, -1,
              J2_INIT_TRIES, err, errlen);
    /* 2-5. configuration (ASSUMED acknowledged like 0x0208: an answer of any kind) */
    if (rc == J2_OK) {
        j2_build_feedforward(m);
        rc = step(a, "torque init step 2/8 (feed-forward advanced 0x0213)", m, J2_ACK, -1,
                  J2_INIT_TRIES, err, errlen);
    }
    if (rc == J2_OK) {
        j2_build_params1(m);
        rc = step(a, "torque init step 3/8 (control parameters 1 0x0214)", m, J2_ACK, -1,
                  J2_INIT_TRIES, err, errlen);
    }
    if (rc == J2_OK) {
        j2_build_params2(m);
        rc = step(a, "torque init step 4/8 (control parameters 2 0x0215)", m, J2_ACK, -1,
                  J2_INIT_TRIES, err, errlen);
    }
    if (rc == J2_OK) {
        j2_build_control_limits(m);
        rc = step(a, "torque init step 5/8 (control limits 0x0212)", m, J2_ACK, -1,
                  J2_INIT_TRIES, err, errlen);
    }
    /* 6. torque safety limits, acknowledged */
    if (rc == J2_OK) {
        j2_build_torque_safety(m);
        rc = step(a, "torque init step 6/8 (torque safety 0x0208)", m, J2_ACK, -1,
                  J2_INIT_TRIES, err, errlen);
    }
    /* 7 + 8. torque-sensor validation (the current position and the measured
     * torque), then the switch, retried together until all six are in torque */
    if (rc == J2_OK) {
        unsigned ok = 0, last_refused = 0;
        int t;
        for (t = 0; t < J2_INIT_TRIES && ok != J2_ASK_JOINTS; t++) {
            float tau[J2_NJOINTS];
            j2_replies r;
            for (int i = 0; i < J2_NJOINTS; i++)
                tau[i] = (float)j2_tau_from_wire(a->torque_wire[i]);
            j2_build_position_torque(m, a->pos_deg, tau);
            rc = step(a, "torque init step 7/8 (torque validation 0x0200)", m, J2_SEND_ALL_VALUES_1, -1,
                      J2_INIT_TRIES, err, errlen);
            if (rc != J2_OK)
                break;
            j2_build_switch_mode(m, J2_MODE_WORD_TORQUE);
            if (j2_bus_exchange(a->bus, m, J2_NJOINTS, J2_SWITCH_CONTROL_MODE_REPLY, 0,
                                J2_ASK_JOINTS, &r) != J2_OK) {
                snprintf(err, errlen, "torque init step 8/8 (switch 0x0203, 1): the bus failed");
                rc = J2_EIO;
                break;
            }
            handle_errors(a, &r);
            last_refused = 0;
            for (int i = 0; i < J2_NJOINTS; i++) {
                if (r.joint[i].got && r.joint[i].word0 == J2_SWITCHED_TORQUE)
                    ok |= 1u << i;
                else if (r.joint[i].got)
                    last_refused |= 1u << i;
            }
        }
        if (rc == J2_OK && ok != J2_ASK_JOINTS) {
            char who[160];
            name_joints(J2_ASK_JOINTS & ~ok, who, sizeof who);
            snprintf(err, errlen, "torque init step 8/8 (switch to torque 0x0203, 1): %s %s after %d tries "
                     "(a refusal means measured and commanded torque differ)", who,
                     (last_refused & ~ok) ? "refused" : "did not answer", t);
            rc = (last_refused & ~ok) ? J2_EREFUSED : J2_ENOREPLY;
        }
        if (rc == J2_OK)
            a->torque_mode = 1;
    }
    if (rc != J2_OK)
        a->torque_init_failures++;
    return rc;
}

/* Shared by both cycles: joints' msgs + fingers + queued clears, one write. */
static int cycle(j2_arm *a, const j2_msg joints[J2_NJOINTS], unsigned awaited, const j2_msg *finger_msgs,
                 int nfinger)
{
    j2_msg out[12];
    int n = J2_NJOINTS, rc;
    unsigned ask = J2_ASK_JOINTS, fawait = 0;
    j2_replies r;
    memcpy(out, joints, sizeof(j2_msg) * J2_NJOINTS);
    for (int k = 0; k < nfinger && n < 12; k++) {
        out[n++] = finger_msgs[k];
        ask |= 1u << (J2_NJOINTS + finger_msgs[k].dest - J2_ADDR_FINGER0);
        fawait = j2_command(&finger_msgs[k]) == J2_POSITION_COMMAND ? J2_POSITION_AND_CURRENT
                                                                    : J2_SEND_ACTUAL_POSITION;
    }
    for (int k = 0; k < a->nclear && n < 12; k++)
        out[n++] = a->clear[k];
    a->clears_sent += a->nclear;
    a->nclear = 0;
    rc = j2_bus_exchange(a->bus, out, n, awaited, fawait, ask, &r);
    a->cycles++;
    if (rc != J2_OK)
        return rc;
    handle_errors(a, &r);
    take_joints(a, &r);
    a->sample_us = j2_now_us();
    a->stale_run = 0;
    for (int i = 0; i < J2_NJOINTS; i++) {
        a->miss_run[i] = r.joint[i].got ? 0 : a->miss_run[i] + 1;
        if (a->miss_run[i] > a->stale_run)
            a->stale_run = a->miss_run[i];
    }
    if (a->stale_run) {
        a->cycles_incomplete++;
        return 0;
    }
    return 1;
}

int j2_arm_cycle_torque(j2_arm *a, const double tau[J2_NJOINTS], const j2_msg *finger_msgs, int nfinger)
{
    j2_msg m[J2_NJOINTS];
    float t[J2_NJOINTS];
    int nclamped;
    j2_clamp_torque(tau, t, &nclamped);
    a->torques_clamped += nclamped;
    j2_build_position_torque(m, a->pos_deg, t);
    return cycle(a, m, J2_SEND_ALL_VALUES_1, finger_msgs, nfinger);
}

int j2_arm_cycle_position(j2_arm *a, const float target_deg[J2_NJOINTS], const j2_msg *finger_msgs,
                          int nfinger)
{
    j2_msg m[J2_NJOINTS];
    j2_build_position(m, target_deg);
    return cycle(a, m, J2_POSITION_AND_CURRENT, finger_msgs, nfinger);
}
