/* armctld: the armctl control daemon (issue 13; DESIGN.md "Time", "LCM
 * rules", "Safety"). main() does everything that may allocate or fail
 * before the first tick (options, the arm, the controllers' memory, LCM and
 * its udpm self-test, real-time scheduling), then hands over to the loop
 * (daemon_loop.c) and tears down after the final HOLD. */
#include <errno.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "daemon.h"

/* Set by the signal handler; the one piece of static mutable state (a
 * handler can reach nothing else). */
static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

/* SCHED_FIFO and mlockall are asked for, not required: a clear warning when
 * the process may not have them (containers, no CAP_SYS_NICE). */
static void realtime_setup(const armctld_config *c)
{
    if (c->mlock && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
        fprintf(stderr, "armctld: warning: mlockall failed (%s); running with pageable memory\n",
                strerror(errno));
    if (c->sched_fifo > 0) {
        struct sched_param sp;
        memset(&sp, 0, sizeof sp);
        sp.sched_priority = c->sched_fifo;
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
            fprintf(stderr, "armctld: warning: SCHED_FIFO %d not permitted (%s); running with the "
                    "default scheduler\n", c->sched_fifo, strerror(errno));
    }
}

int main(int argc, char **argv)
{
    armctld *d;
    char err[ARMCTLD_ERRLEN];
    struct sigaction sa;
    armctld_config cfg;
    int rc = armctld_cli_parse(argc, argv, &cfg);
    if (rc)
        return rc == 1 ? 0 : 2;
    d = calloc(1, sizeof *d);
    if (!d) {
        fprintf(stderr, "armctld: out of memory\n");
        return 1;
    }
    d->cfg = cfg;
    if (armctld_arm_load(&d->arm, cfg.arm, err, sizeof err)) {
        fprintf(stderr, "armctld: %s\n", err);
        free(d);
        return 2;
    }
    d->m = d->arm.m;
    d->n = d->m->ndof;
    if (!d->cfg.prefix[0]) {
        size_t k;
        for (k = 0; d->m->name[k] && k + 1 < sizeof d->cfg.prefix; k++) {
            char ch = d->m->name[k];
            d->cfg.prefix[k] = (char)(ch >= 'a' && ch <= 'z' ? ch - 'a' + 'A' : ch);
        }
        d->cfg.prefix[k] = '\0';
    }
    d->period_us = (int64_t)(1e6 / d->cfg.rate_hz + 0.5);
    d->stale_us = (int64_t)(d->cfg.stale_ms * 1000.0 + 0.5);
    d->cmd_state_seq = d->cmd_state_utime = -1;
    d->last_reject_reason = ARMCTL_MSG_OK;
    if (armctld_ctrl_init(d, err, sizeof err) || armctld_safety_init(d, err, sizeof err)) {
        fprintf(stderr, "armctld: %s\n", err);
        rc = 2;
        goto out;
    }
    /* INFO's strings: room for every name, allocated now, never in a tick */
    d->info_cap = 65536 + strlen(d->m->source) + 256 * (size_t)(d->m->nframes + d->n);
    d->info_buf = malloc(d->info_cap);
    if (!d->info_buf) {
        fprintf(stderr, "armctld: out of memory\n");
        rc = 1;
        goto out;
    }
    if (d->cfg.jitter_file[0]) {
        d->stats.jitter_hist = calloc(ARMCTLD_JITTER_BINS, sizeof(int64_t));
        if (!d->stats.jitter_hist) {
            fprintf(stderr, "armctld: out of memory\n");
            rc = 1;
            goto out;
        }
    }
    if (armctld_io_open(d, err, sizeof err)) {
        fprintf(stderr, "armctld: %s\n", err);
        rc = 2;
        goto out;
    }
    realtime_setup(&d->cfg);
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (!d->cfg.quiet)
        fprintf(stderr, "armctld: %s (%d joints, %d frames) from %s, controller %s, %s clock at %g Hz, "
                "channels %s_*%s\n", d->m->name, d->n, d->m->nframes, d->arm.so_path,
                d->controller == ARMCTLD_OSC ? "osc" : d->controller == ARMCTLD_JOINT ? "joint" :
                d->controller == ARMCTLD_SLIDING ? "sliding" : "floating",
                d->cfg.lockstep ? "lockstep" : "realtime", d->cfg.rate_hz, d->cfg.prefix,
                d->auth.on ? ", authenticated (--key)" : "");
    armctld_io_publish_info(d, 0);
    armctld_io_publish_status(d, 0, armctld_wall_us());
    rc = armctld_loop_run(d, &g_stop);
    if (d->stats.jitter_hist && armctld_loop_write_jitter(d, d->cfg.jitter_file)) {
        fprintf(stderr, "armctld: --jitter-histogram: cannot write %s\n", d->cfg.jitter_file);
        rc = 1;
    }
    if (!d->cfg.quiet)
        fprintf(stderr, "armctld: exit after %lld ticks, %lld overruns, %lld commands, fault %d\n",
                (long long)d->ticks, (long long)d->overruns, (long long)d->cmd_seq, d->fault);
out:
    armctld_io_close(d);
    armctld_ctrl_free(d);
    free(d->info_buf);
    free(d->stats.jitter_hist);
    armctld_arm_close(&d->arm);
    free(d);
    return rc;
}
