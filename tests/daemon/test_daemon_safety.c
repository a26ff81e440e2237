/* daemon_safety and daemon_ctrl in-process, on the generated UR5 (linked
 * statically, no LCM traffic): torque shaping at its boundaries
 * (saturation, rate limit, ramp after HOLD), the mode machine (stale HOLD
 * recovering by itself, other faults only after clear_fault, STOPPED never
 * restarting by itself), controller acceptance of targets, that a
 * compute + shape step allocates nothing, and one tick over memq whose
 * controller output overflows: a HOLD command and a latched fault. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "alloc_count.h"
#include "daemon.h"

extern const armctl_model ur5_model;

#define S_IDLE ARMLCM_STATUS_T_MODE_IDLE
#define S_RUNNING ARMLCM_STATUS_T_MODE_RUNNING
#define S_HOLD ARMLCM_STATUS_T_MODE_HOLD
#define S_STOPPED ARMLCM_STATUS_T_MODE_STOPPED

static armctld *make(void)
{
    char err[ARMCTLD_ERRLEN];
    armctld *d = calloc(1, sizeof *d);
    assert_non_null(d);
    armctld_config_default(&d->cfg);
    strcpy(d->cfg.arm, "ur5");
    d->cfg.recovery_ticks = 5;
    d->cfg.ramp_ticks = 4;
    d->cfg.tau_rate_max = 1000;    /* 1 N.m per 1 ms tick */
    d->m = &ur5_model;
    d->n = ur5_model.ndof;
    d->period_us = 1000;
    d->stale_us = 50000;
    assert_int_equal(armctld_ctrl_init(d, err, sizeof err), ARMCTL_OK);
    assert_int_equal(armctld_safety_init(d, err, sizeof err), ARMCTL_OK);
    d->have_state = 1;
    d->state.n = (int8_t)d->n;
    memcpy(d->state.q, ur5_model.q_rest, sizeof(double) * (size_t)d->n);
    return d;
}

static void drop(armctld *d)
{
    armctld_ctrl_free(d);
    free(d);
}

static void test_shape_saturates_and_rate_limits(void **unused)
{
    armctld *d = make();
    double tau[ARMCTL_NMAX];
    (void)unused;
    for (int i = 0; i < d->n; i++)
        d->u[i] = 1e6;
    assert_int_equal(armctld_safety_shape(d, tau, 1e-3), ARMCTL_OK);
    for (int i = 0; i < d->n; i++)
        assert_true(fabs(tau[i] - 1.0) < 1e-12);   /* from 0 by at most 1000 N.m/s * 1 ms */
    for (int k = 0; k < 400; k++)
        armctld_safety_shape(d, tau, 1e-3);
    for (int i = 0; i < d->n; i++)
        assert_true(tau[i] == ur5_model.tau_max[i]);   /* saturated exactly */
    d->u[0] = NAN;
    assert_int_equal(armctld_safety_shape(d, tau, 1e-3), ARMCTL_ENONFINITE);
    drop(d);
}

static void test_stale_hold_recovers_with_ramp(void **unused)
{
    armctld *d = make();
    double tau[ARMCTL_NMAX];
    (void)unused;
    d->state_recv_us = 0;
    assert_int_equal(armctld_safety_watchdog(d, 0, 50000), 0);   /* exactly the timeout: fresh */
    assert_int_equal(armctld_safety_watchdog(d, 0, 50001), 1);
    assert_int_equal(d->mode, S_HOLD);
    assert_int_equal(d->fault, ARMLCM_STATUS_T_FAULT_STATE_STALE);
    assert_int_equal(d->transition_state_age_us, 50001);
    for (int k = 0; k < 4; k++)
        armctld_safety_fresh_tick(d, 0, 0);
    assert_int_equal(d->mode, S_HOLD);
    armctld_safety_fresh_tick(d, 0, 0);   /* the 5th */
    assert_int_equal(d->mode, S_IDLE);
    assert_int_equal(d->fault, ARMLCM_STATUS_T_FAULT_STATE_STALE);  /* latched */
    for (int i = 0; i < d->n; i++)
        d->u[i] = 0.4;
    d->cfg.tau_rate_max = 1e9;
    for (int k = 1; k <= 5; k++) {
        armctld_safety_shape(d, tau, 1e-3);
        assert_true(fabs(tau[0] - 0.4 * (k < 4 ? k : 4) / 4.0) < 1e-12);
    }
    drop(d);
}

static void test_other_faults_need_clear(void **unused)
{
    armctld *d = make();
    armlcm_control_t c;
    int reason;
    (void)unused;
    memset(&c, 0, sizeof c);
    armctld_safety_fault(d, ARMLCM_STATUS_T_FAULT_NONFINITE_OUTPUT, ARMCTL_ENONFINITE, 0, 0);
    assert_int_equal(d->mode, S_HOLD);
    for (int k = 0; k < 50; k++)
        armctld_safety_fresh_tick(d, 0, 0);
    assert_int_equal(d->mode, S_HOLD);
    c.op = ARMLCM_CONTROL_T_OP_CLEAR_FAULT;
    assert_int_equal(armctld_safety_control(d, &c, 0, 0, &reason), ARMCTL_OK);
    assert_int_equal(d->fault, ARMLCM_STATUS_T_FAULT_NONE);
    assert_int_equal(d->mode, S_HOLD);                  /* and then N fresh ticks */
    for (int k = 0; k < 5; k++)
        armctld_safety_fresh_tick(d, 0, 0);
    assert_int_equal(d->mode, S_IDLE);
    drop(d);
}

static void test_stopped_stays_stopped(void **unused)
{
    armctld *d = make();
    armlcm_control_t c;
    int reason;
    (void)unused;
    memset(&c, 0, sizeof c);
    c.op = ARMLCM_CONTROL_T_OP_STOP;
    armctld_safety_control(d, &c, 0, 0, &reason);
    assert_int_equal(d->mode, S_STOPPED);
    d->state_recv_us = 0;
    assert_int_equal(armctld_safety_watchdog(d, 0, 100000), 1);
    assert_int_equal(d->mode, S_STOPPED);              /* latched, still stopped */
    assert_int_equal(d->fault, ARMLCM_STATUS_T_FAULT_STATE_STALE);
    for (int k = 0; k < 50; k++)
        armctld_safety_fresh_tick(d, 0, 0);
    assert_int_equal(d->mode, S_STOPPED);
    c.op = ARMLCM_CONTROL_T_OP_RESUME;                 /* still stale: HOLD, not RUNNING */
    armctld_safety_control(d, &c, 0, 100000, &reason);
    assert_int_equal(d->mode, S_HOLD);
    d->state_recv_us = 100000;
    c.op = ARMLCM_CONTROL_T_OP_SWITCH_CONTROLLER;
    c.controller = ARMLCM_CONTROL_T_CONTROLLER_SLIDING;
    assert_int_equal(armctld_safety_control(d, &c, 0, 0, &reason), ARMCTL_EINVAL);
    assert_int_equal(reason, ARMCTL_MSG_INVALID);
    drop(d);
}

static void test_targets_by_controller_and_no_alloc(void **unused)
{
    armctld *d = make();
    armlcm_target_t t;
    double tau[ARMCTL_NMAX];
    int reason;
    (void)unused;
    memset(&t, 0, sizeof t);
    t.kind = ARMLCM_TARGET_T_KIND_JOINT;
    t.n = (int8_t)d->n;
    assert_int_equal(armctld_ctrl_set_target(d, &t, &reason), ARMCTL_EINVAL);   /* OSC: joint invalid */
    assert_int_equal(reason, ARMCTL_MSG_INVALID);
    t.kind = ARMLCM_TARGET_T_KIND_TASK;
    t.position[0] = -0.4;
    t.position[2] = 0.3;
    t.ctrlr_dof[0] = t.ctrlr_dof[1] = t.ctrlr_dof[2] = 1;
    t.ref_frame = ARMLCM_TARGET_T_FRAME_EE;
    t.quat[0] = 1;
    alloc_count_reset();
    assert_int_equal(armctld_ctrl_set_target(d, &t, &reason), ARMCTL_OK);
    d->mode = S_RUNNING;
    for (int k = 0; k < 10; k++) {
        assert_int_equal(armctld_ctrl_compute(d, k * 1000), ARMCTL_OK);
        assert_int_equal(armctld_safety_shape(d, tau, 1e-3), ARMCTL_OK);
        armctld_ctrl_track(d);
    }
    assert_true(d->error_pos > 0.01);                  /* the arm has not moved: far from it */
    assert_int_equal(armctld_ctrl_switch(d, ARMCTLD_JOINT), ARMCTL_OK);
    assert_int_equal(armctld_ctrl_compute(d, 11000), ARMCTL_OK);
    armctld_ctrl_track(d);
    assert_int_equal(alloc_count(), 0);
    assert_true(d->error_joint < 1e-12);               /* Joint holds the current q */
    assert_int_equal(armctld_ctrl_set_target(d, &t, &reason), ARMCTL_EINVAL);   /* Joint: task invalid */
    d->controller = ARMCTLD_FLOATING;
    t.kind = ARMLCM_TARGET_T_KIND_JOINT;
    assert_int_equal(armctld_ctrl_set_target(d, &t, &reason), ARMCTL_EINVAL);   /* Floating: none */
    drop(d);
}

/* memq (in-process): the COMMANDs a tick publishes */
typedef struct seen {
    int n;
    armlcm_command_t last;
} seen;

static void on_cmd(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    seen *s = u;
    (void)ch;
    if (armlcm_command_t_decode(rb->data, 0, (int)rb->data_size, &s->last) >= 0)
        s->n++;
}

static void test_tick_nonfinite_output_holds(void **unused)
{
    armctld *d = make();
    char err[ARMCTLD_ERRLEN];
    armlcm_target_t t;
    seen got;
    int reason;
    (void)unused;
    memset(&got, 0, sizeof got);
    strcpy(d->cfg.prefix, "UT");
    strcpy(d->cfg.lcm_url, "memq://");
    d->cfg.lockstep = 1;
    d->cmd_state_utime = -1;
    d->info_cap = 1 << 16;
    d->info_buf = malloc(d->info_cap);
    assert_int_equal(armctld_io_open(d, err, sizeof err), ARMCTL_OK);
    lcm_subscribe(d->lc, "UT_COMMAND", on_cmd, &got);
    memset(&t, 0, sizeof t);
    t.kind = ARMLCM_TARGET_T_KIND_TASK;
    t.position[0] = -0.4;
    t.ctrlr_dof[0] = t.ctrlr_dof[1] = t.ctrlr_dof[2] = 1;
    t.ref_frame = ARMLCM_TARGET_T_FRAME_EE;
    assert_int_equal(armctld_ctrl_set_target(d, &t, &reason), ARMCTL_OK);
    armctld_safety_set_mode(d, S_RUNNING, 0, 0);
    d->state_new = 1;
    armctld_loop_tick(d, 1000, 0, 0);
    while (lcm_handle_timeout(d->lc, 0) > 0)
        ;
    assert_int_equal(got.n, 1);
    assert_int_equal(got.last.mode, ARMLCM_COMMAND_T_MODE_TORQUE);
    assert_int_equal(d->mode, S_RUNNING);
    /* finite but absurd velocities (the I/O layer drops these; the tick must
     * still never pass on what the controller makes of them) */
    for (int i = 0; i < d->n; i++)
        d->state.dq[i] = 1e308;   /* kv M dq overflows */
    d->state.seq = 1;
    d->state_new = 1;
    armctld_loop_tick(d, 2000, 0, 0);
    while (lcm_handle_timeout(d->lc, 0) > 0)
        ;
    assert_int_equal(got.n, 2);
    assert_int_equal(got.last.mode, ARMLCM_COMMAND_T_MODE_HOLD);
    assert_int_equal(d->mode, S_HOLD);
    assert_true(d->fault == ARMLCM_STATUS_T_FAULT_NONFINITE_OUTPUT ||
                d->fault == ARMLCM_STATUS_T_FAULT_CONTROLLER_ERROR);
    armctld_io_close(d);
    free(d->info_buf);
    drop(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shape_saturates_and_rate_limits),
        cmocka_unit_test(test_stale_hold_recovers_with_ramp),
        cmocka_unit_test(test_other_faults_need_clear),
        cmocka_unit_test(test_stopped_stays_stopped),
        cmocka_unit_test(test_targets_by_controller_and_no_alloc),
        cmocka_unit_test(test_tick_nonfinite_output_holds),
    };
    return cmocka_run_group_tests_name("daemon_safety", tests, NULL, NULL);
}
