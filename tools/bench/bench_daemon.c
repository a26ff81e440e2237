/* bench_daemon: armctld's timings as `make bench` lines. Run inside
 * tests/netns-run (udpm on the namespace's lo only).
 *
 *   bench_daemon rtt ARMCTLD N
 *       daemon_state_to_command_udpm: a STATE published -> the COMMAND that
 *       answers it received, through armctld (lockstep, ur5, OSC running a
 *       target), vs= lcm_udpm_state_command_rtt measured in the same run the
 *       way bench_lcm does (a bare pong process): added_us = the difference
 *       of the medians (target <= 10 us). Then the same through an armctld
 *       with --key (auth=1): daemon_state_to_command_udpm_auth vs= the
 *       line without (auth=0) of the same run; its added_us is the whole
 *       cost of authentication on the loop: this end signs each STATE and
 *       verifies each COMMAND, armctld verifies the STATE and signs the
 *       COMMAND (4 HMAC-SHA512-256 of ~0.4 kB per round trip).
 *   bench_daemon rtf ARMCTLD ARMSIM SECONDS
 *       lockstep_rtf_ur5: armsim and armctld in lockstep reaching a target;
 *       rtf = simulated seconds per wall second (target >= 20); median and
 *       p99 of the wall time per step (between consecutive STATEs).
 *   bench_daemon jitter ARMCTLD ARMSIM SECONDS
 *       daemon_jitter_1khz: armctld realtime at 1 kHz against armsim
 *       realtime for SECONDS; the whole run's wake-up jitter (p50, p99, max)
 *       from armctld's --jitter-histogram and its overruns (target p99 <= 50
 *       us, reported, not asserted).
 * Benchmark tool: it uses the heap, processes and the OS freely. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>
#include <sodium.h>

#include "bench_timing.h"
#include "msg_auth.h"
#include "msg_check.h"
#include "msg_decode.h"

typedef struct wire {
    lcm_t *lc;
    unsigned char out[4096];
    int64_t answered;          /* state_seq of the newest COMMAND */
    int64_t cmd_count;
    int64_t state_utime;       /* newest STATE (rtf) */
    int64_t states;
    int64_t status_overruns;
    int64_t pong_count;
    double *arrivals;          /* rtf: wall time of each STATE (capacity cap) */
    int n_arrivals, cap;
    armctl_auth auth;          /* rtt auth=1: sign STATEs, verify COMMANDs (off: no-ops) */
} wire;

static void sleep_s(double s)
{
    struct timespec d;
    d.tv_sec = (time_t)s;
    d.tv_nsec = (long)((s - (double)d.tv_sec) * 1e9);
    nanosleep(&d, NULL);
}

static pid_t spawn(char *const argv[])
{
    pid_t p = fork();
    if (p == 0) {
        execv(argv[0], argv);
        _exit(127);
    }
    return p;
}

static int stop(pid_t p)
{
    int st = 0;
    kill(p, SIGTERM);
    waitpid(p, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void on_command(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    wire *w = u;
    armlcm_command_t c;
    if (armctl_auth_verify(&w->auth, ch, rb->data, rb->data_size, armctl_auth_now_us(), NULL) == ARMCTL_OK &&
        armctl_msg_decode_command(rb->data, rb->data_size, &c, NULL) == ARMCTL_OK) {
        w->answered = c.state_seq;
        w->cmd_count++;
    }
}

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    wire *w = u;
    armlcm_state_t s;
    (void)ch;
    if (armctl_msg_decode_state(rb->data, rb->data_size, &s, NULL) == ARMCTL_OK) {
        w->state_utime = s.utime;
        w->states++;
        if (w->arrivals && w->n_arrivals < w->cap)
            w->arrivals[w->n_arrivals++] = bench_now_us();
    }
}

/* The bare pong of bench_lcm: answer each state with a command echoing its seq. */
static void on_pong_state(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    wire *w = u;
    armlcm_state_t s;
    armlcm_command_t c;
    int len;
    (void)ch;
    if (armctl_msg_decode_state(rb->data, rb->data_size, &s, NULL) != ARMCTL_OK)
        return;
    memset(&c, 0, sizeof c);
    c.state_seq = s.seq;
    c.state_utime = s.utime;
    c.seq = w->pong_count++;
    c.mode = ARMLCM_COMMAND_T_MODE_TORQUE;
    c.n = s.n;
    len = armlcm_command_t_encode(w->out, 0, (int)sizeof w->out, &c);
    lcm_publish(w->lc, "BASE_COMMAND", w->out, (unsigned)len);
    if (s.seq < 0)
        w->answered = -9;
}

static void publish_target(wire *w, const char *ch, const double pos[3])
{
    armlcm_target_t t;
    struct timespec ts;
    int len;
    memset(&t, 0, sizeof t);
    clock_gettime(CLOCK_REALTIME, &ts);
    t.seq = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
    t.kind = ARMLCM_TARGET_T_KIND_TASK;
    memcpy(t.position, pos, sizeof t.position);
    t.ctrlr_dof[0] = t.ctrlr_dof[1] = t.ctrlr_dof[2] = 1;
    t.ref_frame = ARMLCM_TARGET_T_FRAME_EE;
    t.quat[0] = 1;
    len = armlcm_target_t_encode(w->out, 0, (int)sizeof w->out, &t);
    armctl_auth_sign(&w->auth, ch, w->out, (size_t)len, armctl_auth_now_us());
    lcm_publish(w->lc, ch, w->out, (unsigned)len);
}

/* Round trips of n states on prefix P; returns the count measured into rtt. */
static int round_trips(wire *w, const char *state_ch, int n, double *rtt, const double *q)
{
    int got = 0;
    for (int i = 0; i < n + 100; i++) {
        armlcm_state_t s;
        double t0;
        int len;
        memset(&s, 0, sizeof s);
        s.seq = i;
        s.utime = (int64_t)i * 1000;
        s.n = 6;
        if (q)
            memcpy(s.q, q, sizeof(double) * 6);
        len = armlcm_state_t_encode(w->out, 0, (int)sizeof w->out, &s);
        w->answered = -2;
        t0 = bench_now_us();
        armctl_auth_sign(&w->auth, state_ch, w->out, (size_t)len, armctl_auth_now_us());
        lcm_publish(w->lc, state_ch, w->out, (unsigned)len);
        while (w->answered != i)
            if (lcm_handle_timeout(w->lc, 200) <= 0)
                break;
        if (w->answered == i && i >= 100)   /* warm-up */
            rtt[got++] = bench_now_us() - t0;
    }
    return got;
}

/* n round trips through an armctld on prefix P (lockstep, OSC running a
 * target), with --key key when key is not NULL; returns the count in rtt. */
static int through_daemon(wire *w, const char *armctld, const char *P, const char *key, int n, double *rtt)
{
    static const double q_rest[6] = {0, -1.5707963267948966, 1.5707963267948966, -1.5707963267948966,
                                     -1.5707963267948966, 0};
    static const double goal[3] = {-0.39, -0.31, 0.23};
    char ch_state[64], ch_target[64], ch_command[64];
    pid_t d;
    int got;
    snprintf(ch_state, sizeof ch_state, "%s_STATE", P);
    snprintf(ch_target, sizeof ch_target, "%s_TARGET", P);
    snprintf(ch_command, sizeof ch_command, "%s_COMMAND", P);
    lcm_subscribe(w->lc, ch_command, on_command, w);
    {
        char *argv[] = {(char *)armctld, "--arm", "ur5", "--prefix", (char *)P, "--clock", "lockstep", "--quiet",
                        "--stale-ms", "5000", key ? "--key" : NULL, (char *)key, NULL};
        d = spawn(argv);
    }
    sleep_s(0.5);
    publish_target(w, ch_target, goal);
    sleep_s(0.1);
    got = round_trips(w, ch_state, n, rtt, q_rest);
    stop(d);
    return got;
}

/* A fresh random key in a mode-600 temporary file (path written to path[]). */
static int make_key(char path[], armctl_auth *a)
{
    unsigned char k[ARMCTL_AUTH_KEYBYTES];
    char err[512];
    int fd = mkstemp(path), ok;
    if (fd < 0 || armctl_auth_init(a, (const unsigned char[ARMCTL_AUTH_KEYBYTES]){0}, 0))
        return -1;
    randombytes_buf(k, sizeof k);
    ok = write(fd, k, sizeof k) == (ssize_t)sizeof k;
    close(fd);
    if (!ok || armctl_auth_load_key(a, path, err, sizeof err)) {
        fprintf(stderr, "bench_daemon: %s\n", err);
        return -1;
    }
    return 0;
}

static int bench_rtt(const char *armctld, int n)
{
    double *rtt = malloc(sizeof(double) * (size_t)n), med, p99, bmed, bp99, amed, ap99;
    char key[] = "/tmp/bench-daemon-key-XXXXXX";
    wire w;
    pid_t pong;
    int got;
    memset(&w, 0, sizeof w);
    /* baseline: the bare pong */
    pong = fork();
    if (pong == 0) {
        wire p;
        memset(&p, 0, sizeof p);
        p.lc = lcm_create(NULL);
        if (!p.lc)
            _exit(3);
        lcm_subscribe(p.lc, "BASE_STATE", on_pong_state, &p);
        while (p.answered != -9 && lcm_handle_timeout(p.lc, 5000) > 0)
            ;
        lcm_destroy(p.lc);
        _exit(0);
    }
    w.lc = lcm_create(NULL);
    if (!w.lc) {
        fprintf(stderr, "bench_daemon: lcm_create failed (run inside tests/netns-run)\n");
        return 1;
    }
    lcm_subscribe(w.lc, "BASE_COMMAND", on_command, &w);
    sleep_s(0.2);
    got = round_trips(&w, "BASE_STATE", n, rtt, NULL);
    {
        armlcm_state_t s;
        int len;
        memset(&s, 0, sizeof s);
        s.seq = -1;
        s.n = 6;
        len = armlcm_state_t_encode(w.out, 0, (int)sizeof w.out, &s);
        lcm_publish(w.lc, "BASE_STATE", w.out, (unsigned)len);
    }
    waitpid(pong, NULL, 0);
    if (got < 10) {
        fprintf(stderr, "bench_daemon: baseline: only %d round trips\n", got);
        return 1;
    }
    bench_stats(rtt, got, &bmed, &bp99);
    printf("bench: lcm_udpm_state_command_rtt median_us=%.1f p99_us=%.1f (bench_daemon's baseline)\n", bmed, bp99);
    /* through armctld, OSC running: without authentication, then with */
    got = through_daemon(&w, armctld, "BD", NULL, n, rtt);
    if (got < 10) {
        fprintf(stderr, "bench_daemon: armctld: only %d round trips\n", got);
        return 1;
    }
    bench_stats(rtt, got, &med, &p99);
    printf("bench: daemon_state_to_command_udpm median_us=%.1f p99_us=%.1f vs=lcm_udpm_state_command_rtt "
           "ratio=%.2f added_us=%.1f target_added_us=10 auth=0 n=%d\n", med, p99, bmed / med, med - bmed, got);
    if (make_key(key, &w.auth)) {
        fprintf(stderr, "bench_daemon: cannot make a key file\n");
        return 1;
    }
    {
        /* the primitive alone: verify one signed STATE (what armctld adds per tick) */
        armctl_auth rx = w.auth;
        armlcm_state_t s;
        int len, k = n < 1000 ? 1000 : n;
        double *v = malloc(sizeof(double) * (size_t)k), vmed, vp99;
        memset(&s, 0, sizeof s);
        s.n = 6;
        len = armlcm_state_t_encode(w.out, 0, (int)sizeof w.out, &s);
        for (int i = 0; i < k; i++) {
            double t0;
            int64_t now = armctl_auth_now_us();
            armctl_auth_sign(&w.auth, "BDA_STATE", w.out, (size_t)len, now);
            t0 = bench_now_us();
            if (armctl_auth_verify(&rx, "BDA_STATE", w.out, (size_t)len, now, NULL) != ARMCTL_OK)
                return 1;
            v[i] = bench_now_us() - t0;
        }
        bench_stats(v, k, &vmed, &vp99);
        printf("bench: auth_verify_state median_us=%.2f p99_us=%.2f bytes=%d n=%d\n", vmed, vp99, len, k);
        free(v);
    }
    got = through_daemon(&w, armctld, "BDA", key, n, rtt);
    unlink(key);
    if (got < 10) {
        fprintf(stderr, "bench_daemon: armctld --key: only %d round trips\n", got);
        return 1;
    }
    bench_stats(rtt, got, &amed, &ap99);
    printf("bench: daemon_state_to_command_udpm_auth median_us=%.1f p99_us=%.1f vs=daemon_state_to_command_udpm "
           "ratio=%.2f added_us=%.1f auth=1 n=%d\n", amed, ap99, med / amed, amed - med, got);
    free(rtt);
    lcm_destroy(w.lc);
    return 0;
}

static int bench_rtf(const char *armctld, const char *armsim, double seconds)
{
    static const double goal[3] = {-0.39, -0.31, 0.23};
    wire w;
    pid_t sim, d;
    double t0, t1;
    int64_t u0, u1, s0, s1;
    memset(&w, 0, sizeof w);
    w.lc = lcm_create(NULL);
    if (!w.lc) {
        fprintf(stderr, "bench_daemon: lcm_create failed (run inside tests/netns-run)\n");
        return 1;
    }
    lcm_subscribe(w.lc, "RTF_STATE", on_state, &w);
    {
        char *a[] = {(char *)armsim, "--arm", "ur5", "--prefix", "RTF", "--clock", "lockstep", "--quiet", NULL};
        char *b[] = {(char *)armctld, "--arm", "ur5", "--prefix", "RTF", "--clock", "lockstep", "--quiet", NULL};
        sim = spawn(a);
        d = spawn(b);
    }
    for (double t = bench_now_us(); w.states < 100 && bench_now_us() - t < 20e6;)
        lcm_handle_timeout(w.lc, 100);
    publish_target(&w, "RTF_TARGET", goal);
    /* warm up, then measure simulated time over a wall-clock window */
    for (double t = bench_now_us(); bench_now_us() - t < 0.5e6;)
        lcm_handle_timeout(w.lc, 50);
    w.cap = 1000000;
    w.arrivals = malloc(sizeof(double) * (size_t)w.cap);
    u0 = w.state_utime;
    s0 = w.states;
    t0 = bench_now_us();
    while ((t1 = bench_now_us()) - t0 < seconds * 1e6)
        lcm_handle_timeout(w.lc, 50);
    u1 = w.state_utime;
    s1 = w.states;
    w.cap = 0;
    stop(d);
    stop(sim);
    lcm_destroy(w.lc);
    if (s1 - s0 < 10) {
        fprintf(stderr, "bench_daemon: rtf: only %lld states\n", (long long)(s1 - s0));
        return 1;
    }
    {
        /* median / p99 of the wall time between consecutive states (one step each) */
        double sim_s = (double)(u1 - u0) * 1e-6, wall_s = (t1 - t0) * 1e-6, med, p99;
        int k = w.n_arrivals - 1;
        for (int i = 0; i < k; i++)
            w.arrivals[i] = w.arrivals[i + 1] - w.arrivals[i];
        bench_stats(w.arrivals, k, &med, &p99);
        printf("bench: lockstep_rtf_ur5 median_us=%.1f p99_us=%.1f rtf=%.1f target_rtf=20 sim_s=%.2f "
               "wall_s=%.2f steps=%d\n", med, p99, sim_s / wall_s, sim_s, wall_s, k);
    }
    free(w.arrivals);
    return 0;
}

static int bench_jitter(const char *armctld, const char *armsim, double seconds)
{
    char hist[] = "/tmp/armctld-jitter-XXXXXX", dur[32];
    int fd = mkstemp(hist);
    pid_t sim, d;
    FILE *f;
    char line[256];
    long long overruns = -1, ticks = 0, total = 0, *cnt;
    int *bin, nb = 0, cap = 20000, rc;
    if (fd < 0)
        return 1;
    close(fd);
    snprintf(dur, sizeof dur, "%g", seconds);
    {
        char *a[] = {(char *)armsim, "--arm", "ur5", "--prefix", "JIT", "--clock", "realtime", "--quiet", NULL};
        char *b[] = {(char *)armctld, "--arm", "ur5", "--prefix", "JIT", "--clock", "realtime", "--rate", "1000",
                     "--quiet", "--duration", dur, "--jitter-histogram", hist, NULL};
        sim = spawn(a);
        d = spawn(b);
    }
    {
        int st = 0;
        waitpid(d, &st, 0);
        rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }
    stop(sim);
    f = fopen(hist, "r");
    if (rc != 0 || !f) {
        fprintf(stderr, "bench_daemon: jitter: armctld exit %d\n", rc);
        return 1;
    }
    bin = malloc(sizeof(int) * (size_t)cap);
    cnt = malloc(sizeof(long long) * (size_t)cap);
    while (fgets(line, sizeof line, f)) {
        int b;
        long long c;
        char *o = strstr(line, "overruns ");
        if (line[0] == '#') {
            if (o)
                sscanf(o, "overruns %lld, ticks %lld", &overruns, &ticks);
            continue;
        }
        if (sscanf(line, "%d %lld", &b, &c) == 2 && nb < cap) {
            bin[nb] = b;
            cnt[nb++] = c;
            total += c;
        }
    }
    fclose(f);
    unlink(hist);
    if (total < 10) {
        fprintf(stderr, "bench_daemon: jitter: only %lld ticks\n", total);
        return 1;
    }
    {
        long long run = 0, k50 = (total + 1) / 2, k99 = (99 * total + 99) / 100;
        int p50 = -1, p99 = -1;
        for (int i = 0; i < nb; i++) {
            run += cnt[i];
            if (p50 < 0 && run >= k50)
                p50 = bin[i];
            if (p99 < 0 && run >= k99)
                p99 = bin[i];
        }
        printf("bench: daemon_jitter_1khz median_us=%d p99_us=%d max_us=%d overruns=%lld ticks=%lld "
               "seconds=%g target_p99_us=50\n", p50, p99, bin[nb - 1], overruns, ticks, seconds);
    }
    free(bin);
    free(cnt);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 4 && !strcmp(argv[1], "rtt"))
        return bench_rtt(argv[2], atoi(argv[3]));
    if (argc == 5 && !strcmp(argv[1], "rtf"))
        return bench_rtf(argv[2], argv[3], atof(argv[4]));
    if (argc == 5 && !strcmp(argv[1], "jitter"))
        return bench_jitter(argv[2], argv[3], atof(argv[4]));
    fprintf(stderr, "usage: bench_daemon rtt ARMCTLD N | rtf ARMCTLD ARMSIM S | jitter ARMCTLD ARMSIM S "
                    "(inside tests/netns-run)\n");
    return 2;
}
