/* lcm_peer: the C side of the C <-> Python round-trip test over LCM
 * (tests/lcm/udpm_roundtrip.py drives it; run both inside tests/netns-run).
 *
 *   lcm_peer [TIMEOUT_MS]      URL from $LCM_DEFAULT_URL
 *
 * Protocol (channel names per type T = "state_t" ...):
 *   1. subscribe PY2C_T for every type and GO; publish READY every 50 ms
 *      until GO arrives;
 *   2. on GO publish C2PY_T = lcmfill(T, seed 1000 + i) for every type i;
 *   3. on each PY2C_T: decode with the exact length (msg_decode's rule),
 *      compare every field with lcmfill(T, seed 2000 + i), re-encode the
 *      decoded struct and publish it on ECHO_T;
 *   4. exit when every type has arrived (or at the timeout), printing one
 *      line per type; the exit code is the number of types that failed.
 * Test tool: it may use the heap (lcm itself does). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <lcm/lcm.h>
#include "lcm_fill.h"

#define MAXTYPES 16

typedef struct peer {
    lcm_t *lcm;
    int go;
    int got[MAXTYPES];   /* 0 = not yet, 1 = ok, -1 = mismatch / bad decode */
    char why[MAXTYPES][160];
} peer;

typedef struct sub_ctx {
    peer *p;
    int type;            /* index into lcmfill_types, or -1 for GO */
} sub_ctx;

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static void on_msg(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sub_ctx *c = user;
    peer *p = c->p;
    const lcm_type_info_t *ti;
    unsigned char got[LCMFILL_MAX_STRUCT], want[LCMFILL_MAX_STRUCT], out[65536];
    int used, len;
    (void)channel;
    if (c->type < 0) {
        p->go = 1;
        return;
    }
    if (p->got[c->type])
        return;  /* first copy only */
    ti = lcmfill_types[c->type].info();
    used = ti->decode(rbuf->data, 0, (int)rbuf->data_size, got);
    if (used < 0 || (size_t)used != rbuf->data_size) {
        snprintf(p->why[c->type], sizeof p->why[0], "decode returned %d for %u bytes",
                 used, (unsigned)rbuf->data_size);
        p->got[c->type] = -1;
        return;
    }
    lcmfill_fill(ti, lcmfill_types[c->type].size, want, 2000u + (unsigned)c->type);
    p->got[c->type] = lcmfill_compare(ti, got, want, p->why[c->type], sizeof p->why[0]) ? -1 : 1;
    len = ti->encode(out, 0, (int)sizeof out, got);
    if (len > 0) {
        char ch[64];
        snprintf(ch, sizeof ch, "ECHO_%s", lcmfill_types[c->type].name);
        lcm_publish(p->lcm, ch, out, (unsigned)len);
    }
    ti->decode_cleanup(got);  /* frees arm_info_t's strings; a no-op for the other types */
}

static int all_in(const peer *p)
{
    for (int i = 0; i < lcmfill_ntypes; i++)
        if (!p->got[i])
            return 0;
    return 1;
}

int main(int argc, char **argv)
{
    static peer p;
    static sub_ctx ctx[MAXTYPES + 1];
    unsigned char msg[LCMFILL_MAX_STRUCT], out[65536];
    double timeout = argc > 1 ? atof(argv[1]) : 10000.0, t0 = now_ms(), last_ready = -1e9;
    int failed = 0;

    if (lcmfill_ntypes > MAXTYPES)
        return 100;
    p.lcm = lcm_create(NULL);
    if (!p.lcm) {
        fprintf(stderr, "lcm_peer: lcm_create failed (LCM_DEFAULT_URL=%s)\n",
                getenv("LCM_DEFAULT_URL") ? getenv("LCM_DEFAULT_URL") : "(unset)");
        return 101;
    }
    for (int i = 0; i < lcmfill_ntypes; i++) {
        char ch[64];
        ctx[i].p = &p;
        ctx[i].type = i;
        snprintf(ch, sizeof ch, "PY2C_%s", lcmfill_types[i].name);
        lcm_subscribe(p.lcm, ch, on_msg, &ctx[i]);
    }
    ctx[MAXTYPES].p = &p;
    ctx[MAXTYPES].type = -1;
    lcm_subscribe(p.lcm, "GO", on_msg, &ctx[MAXTYPES]);

    while (!p.go && now_ms() - t0 < timeout) {
        if (now_ms() - last_ready > 50) {
            lcm_publish(p.lcm, "READY", "", 0);
            last_ready = now_ms();
        }
        lcm_handle_timeout(p.lcm, 20);
    }
    if (p.go) {
        for (int i = 0; i < lcmfill_ntypes; i++) {
            const lcm_type_info_t *ti = lcmfill_types[i].info();
            char ch[64];
            int len;
            lcmfill_fill(ti, lcmfill_types[i].size, msg, 1000u + (unsigned)i);
            len = ti->encode(out, 0, (int)sizeof out, msg);
            snprintf(ch, sizeof ch, "C2PY_%s", lcmfill_types[i].name);
            if (len < 0 || lcm_publish(p.lcm, ch, out, (unsigned)len) != 0)
                fprintf(stderr, "lcm_peer: publish %s failed\n", ch);
        }
    }
    while (!all_in(&p) && now_ms() - t0 < timeout)
        lcm_handle_timeout(p.lcm, 20);

    for (int i = 0; i < lcmfill_ntypes; i++) {
        if (p.got[i] == 1) {
            printf("peer: %s ok\n", lcmfill_types[i].name);
        } else {
            printf("peer: %s FAIL %s\n", lcmfill_types[i].name,
                   p.got[i] ? p.why[i] : "(not received)");
            failed++;
        }
    }
    if (!p.go)
        printf("peer: never got GO\n");
    fflush(stdout);
    lcm_destroy(p.lcm);
    return failed + (p.go ? 0 : 1);
}
