/* armsim: the MuJoCo 2.2 driver. It owns a simulated arm, publishes its
 * STATE over LCM, applies the newest valid COMMAND, and takes the safe action
 * (zero torque plus joint damping) on HOLD, on a stale COMMAND (realtime
 * watchdog) and on SIGINT/SIGTERM; `--help` lists the options. Channels:
 * <P>_STATE, <P>_DRIVER out; <P>_COMMAND, <P>_HAND, <P>_SIM in (types and
 * rules: lcmtypes/, lcmtypes/README.md).
 *
 * Clocks: realtime steps every dt of CLOCK_MONOTONIC on absolute deadlines;
 * lockstep publishes a state and steps only on the COMMAND answering it,
 * re-publishing the same state after --watchdog-ms of wall time.
 *
 * Rendering (--snapshot, --record) goes through sim/render (OSMesa). In
 * realtime the frames are drawn by a second thread from a copy of qpos handed
 * over with a trylock, so a slow frame is dropped (counted) and never delays
 * a tick; in lockstep they are drawn in line (simulated time waits anyway).
 *
 * Everything a tick runs is allocation-free: messages are encoded into
 * static buffers and sent with lcm_publish (not lcm-gen's _publish), LCM is
 * drained with lcm_handle_timeout, MuJoCo steps in its preallocated mjData.
 * Setup (model loading, LCM's udpm self-test, the renderer) happens before
 * the first tick. */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>
#include <mujoco/mujoco.h>

#include "armlcm_driver_status_t.h"
#include "armsim_cmd.h"
#include "armsim_plant.h"
#include "armsim_png.h"
#include "armsim_render.h"
#include "msg_check.h"
#include "msg_decode.h"

#ifndef ARMSIM_MODELS_DIR
#define ARMSIM_MODELS_DIR "sim/models"
#endif
#ifndef ARMSIM_REPO
#define ARMSIM_REPO "."
#endif
#ifndef ARMSIM_PYTHON
#define ARMSIM_PYTHON ".venv/bin/python"
#endif

#define BUFSZ 8192
#define DRIVER_PERIOD_US 100000   /* DRIVER at 10 Hz (and on every change) */

/* Set by the signal handler; the one piece of static mutable state (a
 * handler can reach nothing else). */
static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static int64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

typedef struct options {
    const char *arm, *prefix, *url, *snapshot, *record, *key;
    int lockstep;
    double dt, watchdog_ms, fps, damping, duration;
    int quiet;
} options;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: armsim --arm NAME|MODEL_FILE [options]\n"
        "\n"
        "Simulate an arm with MuJoCo 2.2 and exchange STATE / COMMAND over LCM.\n"
        "\n"
        "  --arm NAME|FILE     a shipped arm (sim/models/NAME.xml: ur5, jaco2, ...) or a model\n"
        "                      file: MJCF .xml, URDF .urdf or DH table .dh.toml (converted to\n"
        "                      MJCF by codegen's converter, as the dynamics are)\n"
        "  --prefix P          channel prefix: P_STATE, P_COMMAND, P_DRIVER, P_HAND, P_SIM\n"
        "                      (default: the arm name in capitals)\n"
        "  --clock C           realtime (step every dt of wall time; default) or lockstep\n"
        "                      (step only when the COMMAND answering the last STATE arrives)\n"
        "  --dt S              physics and STATE period, s (default 0.001)\n"
        "  --lcm-url URL       LCM provider (default: $LCM_DEFAULT_URL, else LCM's default)\n"
        "  --key FILE          authenticate (lcmtypes/README.md \"Authentication\"): sign STATE,\n"
        "                      drop COMMAND / HAND / SIM without a valid MAC (FILE: 32 raw\n"
        "                      bytes, mode 600); only those arriving = no COMMAND (safe action)\n"
        "  --watchdog-ms MS    realtime: no valid COMMAND for MS ms -> zero torque plus joint\n"
        "                      damping, a counted trip, resume on the next valid COMMAND;\n"
        "                      lockstep: re-publish the unanswered STATE every MS ms (default 50)\n"
        "  --damping D         joint damping of the safe action, N.m.s/rad (default 20)\n"
        "  --snapshot FILE     write a PNG of the final state at exit\n"
        "  --record DIR        write PNG frames DIR/frame_NNNNNN.png at --fps of simulated\n"
        "                      time, and DIR/armsim.mp4 if ffmpeg is on PATH\n"
        "  --fps N             frames per simulated second for --record (default 30)\n"
        "  --duration S        exit after S simulated seconds (default: run until SIGINT/SIGTERM)\n"
        "  --quiet             no start/exit lines on stderr\n"
        "  --help              this text\n"
        "\n"
        "The arm is the joint chain from the world to the site EE; other joints (the Jaco2's\n"
        "fingers) are held at their reference pose by a stiff PD unless P_HAND commands them.\n"
        "SIGINT/SIGTERM: safe action, a final STATE and DRIVER, then exit 0.\n"
        "Environment: LCM_DEFAULT_URL (see --lcm-url); ARMCTL_PYTHON, the Python that runs\n"
        "codegen's converter for URDF / DH files (default: the project's .venv).\n"
        "Exit status: 0 ok, 1 a render or write failure, 2 a usage, model or LCM error.\n");
}

static int parse_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return !(errno || end == s || *end || !isfinite(*v));
}

/* 0 ok, 1 help printed, 2 error printed */
static int parse_args(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    o->dt = 0.001;
    o->watchdog_ms = 50;
    o->fps = 30;
    o->damping = 20;
    o->duration = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 1;
        }
        if (!strcmp(a, "--quiet")) {
            o->quiet = 1;
            continue;
        }
        if (!v) {
            fprintf(stderr, "armsim: %s needs a value (see --help)\n", a);
            return 2;
        }
        i++;
        if (!strcmp(a, "--arm")) o->arm = v;
        else if (!strcmp(a, "--prefix")) o->prefix = v;
        else if (!strcmp(a, "--lcm-url")) o->url = v;
        else if (!strcmp(a, "--key")) o->key = v;
        else if (!strcmp(a, "--snapshot")) o->snapshot = v;
        else if (!strcmp(a, "--record")) o->record = v;
        else if (!strcmp(a, "--clock")) {
            if (!strcmp(v, "realtime")) o->lockstep = 0;
            else if (!strcmp(v, "lockstep")) o->lockstep = 1;
            else {
                fprintf(stderr, "armsim: --clock must be realtime or lockstep, not '%s'\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--dt") || !strcmp(a, "--watchdog-ms") || !strcmp(a, "--fps") ||
                   !strcmp(a, "--damping") || !strcmp(a, "--duration")) {
            if (!parse_double(v, &x)) {
                fprintf(stderr, "armsim: %s: '%s' is not a finite number\n", a, v);
                return 2;
            }
            if (!strcmp(a, "--dt")) {
                if (!(x >= 1e-5 && x <= 0.1)) {
                    fprintf(stderr, "armsim: --dt must be in [1e-5, 0.1] s, not %s\n", v);
                    return 2;
                }
                o->dt = x;
            } else if (!strcmp(a, "--watchdog-ms")) {
                if (!(x >= 1 && x <= 60000)) {
                    fprintf(stderr, "armsim: --watchdog-ms must be in [1, 60000], not %s\n", v);
                    return 2;
                }
                o->watchdog_ms = x;
            } else if (!strcmp(a, "--fps")) {
                if (!(x > 0 && x <= 1000)) {
                    fprintf(stderr, "armsim: --fps must be in (0, 1000], not %s\n", v);
                    return 2;
                }
                o->fps = x;
            } else if (!strcmp(a, "--damping")) {
                if (!(x >= 0)) {
                    fprintf(stderr, "armsim: --damping must be >= 0, not %s\n", v);
                    return 2;
                }
                o->damping = x;
            } else {
                if (!(x > 0)) {
                    fprintf(stderr, "armsim: --duration must be > 0, not %s\n", v);
                    return 2;
                }
                o->duration = x;
            }
        } else {
            fprintf(stderr, "armsim: unknown option '%s' (see --help)\n", a);
            return 2;
        }
    }
    if (!o->arm) {
        fprintf(stderr, "armsim: --arm is required (see --help)\n");
        return 2;
    }
    return 0;
}

/* ---- rendering ------------------------------------------------------------ */
typedef struct markers {
    int n;
    armsim_render_marker m[ARMSIM_RENDER_MAXMARK];
} markers;

/* A renderer with its own model copy and data, for one thread. */
typedef struct frame_maker {
    mjModel *m;
    mjData *d;
    armsim_render r;
    unsigned char *rgb;
    int open;
    const char *arm;
} frame_maker;

static void frame_maker_close(frame_maker *f);

/* Copy the model (the tick thread keeps changing its damping and springs)
 * and open a renderer; on failure everything is released again. */
static int frame_maker_open(frame_maker *f, const mjModel *m, const char *arm)
{
    memset(f, 0, sizeof *f);
    f->arm = arm;
    f->m = mj_copyModel(NULL, m);
    f->d = f->m ? mj_makeData(f->m) : NULL;
    if (!f->d || armsim_render_open(&f->r, f->m, 0, 0, NULL, 0) != 0)
        goto fail;
    f->open = 1;
    f->rgb = malloc((size_t)f->r.width * (size_t)f->r.height * 3);
    if (!f->rgb)
        goto fail;
    return 0;
fail:
    frame_maker_close(f);
    return -1;
}

static void frame_maker_close(frame_maker *f)
{
    if (f->open)
        armsim_render_close(&f->r);
    free(f->rgb);
    if (f->d)
        mj_deleteData(f->d);
    if (f->m)
        mj_deleteModel(f->m);
    memset(f, 0, sizeof *f);
}

/* Draw qpos (nq) at time t with the markers into path. */
static int frame_maker_write(frame_maker *f, const double *qpos, double t, const markers *mk,
                             const char *path)
{
    char left[64], right[96];
    armsim_render_text txt;
    memcpy(f->d->qpos, qpos, sizeof(mjtNum) * (size_t)f->m->nq);
    mj_kinematics(f->m, f->d);
    mj_comPos(f->m, f->d);
    mj_camlight(f->m, f->d);
    snprintf(left, sizeof left, "armsim %s", f->arm);
    snprintf(right, sizeof right, "t = %.3f s", t);
    txt.gridpos = mjGRID_TOPLEFT;
    txt.font = mjFONT_NORMAL;
    txt.left = left;
    txt.right = right;
    if (armsim_render_frame(&f->r, f->m, f->d, mk->m, mk->n, &txt, 1, f->rgb) != 0)
        return -1;
    return armsim_png_write(path, f->rgb, f->r.width, f->r.height);
}

/* Realtime recording: the tick hands qpos over with a trylock; the render
 * thread draws and writes. */
typedef struct recorder {
    pthread_t th;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int threaded, started, pending, quit, failed;
    int nq;
    double *qpos;        /* (nq) handed-over state */
    double t;
    markers mk;
    long frame;          /* next frame number */
    long dropped;        /* frames the tick could not hand over */
    const char *dir;
    frame_maker fm;
    const mjModel *m;
    const char *arm;
} recorder;

static void frame_path(const recorder *rc, long k, char *out, size_t n)
{
    snprintf(out, n, "%s/frame_%06ld.png", rc->dir, k);
}

static void *recorder_main(void *arg)
{
    recorder *rc = arg;
    double *q = malloc(sizeof(double) * (size_t)rc->nq);
    markers mk;
    if (!q || frame_maker_open(&rc->fm, rc->m, rc->arm) != 0) {
        pthread_mutex_lock(&rc->mu);
        rc->failed = 1;
        pthread_mutex_unlock(&rc->mu);
        free(q);
        return NULL;
    }
    for (;;) {
        double t;
        long k;
        char path[1200];
        pthread_mutex_lock(&rc->mu);
        while (!rc->pending && !rc->quit)
            pthread_cond_wait(&rc->cv, &rc->mu);
        if (!rc->pending && rc->quit) {
            pthread_mutex_unlock(&rc->mu);
            break;
        }
        memcpy(q, rc->qpos, sizeof(double) * (size_t)rc->nq);
        mk = rc->mk;
        t = rc->t;
        k = rc->frame++;
        rc->pending = 0;
        pthread_mutex_unlock(&rc->mu);
        frame_path(rc, k, path, sizeof path);
        if (frame_maker_write(&rc->fm, q, t, &mk, path) != 0) {
            pthread_mutex_lock(&rc->mu);
            rc->failed = 1;
            pthread_mutex_unlock(&rc->mu);
        }
    }
    frame_maker_close(&rc->fm);
    free(q);
    return NULL;
}

static int recorder_open(recorder *rc, const char *dir, const mjModel *m, const char *arm, int threaded)
{
    memset(rc, 0, sizeof *rc);
    rc->dir = dir;
    rc->m = m;
    rc->arm = arm;
    rc->nq = m->nq;
    rc->threaded = threaded;
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "armsim: --record: cannot create %s: %s\n", dir, strerror(errno));
        return -1;
    }
    rc->qpos = malloc(sizeof(double) * (size_t)rc->nq);
    if (!rc->qpos)
        return -1;
    pthread_mutex_init(&rc->mu, NULL);
    pthread_cond_init(&rc->cv, NULL);
    if (!threaded)
        return frame_maker_open(&rc->fm, m, arm);
    if (pthread_create(&rc->th, NULL, recorder_main, rc) != 0)
        return -1;
    rc->started = 1;
    return 0;
}

/* One frame of the current state; never blocks when threaded. */
static void recorder_frame(recorder *rc, const mjData *d, double t, const markers *mk)
{
    if (!rc->threaded) {
        char path[1200];
        frame_path(rc, rc->frame++, path, sizeof path);
        if (frame_maker_write(&rc->fm, d->qpos, t, mk, path) != 0)
            rc->failed = 1;
        return;
    }
    if (pthread_mutex_trylock(&rc->mu) != 0) {
        rc->dropped++;
        return;
    }
    if (rc->pending)
        rc->dropped++;  /* the previous frame was not taken yet: replaced */
    memcpy(rc->qpos, d->qpos, sizeof(double) * (size_t)rc->nq);
    rc->t = t;
    rc->mk = *mk;
    rc->pending = 1;
    pthread_cond_signal(&rc->cv);
    pthread_mutex_unlock(&rc->mu);
}

static int on_path(const char *prog)
{
    const char *path = getenv("PATH");
    char buf[1200];
    while (path && *path) {
        size_t n = strcspn(path, ":");
        snprintf(buf, sizeof buf, "%.*s/%s", (int)n, path, prog);
        if (access(buf, X_OK) == 0)
            return 1;
        path += n + (path[n] == ':');
    }
    return 0;
}

/* Stop the recorder; returns frames written, -1 on a failure. */
static long recorder_close(recorder *rc, double fps, int quiet)
{
    long frames;
    int failed;
    if (rc->threaded && rc->started) {
        pthread_mutex_lock(&rc->mu);
        rc->quit = 1;
        pthread_cond_signal(&rc->cv);
        pthread_mutex_unlock(&rc->mu);
        pthread_join(rc->th, NULL);
    } else if (!rc->threaded) {
        frame_maker_close(&rc->fm);
    }
    frames = rc->frame;
    failed = rc->failed;
    free(rc->qpos);
    pthread_mutex_destroy(&rc->mu);
    pthread_cond_destroy(&rc->cv);
    if (!failed && frames > 0 && on_path("ffmpeg")) {
        char cmd[4096];
        snprintf(cmd, sizeof cmd,
                 "ffmpeg -y -loglevel error -framerate %g -i '%s/frame_%%06d.png' -pix_fmt yuv420p "
                 "-vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '%s/armsim.mp4'", fps, rc->dir, rc->dir);
        if (system(cmd) != 0)
            fprintf(stderr, "armsim: ffmpeg failed; the PNG frames are in %s\n", rc->dir);
    }
    if (!quiet)
        fprintf(stderr, "armsim: recorded %ld frames into %s (%ld dropped)%s\n", frames, rc->dir,
                rc->dropped, on_path("ffmpeg") ? "" : " (no ffmpeg: no mp4)");
    return failed ? -1 : frames;
}

/* ---- the driver ----------------------------------------------------------- */
typedef struct sim {
    options opt;
    armsim_plant p;
    lcm_t *lc;
    char ch_state[96], ch_command[96], ch_driver[96], ch_hand[96], ch_sim[96];
    armsim_cmd_gate gate;
    armctl_auth auth;           /* --key (off without) */
    int64_t period_us, watchdog_us;

    int64_t seq;                /* seq of the newest STATE published (-1: none) */
    int64_t steps;
    int64_t utime;              /* plant time of the newest STATE */
    int64_t awaited;            /* lockstep: the state seq awaiting its answer, -1 none */
    int answered;               /* lockstep: the awaited state got its COMMAND */

    int mode, cause;            /* driver_status_t MODE_* / CAUSE_* */
    int64_t trips, last_trip_wall, last_trip_utime, lockstep_timeouts;
    int64_t aux_applied, aux_rejected;
    int64_t hand_seq, sim_seq;  /* last accepted client seq per channel (-1 none) */
    int64_t driver_seq, driver_last_us;
    int pending_reset;

    markers mk;
    unsigned char buf[BUFSZ];   /* encode buffer (never lcm-gen's _publish) */
} sim;

static void publish_state(sim *s)
{
    armlcm_state_t st;
    int len;
    memset(&st, 0, sizeof st);
    st.utime = s->utime;
    st.seq = s->seq;
    st.n = (int8_t)s->p.n;
    armsim_plant_read(&s->p, st.q, st.dq, NULL);
    st.has_tau = 1;
    memcpy(st.tau, s->p.tau_applied, sizeof(double) * (size_t)s->p.n);
    len = armlcm_state_t_encode(s->buf, 0, BUFSZ, &st);
    /* signed on every publish: a lockstep re-publish gets a new counter */
    if (len > 0 && armctl_auth_sign(&s->auth, s->ch_state, s->buf, (size_t)len, armctl_auth_now_us()) == ARMCTL_OK)
        lcm_publish(s->lc, s->ch_state, s->buf, (unsigned)len);
}

static void publish_driver(sim *s, int64_t now)
{
    armlcm_driver_status_t m;
    const armsim_cmd_gate *g = &s->gate;
    int len;
    memset(&m, 0, sizeof m);
    m.utime = s->utime;
    m.seq = s->driver_seq++;
    m.clock = s->opt.lockstep ? ARMLCM_DRIVER_STATUS_T_CLOCK_LOCKSTEP : ARMLCM_DRIVER_STATUS_T_CLOCK_REALTIME;
    m.n = (int8_t)s->p.n;
    m.n_hand = (int8_t)s->p.nh;
    m.period_us = s->period_us;
    m.watchdog_us = s->watchdog_us;
    m.mode = (int8_t)s->mode;
    m.safe_cause = (int8_t)s->cause;
    m.hand_mode = (int8_t)(s->p.nh == 0 ? ARMLCM_DRIVER_STATUS_T_HAND_NONE
                           : s->p.hand_commanded ? ARMLCM_DRIVER_STATUS_T_HAND_COMMANDED
                                                 : ARMLCM_DRIVER_STATUS_T_HAND_HELD);
    armsim_plant_read(&s->p, (double[ARMSIM_NMAX]){0}, (double[ARMSIM_NMAX]){0}, m.hand_q);
    m.state_seq = s->seq;
    m.state_utime = s->seq >= 0 ? s->utime : -1;
    m.steps = s->steps;
    armsim_cmd_status(g, now, &m);
    m.aux_applied = s->aux_applied;
    m.aux_rejected = s->aux_rejected;
    m.watchdog_trips = s->trips;
    m.last_trip_wall_us = s->trips ? s->last_trip_wall : -1;
    m.last_trip_utime = s->trips ? s->last_trip_utime : -1;
    m.lockstep_timeouts = s->lockstep_timeouts;
    len = armlcm_driver_status_t_encode(s->buf, 0, BUFSZ, &m);
    if (len > 0)
        lcm_publish(s->lc, s->ch_driver, s->buf, (unsigned)len);
    s->driver_last_us = now;
}

/* Set the mode and cause; a change is published at once. */
static void set_mode(sim *s, int mode, int cause, int64_t now)
{
    if (mode == s->mode && cause == s->cause)
        return;
    s->mode = mode;
    s->cause = cause;
    publish_driver(s, now);
}

static void on_command(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    sim *s = user;
    int v;
    (void)ch;
    v = armsim_cmd_offer(&s->gate, rb->data, rb->data_size, now_us(), s->opt.lockstep ? s->awaited : -1);
    if (v == ARMSIM_CMD_ACCEPTED && s->opt.lockstep)
        s->answered = 1;
}

/* Client-rule order check on a side channel. */
static int client_order_ok(int64_t *last, int64_t seq)
{
    if (*last >= 0 && seq <= *last)
        return 0;
    *last = seq;
    return 1;
}

static void on_hand(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    sim *s = user;
    armlcm_hand_t h;
    int lim[ARMSIM_HMAX];
    (void)ch;
    for (int i = 0; i < ARMSIM_HMAX; i++)
        lim[i] = i < s->p.nh ? s->p.hlimited[i] : 0;
    if (s->p.nh == 0 ||
        armctl_auth_verify(&s->auth, ch, rb->data, rb->data_size, armctl_auth_now_us(), NULL) != ARMCTL_OK ||
        armctl_msg_decode_hand(rb->data, rb->data_size, &h, NULL) != ARMCTL_OK ||
        armctl_msg_check_hand(&h, s->p.nh, lim, s->p.hmin, s->p.hmax, NULL) != ARMCTL_OK ||
        !client_order_ok(&s->hand_seq, h.seq)) {
        s->aux_rejected++;
        return;
    }
    armsim_plant_hand(&s->p, h.mode == ARMLCM_HAND_T_MODE_CLOSE ? 2 : h.mode, h.q);
    s->aux_applied++;
}

static void on_sim(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    sim *s = user;
    armlcm_sim_command_t c;
    if (armctl_auth_verify(&s->auth, ch, rb->data, rb->data_size, armctl_auth_now_us(), NULL) != ARMCTL_OK ||
        armctl_msg_decode_sim_command(rb->data, rb->data_size, &c, NULL) != ARMCTL_OK ||
        armctl_msg_check_sim_command(&c, s->p.m->nbody, NULL) != ARMCTL_OK ||
        !client_order_ok(&s->sim_seq, c.seq)) {
        s->aux_rejected++;
        return;
    }
    s->aux_applied++;
    if (c.op == ARMLCM_SIM_COMMAND_T_OP_MARKERS) {
        s->mk.n = c.n_markers;
        for (int i = 0; i < c.n_markers; i++) {
            armsim_render_marker *m = &s->mk.m[i];
            memcpy(m->pos, c.marker_pos[i], sizeof m->pos);
            memcpy(m->to, c.marker_to[i], sizeof m->to);
            m->to_valid = c.marker_kind[i] == ARMLCM_SIM_COMMAND_T_MARKER_CAPSULE;
            m->radius = c.marker_radius[i];
            memcpy(m->rgba, c.marker_rgba[i], sizeof m->rgba);
        }
    } else if (c.op == ARMLCM_SIM_COMMAND_T_OP_WRENCH) {
        armsim_plant_wrench(&s->p, c.wrench_body, c.wrench);
    } else {
        s->pending_reset = 1;
    }
}

/* Drain LCM without blocking. */
static void drain(sim *s)
{
    while (lcm_handle_timeout(s->lc, 0) > 0)
        ;
}

static void update_utime(sim *s)
{
    s->utime = (int64_t)llround((double)s->steps * s->opt.dt * 1e6);
}

/* Realtime: which action the newest command asks for, with the watchdog. */
static const double *realtime_action(sim *s, int64_t now)
{
    const armsim_cmd_gate *g = &s->gate;
    if (!g->have) {
        set_mode(s, ARMLCM_DRIVER_STATUS_T_MODE_SAFE, ARMLCM_DRIVER_STATUS_T_CAUSE_NO_COMMAND, now);
        return NULL;
    }
    if (now - g->newest_wall_us >= s->watchdog_us) {
        if (s->cause != ARMLCM_DRIVER_STATUS_T_CAUSE_WATCHDOG) {
            s->trips++;
            s->last_trip_wall = now;
            s->last_trip_utime = s->utime;
        }
        set_mode(s, ARMLCM_DRIVER_STATUS_T_MODE_SAFE, ARMLCM_DRIVER_STATUS_T_CAUSE_WATCHDOG, now);
        return NULL;
    }
    if (g->newest.mode != ARMLCM_COMMAND_T_MODE_TORQUE) {
        set_mode(s, ARMLCM_DRIVER_STATUS_T_MODE_SAFE, ARMLCM_DRIVER_STATUS_T_CAUSE_HOLD, now);
        return NULL;
    }
    set_mode(s, ARMLCM_DRIVER_STATUS_T_MODE_TORQUE, ARMLCM_DRIVER_STATUS_T_CAUSE_NONE, now);
    return g->newest.tau;
}

static int duration_done(const sim *s)
{
    return s->opt.duration > 0 && (double)s->steps * s->opt.dt >= s->opt.duration - 0.5 * s->opt.dt;
}

typedef struct frames {
    recorder *rc;
    double next_t;   /* simulated time of the next frame */
    double every;
} frames;

static void maybe_frame(sim *s, frames *fr)
{
    double t = (double)s->steps * s->opt.dt;
    if (!fr->rc || t + 1e-12 < fr->next_t)
        return;
    recorder_frame(fr->rc, s->p.d, t, &s->mk);
    fr->next_t += fr->every;
}

/* Step once with tau (NULL: safe action) and publish the new state. */
static void step_and_publish(sim *s, const double *tau, frames *fr)
{
    armsim_plant_step(&s->p, tau);
    s->steps++;
    update_utime(s);
    s->seq++;
    publish_state(s);
    maybe_frame(s, fr);
}

static void do_reset(sim *s)
{
    s->pending_reset = 0;
    armsim_plant_reset(&s->p);
    s->seq++;          /* a new state (same utime: time never goes back) */
    publish_state(s);
}

static void run_realtime(sim *s, frames *fr)
{
    struct timespec next;
    int64_t period_ns = (int64_t)llround(s->opt.dt * 1e9);
    clock_gettime(CLOCK_MONOTONIC, &next);
    s->seq = 0;
    publish_state(s);
    while (!g_stop && !duration_done(s)) {
        int64_t now;
        const double *tau;
        next.tv_nsec += period_ns;
        while (next.tv_nsec >= 1000000000L) {
            next.tv_nsec -= 1000000000L;
            next.tv_sec++;
        }
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) == EINTR && !g_stop)
            ;
        if (g_stop)
            break;
        drain(s);
        now = now_us();
        if (s->pending_reset) {
            do_reset(s);
            continue;
        }
        tau = realtime_action(s, now);
        step_and_publish(s, tau, fr);
        if (now - s->driver_last_us >= DRIVER_PERIOD_US)
            publish_driver(s, now);
        /* far behind (a stall): restart the deadlines from now rather than
         * running a burst of catch-up steps */
        {
            struct timespec t;
            clock_gettime(CLOCK_MONOTONIC, &t);
            if ((int64_t)(t.tv_sec - next.tv_sec) * 1000000000LL + (t.tv_nsec - next.tv_nsec) >
                100 * period_ns)
                next = t;
        }
    }
}

static void run_lockstep(sim *s, frames *fr)
{
    int64_t published_at;
    s->seq = 0;
    s->awaited = 0;
    publish_state(s);
    published_at = now_us();
    while (!g_stop && !duration_done(s)) {
        int64_t now = now_us(), left_us = s->watchdog_us - (now - published_at);
        if (left_us <= 0) {
            /* no answer in time: the same state again, same seq */
            s->lockstep_timeouts++;
            publish_state(s);
            published_at = now;
            publish_driver(s, now);
            continue;
        }
        if (now - s->driver_last_us >= DRIVER_PERIOD_US)
            publish_driver(s, now);
        {
            int64_t wait_ms = (left_us + 999) / 1000;
            if (wait_ms > DRIVER_PERIOD_US / 1000)
                wait_ms = DRIVER_PERIOD_US / 1000;
            lcm_handle_timeout(s->lc, (int)wait_ms);
        }
        if (s->pending_reset) {
            do_reset(s);
            s->answered = 0;
            s->awaited = s->seq;
            published_at = now_us();
            continue;
        }
        if (!s->answered)
            continue;
        s->answered = 0;
        {
            const armlcm_command_t *c = &s->gate.newest;
            int torque = c->mode == ARMLCM_COMMAND_T_MODE_TORQUE;
            set_mode(s, torque ? ARMLCM_DRIVER_STATUS_T_MODE_TORQUE : ARMLCM_DRIVER_STATUS_T_MODE_SAFE,
                     torque ? ARMLCM_DRIVER_STATUS_T_CAUSE_NONE : ARMLCM_DRIVER_STATUS_T_CAUSE_HOLD, now_us());
            step_and_publish(s, torque ? c->tau : NULL, fr);
        }
        s->awaited = s->seq;
        published_at = now_us();
    }
}

int main(int argc, char **argv)
{
    static sim s;   /* large (buffers): not on the stack */
    char err[1200], model_path[1100], tmpdir[] = "/tmp/armsim.XXXXXX";
    int rc = parse_args(argc, argv, &s.opt), tmp_made = 0, status = 0;
    recorder rec;
    frames fr;
    const char *url;
    struct sigaction sa;

    if (rc)
        return rc == 1 ? 0 : 2;
    armctl_auth_off(&s.auth);
    if (s.opt.key && armctl_auth_load_key(&s.auth, s.opt.key, err, sizeof err)) {
        fprintf(stderr, "armsim: --key: %s\n", err);
        return 2;
    }
    {
        const char *a = s.opt.arm;
        int conv = strstr(a, ".urdf") || strstr(a, ".toml");
        if (conv) {
            if (!mkdtemp(tmpdir)) {
                fprintf(stderr, "armsim: mkdtemp: %s\n", strerror(errno));
                return 2;
            }
            tmp_made = 1;
        }
        {
            const char *py = getenv("ARMCTL_PYTHON") ? getenv("ARMCTL_PYTHON") : ARMSIM_PYTHON;
            if (armsim_resolve_model(a, ARMSIM_MODELS_DIR, ARMSIM_REPO, py, tmpdir, model_path,
                                     sizeof model_path, err, sizeof err)) {
                fprintf(stderr, "armsim: %s\n", err);
                return 2;
            }
        }
    }
    if (armsim_plant_open(&s.p, model_path, s.opt.dt, s.opt.damping, err, sizeof err)) {
        fprintf(stderr, "armsim: %s\n", err);
        return 2;
    }
    if (tmp_made) {
        unlink(model_path);
        rmdir(tmpdir);
    }
    {
        /* default prefix: the arm name (file stem for a model file) in capitals */
        char pre[64];
        const char *p = s.opt.prefix;
        if (!p) {
            const char *b = strrchr(s.opt.arm, '/');
            size_t k = 0;
            b = b ? b + 1 : s.opt.arm;
            for (; b[k] && b[k] != '.' && k + 1 < sizeof pre; k++)
                pre[k] = (char)((b[k] >= 'a' && b[k] <= 'z') ? b[k] - 'a' + 'A' : b[k]);
            pre[k] = '\0';
            p = pre;
        }
        snprintf(s.ch_state, sizeof s.ch_state, "%s_STATE", p);
        snprintf(s.ch_command, sizeof s.ch_command, "%s_COMMAND", p);
        snprintf(s.ch_driver, sizeof s.ch_driver, "%s_DRIVER", p);
        snprintf(s.ch_hand, sizeof s.ch_hand, "%s_HAND", p);
        snprintf(s.ch_sim, sizeof s.ch_sim, "%s_SIM", p);
    }
    s.period_us = (int64_t)llround(s.opt.dt * 1e6);
    if (s.period_us < 1)
        s.period_us = 1;
    s.watchdog_us = (int64_t)llround(s.opt.watchdog_ms * 1000.0);
    armsim_cmd_init(&s.gate, s.p.n, s.watchdog_us);
    if (s.auth.on)
        armsim_cmd_auth(&s.gate, &s.auth, s.ch_command);
    s.seq = -1;
    s.awaited = -1;
    s.hand_seq = s.sim_seq = -1;
    s.mode = ARMLCM_DRIVER_STATUS_T_MODE_SAFE;
    s.cause = ARMLCM_DRIVER_STATUS_T_CAUSE_NO_COMMAND;

    url = s.opt.url ? s.opt.url : getenv("LCM_DEFAULT_URL");
    s.lc = lcm_create(url);
    if (!s.lc) {
        fprintf(stderr, "armsim: lcm_create(%s) failed\n", url ? url : "(default)");
        armsim_plant_close(&s.p);
        return 2;
    }
    lcm_subscribe(s.lc, s.ch_command, on_command, &s);
    lcm_subscribe(s.lc, s.ch_hand, on_hand, &s);
    lcm_subscribe(s.lc, s.ch_sim, on_sim, &s);

    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    memset(&fr, 0, sizeof fr);
    if (s.opt.record) {
        if (recorder_open(&rec, s.opt.record, s.p.m, s.opt.arm, !s.opt.lockstep) != 0) {
            fprintf(stderr, "armsim: --record: cannot start the renderer (OSMesa)\n");
            lcm_destroy(s.lc);
            armsim_plant_close(&s.p);
            return 2;
        }
        fr.rc = &rec;
        fr.every = 1.0 / s.opt.fps;
    }
    if (!s.opt.quiet)
        fprintf(stderr, "armsim: %s (%d arm joints, %d held off-chain) from %s, %s clock, dt %g s, "
                "channels %s / %s\n", s.opt.arm, s.p.n, s.p.nh, model_path,
                s.opt.lockstep ? "lockstep" : "realtime", s.opt.dt, s.ch_state, s.ch_command);
    publish_driver(&s, now_us());
    maybe_frame(&s, &fr);

    if (s.opt.lockstep)
        run_lockstep(&s, &fr);
    else
        run_realtime(&s, &fr);

    /* shutdown: the safe action (realtime: for one more step), the final state and status */
    if (g_stop) {
        int64_t now = now_us();
        s.mode = ARMLCM_DRIVER_STATUS_T_MODE_SAFE;
        s.cause = ARMLCM_DRIVER_STATUS_T_CAUSE_SHUTDOWN;
        if (s.opt.lockstep)
            publish_state(&s);   /* simulated time never advances without an answer */
        else
            step_and_publish(&s, NULL, &fr);
        publish_driver(&s, now);
    } else {
        publish_driver(&s, now_us());
    }
    if (fr.rc && recorder_close(&rec, s.opt.fps, s.opt.quiet) < 0) {
        fprintf(stderr, "armsim: --record: writing frames failed\n");
        status = 1;
    }
    if (s.opt.snapshot) {
        frame_maker fm;
        if (frame_maker_open(&fm, s.p.m, s.opt.arm) != 0 ||
            frame_maker_write(&fm, s.p.d->qpos, (double)s.steps * s.opt.dt, &s.mk, s.opt.snapshot) != 0) {
            fprintf(stderr, "armsim: --snapshot: cannot render or write %s\n", s.opt.snapshot);
            status = 1;
        }
        frame_maker_close(&fm);
    }
    if (!s.opt.quiet)
        fprintf(stderr, "armsim: exit after %lld steps (t = %.3f s), %lld commands applied, "
                "%lld watchdog trips, %lld lockstep timeouts\n", (long long)s.steps,
                (double)s.steps * s.opt.dt, (long long)s.gate.applied, (long long)s.trips,
                (long long)s.lockstep_timeouts);
    lcm_destroy(s.lc);
    armsim_plant_close(&s.p);
    return status;
}
