/* bench_lcm: timings of the message path, printed as `make bench` lines.
 *
 *   bench_lcm decode          checked decode + validation of STATE and TARGET
 *                             vs lcm-gen's bare decode (in-process, no network)
 *   bench_lcm pingpong N      STATE -> COMMAND round trip between two threads'
 *                             worth of processes over udpm: run inside
 *                             tests/netns-run; forks a pong child that answers
 *                             each state with a command echoing its seq
 * Lines: bench: NAME median_us=X p99_us=Y [vs=BASELINE ratio=R], ratio =
 * baseline time / ours. Benchmark tool: it uses the heap and the OS freely. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <sys/wait.h>
#include <lcm/lcm.h>
#include "bench_timing.h"
#include "msg_check.h"
#include "msg_decode.h"


#define REPS 200   /* decodes per timing sample: one decode is well under 1 us */
#define SAMPLES 2000

static int bench_decode(void)
{
    static double ours[SAMPLES], base[SAMPLES];
    unsigned char buf[4096];
    armlcm_state_t s, out;
    armlcm_target_t t, tout;
    int len, tlen, reason;
    volatile int sink = 0;
    double m1, p1, m0, p0;

    memset(&s, 0, sizeof s);
    s.n = 6;
    for (int k = 0; k < 6; k++)
        s.q[k] = 0.1 * k;
    len = armlcm_state_t_encode(buf, 0, (int)sizeof buf, &s);
    for (int i = 0; i < SAMPLES; i++) {
        double t0 = bench_now_us();
        for (int r = 0; r < REPS; r++)
            sink += armlcm_state_t_decode(buf, 0, len, &out);
        base[i] = (bench_now_us() - t0) / REPS;
        t0 = bench_now_us();
        for (int r = 0; r < REPS; r++)
            sink += armctl_msg_decode_state(buf, (size_t)len, &out, &reason) +
                    armctl_msg_check_state(&out, 6, &reason);
        ours[i] = (bench_now_us() - t0) / REPS;
    }
    bench_stats(base, SAMPLES, &m0, &p0);
    bench_stats(ours, SAMPLES, &m1, &p1);
    printf("bench: lcm_state_decode_check median_us=%.4f p99_us=%.4f vs=lcmgen_decode ratio=%.2f\n",
           m1, p1, m0 / m1);

    memset(&t, 0, sizeof t);
    t.kind = ARMLCM_TARGET_T_KIND_TASK;
    t.orient_repr = ARMLCM_TARGET_T_ORIENT_QUAT;
    t.quat[0] = 1;
    t.ctrlr_dof[0] = t.ctrlr_dof[1] = t.ctrlr_dof[2] = 1;
    t.ref_frame = -1;
    tlen = armlcm_target_t_encode(buf, 0, (int)sizeof buf, &t);
    for (int i = 0; i < SAMPLES; i++) {
        double t0 = bench_now_us();
        for (int r = 0; r < REPS; r++)
            sink += armlcm_target_t_decode(buf, 0, tlen, &tout);
        base[i] = (bench_now_us() - t0) / REPS;
        t0 = bench_now_us();
        for (int r = 0; r < REPS; r++)
            sink += armctl_msg_decode_target(buf, (size_t)tlen, &tout, &reason) +
                    armctl_msg_check_target(&tout, 6, 0, &reason);
        ours[i] = (bench_now_us() - t0) / REPS;
    }
    bench_stats(base, SAMPLES, &m0, &p0);
    bench_stats(ours, SAMPLES, &m1, &p1);
    printf("bench: lcm_target_decode_check median_us=%.4f p99_us=%.4f vs=lcmgen_decode ratio=%.2f\n",
           m1, p1, m0 / m1);
    (void)sink;  /* volatile: the decodes cannot be optimised away */
    return 0;
}

typedef struct pp {
    lcm_t *lc;
    unsigned char out[4096];
    int64_t last_seq;
    int count;
} pp;

/* pong: answer each STATE with a COMMAND echoing its seq */
static void on_state(const lcm_recv_buf_t *rbuf, const char *ch, void *u)
{
    pp *p = u;
    armlcm_state_t s;
    armlcm_command_t c;
    int len;
    (void)ch;
    if (armctl_msg_decode_state(rbuf->data, rbuf->data_size, &s, NULL) != ARMCTL_OK)
        return;
    memset(&c, 0, sizeof c);
    c.state_seq = s.seq;
    c.state_utime = s.utime;
    c.seq = p->count++;
    c.mode = ARMLCM_COMMAND_T_MODE_TORQUE;
    c.n = s.n;
    len = armlcm_command_t_encode(p->out, 0, (int)sizeof p->out, &c);
    lcm_publish(p->lc, "BENCH_COMMAND", p->out, (unsigned)len);
    if (s.seq < 0)
        p->last_seq = s.seq;  /* seq -1: stop */
}

/* ping: record the seq the newest COMMAND answers */
static void on_command(const lcm_recv_buf_t *rbuf, const char *ch, void *u)
{
    pp *p = u;
    armlcm_command_t c;
    (void)ch;
    if (armctl_msg_decode_command(rbuf->data, rbuf->data_size, &c, NULL) == ARMCTL_OK)
        p->last_seq = c.state_seq;
}

static int bench_pingpong(int n)
{
    pid_t child;
    double *rtt;
    pp p;
    int got = 0, lost = 0;
    double med, p99;

    memset(&p, 0, sizeof p);
    child = fork();
    if (child == 0) {
        p.lc = lcm_create(NULL);
        if (!p.lc)
            _exit(3);
        lcm_subscribe(p.lc, "BENCH_STATE", on_state, &p);
        p.last_seq = 0;
        while (p.last_seq >= 0)
            if (lcm_handle_timeout(p.lc, 5000) <= 0)
                break;
        lcm_destroy(p.lc);
        _exit(0);
    }
    p.lc = lcm_create(NULL);
    if (!p.lc) {
        fprintf(stderr, "bench_lcm: lcm_create failed (run inside tests/netns-run)\n");
        return 1;
    }
    lcm_subscribe(p.lc, "BENCH_COMMAND", on_command, &p);
    rtt = malloc(sizeof *rtt * (size_t)n);
    {
        struct timespec d = { 0, 200000000L };  /* let the pong child subscribe */
        nanosleep(&d, NULL);
    }
    for (int i = 0; i < n + 50; i++) {
        armlcm_state_t s;
        double t0;
        int len;
        memset(&s, 0, sizeof s);
        s.seq = i;
        s.n = 6;
        len = armlcm_state_t_encode(p.out, 0, (int)sizeof p.out, &s);
        p.last_seq = -2;
        t0 = bench_now_us();
        lcm_publish(p.lc, "BENCH_STATE", p.out, (unsigned)len);
        while (p.last_seq != i)
            if (lcm_handle_timeout(p.lc, 100) <= 0)
                break;
        if (p.last_seq != i) {
            lost++;
            continue;
        }
        if (i >= 50)  /* warm-up */
            rtt[got++] = bench_now_us() - t0;
    }
    {
        armlcm_state_t s;
        int len;
        memset(&s, 0, sizeof s);
        s.seq = -1;
        s.n = 6;
        len = armlcm_state_t_encode(p.out, 0, (int)sizeof p.out, &s);
        lcm_publish(p.lc, "BENCH_STATE", p.out, (unsigned)len);
    }
    waitpid(child, NULL, 0);
    if (got < 10) {
        fprintf(stderr, "bench_lcm: only %d round trips\n", got);
        return 1;
    }
    bench_stats(rtt, got, &med, &p99);
    printf("bench: lcm_udpm_state_command_rtt median_us=%.1f p99_us=%.1f\n", med, p99);
    fprintf(stderr, "bench_lcm: pingpong %d round trips, %d lost\n", got, lost);
    free(rtt);
    lcm_destroy(p.lc);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "decode") == 0)
        return bench_decode();
    if (argc > 2 && strcmp(argv[1], "pingpong") == 0)
        return bench_pingpong(atoi(argv[2]));
    fprintf(stderr, "usage: bench_lcm decode | pingpong N\n");
    return 2;
}
