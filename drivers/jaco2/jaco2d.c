/* jaco2d: the Kinova Jaco2 driver. It drives the arm in torque mode over
 * the vendor's RS-485 layer (Kinova.API.CommLayerUbuntu.so, or the
 * simulated arm's libkinova_sim.so: same ABI), publishes one STATE per bus
 * cycle, applies the newest valid COMMAND, and falls back to the arm's own
 * position mode at the current pose whenever it cannot trust its input.
 * `--help` lists the options. Channels: <P>_STATE, <P>_DRIVER out;
 * <P>_COMMAND, <P>_HAND in (lcmtypes/; rules lcmtypes/README.md).
 *
 * Safety (issue 18):
 *  - every torque is clamped to the torque-safety limits (J2_MAX_TORQUE);
 *  - no COMMAND HOLD / none yet / no valid COMMAND for --watchdog-ms
 *    (default 50, below the actuators' own 200 ms) -> position mode at the
 *    current pose; torque mode comes back only through the full eight-step
 *    init, when TORQUE commands resume (DRIVER mode POSITION meanwhile);
 *  - SIGINT/SIGTERM -> position mode, a final STATE and DRIVER, close;
 *  - with the real library (--sdk) the measured-torque sign is checked in
 *    position mode at three poses against +g(q) before torque mode is
 *    allowed; jaco2d exits (status 3) if it does not match.
 *
 * Realtime only: the arm does not wait, so there is no lockstep clock;
 * armctld in lockstep answers each STATE, and jaco2d applies the newest
 * answer on its next cycle. A cycle: drain LCM (non-blocking), write six
 * packets, wait the bus latency, read the replies, publish; nothing in it
 * allocates or prints (bus counters and actuator errors are summarised at
 * exit, --stats FILE). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/lcm.h>

#include "armlcm_driver_status_t.h"
#include "armlcm_hand_t.h"
#include "armlcm_state_t.h"
#include "armsim_cmd.h"
#include "jaco2.h"
#include "jaco2_arm.h"
#include "msg_check.h"
#include "msg_decode.h"

#define BUFSZ 4096
#define DRIVER_PERIOD_US 100000
#define INIT_RETRY_US 500000     /* a failed torque init is retried after this */

static volatile sig_atomic_t g_stop;
static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

typedef struct options {
    const char *sdk, *sim_sdk, *prefix, *url, *stats, *key;
    double watchdog_ms, home_speed;
    long period_us, latency_us, timeout_us;
    int home, sign_check, quiet;
} options;

enum action { ACT_HOLD, ACT_TORQUE };

typedef struct drv {
    options o;
    j2_bus bus;
    j2_arm arm;
    lcm_t *lc;
    char ch_state[96], ch_command[96], ch_driver[96], ch_hand[96];
    armsim_cmd_gate gate;
    armctl_auth auth;                 /* --key (off without) */
    int64_t watchdog_us;
    int64_t seq, utime, driver_seq, driver_last_us;
    int mode, cause;
    int64_t trips, last_trip_wall, last_trip_utime;
    int64_t aux_applied, aux_rejected, hand_seq;
    float hold_deg[J2_NJOINTS];       /* position-mode target */
    int hand_commanded;
    double hand_target[J2_NFINGERS];  /* rad */
    int64_t next_init_us;
    int incomplete_run;               /* consecutive cycles without all six replies */
    int64_t bus_faults;
    int64_t last_torque_us;           /* when the newest torque packets were written (0: none) */
    int64_t cycles_late, max_late_us; /* cycles that began a period or more after their deadline */
    int64_t states_withheld;          /* cycles without a STATE: a joint silent > J2_MAX_STALE_CYCLES */
    int64_t stall_fallbacks;
    int64_t state_published;
    char last_err[400];
    unsigned char buf[BUFSZ];
} drv;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: jaco2d (--sdk PATH | --sim-sdk PATH) [options]\n"
        "\n"
        "Drive a Kinova Jaco2 in torque mode over RS-485 and exchange STATE / COMMAND over LCM.\n"
        "\n"
        "  --sdk PATH          the vendor library Kinova.API.CommLayerUbuntu.so (real arm);\n"
        "                      default $ARMCTL_KINOVA_SDK. The working directory is never searched.\n"
        "                      With it the measured-torque sign is checked at three poses first.\n"
        "  --sim-sdk PATH      the simulated arm's libkinova_sim.so (sim/kinova_sim; it reads\n"
        "                      $KINOVA_SIM_SOCKET); no sign check unless --sign-check\n"
        "  --prefix P          channels P_STATE, P_COMMAND, P_DRIVER, P_HAND (default JACO2)\n"
        "  --clock realtime    the only clock (the arm does not wait)\n"
        "  --lcm-url URL       LCM provider (default: $LCM_DEFAULT_URL, else LCM's default)\n"
        "  --key FILE          authenticate (lcmtypes/README.md \"Authentication\"): sign STATE,\n"
        "                      drop COMMAND / HAND without a valid MAC (FILE: 32 raw bytes,\n"
        "                      mode 600); only those arriving = no COMMAND (position hold)\n"
        "  --watchdog-ms MS    no valid COMMAND for MS ms -> position mode at the current pose\n"
        "                      (default 50; the actuators' own fallback is at 200)\n"
        "  --period-us US      bus cycle and STATE period (default 2000: 500 Hz)\n"
        "  --latency-us US     wait between writing and reading (default 1250, the reference's)\n"
        "  --reply-timeout-us US  replies later than this after the write are missing (default 1700)\n"
        "  --home              first move to the home pose (the real arm's START_ANGLES) in\n"
        "                      position mode at --home-speed\n"
        "  --home-speed D      deg/s for --home and the sign-check poses (default 20)\n"
        "  --sign-check        run the measured-torque sign check with --sim-sdk too\n"
        "  --stats FILE        write the bus counters and actuator errors as JSON at exit\n"
        "  --quiet             no start/exit lines on stderr\n"
        "  --help              this text\n"
        "\n"
        "SIGINT/SIGTERM: position mode at the current pose, a final STATE and DRIVER, close, exit 0.\n"
        "Exit status: 0 ok, 1 the bus failed, 2 a usage, library or LCM error, 3 the arm refused\n"
        "or failed the init or the sign check.\n");
}

static int num(const char *a, const char *v, double lo, double hi, double *out)
{
    char *e;
    errno = 0;
    *out = strtod(v, &e);
    if (errno || e == v || *e || !(*out >= lo && *out <= hi)) {
        fprintf(stderr, "jaco2d: %s must be a number in [%g, %g], not '%s'\n", a, lo, hi, v);
        return -1;
    }
    return 0;
}

static int parse_args(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    o->watchdog_ms = J2_WATCHDOG_MS;
    o->home_speed = J2_HOME_SPEED_DEG_S;
    o->period_us = J2_PERIOD_US;
    o->latency_us = J2_BUS_LATENCY_US;
    o->timeout_us = J2_REPLY_TIMEOUT_US;
    o->prefix = "JACO2";
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 1;
        }
        if (!strcmp(a, "--home")) { o->home = 1; continue; }
        if (!strcmp(a, "--sign-check")) { o->sign_check = 1; continue; }
        if (!strcmp(a, "--quiet")) { o->quiet = 1; continue; }
        if (!v) {
            fprintf(stderr, "jaco2d: %s needs a value (see --help)\n", a);
            return 2;
        }
        i++;
        if (!strcmp(a, "--sdk")) o->sdk = v;
        else if (!strcmp(a, "--sim-sdk")) o->sim_sdk = v;
        else if (!strcmp(a, "--prefix")) o->prefix = v;
        else if (!strcmp(a, "--lcm-url")) o->url = v;
        else if (!strcmp(a, "--key")) o->key = v;
        else if (!strcmp(a, "--stats")) o->stats = v;
        else if (!strcmp(a, "--clock")) {
            if (strcmp(v, "realtime")) {
                fprintf(stderr, "jaco2d: --clock must be realtime (the arm does not wait for "
                        "commands), not '%s'\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--watchdog-ms")) {
            if (num(a, v, 1, J2_ACTUATOR_TIMEOUT_MS - 20, &o->watchdog_ms)) return 2;
        } else if (!strcmp(a, "--home-speed")) {
            if (num(a, v, 0.1, 180, &o->home_speed)) return 2;
        } else if (!strcmp(a, "--period-us")) {
            if (num(a, v, 500, 100000, &x)) return 2;
            o->period_us = (long)x;
        } else if (!strcmp(a, "--latency-us")) {
            if (num(a, v, 0, 50000, &x)) return 2;
            o->latency_us = (long)x;
        } else if (!strcmp(a, "--reply-timeout-us")) {
            if (num(a, v, 0, 50000, &x)) return 2;
            o->timeout_us = (long)x;
        } else {
            fprintf(stderr, "jaco2d: unknown option '%s' (see --help)\n", a);
            return 2;
        }
    }
    if (!o->sdk && !o->sim_sdk) {
        const char *env = getenv("ARMCTL_KINOVA_SDK");
        if (env && *env)
            o->sdk = env;
    }
    if (o->sdk && o->sim_sdk) {
        fprintf(stderr, "jaco2d: give --sdk or --sim-sdk, not both\n");
        return 2;
    }
    if (!o->sdk && !o->sim_sdk) {
        fprintf(stderr, "jaco2d: no vendor library: give --sdk PATH (Kinova.API.CommLayerUbuntu.so), "
                "--sim-sdk PATH (libkinova_sim.so) or set ARMCTL_KINOVA_SDK; the working directory "
                "is never searched\n");
        return 2;
    }
    if (o->timeout_us < o->latency_us) {
        fprintf(stderr, "jaco2d: --reply-timeout-us (%ld) is below --latency-us (%ld)\n", o->timeout_us,
                o->latency_us);
        return 2;
    }
    if (o->timeout_us + 200 > o->period_us) {
        fprintf(stderr, "jaco2d: --period-us (%ld) leaves no time after the reply timeout (%ld us)\n",
                o->period_us, o->timeout_us);
        return 2;
    }
    return 0;
}

/* ---- publishing ----------------------------------------------------------- */
static void publish_state(drv *d)
{
    armlcm_state_t st;
    int len;
    memset(&st, 0, sizeof st);
    st.utime = d->utime;
    st.seq = d->seq;
    st.n = J2_NJOINTS;
    for (int i = 0; i < J2_NJOINTS; i++) {
        st.q[i] = j2_q_from_deg(d->arm.pos_deg[i]);
        st.dq[i] = j2_dq_from_deg_s(d->arm.vel_deg_s[i]);
        st.tau[i] = j2_tau_from_wire(d->arm.torque_wire[i]);
    }
    st.has_tau = 1;
    len = armlcm_state_t_encode(d->buf, 0, BUFSZ, &st);
    if (len > 0 && armctl_auth_sign(&d->auth, d->ch_state, d->buf, (size_t)len, armctl_auth_now_us()) == ARMCTL_OK)
        lcm_publish(d->lc, d->ch_state, d->buf, (unsigned)len);
    d->state_published++;
}

static void publish_driver(drv *d, int64_t now)
{
    armlcm_driver_status_t m;
    const armsim_cmd_gate *g = &d->gate;
    int len;
    memset(&m, 0, sizeof m);
    m.utime = d->utime > 0 ? d->utime : now;
    m.seq = d->driver_seq++;
    m.clock = ARMLCM_DRIVER_STATUS_T_CLOCK_REALTIME;
    m.n = J2_NJOINTS;
    m.n_hand = J2_NFINGERS;
    m.period_us = d->o.period_us;
    m.watchdog_us = d->watchdog_us;
    m.mode = (int8_t)d->mode;
    m.safe_cause = (int8_t)d->cause;
    m.hand_mode = d->hand_commanded ? ARMLCM_DRIVER_STATUS_T_HAND_COMMANDED : ARMLCM_DRIVER_STATUS_T_HAND_HELD;
    for (int k = 0; k < J2_NFINGERS; k++)
        m.hand_q[k] = d->arm.finger_deg[k] / J2_FINGER_UNITS_PER_RAD;
    m.state_seq = d->seq;
    m.state_utime = d->seq >= 0 ? d->utime : -1;
    m.steps = d->arm.cycles;
    armsim_cmd_status(g, now, &m);
    m.bus_replies_missing = d->bus.st.missing;
    m.bus_replies_duplicate = d->bus.st.duplicate;
    m.bus_replies_unknown_addr = d->bus.st.unknown_addr;
    m.bus_replies_invalid = d->bus.st.invalid;
    m.bus_error_reports = d->bus.st.error_reports;
    m.torque_inits = d->arm.torque_inits;
    m.aux_applied = d->aux_applied;
    m.aux_rejected = d->aux_rejected;
    m.watchdog_trips = d->trips;
    m.last_trip_wall_us = d->trips ? d->last_trip_wall : -1;
    m.last_trip_utime = d->trips ? d->last_trip_utime : -1;
    m.lockstep_timeouts = 0;
    len = armlcm_driver_status_t_encode(d->buf, 0, BUFSZ, &m);
    if (len > 0)
        lcm_publish(d->lc, d->ch_driver, d->buf, (unsigned)len);
    d->driver_last_us = now;
}

static void set_mode(drv *d, int mode, int cause, int64_t now)
{
    if (mode == d->mode && cause == d->cause)
        return;
    d->mode = mode;
    d->cause = cause;
    publish_driver(d, now);
}

/* ---- LCM input -------------------------------------------------------------- */
static void on_command(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    drv *d = user;
    (void)ch;
    armsim_cmd_offer(&d->gate, rb->data, rb->data_size, j2_now_us(), -1);
}

static void on_hand(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    drv *d = user;
    armlcm_hand_t h;
    static const int lim[J2_NFINGERS] = { 1, 1, 1 };
    static const double lo[J2_NFINGERS] = { J2_FINGER_OPEN_RAD, J2_FINGER_OPEN_RAD, J2_FINGER_OPEN_RAD };
    static const double hi[J2_NFINGERS] = { J2_FINGER_CLOSED_RAD, J2_FINGER_CLOSED_RAD, J2_FINGER_CLOSED_RAD };
    if (armctl_auth_verify(&d->auth, ch, rb->data, rb->data_size, armctl_auth_now_us(), NULL) != ARMCTL_OK ||
        armctl_msg_decode_hand(rb->data, rb->data_size, &h, NULL) != ARMCTL_OK ||
        armctl_msg_check_hand(&h, J2_NFINGERS, lim, lo, hi, NULL) != ARMCTL_OK ||
        (d->hand_seq >= 0 && h.seq <= d->hand_seq)) {
        d->aux_rejected++;
        return;
    }
    d->hand_seq = h.seq;
    d->aux_applied++;
    d->hand_commanded = 1;
    for (int k = 0; k < J2_NFINGERS; k++)
        d->hand_target[k] = h.mode == ARMLCM_HAND_T_MODE_OPEN ? J2_FINGER_OPEN_RAD
                          : h.mode == ARMLCM_HAND_T_MODE_POSITION ? h.q[k]
                          : J2_FINGER_CLOSED_RAD;   /* close; HOLD_REF: the reference is the closed hand */
}

static void drain(drv *d)
{
    while (lcm_handle_timeout(d->lc, 0) > 0)
        ;
}

/* ---- one cycle ---------------------------------------------------------------- */
static int finger_msgs(drv *d, j2_msg out[J2_NFINGERS])
{
    if (d->arm.cycles % J2_HAND_EVERY)
        return 0;
    for (int k = 0; k < J2_NFINGERS; k++) {
        if (d->hand_commanded)
            j2_build_finger_position(&out[k], k, (float)(d->hand_target[k] * J2_FINGER_UNITS_PER_RAD));
        else
            j2_build_finger_get_position(&out[k], k);
    }
    return J2_NFINGERS;
}

/* Run one bus cycle (torque with tau, or position at hold_deg), publish the
 * STATE if all six answered. Returns J2_OK or J2_EIO. */
static int run_cycle(drv *d, int torque, const double *tau)
{
    j2_msg f[J2_NFINGERS];
    int nf = finger_msgs(d, f), rc;
    rc = torque ? j2_arm_cycle_torque(&d->arm, tau, f, nf) : j2_arm_cycle_position(&d->arm, d->hold_deg, f, nf);
    if (rc < 0)
        return J2_EIO;
    /* One STATE per cycle. A joint whose reply is missing keeps its previous
     * value (counted); once any value would be older than
     * J2_MAX_STALE_CYCLES cycles no STATE goes out, so the daemon's
     * stale-state watchdog sees the silence. */
    if (d->arm.stale_run <= J2_MAX_STALE_CYCLES) {
        d->seq++;
        d->utime = d->arm.sample_us > d->utime ? d->arm.sample_us : d->utime + 1;
        publish_state(d);
    } else {
        d->states_withheld++;
    }
    if (rc == 1)
        d->incomplete_run = 0;
    else if (++d->incomplete_run == J2_DEAD_BUS_CYCLES)
        d->bus_faults++;
    return J2_OK;
}

/* Position mode at the current pose (from torque mode, or to refresh the hold). */
static void hold_here(drv *d)
{
    char err[400];
    if (d->arm.torque_mode && j2_arm_position_mode(&d->arm, err, sizeof err) != J2_OK) {
        /* the bus may be gone: the actuators fall back by themselves after 200 ms */
        snprintf(d->last_err, sizeof d->last_err, "%s", err);
        d->arm.torque_mode = 0;
    }
    memcpy(d->hold_deg, d->arm.pos_deg, sizeof d->hold_deg);
}

/* Shortest signed step (deg) from a to b for an unlimited joint; the plain
 * difference for a limited one (never through its limits). */
static double joint_delta(int i, double a, double b)
{
    double dlt = b - a;
    if (i == 1 || i == 2)   /* jaco2.xml: joints 1 and 2 are limited */
        return dlt;
    dlt = fmod(dlt, 360.0);
    if (dlt > 180.0) dlt -= 360.0;
    if (dlt < -180.0) dlt += 360.0;
    return dlt;
}

/* Move in position mode to goal (rad) at the home speed, publishing STATE.
 * J2_OK, J2_ESTOP, J2_EIO or J2_ENOREPLY (not reached in time). */
static int move_to(drv *d, const double goal_rad[J2_NJOINTS], int settle_cycles)
{
    double goal[J2_NJOINTS], dist = 0, step = d->o.home_speed * d->o.period_us * 1e-6;
    int64_t next = j2_now_us(), give_up;
    int settled = 0;
    hold_here(d);
    for (int i = 0; i < J2_NJOINTS; i++) {
        double cur = d->arm.pos_deg[i];
        goal[i] = cur + joint_delta(i, j2_q_from_deg(cur) * J2_DEG_PER_RAD, goal_rad[i] * J2_DEG_PER_RAD);
        if (fabs(goal[i] - cur) > dist)
            dist = fabs(goal[i] - cur);
    }
    give_up = next + (int64_t)((dist / d->o.home_speed + 10.0) * 1e6);
    set_mode(d, ARMLCM_DRIVER_STATUS_T_MODE_POSITION, ARMLCM_DRIVER_STATUS_T_CAUSE_NONE, next);
    while (!g_stop) {
        int at = 1;
        int64_t now;
        next += d->o.period_us;
        j2_sleep_until_us(next);
        drain(d);
        for (int i = 0; i < J2_NJOINTS; i++) {
            double e = goal[i] - d->hold_deg[i];
            if (fabs(e) <= step)
                d->hold_deg[i] = (float)goal[i];   /* the last step lands exactly */
            else
                d->hold_deg[i] += (float)(e > 0 ? step : -step);
            at &= fabs(goal[i] - d->arm.pos_deg[i]) < J2_HOME_TOLERANCE_DEG && d->hold_deg[i] == (float)goal[i];
        }
        if (run_cycle(d, 0, NULL) != J2_OK)
            return J2_EIO;
        now = j2_now_us();
        if (now - d->driver_last_us >= DRIVER_PERIOD_US)
            publish_driver(d, now);
        settled = at ? settled + 1 : 0;
        if (settled > settle_cycles)
            return J2_OK;
        if (now > give_up) {
            snprintf(d->last_err, sizeof d->last_err, "the arm did not reach its target pose in time");
            return J2_ENOREPLY;
        }
        if (now - next > 50 * d->o.period_us)
            next = now;
    }
    return J2_ESTOP;
}

/* The measured-torque sign check: at three poses, -[3] of the replies must
 * match +g(q) within J2_SIGN_TOLERANCE on every joint with |g| >= J2_SIGN_MIN_G. */
static int sign_check(drv *d)
{
    static const double poses[3][J2_NJOINTS] = J2_SIGN_POSES;
    for (int p = 0; p < 3; p++) {
        double tau[J2_NJOINTS] = { 0 }, q[J2_NJOINTS], g[J2_NJOINTS];
        int rc = move_to(d, poses[p], J2_SIGN_SETTLE_CYCLES), used = 0;
        int64_t next = j2_now_us();
        if (rc != J2_OK)
            return rc;
        for (int k = 0; k < J2_SIGN_AVG_CYCLES && !g_stop; k++) {
            next += d->o.period_us;
            j2_sleep_until_us(next);
            if (run_cycle(d, 0, NULL) != J2_OK)
                return J2_EIO;
            for (int i = 0; i < J2_NJOINTS; i++)
                tau[i] += j2_tau_from_wire(d->arm.torque_wire[i]) / J2_SIGN_AVG_CYCLES;
        }
        for (int i = 0; i < J2_NJOINTS; i++)
            q[i] = j2_q_from_deg(d->arm.pos_deg[i]);
        jaco2_g(q, g);
        for (int i = 0; i < J2_NJOINTS; i++) {
            if (fabs(g[i]) < J2_SIGN_MIN_G)
                continue;
            used++;
            if (fabs(tau[i] - g[i]) > J2_SIGN_TOLERANCE * fabs(g[i])) {
                snprintf(d->last_err, sizeof d->last_err, "measured-torque sign check failed at pose %d, "
                         "joint %d: measured %.3f N.m, +g(q) = %.3f N.m (more than %.0f%% apart%s); "
                         "torque mode refused", p + 1, i, tau[i], g[i], J2_SIGN_TOLERANCE * 100,
                         tau[i] * g[i] < 0 ? ", opposite sign" : "");
                return J2_ESIGN;
            }
        }
        if (!used) {
            snprintf(d->last_err, sizeof d->last_err, "sign check pose %d has no joint with |g| >= %g N.m",
                     p + 1, J2_SIGN_MIN_G);
            return J2_ESIGN;
        }
    }
    return J2_OK;
}

/* ---- the main loop ------------------------------------------------------------ */
static int run(drv *d)
{
    int64_t next = j2_now_us();
    int64_t trip_armed = 1;   /* a trip is counted once per silence */
    while (!g_stop) {
        const armsim_cmd_gate *g = &d->gate;
        int64_t now;
        int want_torque = 0, mode, cause;
        next += d->o.period_us;
        j2_sleep_until_us(next);
        drain(d);
        now = j2_now_us();
        if (now - next > d->o.period_us) {
            /* woken a whole period late: the machine did not run us (counted,
             * so a test can tell a stalled process from a driver fault) */
            d->cycles_late++;
            if (now - next > d->max_late_us)
                d->max_late_us = now - next;
        }
        if (!g->have) {
            mode = ARMLCM_DRIVER_STATUS_T_MODE_SAFE;
            cause = ARMLCM_DRIVER_STATUS_T_CAUSE_NO_COMMAND;
        } else if (now - g->newest_wall_us >= d->watchdog_us) {
            if (trip_armed) {
                d->trips++;
                d->last_trip_wall = now;
                d->last_trip_utime = d->utime;
                trip_armed = 0;
            }
            mode = ARMLCM_DRIVER_STATUS_T_MODE_SAFE;
            cause = ARMLCM_DRIVER_STATUS_T_CAUSE_WATCHDOG;
        } else if (g->newest.mode != ARMLCM_COMMAND_T_MODE_TORQUE) {
            mode = ARMLCM_DRIVER_STATUS_T_MODE_SAFE;
            cause = ARMLCM_DRIVER_STATUS_T_CAUSE_HOLD;
        } else {
            want_torque = 1;
            mode = ARMLCM_DRIVER_STATUS_T_MODE_TORQUE;
            cause = ARMLCM_DRIVER_STATUS_T_CAUSE_NONE;
        }
        if (g->have && now - g->newest_wall_us < d->watchdog_us)
            trip_armed = 1;
        if (!want_torque) {
            /* position mode at the current pose; torque comes back only through
             * the full init, on a TORQUE command newer than this fallback (the
             * newest one is HOLD or stale, so a fresh TORQUE one is a new one) */
            if (d->arm.torque_mode || d->mode == ARMLCM_DRIVER_STATUS_T_MODE_TORQUE)
                hold_here(d);
        } else if (!d->arm.torque_mode) {
            if (now >= d->next_init_us) {
                char err[400];
                int rc;
                /* DRIVER says POSITION while the init runs, TORQUE only after it */
                set_mode(d, ARMLCM_DRIVER_STATUS_T_MODE_POSITION, ARMLCM_DRIVER_STATUS_T_CAUSE_NONE, now);
                rc = j2_arm_torque_init(&d->arm, err, sizeof err);
                if (rc == J2_ESTOP)
                    break;
                if (rc != J2_OK) {
                    snprintf(d->last_err, sizeof d->last_err, "%s", err);
                    d->next_init_us = j2_now_us() + INIT_RETRY_US;
                    hold_here(d);
                }
                next = j2_now_us();   /* the init took several cycles: new deadlines */
            }
            if (!d->arm.torque_mode) {
                want_torque = 0;
                mode = ARMLCM_DRIVER_STATUS_T_MODE_POSITION;
                cause = ARMLCM_DRIVER_STATUS_T_CAUSE_NONE;
            }
        }
        /* The actuators leave torque mode by themselves after 200 ms without a
         * torque packet (and say nothing): after a stalled exchange as long
         * as that, assume they did, hold, and re-enter through the init. */
        if (want_torque && d->arm.torque_mode && d->last_torque_us > 0 &&
            now - d->last_torque_us >= J2_STALL_ASSUME_FALLBACK_US) {
            d->stall_fallbacks++;
            hold_here(d);
            want_torque = 0;
            mode = ARMLCM_DRIVER_STATUS_T_MODE_POSITION;
            cause = ARMLCM_DRIVER_STATUS_T_CAUSE_NONE;
        }
        set_mode(d, mode, cause, now);
        if (want_torque)
            d->last_torque_us = j2_now_us();
        else
            d->last_torque_us = 0;
        if (run_cycle(d, want_torque, g->newest.tau) != J2_OK) {
            snprintf(d->last_err, sizeof d->last_err, "the bus failed: RS485_Write/Read did not return 1");
            return J2_EIO;
        }
        if (d->incomplete_run >= J2_DEAD_BUS_CYCLES && d->arm.torque_mode)
            hold_here(d);   /* no feedback: stop commanding torque */
        now = j2_now_us();
        if (now - d->driver_last_us >= DRIVER_PERIOD_US)
            publish_driver(d, now);
        if (now - next > 50 * d->o.period_us)
            next = now;   /* far behind (a stall): restart the deadlines */
    }
    return J2_OK;
}

static void write_stats(const drv *d, FILE *f)
{
    const j2_bus_stats *b = &d->bus.st;
    const j2_arm *a = &d->arm;
    fprintf(f, "{\"exchanges\": %lld, \"cycles\": %lld, \"cycles_incomplete\": %lld, \"states\": %lld, "
            "\"replies_missing\": %lld, \"replies_duplicate\": %lld, \"replies_unknown_addr\": %lld, "
            "\"replies_invalid\": %lld, \"replies_late\": %lld, \"replies_other\": %lld, "
            "\"error_reports\": %lld, \"errors_cleared\": %lld, \"api_errors\": %lld, \"slow_writes\": %lld, "
            "\"torque_inits\": %lld, \"torque_init_failures\": %lld, \"position_switches\": %lld, "
            "\"torques_clamped\": %lld, \"bus_faults\": %lld, \"stall_fallbacks\": %lld, \"watchdog_trips\": %lld, "
            "\"cycles_late\": %lld, \"max_late_us\": %lld, \"states_withheld\": %lld, \"errors\": [",
            (long long)b->exchanges, (long long)a->cycles, (long long)a->cycles_incomplete,
            (long long)d->state_published, (long long)b->missing, (long long)b->duplicate,
            (long long)b->unknown_addr, (long long)b->invalid, (long long)b->late, (long long)b->other,
            (long long)b->error_reports, (long long)a->clears_sent, (long long)b->api_errors,
            (long long)b->slow, (long long)a->torque_inits, (long long)a->torque_init_failures,
            (long long)a->position_switches, (long long)a->torques_clamped, (long long)d->bus_faults,
            (long long)d->stall_fallbacks, (long long)d->trips, (long long)d->cycles_late,
            (long long)d->max_late_us, (long long)d->states_withheld);
    {
        int64_t from = a->nerr > J2_ERR_RING ? a->nerr - J2_ERR_RING : 0;
        static const char *const names[J2_NERR_NAMES] = J2_ERROR_NAMES;
        for (int64_t k = from; k < a->nerr; k++) {
            const j2_error_report *e = &a->err[k % J2_ERR_RING];
            fprintf(f, "%s{\"addr\": %u, \"code\": %u, \"name\": \"%s\", \"t_us\": %lld}", k > from ? ", " : "",
                    e->addr, e->code, e->code < J2_NERR_NAMES ? names[e->code] : "unknown",
                    (long long)a->err_us[k % J2_ERR_RING]);
        }
    }
    fprintf(f, "], \"last_error\": \"%s\"}\n", d->last_err);
}

int main(int argc, char **argv)
{
    static drv d;
    char err[400];
    const char *url, *lib;
    struct sigaction sa;
    int rc = parse_args(argc, argv, &d.o), status = 0, real;

    if (rc)
        return rc == 1 ? 0 : 2;
    armctl_auth_off(&d.auth);
    if (d.o.key && armctl_auth_load_key(&d.auth, d.o.key, err, sizeof err)) {
        fprintf(stderr, "jaco2d: --key: %s\n", err);
        return 2;
    }
    real = d.o.sdk != NULL;
    lib = real ? d.o.sdk : d.o.sim_sdk;
    snprintf(d.ch_state, sizeof d.ch_state, "%s_STATE", d.o.prefix);
    snprintf(d.ch_command, sizeof d.ch_command, "%s_COMMAND", d.o.prefix);
    snprintf(d.ch_driver, sizeof d.ch_driver, "%s_DRIVER", d.o.prefix);
    snprintf(d.ch_hand, sizeof d.ch_hand, "%s_HAND", d.o.prefix);
    d.watchdog_us = (int64_t)llround(d.o.watchdog_ms * 1000.0);
    armsim_cmd_init(&d.gate, J2_NJOINTS, d.watchdog_us);
    if (d.auth.on)
        armsim_cmd_auth(&d.gate, &d.auth, d.ch_command);
    d.seq = -1;
    d.hand_seq = -1;
    d.mode = ARMLCM_DRIVER_STATUS_T_MODE_SAFE;
    d.cause = ARMLCM_DRIVER_STATUS_T_CAUSE_NO_COMMAND;

    if (j2_bus_open(&d.bus, lib, d.o.latency_us, d.o.timeout_us, err, sizeof err) != J2_OK) {
        fprintf(stderr, "jaco2d: %s\n", err);
        return 2;
    }
    url = d.o.url ? d.o.url : getenv("LCM_DEFAULT_URL");
    d.lc = lcm_create(url);
    if (!d.lc) {
        fprintf(stderr, "jaco2d: lcm_create(%s) failed\n", url ? url : "(default)");
        j2_bus_close(&d.bus);
        return 2;
    }
    lcm_subscribe(d.lc, d.ch_command, on_command, &d);
    lcm_subscribe(d.lc, d.ch_hand, on_hand, &d);
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    j2_arm_init(&d.arm, &d.bus, &g_stop);
    rc = j2_arm_connect(&d.arm, err, sizeof err);
    if (rc == J2_OK)
        rc = j2_arm_position_mode(&d.arm, err, sizeof err);
    if (rc != J2_OK) {
        fprintf(stderr, "jaco2d: %s: %s\n", lib, err);
        lcm_destroy(d.lc);
        j2_bus_close(&d.bus);
        return rc == J2_ESTOP ? 0 : 3;
    }
    memcpy(d.hold_deg, d.arm.pos_deg, sizeof d.hold_deg);
    if (!d.o.quiet)
        fprintf(stderr, "jaco2d: connected through %s (%s), %ld us cycle, watchdog %.0f ms, channels %s / %s\n",
                lib, real ? "vendor library" : "simulated arm", d.o.period_us, d.o.watchdog_ms,
                d.ch_state, d.ch_command);
    publish_driver(&d, j2_now_us());

    rc = J2_OK;
    if (d.o.home) {
        static const double home[J2_NJOINTS] = J2_HOME_Q;
        rc = move_to(&d, home, 25);
    }
    if (rc == J2_OK && (real || d.o.sign_check))
        rc = sign_check(&d);
    if (rc == J2_OK) {
        set_mode(&d, ARMLCM_DRIVER_STATUS_T_MODE_SAFE, ARMLCM_DRIVER_STATUS_T_CAUSE_NO_COMMAND, j2_now_us());
        rc = run(&d);
    }
    if (rc == J2_ESTOP)
        rc = J2_OK;
    if (rc != J2_OK) {
        fprintf(stderr, "jaco2d: %s\n", d.last_err);
        status = rc == J2_EIO ? 1 : 3;
    }

    /* shutdown (and every failure): position mode at the current pose, a final
     * STATE, close. Not interruptible: the signal that brought us here must
     * not cut the switch short. */
    d.arm.stop = NULL;
    hold_here(&d);
    d.cause = ARMLCM_DRIVER_STATUS_T_CAUSE_SHUTDOWN;
    d.mode = ARMLCM_DRIVER_STATUS_T_MODE_SAFE;
    if (run_cycle(&d, 0, NULL) != J2_OK && !status)
        status = 1;
    publish_driver(&d, j2_now_us());
    if (d.o.stats) {
        FILE *f = fopen(d.o.stats, "w");
        if (f) {
            write_stats(&d, f);
            fclose(f);
        } else {
            fprintf(stderr, "jaco2d: cannot write %s\n", d.o.stats);
        }
    }
    if (!d.o.quiet) {
        fprintf(stderr, "jaco2d: exit after %lld cycles, %lld states, %lld commands applied, %lld watchdog "
                "trips, %lld torque inits; bus: ", (long long)d.arm.cycles, (long long)d.state_published,
                (long long)d.gate.applied, (long long)d.trips, (long long)d.arm.torque_inits);
        write_stats(&d, stderr);
    }
    lcm_destroy(d.lc);
    j2_bus_close(&d.bus);
    return status;
}
