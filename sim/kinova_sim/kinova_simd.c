/* kinova_simd: the simulated Jaco2 behind libkinova_sim.so. It owns the
 * MuJoCo jaco2 model (through drivers/mujoco's armsim_plant, linked, not
 * copied: arm chain, fingers held by their PD) and the actuators' firmware
 * model (ksim_fw), and runs in real time: one 1 ms physics step per
 * millisecond of CLOCK_MONOTONIC whether or not anyone talks to it.
 *
 * The library connects over a UNIX SOCK_SEQPACKET socket; written messages
 * are handled by the firmware at once (or after a stall, if injected) and
 * their replies become readable --latency-us later (default 1250 us, the
 * reference's wait). Faults are chosen per run with --fault (see --help).
 * The log (--log) has one line per physics step with each joint's mode and
 * the torque applied, and one line per firmware event (mode switches, the
 * 200 ms timeout with the time of the last torque packet, refusals,
 * errors). Times are CLOCK_MONOTONIC microseconds, the clock of jaco2d's
 * STATE utime. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include "armsim_plant.h"
#include "ksim_fw.h"

#ifndef KSIM_MODEL
#define KSIM_MODEL "sim/models/jaco2.xml"
#endif

#define PENDING_CAP 1024
#define INBOX_CAP 64
#define DT_US 1000
#define KSIM_PI 3.14159265358979323846

static volatile sig_atomic_t g_stop;
static void on_signal(int s)
{
    (void)s;
    g_stop = 1;
}

static int64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

typedef struct faults {
    double drop, late, dup, corrupt, wrongaddr;
    int64_t late_us;
    int err_joint;             /* -1 none */
    int64_t err_at_ms;
    int64_t stall_ms, stall_at_ms;   /* stall_ms 0: none */
    int64_t dead_at_ms;        /* -1 none */
    int sign;
    unsigned mute;             /* bit i: joint i never answers */
    int stall_done, err_done;
} faults;

typedef struct pending {
    int64_t due;
    RS485_Message m;
} pending;

typedef struct inbox_item {
    int64_t due;
    ksim_pkt p;
} inbox_item;

typedef struct simd {
    armsim_plant p;
    ksim_fw fw;
    ksim_meas meas;
    faults f;
    int64_t latency_us;
    uint64_t rng;
    int lfd, cfd;
    int64_t t_activate;        /* first RS485_Activate (-1: not yet) */
    pending q[PENDING_CAP];
    int nq;
    inbox_item in[INBOX_CAP];
    int nin;
    FILE *log;
    int finger_q[KSIM_NF];     /* hand index of each finger's proximal joint */
    double max_hw[KSIM_NJ];
    int64_t steps, dropped, written, replies;
} simd;

static double urand(simd *s)
{
    s->rng ^= s->rng << 13;
    s->rng ^= s->rng >> 7;
    s->rng ^= s->rng << 17;
    return (double)(s->rng >> 11) / 9007199254740992.0;
}

static void usage(FILE *o)
{
    fprintf(o,
        "usage: kinova_simd --socket PATH [options]\n"
        "\n"
        "The simulated Kinova Jaco2 behind libkinova_sim.so (set KINOVA_SIM_SOCKET=PATH for\n"
        "the library). MuJoCo jaco2 model, actuator firmware model, 1 ms steps in real time.\n"
        "\n"
        "  --socket PATH        UNIX socket to listen on (required)\n"
        "  --model FILE         MJCF model (default " KSIM_MODEL ")\n"
        "  --latency-us US      reply latency after a write (default 1250)\n"
        "  --log FILE           per-step mode + applied torque, and firmware events\n"
        "  --start-q Q0,..,Q5   initial joint angles, rad (default: the model's rest keyframe)\n"
        "  --fault SPEC         inject a fault (repeatable); times are ms after RS485_Activate:\n"
        "                         drop=P  late=P[:US]  dup=P  corrupt=P  wrongaddr=P\n"
        "                         (each reply with probability P: dropped, US (default 2000) late,\n"
        "                         sent twice, a random byte flipped, from address 0x1f)\n"
        "                         error=J@MS   actuator J reports error 1 (temperature) at MS\n"
        "                         stall=D@MS   the first write at or after MS is accepted D ms late\n"
        "                         dead=MS      from MS on the actuators hear nothing and answer\n"
        "                                      nothing (a dead RS-485 bus behind a live USB link)\n"
        "                         sign         the torque sensor reports +torque (wrong sign)\n"
        "                         mute=J       joint J never answers\n"
        "  --seed N             fault random seed (default 1)\n"
        "  --duration S         exit after S s\n"
        "  --exit-with-parent   exit when the parent process dies (test launchers)\n"
        "  --quiet              no start/exit lines\n"
        "Exit status: 0 ok (SIGINT/SIGTERM or --duration), 2 usage or setup error.\n");
}

static int parse_fault(faults *f, const char *s)
{
    char *e;
    if (!strcmp(s, "sign")) {
        f->sign = 1;
        return 0;
    }
#define PROB(name, field)                                                       \
    if (!strncmp(s, name "=", strlen(name) + 1)) {                              \
        f->field = strtod(s + strlen(name) + 1, &e);                            \
        if (!strcmp(name, "late") && *e == ':')                                 \
            f->late_us = strtoll(e + 1, &e, 10);                                \
        return (*e || !(f->field >= 0 && f->field <= 1)) ? -1 : 0;              \
    }
    PROB("drop", drop)
    PROB("late", late)
    PROB("dup", dup)
    PROB("corrupt", corrupt)
    PROB("wrongaddr", wrongaddr)
#undef PROB
    if (!strncmp(s, "error=", 6)) {
        f->err_joint = (int)strtol(s + 6, &e, 10);
        if (*e != '@' || f->err_joint < 0 || f->err_joint >= KSIM_NJ)
            return -1;
        f->err_at_ms = strtoll(e + 1, &e, 10);
        return *e ? -1 : 0;
    }
    if (!strncmp(s, "stall=", 6)) {
        f->stall_ms = strtoll(s + 6, &e, 10);
        if (*e != '@' || f->stall_ms <= 0)
            return -1;
        f->stall_at_ms = strtoll(e + 1, &e, 10);
        return *e ? -1 : 0;
    }
    if (!strncmp(s, "mute=", 5)) {
        long j = strtol(s + 5, &e, 10);
        if (*e || j < 0 || j >= KSIM_NJ)
            return -1;
        f->mute |= 1u << j;
        return 0;
    }
    if (!strncmp(s, "dead=", 5)) {
        f->dead_at_ms = strtoll(s + 5, &e, 10);
        return (*e || f->dead_at_ms < 0) ? -1 : 0;
    }
    return -1;
}

static void read_meas(simd *s)
{
    double q[ARMSIM_NMAX], dq[ARMSIM_NMAX], hq[ARMSIM_HMAX];
    armsim_plant_read(&s->p, q, dq, hq);
    for (int i = 0; i < KSIM_NJ; i++) {
        s->meas.pos_deg[i] = q[i] * (180.0 / KSIM_PI);
        s->meas.vel_deg_s[i] = dq[i] * (180.0 / KSIM_PI);
        s->meas.torque[i] = s->p.tau_applied[i];
    }
    for (int k = 0; k < KSIM_NF; k++)
        s->meas.finger_deg[k] = s->finger_q[k] >= 0 ? hq[s->finger_q[k]] * (180.0 / KSIM_PI) : 0;
}

static const char *ev_name(int k)
{
    switch (k) {
    case KSIM_EV_TORQUE_MODE: return "torque_mode";
    case KSIM_EV_POSITION_MODE: return "position_mode";
    case KSIM_EV_TIMEOUT: return "torque_timeout";
    case KSIM_EV_REFUSED: return "switch_refused";
    case KSIM_EV_OVER_LIMIT: return "over_limit";
    case KSIM_EV_ERROR_RAISED: return "error_raised";
    case KSIM_EV_ERROR_CLEARED: return "error_cleared";
    default: return "?";
    }
}

static void flush_events(simd *s)
{
    for (int k = 0; k < s->fw.nev; k++) {
        const ksim_event *e = &s->fw.ev[k];
        if (s->log)
            fprintf(s->log, "E %lld %d %s %.6g %.6g %lld\n", (long long)e->t_us, e->joint, ev_name(e->kind),
                    e->a, e->b, (long long)e->last_torque_us);
    }
    s->fw.nev = 0;
}

static int64_t since_activate_ms(const simd *s, int64_t now)
{
    return s->t_activate < 0 ? -1 : (now - s->t_activate) / 1000;
}

/* t_write: when the library's RS485_Write was called (the latency counts from it) */
static void schedule(simd *s, const RS485_Message *m, int64_t now, int64_t t_write)
{
    int copies = 1;
    int64_t due = (t_write > 0 && t_write <= now ? t_write : now) + s->latency_us;
    RS485_Message r = *m;
    int64_t t = since_activate_ms(s, now);
    if (s->f.dead_at_ms >= 0 && t >= s->f.dead_at_ms)
        return;
    if (m->SourceAddress >= 0x10 && m->SourceAddress < 0x10 + KSIM_NJ && (s->f.mute >> (m->SourceAddress - 0x10) & 1u))
        return;
    if (s->f.drop > 0 && urand(s) < s->f.drop) {
        s->dropped++;
        return;
    }
    if (s->f.late > 0 && urand(s) < s->f.late)
        due += s->f.late_us;
    if (s->f.dup > 0 && urand(s) < s->f.dup)
        copies = 2;
    if (s->f.corrupt > 0 && urand(s) < s->f.corrupt) {
        unsigned char *b = (unsigned char *)&r;
        int k = (int)(urand(s) * 20);
        b[k < 20 ? k : 19] ^= (unsigned char)(1u << (int)(urand(s) * 8));
    }
    if (s->f.wrongaddr > 0 && urand(s) < s->f.wrongaddr)
        r.SourceAddress = 0x1f;
    while (copies-- > 0 && s->nq < PENDING_CAP) {
        /* keep the queue ordered by due time (late replies overtake nothing) */
        int k = s->nq++;
        while (k > 0 && s->q[k - 1].due > due) {
            s->q[k] = s->q[k - 1];
            k--;
        }
        s->q[k].due = due;
        s->q[k].m = r;
    }
}

static void send_pkt(simd *s, uint32_t type, uint32_t n, const RS485_Message *m)
{
    ksim_pkt p;
    if (s->cfd < 0)
        return;
    memset(&p, 0, sizeof p);
    p.type = type;
    p.n = n;
    if (m)   /* an ACK carries only the count */
        memcpy(p.m, m, sizeof(RS485_Message) * n);
    if (send(s->cfd, &p, KSIM_PKT_HEAD + (m ? sizeof(RS485_Message) * n : 0), MSG_NOSIGNAL | MSG_DONTWAIT) < 0 &&
        errno != EAGAIN) {
        close(s->cfd);
        s->cfd = -1;
    }
}

/* Handle a write packet now (its due time came): firmware, replies, ACK. */
static void process_write(simd *s, const ksim_pkt *p, int64_t now)
{
    uint32_t n = p->n > KSIM_MSG_MAX_PER_PACKET ? KSIM_MSG_MAX_PER_PACKET : p->n;
    for (uint32_t i = 0; i < n; i++) {
        RS485_Message out[3];
        int k = ksim_fw_handle(&s->fw, &p->m[i], &s->meas, now, out);
        for (int j = 0; j < k; j++)
            schedule(s, &out[j], now, p->t_us);
        s->written++;
    }
    flush_events(s);
    send_pkt(s, KSIM_PKT_ACK, n, NULL);
}

static void on_client_packet(simd *s, const ksim_pkt *p, int64_t now)
{
    if (p->type == KSIM_PKT_ACTIVATE) {
        if (s->t_activate < 0)
            s->t_activate = now;
        send_pkt(s, KSIM_PKT_ACK, 0, NULL);
        return;
    }
    if (p->type != KSIM_PKT_WRITE)
        return;
    {
        int64_t due = now, t = since_activate_ms(s, now);
        if (s->f.dead_at_ms >= 0 && t >= s->f.dead_at_ms) {
            /* a dead bus: the USB side accepts the packets, no actuator hears them */
            send_pkt(s, KSIM_PKT_ACK, p->n, NULL);
            return;
        }
        if (s->f.stall_ms > 0 && !s->f.stall_done && t >= s->f.stall_at_ms) {
            s->f.stall_done = 1;
            due = now + s->f.stall_ms * 1000;
        }
        if (s->nin > 0 || due > now) {
            /* behind a stalled one, or stalled itself: wait in the inbox, in order */
            if (s->nin < INBOX_CAP) {
                int64_t d = s->nin > 0 && s->in[s->nin - 1].due > due ? s->in[s->nin - 1].due : due;
                s->in[s->nin].due = d;
                s->in[s->nin].p = *p;
                s->nin++;
            }
            return;
        }
        process_write(s, p, now);
    }
}

static void send_due(simd *s, int64_t now)
{
    int k = 0;
    while (k < s->nq && s->q[k].due <= now) {
        RS485_Message b[KSIM_MSG_MAX_PER_PACKET];
        int n = 0;
        while (n < KSIM_MSG_MAX_PER_PACKET && k < s->nq && s->q[k].due <= now)
            b[n++] = s->q[k++].m;
        send_pkt(s, KSIM_PKT_REPLY, (uint32_t)n, b);
        s->replies += n;
    }
    if (k) {
        memmove(s->q, s->q + k, sizeof(pending) * (size_t)(s->nq - k));
        s->nq -= k;
    }
    while (s->nin > 0 && s->in[0].due <= now) {
        ksim_pkt p = s->in[0].p;
        memmove(s->in, s->in + 1, sizeof(inbox_item) * (size_t)(s->nin - 1));
        s->nin--;
        process_write(s, &p, now);
    }
}

static void physics_step(simd *s, int64_t now)
{
    double tau[KSIM_NJ], bias[KSIM_NJ], hq[ARMSIM_HMAX];
    int t = (int)since_activate_ms(s, now);
    if (s->f.err_joint >= 0 && !s->f.err_done && s->t_activate >= 0 && t >= s->f.err_at_ms) {
        s->f.err_done = 1;
        ksim_fw_raise(&s->fw, s->f.err_joint, 1, now);
    }
    for (int i = 0; i < KSIM_NJ; i++)
        bias[i] = s->p.d->qfrc_bias[s->p.dadr[i]];
    ksim_fw_torques(&s->fw, &s->meas, bias, s->max_hw, now, tau);
    /* fingers: the proximal joints follow their targets, the distal ones held at the reference */
    for (int h = 0; h < s->p.nh; h++)
        hq[h] = s->p.href[h];
    for (int k = 0; k < KSIM_NF; k++)
        if (s->finger_q[k] >= 0)
            hq[s->finger_q[k]] = s->fw.finger_target_deg[k] * (KSIM_PI / 180.0);
    armsim_plant_hand(&s->p, 3, hq);
    armsim_plant_step(&s->p, tau);
    s->steps++;
    read_meas(s);
    if (s->log) {
        char modes[KSIM_NJ + 1];
        for (int i = 0; i < KSIM_NJ; i++)
            modes[i] = s->fw.j[i].mode == KSIM_MODE_TORQUE ? 'T' : 'P';
        modes[KSIM_NJ] = '\0';
        fprintf(s->log, "S %lld %s %.5f %.5f %.5f %.5f %.5f %.5f\n", (long long)now, modes,
                s->p.tau_applied[0], s->p.tau_applied[1], s->p.tau_applied[2], s->p.tau_applied[3],
                s->p.tau_applied[4], s->p.tau_applied[5]);
    }
    flush_events(s);
}

static int listen_on(const char *path)
{
    struct sockaddr_un a;
    char tmp[sizeof a.sun_path];
    int fd;
    if (strlen(path) + 5 >= sizeof a.sun_path) {
        fprintf(stderr, "kinova_simd: socket path too long: %s\n", path);
        return -1;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    fd = socket(AF_UNIX, SOCK_SEQPACKET, 0);
    if (fd < 0)
        return -1;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    strcpy(a.sun_path, tmp);
    unlink(tmp);
    /* bind + listen on a temporary name, then rename: the path appears only
     * once it accepts connections */
    if (bind(fd, (struct sockaddr *)&a, sizeof a) != 0 || listen(fd, 4) != 0 || rename(tmp, path) != 0) {
        fprintf(stderr, "kinova_simd: cannot listen on %s: %s\n", path, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

int main(int argc, char **argv)
{
    static simd s;
    const char *sock = NULL, *model = KSIM_MODEL, *logpath = NULL, *startq = NULL;
    double duration = -1;
    int quiet = 0, with_parent = 0;
    char err[1200];
    int64_t next, t0;
    struct sigaction sa;

    memset(&s, 0, sizeof s);
    s.latency_us = 1250;
    s.rng = 1;
    s.f.late_us = 2000;
    s.f.err_joint = -1;
    s.f.dead_at_ms = -1;
    s.t_activate = -1;
    s.cfd = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        }
        if (!strcmp(a, "--quiet")) {
            quiet = 1;
            continue;
        }
        if (!strcmp(a, "--exit-with-parent")) {
            with_parent = 1;
            continue;
        }
        if (!v) {
            fprintf(stderr, "kinova_simd: %s needs a value (see --help)\n", a);
            return 2;
        }
        i++;
        if (!strcmp(a, "--socket")) sock = v;
        else if (!strcmp(a, "--model")) model = v;
        else if (!strcmp(a, "--log")) logpath = v;
        else if (!strcmp(a, "--start-q")) startq = v;
        else if (!strcmp(a, "--latency-us")) {
            char *e;
            s.latency_us = strtoll(v, &e, 10);
            if (*e || s.latency_us < 0 || s.latency_us > 1000000) {
                fprintf(stderr, "kinova_simd: --latency-us must be 0..1000000, not '%s'\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--seed")) {
            s.rng = strtoull(v, NULL, 10) * 2654435761u + 1;
        } else if (!strcmp(a, "--duration")) {
            duration = strtod(v, NULL);
        } else if (!strcmp(a, "--fault")) {
            if (parse_fault(&s.f, v) != 0) {
                fprintf(stderr, "kinova_simd: bad --fault '%s' (see --help)\n", v);
                return 2;
            }
        } else {
            fprintf(stderr, "kinova_simd: unknown option '%s' (see --help)\n", a);
            return 2;
        }
    }
    if (!sock) {
        fprintf(stderr, "kinova_simd: --socket is required (see --help)\n");
        return 2;
    }
    if (with_parent)
        prctl(PR_SET_PDEATHSIG, SIGTERM);
    s.f.sign = s.f.sign ? 1 : 0;
    if (armsim_plant_open(&s.p, model, DT_US * 1e-6, 0.0, err, sizeof err) != 0) {
        fprintf(stderr, "kinova_simd: %s\n", err);
        return 2;
    }
    if (s.p.n != KSIM_NJ) {
        fprintf(stderr, "kinova_simd: %s has %d arm joints, the Jaco2 has %d\n", model, s.p.n, KSIM_NJ);
        return 2;
    }
    if (startq) {
        const char *c = startq;
        for (int i = 0; i < KSIM_NJ; i++) {
            char *e;
            s.p.d->qpos[s.p.qadr[i]] = strtod(c, &e);
            if (e == c || (i < KSIM_NJ - 1 && *e != ',') || (i == KSIM_NJ - 1 && *e)) {
                fprintf(stderr, "kinova_simd: --start-q needs 6 comma-separated angles\n");
                return 2;
            }
            c = e + 1;
        }
        mj_forward(s.p.m, s.p.d);
    }
    {
        static const char *const names[KSIM_NF] = { "joint_thumb", "joint_index", "joint_pinky" };
        for (int k = 0; k < KSIM_NF; k++) {
            int jid = mj_name2id(s.p.m, mjOBJ_JOINT, names[k]);
            s.finger_q[k] = -1;
            for (int h = 0; h < s.p.nh; h++)
                if (s.p.hjnt[h] == jid)
                    s.finger_q[k] = h;
        }
    }
    for (int i = 0; i < KSIM_NJ; i++) {
        int act = s.p.act[i];
        s.max_hw[i] = act >= 0 && s.p.m->actuator_ctrllimited[act] ? s.p.m->actuator_ctrlrange[2 * act + 1] : 100;
    }
    mj_forward(s.p.m, s.p.d);
    read_meas(&s);
    ksim_fw_init(&s.fw, &s.meas);
    s.fw.sign_flip = s.f.sign;
    if (logpath) {
        s.log = fopen(logpath, "w");
        if (!s.log) {
            fprintf(stderr, "kinova_simd: cannot write %s: %s\n", logpath, strerror(errno));
            return 2;
        }
        setvbuf(s.log, NULL, _IOFBF, 1 << 16);
        fprintf(s.log, "# kinova_simd log: S t_us modes(P/T x6) tau0..tau5 N.m | "
                "E t_us joint event a b last_torque_packet_us (t: CLOCK_MONOTONIC us)\n");
    }
    s.lfd = listen_on(sock);
    if (s.lfd < 0)
        return 2;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (!quiet)
        fprintf(stderr, "kinova_simd: %s, socket %s, latency %lld us\n", model, sock, (long long)s.latency_us);

    t0 = now_us();
    next = t0 + DT_US;
    while (!g_stop && (duration < 0 || now_us() - t0 < (int64_t)(duration * 1e6))) {
        int64_t now = now_us(), wake = next;
        fd_set rd;
        struct timespec ts;
        int maxfd = s.lfd;
        if (s.nq > 0 && s.q[0].due < wake)
            wake = s.q[0].due;
        if (s.nin > 0 && s.in[0].due < wake)
            wake = s.in[0].due;
        FD_ZERO(&rd);
        FD_SET(s.lfd, &rd);
        if (s.cfd >= 0) {
            FD_SET(s.cfd, &rd);
            if (s.cfd > maxfd)
                maxfd = s.cfd;
        }
        if (wake < now)
            wake = now;
        ts.tv_sec = (time_t)((wake - now) / 1000000);
        ts.tv_nsec = (long)((wake - now) % 1000000) * 1000;
        if (pselect(maxfd + 1, &rd, NULL, NULL, &ts, NULL) > 0) {
            now = now_us();
            if (FD_ISSET(s.lfd, &rd)) {
                int c = accept(s.lfd, NULL, NULL);
                if (c >= 0) {
                    if (s.cfd >= 0)
                        close(s.cfd);   /* a new library instance replaces the old one */
                    s.cfd = c;
                    s.nq = 0;
                    s.nin = 0;
                }
            }
            if (s.cfd >= 0 && FD_ISSET(s.cfd, &rd)) {
                ksim_pkt p;
                ssize_t n;
                while ((n = recv(s.cfd, &p, sizeof p, MSG_DONTWAIT)) > 0)
                    if (n >= KSIM_PKT_HEAD)
                        on_client_packet(&s, &p, now);
                if (n == 0) {
                    close(s.cfd);
                    s.cfd = -1;
                    s.nq = 0;
                    s.nin = 0;
                }
            }
        }
        now = now_us();
        send_due(&s, now);
        if (now >= next) {
            physics_step(&s, now);
            next += DT_US;
            if (now - next > 100 * DT_US)
                next = now + DT_US;   /* a long stall: no burst of catch-up steps */
        }
    }
    if (s.log) {
        fprintf(s.log, "# end\n");   /* readers wait for it: the log is complete */
        fclose(s.log);
    }
    close(s.lfd);
    unlink(sock);
    if (s.cfd >= 0)
        close(s.cfd);
    if (!quiet)
        fprintf(stderr, "kinova_simd: exit after %lld steps, %lld messages, %lld replies (%lld dropped), "
                "%lld torque packets, %lld switches refused\n", (long long)s.steps, (long long)s.written,
                (long long)s.replies, (long long)s.dropped, (long long)s.fw.torque_packets,
                (long long)s.fw.refused);
    armsim_plant_close(&s.p);
    return 0;
}
