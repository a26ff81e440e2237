/* Closed loop in one process: the C controllers drive MuJoCo 2.2 simulating
 * the same model file the arm code was generated from (no LCM, no daemon).
 *
 * Plant: sim/models/NAME.xml in MuJoCo, its motors' ctrlrange lifted and the
 * joints outside the arm chain held rigid (closedloop_plant.h says how and why).
 *
 * Targets: 20 per arm and task, seed fixed, each the pose of the EE at a
 * uniformly random configuration inside the joint limits ([-pi, pi) where a
 * joint has none), rejected if within 10 cm of the start or where
 * sigma_min(J_s) < 0.05. Start: the model's rest posture, at rest.
 * 6-DOF control of a 6-joint arm also needs the target in the rest
 * posture's IK branch (see draw_target) and is given a reference to track
 * on the way: for 1.2 s the pose along the joint-space segment from rest to
 * the target configuration (minimum-jerk timed) with its velocity J dq fed
 * forward (OSC's target-velocity branch), then the target itself with zero
 * target velocity. Without one, the straight task-space approach from rest
 * swings the UR5 through near-singular poses into its +-2 pi joint limits
 * for 5-6 of 20 targets (measured).
 * Joint targets are drawn, as abr_control's Joint wraps, so that the
 * shortest way from rest stays inside a limited joint's range (the Jaco2's
 * joints 1 and 2 span more than pi: the wrapped way can lead into a limit).
 * Gains (stated here, used for every arm): OSC kp = 200 (kv default
 * sqrt(kp + ko) = 20), with a Damping(kv = 10) null-space controller;
 * Joint kp = 100, kv = 20.
 * Pass: after 2 s of simulated time the EE is within 1 mm (and, with
 * 6 DOF, 0.01 rad); Joint within 1e-3 rad; Floating drifts < 1e-3 rad in 2 s
 * from rest and, dynamic, brings a pushed arm to rest. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "armctl/joint.h"
#include "armctl/la.h"
#include "armctl/osc.h"
#include "armctl/rot.h"
#include "closedloop_plant.h"
#include "jaco2.h"
#include "threejoint.h"
#include "ur5.h"
#include "testutil.h"

#define N ARMCTL_NMAX
#define NTARGETS 20
#define SIM_STEPS 2000 /* 2 s at the models' 1 ms timestep */
#define SHAPE_STEPS 1200 /* 6-DOF reference: 1.2 s along the joint-space segment, then the target */

static double WS[8192];

static void run_osc(const armctl_model *am, const int dof[6], unsigned long long seed)
{
    plant p;
    plant_open(&p, am);
    armctl_null damp;
    assert_int_equal(armctl_null_damping_init(&damp, am, 10.0, 1), ARMCTL_OK);
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    cfg.kp = 200;
    memcpy(cfg.ctrlr_dof, dof, sizeof cfg.ctrlr_dof);
    cfg.n_null = 1;
    cfg.null_controllers[0] = &damp;
    armctl_osc c;
    assert_int_equal(armctl_osc_init(&c, am, &cfg, WS, sizeof WS), ARMCTL_OK);
    const int six = dof[3] || dof[4] || dof[5];
    double start[3], T[16];
    am->T(am->q_rest, am->ee_frame, T);
    start[0] = T[3]; start[1] = T[7]; start[2] = T[11];
    double worst_p = 0, worst_o = 0;
    for (int t = 0; t < NTARGETS; t++) {
        double pose[6], qt[4], q[N], dq[N], u[N], x[3], qe[4], qgoal[N];
        draw_target(&seed, am, dof, start, pose, qt, qgoal);
        armctl_osc_reset_integrator(&c);
        plant_reset(&p, am->q_rest, NULL);
        for (int k = 0; k < SIM_STEPS; k++) {
            plant_state(&p, q, dq);
            double goal[6], gv[6] = {0, 0, 0, 0, 0, 0};
            memcpy(goal, pose, sizeof goal);
            if (six && k < SHAPE_STEPS) {
                /* reference: the pose along the joint-space segment from rest to
                 * the target configuration, minimum-jerk timed */
                const double r = (double)k / SHAPE_STEPS, sb = r * r * r * (10 - 15 * r + 6 * r * r);
                double qs[N], Ts[16];
                for (int i = 0; i < am->ndof; i++)
                    qs[i] = am->q_rest[i] + sb * (qgoal[i] - am->q_rest[i]);
                am->T(qs, am->ee_frame, Ts);
                const double Rs[9] = {Ts[0], Ts[1], Ts[2], Ts[4], Ts[5], Ts[6], Ts[8], Ts[9], Ts[10]};
                goal[0] = Ts[3]; goal[1] = Ts[7]; goal[2] = Ts[11];
                armctl_rot_mat_to_euler(Rs, armctl_rot_axes_from_string("rxyz"), goal + 3);
                /* and its velocity [v; omega] = J(qs) dqs/dt, fed forward */
                const double dsb = 30.0 * r * r * (1 - r) * (1 - r) / (SHAPE_STEPS * 1e-3);
                double Jg[6 * N], dqs[N];
                for (int i = 0; i < am->ndof; i++)
                    dqs[i] = dsb * (qgoal[i] - am->q_rest[i]);
                am->J(qs, am->ee_frame, NULL, Jg);
                armctl_la_mv(Jg, dqs, 6, am->ndof, gv);
            }
            assert_int_equal(armctl_osc_generate(&c, q, dq, goal, gv, am->ee_frame, NULL, u),
                             ARMCTL_OK);
            plant_step(&p, u);
        }
        plant_ee(&p, x, qe);
        double e[3] = {0, 0, 0};
        for (int i = 0; i < 3; i++)
            if (dof[i] || !six) /* xyz: the controlled axes (threejoint: its plane) */
                e[i] = dof[i] ? x[i] - pose[i] : 0.0;
        const double ep = armctl_la_norm(e, 3);
        const double eo = six ? armctl_rot_quat_angle(qe, qt) : 0.0;
        if (ep > worst_p)
            worst_p = ep;
        if (eo > worst_o)
            worst_o = eo;
        if (ep > 1e-3 || eo > 1e-2)
            fail_msg("%s OSC %s target %d: position error %.3g m, orientation %.3g rad after 2 s",
                     am->name, six ? "6-DOF" : "xyz", t, ep, eo);
    }
    printf("%s OSC %s: %d targets, worst %.2g m, %.2g rad after 2 s\n", am->name,
           six ? "6-DOF" : "xyz", NTARGETS, worst_p, worst_o);
    plant_close(&p);
}

static void test_osc_xyz(void **state)
{
    (void)state;
    const int xy[6] = {1, 1, 0, 0, 0, 0}, xyz[6] = {1, 1, 1, 0, 0, 0};
    run_osc(&threejoint_model, xy, 101);
    run_osc(&ur5_model, xyz, 102);
    run_osc(&jaco2_model, xyz, 103);
}

static void test_osc_6dof(void **state)
{
    (void)state;
    const int all[6] = {1, 1, 1, 1, 1, 1};
    run_osc(&ur5_model, all, 202);
    run_osc(&jaco2_model, all, 203);
}

static void test_joint(void **state)
{
    (void)state;
    const armctl_model *arms[3] = {&threejoint_model, &ur5_model, &jaco2_model};
    unsigned long long s = 301;
    for (int a = 0; a < 3; a++) {
        const armctl_model *am = arms[a];
        plant p;
        plant_open(&p, am);
        armctl_joint_config cfg;
        armctl_joint_config_default(&cfg);
        cfg.kp = 100;
        cfg.kv = 20;
        armctl_joint c;
        assert_int_equal(armctl_joint_init(&c, am, &cfg, WS, sizeof WS), ARMCTL_OK);
        double worst = 0;
        for (int t = 0; t < NTARGETS; t++) {
            double tgt[N], q[N], dq[N], u[N];
            for (int i = 0; i < am->ndof; i++) {
                const double lo = am->joint_limited[i] ? am->q_min[i] : -3.141592653589793;
                const double hi = am->joint_limited[i] ? am->q_max[i] : 3.141592653589793;
                do
                    tgt[i] = lo + (hi - lo) * urand_lcg(&s);
                while (am->joint_limited[i] && fabs(tgt[i] - am->q_rest[i]) >= 3.141592653589793);
            }
            plant_reset(&p, am->q_rest, NULL);
            for (int k = 0; k < SIM_STEPS; k++) {
                plant_state(&p, q, dq);
                assert_int_equal(armctl_joint_generate(&c, q, dq, tgt, NULL, u), ARMCTL_OK);
                plant_step(&p, u);
            }
            plant_state(&p, q, dq);
            for (int i = 0; i < am->ndof; i++) {
                /* the error the controller sees (wrapped), as abr_control's Joint */
                const double e = fabs(remainder(tgt[i] - q[i], 2 * 3.141592653589793));
                if (e > worst)
                    worst = e;
                if (e > 1e-3)
                    fail_msg("%s Joint target %d joint %d: error %.3g rad after 2 s", am->name, t, i, e);
            }
        }
        printf("%s Joint: %d targets, worst %.2g rad after 2 s\n", am->name, NTARGETS, worst);
        plant_close(&p);
    }
}

static void test_floating(void **state)
{
    (void)state;
    const armctl_model *arms[3] = {&threejoint_model, &ur5_model, &jaco2_model};
    for (int a = 0; a < 3; a++) {
        const armctl_model *am = arms[a];
        plant p;
        plant_open(&p, am);
        for (int v = 0; v < 2; v++) { /* joint space, without and with -M dq */
            armctl_floating_config cfg;
            armctl_floating_config_default(&cfg);
            cfg.dynamic = v;
            armctl_floating c;
            assert_int_equal(armctl_floating_init(&c, am, &cfg, WS, sizeof WS), ARMCTL_OK);
            double q[N], dq[N], u[N], push[N];
            /* from rest: drift */
            plant_reset(&p, am->q_rest, NULL);
            for (int k = 0; k < SIM_STEPS; k++) {
                plant_state(&p, q, dq);
                assert_int_equal(armctl_floating_generate(&c, q, dq, u), ARMCTL_OK);
                plant_step(&p, u);
            }
            plant_state(&p, q, dq);
            double drift = 0;
            for (int i = 0; i < am->ndof; i++)
                if (fabs(q[i] - am->q_rest[i]) > drift)
                    drift = fabs(q[i] - am->q_rest[i]);
            printf("%s Floating%s: drift %.2g rad in 2 s\n", am->name, cfg.dynamic ? "(dynamic)" : "",
                   drift);
            if (drift >= 1e-3)
                fail_msg("%s Floating dynamic=%d drifts %.3g rad in 2 s", am->name, cfg.dynamic, drift);
            if (!cfg.dynamic)
                continue;
            /* a push: 1 rad/s on every joint; -M dq makes dq decay as exp(-t),
             * so after 8 s |dq| is about 3e-4 |dq0| */
            for (int i = 0; i < am->ndof; i++)
                push[i] = 1.0;
            plant_reset(&p, am->q_rest, push);
            for (int k = 0; k < 4 * SIM_STEPS; k++) {
                plant_state(&p, q, dq);
                assert_int_equal(armctl_floating_generate(&c, q, dq, u), ARMCTL_OK);
                plant_step(&p, u);
            }
            plant_state(&p, q, dq);
            const double speed = armctl_la_norm(dq, am->ndof);
            printf("%s Floating(dynamic) after a 1 rad/s push: |dq| = %.2g rad/s at 8 s\n", am->name,
                   speed);
            if (speed > 1e-2)
                fail_msg("%s Floating dynamic: |dq| = %.3g rad/s 8 s after a push", am->name, speed);
        }
        plant_close(&p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_osc_xyz),
        cmocka_unit_test(test_osc_6dof),
        cmocka_unit_test(test_joint),
        cmocka_unit_test(test_floating),
    };
    return cmocka_run_group_tests_name("closedloop", tests, NULL, NULL);
}
