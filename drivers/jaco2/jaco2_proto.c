/* jaco2_proto: packet building and reply sorting (see jaco2_proto.h). */
#include <math.h>
#include <string.h>
#include "jaco2_proto.h"

static const unsigned j2_kp[J2_NJOINTS] = J2_TORQUE_KP;
static const unsigned j2_damping[J2_NJOINTS] = J2_TORQUE_DAMPING;
static const double j2_max_torque[J2_NJOINTS] = J2_MAX_TORQUE;

void j2_set_u(j2_msg *m, int k, uint32_t v)
{
    uint8_t *p = m->data + 4 * k;
    p[0] = (uint8_t)(v & 0xff);
    p[1] = (uint8_t)((v >> 8) & 0xff);
    p[2] = (uint8_t)((v >> 16) & 0xff);
    p[3] = (uint8_t)((v >> 24) & 0xff);
}

void j2_set_f(j2_msg *m, int k, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);   /* IEEE binary32 on every supported host */
    j2_set_u(m, k, u);
}

uint32_t j2_get_u(const j2_msg *m, int k)
{
    const uint8_t *p = m->data + 4 * k;
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

float j2_get_f(const j2_msg *m, int k)
{
    uint32_t u = j2_get_u(m, k);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

unsigned j2_command(const j2_msg *m)
{
    uint8_t c[2];
    memcpy(c, &m->command, 2);
    return (unsigned)c[0] | (unsigned)c[1] << 8;
}

/* Header of a message to addr; payload zeroed. The command is stored so its
 * two bytes are little-endian whatever the host. */
static void head(j2_msg *m, unsigned command, uint8_t addr)
{
    uint8_t c[2];
    memset(m, 0, sizeof *m);
    c[0] = (uint8_t)(command & 0xff);
    c[1] = (uint8_t)(command >> 8);
    memcpy(&m->command, c, 2);
    m->source = J2_SOURCE_ADDRESS;
    m->dest = addr;
}

static void all_joints(j2_msg out[J2_NJOINTS], unsigned command)
{
    for (int i = 0; i < J2_NJOINTS; i++)
        head(&out[i], command, (uint8_t)(J2_ADDR_JOINT0 + i));
}

static void four_floats(j2_msg out[J2_NJOINTS], unsigned command, float a, float b, float c, float d)
{
    all_joints(out, command);
    for (int i = 0; i < J2_NJOINTS; i++) {
        j2_set_f(&out[i], 0, a);
        j2_set_f(&out[i], 1, b);
        j2_set_f(&out[i], 2, c);
        j2_set_f(&out[i], 3, d);
    }
}

void j2_build_get_position(j2_msg out[J2_NJOINTS])
{
    all_joints(out, J2_GET_ACTUAL_POSITION);
}

void j2_build_switch_mode(j2_msg out[J2_NJOINTS], uint32_t mode)
{
    all_joints(out, J2_SWITCH_CONTROL_MODE);
    for (int i = 0; i < J2_NJOINTS; i++)
        j2_set_u(&out[i], 0, mode);
}

void j2_build_feedforward(j2_msg out[J2_NJOINTS])
{
    four_floats(out, J2_TORQUE_CONFIG_FEEDFORWARD, J2_FF_VELOCITY_UNDER_GAIN, J2_FF_CURRENT_VOLTAGE,
                J2_FF_STATIC_FRICTION, J2_FF_MAX_STATIC_FRICTION);
}

void j2_build_params1(j2_msg out[J2_NJOINTS])
{
    four_floats(out, J2_TORQUE_CONFIG_PARAMS_1, J2_P1_VELOCITY_SAFETY_FILTER, J2_P1_FEEDFORWARD_FILTER,
                J2_P1_INACTIVITY_TIME, J2_P1_ERROR_RESEND_TIME);
}

void j2_build_params2(j2_msg out[J2_NJOINTS])
{
    four_floats(out, J2_TORQUE_CONFIG_PARAMS_2, J2_P2_SWITCH_THRESHOLD, J2_P2_POSITION_LIMIT_DISTANCE,
                J2_P2_ERROR_DEADBAND, J2_P2_TORQUE_BRAKE);
}

void j2_build_control_limits(j2_msg out[J2_NJOINTS])
{
    four_floats(out, J2_TORQUE_CONTROL_LIMITS, J2_LIM_CONTROL_GAIN_MAX, J2_LIM_TORQUE_ERROR_RATE,
                0.0f, 0.0f);
}

void j2_build_torque_safety(j2_msg out[J2_NJOINTS])
{
    all_joints(out, J2_TORQUE_CONFIG_SAFETY);
    for (int i = 0; i < J2_NJOINTS; i++) {
        j2_set_f(&out[i], 0, (float)j2_max_torque[i]);
        j2_set_f(&out[i], 1, J2_SPEED_SAFETY_FACTOR);
    }
}

void j2_build_position_torque(j2_msg out[J2_NJOINTS], const float pos_deg[J2_NJOINTS],
                              const float tau[J2_NJOINTS])
{
    all_joints(out, J2_POSITION_AND_TORQUE);
    for (int i = 0; i < J2_NJOINTS; i++) {
        j2_set_f(&out[i], 0, pos_deg[i]);
        j2_set_u(&out[i], 1, 0);
        j2_set_f(&out[i], 2, tau[i]);
        j2_set_u(&out[i], 3, (uint32_t)j2_kp[i] << 16 | J2_TORQUE_CONTROL_MODE << 8 | j2_damping[i]);
    }
}

void j2_build_position(j2_msg out[J2_NJOINTS], const float target_deg[J2_NJOINTS])
{
    all_joints(out, J2_POSITION_COMMAND);
    for (int i = 0; i < J2_NJOINTS; i++) {
        j2_set_f(&out[i], 0, target_deg[i]);
        j2_set_f(&out[i], 1, target_deg[i]);
    }
}

void j2_build_finger_position(j2_msg *out, int finger, float target)
{
    head(out, J2_POSITION_COMMAND, (uint8_t)(J2_ADDR_FINGER0 + finger));
    j2_set_f(out, 0, target);
    j2_set_f(out, 1, target);
}

void j2_build_finger_get_position(j2_msg *out, int finger)
{
    head(out, J2_GET_ACTUAL_POSITION, (uint8_t)(J2_ADDR_FINGER0 + finger));
}

void j2_build_clear_error(j2_msg *out, uint8_t addr, uint32_t flags)
{
    head(out, J2_CLEAR_ERROR_FLAG, addr);
    j2_set_u(out, 1, flags);
}

void j2_clamp_torque(const double tau[J2_NJOINTS], float out[J2_NJOINTS], int *nclamped)
{
    int n = 0;
    for (int i = 0; i < J2_NJOINTS; i++) {
        double t = tau[i], lim = j2_max_torque[i];
        if (!isfinite(t)) {
            t = 0;
            n++;
        } else if (t > lim) {
            t = lim;
            n++;
        } else if (t < -lim) {
            t = -lim;
            n++;
        }
        out[i] = (float)t;
    }
    if (nclamped)
        *nclamped = n;
}

static int plausible(const j2_msg *m)
{
    float p = j2_get_f(m, 1), v = j2_get_f(m, 2), t = j2_get_f(m, 3);
    return isfinite(p) && isfinite(v) && isfinite(t) && fabsf(p) <= J2_MAX_ABS_DEG &&
           fabsf(v) <= J2_MAX_ABS_DEG_S && fabsf(t) <= J2_MAX_ABS_TORQUE;
}

/* Codes whose words 1..3 are position / velocity / torque. */
static int is_feedback(unsigned c)
{
    return c == J2_SEND_ACTUAL_POSITION || c == J2_POSITION_AND_CURRENT || c == J2_SEND_ALL_VALUES_1;
}

static void take(j2_joint_reply *r, const j2_msg *m, j2_replies *out)
{
    if (r->got) {
        out->duplicate++;
        return;
    }
    r->got = 1;
    r->word0 = j2_get_u(m, 0);
    if (is_feedback(j2_command(m))) {
        r->feedback = 1;
        r->pos_deg = j2_get_f(m, 1);
        r->vel_deg_s = j2_get_f(m, 2);
        r->torque_wire = j2_get_f(m, 3);
    }
}

void j2_sort_replies(const j2_msg *in, int n, unsigned awaited, unsigned finger_awaited,
                     unsigned ask_mask, j2_replies *out)
{
    memset(out, 0, sizeof *out);
    for (int k = 0; k < n; k++) {
        const j2_msg *m = &in[k];
        unsigned c = j2_command(m);
        int a = m->source;
        int joint = a >= J2_ADDR_JOINT0 && a < J2_ADDR_JOINT0 + J2_NJOINTS;
        int finger = a >= J2_ADDR_FINGER0 && a < J2_ADDR_FINGER0 + J2_NFINGERS;
        if (!joint && !finger) {
            out->unknown_addr++;
            continue;
        }
        if (c == J2_REPORT_ERROR) {
            if (out->nerrors < J2_MAX_ERR_REPORTS) {
                j2_error_report *e = &out->errors[out->nerrors];
                e->addr = (uint8_t)a;
                e->flags = j2_get_u(m, 0);
                e->code = j2_get_u(m, 1);
            }
            out->nerrors++;
            continue;
        }
        if (is_feedback(c) && !plausible(m)) {
            out->invalid++;
            continue;
        }
        if (joint && c == awaited)
            take(&out->joint[a - J2_ADDR_JOINT0], m, out);
        else if (finger && finger_awaited && c == finger_awaited)
            take(&out->finger[a - J2_ADDR_FINGER0], m, out);
        else
            out->other++;
    }
    for (int i = 0; i < J2_NJOINTS; i++)
        if ((ask_mask >> i & 1u) && !out->joint[i].got)
            out->missing++;
    for (int k = 0; k < J2_NFINGERS; k++)
        if ((ask_mask >> (J2_NJOINTS + k) & 1u) && !out->finger[k].got)
            out->missing++;
}

double j2_q_from_deg(double deg)
{
    double q = fmod(deg / J2_DEG_PER_RAD, 2.0 * J2_PI);
    if (q < 0)
        q += 2.0 * J2_PI;
    if (q >= 2.0 * J2_PI)   /* -tiny + 2 pi rounds up to 2 pi */
        q = 0.0;
    return q;
}

double j2_dq_from_deg_s(double deg_s)
{
    return deg_s / J2_DEG_PER_RAD;
}

double j2_tau_from_wire(double torque_wire)
{
    return -torque_wire;
}
