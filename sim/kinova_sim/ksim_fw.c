/* ksim_fw: the actuators' firmware model (see ksim_fw.h). */
#include <math.h>
#include <string.h>
#include "ksim_fw.h"

/* Position loop: kp N.m/deg-equivalent expressed per rad, critically damped
 * for the arm's own inertia at rest (jaco2.xml M diagonal ~ 1.3 .. 0.03). */
static const double kp_rad[KSIM_NJ] = { 300, 300, 300, 100, 100, 30 };
static const double inertia[KSIM_NJ] = { 1.3, 1.1, 0.9, 0.4, 0.2, 0.03 };
#define DEG (180.0 / 3.14159265358979323846)

static void event(ksim_fw *f, int64_t t, int joint, int kind, double a, double b)
{
    ksim_event *e;
    if (f->nev >= KSIM_MAX_EVENTS)
        return;
    e = &f->ev[f->nev++];
    e->t_us = t;
    e->joint = joint;
    e->kind = kind;
    e->a = a;
    e->b = b;
    e->last_torque_us = f->j[joint < KSIM_NJ && joint >= 0 ? joint : 0].last_torque_us;
}

void ksim_fw_init(ksim_fw *f, const ksim_meas *m)
{
    memset(f, 0, sizeof *f);
    for (int i = 0; i < KSIM_NJ; i++) {
        ksim_joint *j = &f->j[i];
        j->mode = KSIM_MODE_POSITION;
        j->target_deg = m->pos_deg[i];
        j->last_torque_us = -1;
        j->valid_us = -1;
        j->kp = kp_rad[i];
        j->kd = 2.0 * sqrt(kp_rad[i] * inertia[i]);
    }
    for (int k = 0; k < KSIM_NF; k++)
        f->finger_target_deg[k] = m->finger_deg[k];
}

static void reply(RS485_Message *o, unsigned cmd, int addr)
{
    memset(o, 0, sizeof *o);
    o->Command = (short)cmd;
    o->SourceAddress = (unsigned char)addr;
    o->DestinationAddress = 0x00;
}

static void feedback(const ksim_fw *f, RS485_Message *o, unsigned cmd, int i, const ksim_meas *m)
{
    reply(o, cmd, 0x10 + i);
    o->u.DataFloat[0] = 0.0f;   /* current, not modelled */
    o->u.DataFloat[1] = (float)m->pos_deg[i];
    o->u.DataFloat[2] = (float)m->vel_deg_s[i];
    o->u.DataFloat[3] = (float)(f->sign_flip ? m->torque[i] : -m->torque[i]);
}

static void to_position(ksim_fw *f, int i, const ksim_meas *m, int64_t now)
{
    ksim_joint *j = &f->j[i];
    if (j->mode == KSIM_MODE_TORQUE)
        event(f, now, i, KSIM_EV_POSITION_MODE, m->pos_deg[i], 0);
    j->mode = KSIM_MODE_POSITION;
    j->target_deg = m->pos_deg[i];
    j->cfg = 0;                 /* torque mode needs the whole init again */
}

void ksim_fw_raise(ksim_fw *f, int joint, uint32_t code, int64_t now_us)
{
    if (joint < 0 || joint >= KSIM_NJ)
        return;
    f->j[joint].err_code = code;
    f->j[joint].err_flags = 1u << code;
    event(f, now_us, joint, KSIM_EV_ERROR_RAISED, code, 0);
}

static int handle_finger(ksim_fw *f, const RS485_Message *in, const ksim_meas *m, RS485_Message out[3])
{
    int k = in->DestinationAddress - 0x16;
    unsigned c = (unsigned)(unsigned short)in->Command;
    if (c == KSIM_POSITION_COMMAND) {
        f->finger_target_deg[k] = in->u.DataFloat[0];
        reply(&out[0], KSIM_SEND_POSITION_CURRENT, in->DestinationAddress);
    } else if (c == KSIM_GET_ACTUALPOSITION) {
        reply(&out[0], KSIM_SEND_ACTUALPOSITION, in->DestinationAddress);
    } else {
        f->unknown++;
        reply(&out[0], KSIM_NACK, in->DestinationAddress);
        return 1;
    }
    out[0].u.DataFloat[1] = (float)m->finger_deg[k];
    return 1;
}

int ksim_fw_handle(ksim_fw *f, const RS485_Message *in, const ksim_meas *m, int64_t now_us,
                   RS485_Message out[3])
{
    int a = in->DestinationAddress, i = a - 0x10, n = 0;
    unsigned c = (unsigned)(unsigned short)in->Command;
    ksim_joint *j;
    if (a >= 0x16 && a <= 0x18)
        return handle_finger(f, in, m, out);
    if (i < 0 || i >= KSIM_NJ) {
        f->unknown++;
        return 0;               /* nobody at that address */
    }
    j = &f->j[i];
    /* a pending error is reported before the reply (cleared only by 0x0033) */
    if (j->err_code && c != KSIM_CLEAR_FAULT_FLAG) {
        reply(&out[n], KSIM_REPORT_ERROR, a);
        out[n].u.DataLong[0] = j->err_flags;
        out[n].u.DataLong[1] = j->err_code;
        n++;
    }
    switch (c) {
    case KSIM_GET_ACTUALPOSITION:
        feedback(f, &out[n++], KSIM_SEND_ACTUALPOSITION, i, m);
        break;
    case KSIM_POSITION_COMMAND:
        if (j->mode == KSIM_MODE_POSITION)
            j->target_deg = in->u.DataFloat[0];
        feedback(f, &out[n++], KSIM_SEND_POSITION_CURRENT, i, m);
        break;
    case KSIM_POSITION_AND_TORQUE: {
        double t = in->u.DataFloat[2];
        f->torque_packets++;
        j->last_torque_us = now_us;
        j->valid_torque = t;
        j->valid_us = now_us;
        if (j->mode == KSIM_MODE_TORQUE) {
            if (!isfinite(t))
                t = 0;
            if (fabs(t) > j->max_torque) {
                f->over_limit++;
                if (!j->err_code) {
                    j->err_code = KSIM_ERR_TORQUE;
                    j->err_flags = 1u << KSIM_ERR_TORQUE;
                    event(f, now_us, i, KSIM_EV_OVER_LIMIT, t, j->max_torque);
                }
                t = t > 0 ? j->max_torque : -j->max_torque;
            }
            j->cmd_torque = t;
        }
        feedback(f, &out[n++], KSIM_SEND_ALL_VALUES_1, i, m);
        break;
    }
    case KSIM_SWITCH_MODE_REQUEST: {
        unsigned want = in->u.DataLong[0];
        reply(&out[n], KSIM_SWITCH_MODE_REPLY, a);
        if (want == 0) {
            to_position(f, i, m, now_us);
            out[n].u.DataLong[0] = 1;
        } else if (want == 1 && j->mode == KSIM_MODE_TORQUE) {
            out[n].u.DataLong[0] = 257;
        } else if (want == 1) {
            double meas = m->torque[i];
            int ok = j->cfg == KSIM_CFG_ALL && j->valid_us >= 0 &&
                     now_us - j->valid_us <= KSIM_VALIDATION_AGE_US &&
                     fabs(j->valid_torque - meas) <= j->switch_threshold;
            if (ok) {
                j->mode = KSIM_MODE_TORQUE;
                j->cmd_torque = j->valid_torque;
                j->last_torque_us = now_us;
                event(f, now_us, i, KSIM_EV_TORQUE_MODE, j->valid_torque, meas);
                out[n].u.DataLong[0] = 257;
            } else {
                f->refused++;
                event(f, now_us, i, KSIM_EV_REFUSED, j->cfg == KSIM_CFG_ALL ? j->valid_torque : NAN, meas);
                out[n].u.DataLong[0] = 0;
            }
        } else {
            out[n].u.DataLong[0] = 0;
        }
        n++;
        break;
    }
    case KSIM_TORQUE_SAFETY:
    case KSIM_TORQUE_LIMITS:
    case KSIM_TORQUE_FEEDFORWARD:
    case KSIM_TORQUE_PARAMS_1:
    case KSIM_TORQUE_PARAMS_2:
        j->valid_us = -1;       /* the validation must follow the configuration */
        if (c == KSIM_TORQUE_SAFETY) {
            j->max_torque = in->u.DataFloat[0];
            j->cfg |= KSIM_CFG_SAFETY;
        } else if (c == KSIM_TORQUE_LIMITS) {
            j->cfg |= KSIM_CFG_LIM;
        } else if (c == KSIM_TORQUE_FEEDFORWARD) {
            j->cfg |= KSIM_CFG_FF;
        } else if (c == KSIM_TORQUE_PARAMS_1) {
            j->cfg |= KSIM_CFG_P1;
        } else {
            j->switch_threshold = in->u.DataFloat[0];
            j->cfg |= KSIM_CFG_P2;
        }
        reply(&out[n], KSIM_ACK, a);
        out[n++].u.DataLong[0] = c;
        break;
    case KSIM_TORQUE_FILTERS:
    case KSIM_PID_GAINS:
        reply(&out[n], KSIM_ACK, a);
        out[n++].u.DataLong[0] = c;
        break;
    case KSIM_CLEAR_FAULT_FLAG:
        if (j->err_code && (in->u.DataLong[1] & j->err_flags)) {
            event(f, now_us, i, KSIM_EV_ERROR_CLEARED, j->err_code, 0);
            j->err_code = 0;
            j->err_flags = 0;
        }
        reply(&out[n], KSIM_ACK, a);
        out[n++].u.DataLong[0] = c;
        break;
    default:
        f->unknown++;
        reply(&out[n], KSIM_NACK, a);
        out[n++].u.DataLong[0] = c;
        break;
    }
    return n;
}

void ksim_fw_torques(ksim_fw *f, const ksim_meas *m, const double bias[KSIM_NJ],
                     const double max_torque_hw[KSIM_NJ], int64_t now_us, double tau[KSIM_NJ])
{
    for (int i = 0; i < KSIM_NJ; i++) {
        ksim_joint *j = &f->j[i];
        double t, lim = max_torque_hw[i];
        if (j->mode == KSIM_MODE_TORQUE && now_us - j->last_torque_us >= KSIM_TORQUE_TIMEOUT_US) {
            event(f, now_us, i, KSIM_EV_TIMEOUT, m->pos_deg[i], 0);
            to_position(f, i, m, now_us);
        }
        if (j->mode == KSIM_MODE_TORQUE) {
            t = j->cmd_torque;
            if (j->max_torque > 0 && j->max_torque < lim)
                lim = j->max_torque;
        } else {
            t = bias[i] + j->kp * (j->target_deg - m->pos_deg[i]) / DEG - j->kd * m->vel_deg_s[i] / DEG;
        }
        if (t > lim)
            t = lim;
        if (t < -lim)
            t = -lim;
        tau[i] = t;
    }
}
