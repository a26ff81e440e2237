/* daemon_loop: armctld's two clocks (DESIGN.md "Time") and the tick they share.
 *
 * realtime: absolute deadlines on CLOCK_MONOTONIC (clock_nanosleep
 *   TIMER_ABSTIME), so a late tick does not shift the ones after it; each
 *   tick drains LCM without blocking (lcm_handle_timeout(0)), runs the
 *   stale-state watchdog, keeps the newest state and answers it. A tick that
 *   ends past the next deadline is an overrun; the missed deadlines are
 *   skipped rather than run late in a burst.
 * lockstep: one COMMAND per STATE, computed on the state's utime (so control,
 *   paths and STATUS run on simulated time); a duplicate of the state just
 *   answered gets the very same bytes again (re-signed with a key). The wait for a state is a
 *   select() bounded by one period of wall time, so the watchdog runs even
 *   when no state comes (a stalled simulator is a real fault).
 * The tick allocates nothing: every buffer lives in the armctld struct. */
#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/select.h>
#include <time.h>

#include "daemon.h"

#define MODE_IDLE ARMLCM_STATUS_T_MODE_IDLE
#define MODE_RUNNING ARMLCM_STATUS_T_MODE_RUNNING
#define MODE_HOLD ARMLCM_STATUS_T_MODE_HOLD

int64_t armctld_wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void stats_add(armctld_stats *st, double compute, double jitter, double period)
{
    if (st->jitter_hist) {
        int64_t b = (int64_t)jitter;
        st->jitter_hist[b < 0 ? 0 : b >= ARMCTLD_JITTER_BINS ? ARMCTLD_JITTER_BINS - 1 : b]++;
    }
    st->compute_us[st->head] = compute;
    st->jitter_us[st->head] = jitter;
    st->period_us[st->head] = period;
    st->head = (st->head + 1) % ARMCTLD_STATS_WINDOW;
    if (st->n < ARMCTLD_STATS_WINDOW)
        st->n++;
}

static void maybe_publish(armctld *d, int64_t now_us, int64_t wall_us)
{
    if (d->status_now || now_us - d->last_status_us >= ARMCTLD_STATUS_PERIOD_US ||
        now_us < d->last_status_us)
        armctld_io_publish_status(d, now_us, wall_us);
    if (d->info_dirty || now_us - d->last_info_us >= ARMCTLD_INFO_PERIOD_US || now_us < d->last_info_us)
        armctld_io_publish_info(d, now_us);
}

void armctld_loop_tick(armctld *d, int64_t now_us, int64_t wall_us, int64_t jitter_us)
{
    double tau[ARMCTL_NMAX];
    int fresh = d->state_new, cmd = ARMLCM_COMMAND_T_MODE_HOLD;
    int64_t prev_utime = d->cmd_state_utime, out_us = 0;
    d->state_new = 0;
    if (fresh) {
        if (!armctld_safety_state_ok(d, &d->state))
            armctld_safety_fault(d, ARMLCM_STATUS_T_FAULT_STATE_OUT_OF_LIMITS, 0, now_us, wall_us);
        else
            armctld_safety_fresh_tick(d, now_us, wall_us);
    }
    memset(tau, 0, sizeof tau);
    if (d->have_state) {
        int rc = armctld_ctrl_compute(d, now_us);
        if (d->mode == MODE_IDLE || d->mode == MODE_RUNNING) {
            if (rc == ARMCTL_ENONFINITE)
                armctld_safety_fault(d, ARMLCM_STATUS_T_FAULT_NONFINITE_OUTPUT, rc, now_us, wall_us);
            else if (rc)
                armctld_safety_fault(d, ARMLCM_STATUS_T_FAULT_CONTROLLER_ERROR, rc, now_us, wall_us);
            else if (armctld_safety_shape(d, tau, 1.0 / d->cfg.rate_hz))
                armctld_safety_fault(d, ARMLCM_STATUS_T_FAULT_NONFINITE_OUTPUT, ARMCTL_ENONFINITE,
                                     now_us, wall_us);
            else
                cmd = ARMLCM_COMMAND_T_MODE_TORQUE;
        }
        /* realtime answers each new state, and repeats HOLD every tick */
        if (d->cfg.lockstep || fresh || cmd == ARMLCM_COMMAND_T_MODE_HOLD) {
            armctld_io_publish_command(d, cmd, tau, now_us);
            out_us = armctld_wall_us();
        }
        armctld_ctrl_track(d);
    }
    {
        int64_t end = out_us ? out_us : armctld_wall_us();   /* state in -> command out */
        double period = d->cfg.lockstep
            ? (prev_utime >= 0 && d->have_state ? (double)(d->state.utime - prev_utime) : (double)d->period_us)
            : (d->last_wake_us ? (double)(wall_us - d->last_wake_us) : (double)d->period_us);
        stats_add(&d->stats, (double)(end - wall_us), (double)jitter_us, period);
        d->last_wake_us = wall_us;
    }
    d->ticks++;
    maybe_publish(d, now_us, wall_us);
}

static int done(const armctld *d, int64_t now_us)
{
    return d->cfg.duration > 0 && d->ticks > 0 &&
           (double)(now_us - d->start_us) >= d->cfg.duration * 1e6;
}

static int run_realtime(armctld *d, volatile sig_atomic_t *stop)
{
    int64_t next = armctld_wall_us() + d->period_us;
    d->start_us = next;
    while (!*stop) {
        struct timespec ts;
        int64_t wake, end;
        ts.tv_sec = (time_t)(next / 1000000);
        ts.tv_nsec = (long)(next % 1000000) * 1000;
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !*stop)
            ;
        if (*stop)
            break;
        wake = armctld_wall_us();
        /* drain without blocking; bounded so a flood cannot starve the tick */
        for (int k = 0; k < 256 && lcm_handle_timeout(d->lc, 0) > 0; k++)
            ;
        armctld_safety_watchdog(d, wake, wake);
        armctld_loop_tick(d, wake, wake, wake > next ? wake - next : next - wake);
        end = armctld_wall_us();
        next += d->period_us;
        if (end > next) {
            d->overruns++;
            if (d->cfg.max_overruns > 0 && ++d->consecutive_overruns >= d->cfg.max_overruns &&
                d->mode != MODE_HOLD)
                armctld_safety_fault(d, ARMLCM_STATUS_T_FAULT_OVERRUN, 0, end, end);
            while (next <= end)
                next += d->period_us;
        } else {
            d->consecutive_overruns = 0;
        }
        if (done(d, wake))
            break;
    }
    return 0;
}

static int run_lockstep(armctld *d, volatile sig_atomic_t *stop)
{
    int fd = lcm_get_fileno(d->lc);
    int64_t last_status_wall = 0, last_info_wall = 0;
    int started = 0;
    while (!*stop) {
        fd_set rd;
        struct timeval tv;
        int64_t wall, now;
        FD_ZERO(&rd);
        FD_SET(fd, &rd);
        tv.tv_sec = (time_t)(d->period_us / 1000000);
        tv.tv_usec = (suseconds_t)(d->period_us % 1000000);
        if (select(fd + 1, &rd, NULL, NULL, &tv) > 0) {
            for (int k = 0; k < 256 && !*stop && lcm_handle_timeout(d->lc, 0) > 0; k++) {
                if (d->state_new) {
                    int64_t w = armctld_wall_us();
                    if (!started) {
                        d->start_us = d->state.utime;
                        started = 1;
                    }
                    armctld_loop_tick(d, d->state.utime, w, 0);
                    if (done(d, d->state.utime))
                        return 0;
                } else if (d->dup_pending) {
                    d->dup_pending = 0;
                    armctld_io_republish_command(d);
                }
            }
        }
        wall = armctld_wall_us();
        now = d->have_state ? d->state.utime : 0;
        armctld_safety_watchdog(d, now, wall);
        /* STATUS and INFO also on wall time, so a client that starts while the
         * simulator is stalled (or not started) still sees a live daemon */
        if (d->status_now || wall - last_status_wall >= ARMCTLD_STATUS_PERIOD_US) {
            armctld_io_publish_status(d, now, wall);
            last_status_wall = wall;
        }
        if (d->info_dirty || wall - last_info_wall >= ARMCTLD_INFO_PERIOD_US) {
            armctld_io_publish_info(d, now);
            last_info_wall = wall;
        }
    }
    return 0;
}

int armctld_loop_write_jitter(const armctld *d, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return ARMCTL_EIO;
    fprintf(f, "# armctld wake-up jitter, us (1 us bins; the last bin counts >= %d), overruns %lld, ticks %lld\n",
            ARMCTLD_JITTER_BINS - 1, (long long)d->overruns, (long long)d->ticks);
    for (int b = 0; b < ARMCTLD_JITTER_BINS; b++)
        if (d->stats.jitter_hist[b])
            fprintf(f, "%d %lld\n", b, (long long)d->stats.jitter_hist[b]);
    return fclose(f) ? ARMCTL_EIO : ARMCTL_OK;
}

int armctld_loop_run(armctld *d, volatile sig_atomic_t *stop)
{
    int rc = d->cfg.lockstep ? run_lockstep(d, stop) : run_realtime(d, stop);
    /* the final HOLD: answer the newest state (or none) with the safe action */
    {
        int64_t wall = armctld_wall_us();
        int64_t now = d->cfg.lockstep ? (d->have_state ? d->state.utime : 0) : wall;
        armctld_safety_set_mode(d, MODE_HOLD, now, wall);
        armctld_io_publish_command(d, ARMLCM_COMMAND_T_MODE_HOLD, NULL, now);
        armctld_io_publish_status(d, now, wall);
    }
    return rc;
}
