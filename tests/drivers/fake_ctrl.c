/* fake_ctrl: a scripted stand-in for the daemon in lockstep tests.
 *
 *   fake_ctrl PREFIX UNTIL LOGFILE [THROTTLE_US]     URL from $LCM_DEFAULT_URL
 *
 * Answers every STATE on PREFIX_STATE with a TORQUE COMMAND whose tau is
 * fake_script_tau(state seq) (fake_script.h), following the contract
 * (lcmtypes/README.md): command seq from 0, +1 per new state; a duplicate of
 * the state just answered gets the very same COMMAND bytes again. Appends
 * one line per new state to LOGFILE, "seq utime q[0..n) dq[0..n)" with the
 * doubles in C99 hex (%a, exact), flushed at once (the test may SIGKILL us).
 * Waits THROTTLE_US microseconds before each answer (a slow controller, so a
 * test can kill it mid-run). Exits 0 once a state with seq >= UNTIL arrived
 * (logged, not answered), 1 after 10 s without any state. Test tool. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <lcm/lcm.h>

#include "armlcm_command_t.h"
#include "armlcm_state_t.h"
#include "fake_script.h"
#include "msg_decode.h"

typedef struct ctrl {
    lcm_t *lc;
    char ch_command[96];
    FILE *log;
    long long until, throttle_us;
    long long cmd_seq, answered, logged;   /* answered / logged: last state seq (-1 none) */
    unsigned char last[1024];
    int last_len;
    int done;
    struct timespec last_rx;
} ctrl;

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    ctrl *c = user;
    armlcm_state_t s;
    armlcm_command_t cmd;
    (void)ch;
    clock_gettime(CLOCK_MONOTONIC, &c->last_rx);
    if (armctl_msg_decode_state(rb->data, rb->data_size, &s, NULL) != ARMCTL_OK ||
        armctl_msg_check_state(&s, 0, NULL) != ARMCTL_OK) {
        fprintf(stderr, "fake_ctrl: bad STATE\n");
        return;
    }
    if (s.seq > c->logged) {
        fprintf(c->log, "%lld %lld", (long long)s.seq, (long long)s.utime);
        for (int i = 0; i < s.n; i++)
            fprintf(c->log, " %a", s.q[i]);
        for (int i = 0; i < s.n; i++)
            fprintf(c->log, " %a", s.dq[i]);
        fprintf(c->log, "\n");
        fflush(c->log);
        c->logged = s.seq;
    }
    if (s.seq >= c->until) {
        c->done = 1;
        return;
    }
    if (c->throttle_us > 0) {
        struct timespec ts = { 0, (long)(c->throttle_us * 1000) };
        nanosleep(&ts, NULL);
    }
    if (s.seq == c->answered && c->last_len > 0) {   /* a re-published state: same answer */
        lcm_publish(c->lc, c->ch_command, c->last, (unsigned)c->last_len);
        return;
    }
    memset(&cmd, 0, sizeof cmd);
    cmd.utime = s.utime;
    cmd.seq = c->cmd_seq++;
    cmd.state_seq = s.seq;
    cmd.state_utime = s.utime;
    cmd.mode = ARMLCM_COMMAND_T_MODE_TORQUE;
    cmd.n = s.n;
    fake_script_tau(s.seq, s.n, cmd.tau);
    c->last_len = armlcm_command_t_encode(c->last, 0, (int)sizeof c->last, &cmd);
    c->answered = s.seq;
    if (c->last_len > 0)
        lcm_publish(c->lc, c->ch_command, c->last, (unsigned)c->last_len);
}

int main(int argc, char **argv)
{
    static ctrl c;
    char ch_state[96];
    if (argc < 4) {
        fprintf(stderr, "usage: fake_ctrl PREFIX UNTIL LOGFILE [THROTTLE_US]\n");
        return 2;
    }
    c.until = atoll(argv[2]);
    c.throttle_us = argc > 4 ? atoll(argv[4]) : 0;
    c.answered = c.logged = -1;
    c.log = fopen(argv[3], "a");
    c.lc = lcm_create(NULL);
    if (!c.log || !c.lc) {
        fprintf(stderr, "fake_ctrl: cannot open %s or create LCM\n", argv[3]);
        return 2;
    }
    snprintf(ch_state, sizeof ch_state, "%s_STATE", argv[1]);
    snprintf(c.ch_command, sizeof c.ch_command, "%s_COMMAND", argv[1]);
    lcm_subscribe(c.lc, ch_state, on_state, &c);
    clock_gettime(CLOCK_MONOTONIC, &c.last_rx);
    while (!c.done) {
        struct timespec now;
        lcm_handle_timeout(c.lc, 100);
        clock_gettime(CLOCK_MONOTONIC, &now);
        if (now.tv_sec - c.last_rx.tv_sec > 10) {
            fprintf(stderr, "fake_ctrl: no STATE for 10 s\n");
            return 1;
        }
    }
    fclose(c.log);
    lcm_destroy(c.lc);
    return 0;
}
