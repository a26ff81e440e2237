/* Closed loop in one process: the C controllers drive MuJoCo 2.2 simulating
 * the same model file the arm code was generated from (no LCM, no daemon).
 *
 * Plant: sim/models/NAME.xml at its 1 ms timestep, torques through the
 * model's motors with their ctrlrange lifted: this checks the control law,
 * and the shipped ranges (threejoint +-100 N m on ~30 kg m^2 of inertia)
 * cannot move the arms across their workspace in 2 s at all; saturating to
 * tau_max is the daemon's job. Joints that are not in
 * the arm chain (the Jaco2's six finger joints, actuated or not) are held
 * rigid at their reference pose by a stiff joint-space PD, which is what
 * the generated model assumes (DESIGN.md: side branches are lumped): a
 * spring of HOLD_KP N m/rad through qfrc_applied and HOLD_KD N m s/rad of
 * joint damping, which MuJoCo's Euler integrator treats implicitly, so the
 * stiff hold is stable at 1 ms (HOLD_KD = HOLD_KP * timestep: the
 * deflection relaxes in about one step). The hand's own springs (up to
 * 5.5 N m) then deflect a finger by under 1e-4 rad.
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

#include <mujoco/mujoco.h>

#include "armctl/joint.h"
#include "armctl/la.h"
#include "armctl/osc.h"
#include "armctl/rot.h"
#include "jaco2.h"
#include "threejoint.h"
#include "ur5.h"
#include "testutil.h"

#define N ARMCTL_NMAX
#define NTARGETS 20
#define SIM_STEPS 2000 /* 2 s at the models' 1 ms timestep */
#define SHAPE_STEPS 1200 /* 6-DOF reference: 1.2 s along the joint-space segment, then the target */
#define HOLD_KP 1e5
#define HOLD_KD 100.0

typedef struct {
    mjModel *mm;
    mjData *d;
    const armctl_model *am;
    int n, site;
    int qadr[N], vadr[N], act[N];
    int nhold, hq[32], hv[32];
    double href[32], hkp[32];
} plant;

static double WS[8192];

static void plant_open(plant *p, const armctl_model *am)
{
    char path[512], err[1000];
    snprintf(path, sizeof path, "%s/%s.xml", MODELS_DIR, am->name);
    memset(p, 0, sizeof *p);
    p->mm = mj_loadXML(path, NULL, err, sizeof err);
    if (!p->mm)
        fail_msg("mj_loadXML %s: %s", path, err);
    p->d = mj_makeData(p->mm);
    p->am = am;
    p->n = am->ndof;
    p->site = mj_name2id(p->mm, mjOBJ_SITE, "EE");
    assert_true(p->site >= 0);
    int is_arm[64] = {0};
    for (int i = 0; i < p->n; i++) {
        const int j = mj_name2id(p->mm, mjOBJ_JOINT, am->joint_names[i]);
        assert_true(j >= 0 && j < 64);
        is_arm[j] = 1;
        p->qadr[i] = p->mm->jnt_qposadr[j];
        p->vadr[i] = p->mm->jnt_dofadr[j];
        p->act[i] = -1;
        for (int a = 0; a < p->mm->nu; a++)
            if (p->mm->actuator_trntype[a] == mjTRN_JOINT && p->mm->actuator_trnid[2 * a] == j)
                p->act[i] = a;
        assert_true(p->act[i] >= 0);
        p->mm->actuator_ctrllimited[p->act[i]] = 0;
    }
    /* every other joint: held at its reference pose (qpos0) */
    for (int j = 0; j < p->mm->njnt; j++) {
        if (is_arm[j])
            continue;
        assert_true(p->mm->jnt_type[j] == mjJNT_HINGE || p->mm->jnt_type[j] == mjJNT_SLIDE);
        const int k = p->nhold++;
        assert_true(k < 32);
        p->hq[k] = p->mm->jnt_qposadr[j];
        p->hv[k] = p->mm->jnt_dofadr[j];
        p->href[k] = p->mm->qpos0[p->hq[k]];
        p->hkp[k] = HOLD_KP;
        p->mm->dof_damping[p->hv[k]] += HOLD_KD; /* implicit in mj_step's Euler */
    }
}

static void plant_close(plant *p)
{
    mj_deleteData(p->d);
    mj_deleteModel(p->mm);
}

static void plant_reset(plant *p, const double q[], const double dq[])
{
    mj_resetData(p->mm, p->d);
    for (int i = 0; i < p->n; i++) {
        p->d->qpos[p->qadr[i]] = q[i];
        p->d->qvel[p->vadr[i]] = dq ? dq[i] : 0.0;
    }
    mj_forward(p->mm, p->d);
}

static void plant_state(const plant *p, double q[], double dq[])
{
    for (int i = 0; i < p->n; i++) {
        q[i] = p->d->qpos[p->qadr[i]];
        dq[i] = p->d->qvel[p->vadr[i]];
    }
}

static void plant_step(plant *p, const double u[])
{
    for (int i = 0; i < p->n; i++)
        p->d->ctrl[p->act[i]] = u[i];
    for (int k = 0; k < p->nhold; k++)
        p->d->qfrc_applied[p->hv[k]] = -p->hkp[k] * (p->d->qpos[p->hq[k]] - p->href[k]);
    mj_step(p->mm, p->d);
}

/* MuJoCo's own EE site pose (after mj_forward). */
static void plant_ee(plant *p, double x[3], double quat[4])
{
    mj_forward(p->mm, p->d);
    for (int i = 0; i < 3; i++)
        x[i] = p->d->site_xpos[3 * p->site + i];
    double R[9];
    for (int i = 0; i < 9; i++)
        R[i] = p->d->site_xmat[9 * p->site + i];
    assert_int_equal(armctl_rot_mat_to_quat(R, quat), ARMCTL_OK);
}

/* sigma_min of the controlled rows of J(q). */
static double smin(const armctl_model *m, const int dof[6], const double q[])
{
    double J[6 * N], Js[6 * N], U[36], sv[6], V[6 * N], w[6 * N];
    m->J(q, m->ee_frame, NULL, J);
    int r = 0;
    for (int i = 0; i < 6; i++)
        if (dof[i])
            armctl_la_copy(J + i * m->ndof, m->ndof, Js + (r++) * m->ndof);
    assert_int_equal(armctl_la_svd(Js, r, m->ndof, U, sv, V, w), ARMCTL_OK);
    return sv[r - 1];
}

/* det of the controlled rows of J(q) when they are square. */
static double det_s(const armctl_model *m, const int dof[6], const double q[])
{
    double J[6 * N], Js[36], d;
    m->J(q, m->ee_frame, NULL, J);
    int r = 0;
    for (int i = 0; i < 6; i++)
        if (dof[i])
            armctl_la_copy(J + i * m->ndof, m->ndof, Js + (r++) * m->ndof);
    assert_int_equal(r, m->ndof);
    assert_int_equal(armctl_la_det(Js, r, &d), ARMCTL_OK);
    return d;
}

/* Next accepted target pose [x y z a b g] (rxyz) and its quaternion. With as
 * many task DOF as joints (6-DOF control of a 6-joint arm) the IK branch is
 * fixed by the pose, so the target configuration must also be in the rest
 * posture's branch: det(J_s) keeps one sign along the joint-space segment
 * from the rest posture to it, and sigma_min(J_s) >= 0.05 on it after its
 * first tenth (the Jaco2's rest is itself a wrist singularity). Otherwise reaching the pose means passing through a
 * singularity (a UR5 wrist or elbow flip), which no task-space controller
 * does in bounded time. */
static void draw_target(unsigned long long *s, const armctl_model *m, const int dof[6],
                        const double start[3], double pose[6], double quat[4], double qgoal[])
{
    const int rx = armctl_rot_axes_from_string("rxyz");
    for (int tries = 0; tries < 10000; tries++) {
        double q[N], T[16];
        for (int i = 0; i < m->ndof; i++) {
            const double lo = m->joint_limited[i] ? m->q_min[i] : -3.141592653589793;
            const double hi = m->joint_limited[i] ? m->q_max[i] : 3.141592653589793;
            q[i] = lo + (hi - lo) * urand_lcg(s);
        }
        m->T(q, m->ee_frame, T);
        const double d[3] = {T[3] - start[0], T[7] - start[1], T[11] - start[2]};
        if (armctl_la_norm(d, 3) < 0.1)
            continue;
        if (smin(m, dof, q) < 0.05)
            continue;
        int nt = 0;
        for (int i = 0; i < 6; i++)
            nt += dof[i] != 0;
        if (nt == m->ndof) {
            int ok = 1;
            double sign = 0;
            for (int k = 1; k <= 50 && ok; k++) {
                double qs[N];
                for (int i = 0; i < m->ndof; i++)
                    qs[i] = m->q_rest[i] + (k / 50.0) * (q[i] - m->q_rest[i]);
                const double d = det_s(m, dof, qs);
                if (k == 1)
                    sign = d;
                ok = d * sign > 0 && (k < 5 || smin(m, dof, qs) >= 0.05);
            }
            if (!ok)
                continue;
        }
        const double R[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
        pose[0] = T[3]; pose[1] = T[7]; pose[2] = T[11];
        assert_int_equal(armctl_rot_mat_to_euler(R, rx, pose + 3), ARMCTL_OK);
        assert_int_equal(armctl_rot_mat_to_quat(R, quat), ARMCTL_OK);
        memcpy(qgoal, q, sizeof(double) * m->ndof);
        return;
    }
    fail_msg("no target accepted");
}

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
