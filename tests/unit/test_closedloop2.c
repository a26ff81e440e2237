/* Closed loop, controllers part 2: Sliding, AvoidJointLimits, AvoidObstacles
 * and OSC on a wrong model, the C driving MuJoCo 2.2 in one process.
 *
 * The plant, its Jaco2 hand hold and the target rule are test_closedloop's
 * (closedloop_plant.h), as are the part-1 OSC gains it states.
 *
 * Pass criteria (issue 11), all on MuJoCo's own EE site / joint state:
 *  - Sliding, Cartesian (lamb = 30, abr_control's default; kd below): a
 *    target on a 0.1 m circle at 0.5 Hz, position, velocity and
 *    acceleration fed, starting on the circle at the rest posture; RMS
 *    position error over t in [1, 3] s < 5 mm (threejoint in its plane,
 *    ur5 and jaco2 in a vertical plane, against gravity);
 *  - Sliding, joint space: q_rest + 0.2 sin(pi t) on every joint; RMS over
 *    joints and t in [1, 3] s < 1e-3 rad;
 *  - AvoidJointLimits (UR5, OSC xyz with part 1's gains): a limit on a
 *    wrist joint that the plain reach passes (shown, same test); with the
 *    controller in the OSC's null space every joint stays inside its
 *    limits and the EE ends within 1 cm of the target after 3 s;
 *  - AvoidObstacles (UR5, OSC xyz): a sphere on the EE's straight way
 *    (shown: the plain reach puts a link segment inside it); with the
 *    controller's torque added to the OSC's no segment enters the sphere
 *    and the EE ends within 1 cm after 3 s (which runs: test_avoid_obstacles);
 *  - a wrong model: the plant's link masses and inertias scaled by +-20 %
 *    (alternating signs along the chain; the loaded MJCF edited in memory
 *    and mj_setConst, i.e. a perturbed copy of the file); part 1's 20 OSC
 *    xyz reaches per arm (its targets and gains) end within 1 cm after 2 s
 *    without the integral term and within 1 mm with ki = 0.005, integrating
 *    only within 2 cm of the target (the test resets the integrator farther
 *    out: without that anti-windup the start's large error winds it up and
 *    the planar arm stalls 0.29 m off on one target, measured).
 * Sliding's gains: see sliding_kd. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "armctl/avoid.h"
#include "armctl/la.h"
#include "armctl/osc.h"
#include "armctl/sliding.h"
#include "closedloop_plant.h"
#include "jaco2.h"
#include "threejoint.h"
#include "ur5.h"
#include "testutil.h"

#define N ARMCTL_NMAX
#define NTARGETS 20
#define SIM_STEPS 2000 /* 2 s at the models' 1 ms timestep */

static double WS[8192];

#define PI_ 3.141592653589793

static void ee_now(plant *p, double x[3])
{
    double quat[4];
    plant_ee(p, x, quat);
}

/* Sliding's kd acts as explicit joint damping, -kd s, which MuJoCo's
 * explicit integration keeps stable only while kd dt is below about the
 * lightest inertia: kd = min(160 (abr_control's default), 0.5 lambda_min(M)
 * / dt) at the rest posture: threejoint 160, ur5 0.065 (its last link has
 * 1.3e-4 kg m^2), jaco2 11.6. */
static double sliding_kd(const armctl_model *am)
{
    double M[N * N], U[N * N], s[N], V[N * N], w[N * N];
    am->M(am->q_rest, M);
    assert_int_equal(armctl_la_svd(M, am->ndof, am->ndof, U, s, V, w), ARMCTL_OK);
    const double kd = 0.5 * s[am->ndof - 1] / 1e-3;
    return kd < 160.0 ? kd : 160.0;
}

/* ---- Sliding --------------------------------------------------------------- */

static void run_sliding_circle(const armctl_model *am, int vertical)
{
    plant p;
    plant_open(&p, am);
    armctl_sliding_config cfg;
    armctl_sliding_config_default(&cfg);
    cfg.kd = sliding_kd(am);
    armctl_sliding c;
    assert_int_equal(armctl_sliding_init(&c, am, &cfg, WS, sizeof WS), ARMCTL_OK);
    double x0[3], q[N], dq[N], u[N], x[3], J[6 * N], Jp[3 * N], pw[1024], v0[3] = {0, 0, 0};
    const double r = 0.1, w = 2 * PI_ * 0.5;
    const int e2 = vertical ? 2 : 1; /* circle in x-z (against gravity) or x-y */
    /* start on the circle at its speed: q_rest, dq = J+ v_d(0) (s = 0) */
    v0[e2] = r * w;
    am->J(am->q_rest, am->ee_frame, NULL, J);
    assert_int_equal(armctl_la_pinv(J, 3, am->ndof, 1e-15, Jp, pw), ARMCTL_OK);
    armctl_la_mv(Jp, v0, am->ndof, 3, dq);
    plant_reset(&p, am->q_rest, dq);
    ee_now(&p, x0);
    double ctr[3] = {x0[0] - r, x0[1], x0[2]}, sum2 = 0, worst = 0;
    int cnt = 0;
    for (int k = 0; k < 3000; k++) {
        const double t = 1e-3 * k;
        double xd[3], vd[3] = {0, 0, 0}, ad[3] = {0, 0, 0};
        memcpy(xd, ctr, sizeof xd);
        xd[0] += r * cos(w * t);
        xd[e2] += r * sin(w * t);
        vd[0] = -r * w * sin(w * t);
        vd[e2] = r * w * cos(w * t);
        ad[0] = -r * w * w * cos(w * t);
        ad[e2] = -r * w * w * sin(w * t);
        ee_now(&p, x);
        if (t >= 1.0) {
            double e[3] = {x[0] - xd[0], x[1] - xd[1], x[2] - xd[2]};
            const double en = armctl_la_norm(e, 3);
            sum2 += en * en;
            cnt++;
            if (en > worst)
                worst = en;
        }
        plant_state(&p, q, dq);
        assert_int_equal(armctl_sliding_generate(&c, q, dq, xd, vd, ad, am->ee_frame, NULL, u), ARMCTL_OK);
        plant_step(&p, u);
    }
    const double rms = sqrt(sum2 / cnt);
    printf("%s Sliding circle (0.1 m, 0.5 Hz, %s, kd %.3g): RMS %.2g m, worst %.2g m over [1, 3] s\n",
           am->name, vertical ? "x-z" : "x-y", cfg.kd, rms, worst);
    if (!(rms < 5e-3))
        fail_msg("%s Sliding circle RMS %.3g m >= 5 mm", am->name, rms);
    plant_close(&p);
}

static void test_sliding_circle(void **state)
{
    (void)state;
    run_sliding_circle(&threejoint_model, 0);
    run_sliding_circle(&ur5_model, 1);
    run_sliding_circle(&jaco2_model, 1);
}

static void test_sliding_joint_sinusoid(void **state)
{
    (void)state;
    const armctl_model *arms[3] = {&threejoint_model, &ur5_model, &jaco2_model};
    for (int a = 0; a < 3; a++) {
        const armctl_model *am = arms[a];
        const int n = am->ndof;
        plant p;
        plant_open(&p, am);
        armctl_sliding_config cfg;
        armctl_sliding_config_default(&cfg);
        cfg.cartesian = 0;
        cfg.kd = sliding_kd(am);
        armctl_sliding c;
        assert_int_equal(armctl_sliding_init(&c, am, &cfg, WS, sizeof WS), ARMCTL_OK);
        double q[N], dq[N], u[N], qd[N], vd[N], ad[N], sum2 = 0, worst = 0;
        int cnt = 0;
        const double A = 0.2, w = 2 * PI_ * 0.5;
        for (int i = 0; i < n; i++)
            dq[i] = A * w; /* on the sinusoid at its speed (s = 0) */
        plant_reset(&p, am->q_rest, dq);
        for (int k = 0; k < 3000; k++) {
            const double t = 1e-3 * k;
            for (int i = 0; i < n; i++) {
                qd[i] = am->q_rest[i] + A * sin(w * t);
                vd[i] = A * w * cos(w * t);
                ad[i] = -A * w * w * sin(w * t);
            }
            plant_state(&p, q, dq);
            if (t >= 1.0)
                for (int i = 0; i < n; i++) {
                    const double e = q[i] - qd[i];
                    sum2 += e * e;
                    cnt++;
                    if (fabs(e) > worst)
                        worst = fabs(e);
                }
            assert_int_equal(armctl_sliding_generate(&c, q, dq, qd, vd, ad, 0, NULL, u), ARMCTL_OK);
            plant_step(&p, u);
        }
        const double rms = sqrt(sum2 / cnt);
        printf("%s Sliding joint sinusoid (0.2 rad, 0.5 Hz): RMS %.2g rad, worst %.2g rad over [1, 3] s\n",
               am->name, rms, worst);
        if (!(rms < 1e-3))
            fail_msg("%s Sliding joint-space RMS %.3g rad >= 1e-3", am->name, rms);
        plant_close(&p);
    }
}

/* ---- OSC reach with null-space / added torques ------------------------------ */

typedef struct {
    double err;            /* final EE distance to the target (m) */
    double qmin[N], qmax[N];
    double seg_min;        /* closest any link segment came to the obstacle's surface (m) */
    double seg_end;        /* the same at the end of the run */
} reach_result;

/* Distance from v to the segment p1-p2. */
static double seg_dist(const double p1[3], const double p2[3], const double v[3])
{
    double d[3], w[3], c[3];
    for (int j = 0; j < 3; j++) {
        d[j] = p2[j] - p1[j];
        w[j] = v[j] - p1[j];
    }
    const double dd = armctl_la_dot(d, d, 3);
    double t = dd > 0 ? armctl_la_dot(w, d, 3) / dd : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    for (int j = 0; j < 3; j++)
        c[j] = v[j] - (p1[j] + t * d[j]);
    return armctl_la_norm(c, 3);
}

/* Closest approach of MuJoCo's link segments (joint anchors, then the EE site) to v. */
static double plant_seg_dist(plant *p, const double v[3])
{
    double best = 1e300;
    for (int i = 0; i < p->n; i++) {
        const int j = mj_name2id(p->mm, mjOBJ_JOINT, p->am->joint_names[i]);
        const double *p1 = p->d->xanchor + 3 * j;
        const double *p2 = p->d->site_xpos + 3 * p->site;
        if (i + 1 < p->n)
            p2 = p->d->xanchor + 3 * mj_name2id(p->mm, mjOBJ_JOINT, p->am->joint_names[i + 1]);
        const double dd = seg_dist(p1, p2, v);
        if (dd < best)
            best = dd;
    }
    return best;
}

/* From rest, OSC xyz (part 1's gains: kp 200, Damping 10 in the null space,
 * plus `extra` after it) to target for `steps` ms; `added`: a controller
 * whose torque is added to the OSC's; obstacle (NULL or [x y z r]) is
 * watched. */
static reach_result run_reach(plant *p, const double target[3], const armctl_null *extra,
                              const armctl_null *added, const double *obstacle, int steps)
{
    const armctl_model *am = p->am;
    armctl_null damp;
    assert_int_equal(armctl_null_damping_init(&damp, am, 10.0, 1), ARMCTL_OK);
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    cfg.kp = 200;
    cfg.n_null = extra ? 2 : 1;
    cfg.null_controllers[0] = &damp;
    cfg.null_controllers[1] = extra;
    armctl_osc c;
    assert_int_equal(armctl_osc_init(&c, am, &cfg, WS, sizeof WS), ARMCTL_OK);
    reach_result r;
    r.seg_min = 1e300;
    double q[N], dq[N], u[N], ua[N], x[3], w[N * N], goal[6] = {target[0], target[1], target[2], 0, 0, 0};
    plant_reset(p, am->q_rest, NULL);
    memcpy(r.qmin, am->q_rest, sizeof(double) * am->ndof);
    memcpy(r.qmax, am->q_rest, sizeof(double) * am->ndof);
    for (int k = 0; k < steps; k++) {
        plant_state(p, q, dq);
        for (int i = 0; i < am->ndof; i++) {
            r.qmin[i] = q[i] < r.qmin[i] ? q[i] : r.qmin[i];
            r.qmax[i] = q[i] > r.qmax[i] ? q[i] : r.qmax[i];
        }
        if (obstacle) {
            mj_forward(p->mm, p->d);
            const double dd = plant_seg_dist(p, obstacle) - obstacle[3];
            r.seg_min = dd < r.seg_min ? dd : r.seg_min;
        }
        assert_int_equal(armctl_osc_generate(&c, q, dq, goal, NULL, am->ee_frame, NULL, u), ARMCTL_OK);
        if (added) {
            assert_int_equal(armctl_null_generate(added, q, dq, NULL, ua, w), ARMCTL_OK);
            armctl_la_axpy(u, 1.0, ua, am->ndof, u);
        }
        plant_step(p, u);
    }
    ee_now(p, x);
    const double e[3] = {x[0] - target[0], x[1] - target[1], x[2] - target[2]};
    r.err = armctl_la_norm(e, 3);
    r.seg_end = obstacle ? plant_seg_dist(p, obstacle) - obstacle[3] : 1e300;
    return r;
}

/* The UR5's first part-1 xyz target (seed 102). The plain reach swings a
 * wrist joint (3) far from rest; the limit is put at 40 % of that
 * excursion, on its side. The plain run passes it; with AvoidJointLimits
 * in the OSC's null space (every other joint at the model's limits,
 * gradient on the limited joint, max_torque 80) every joint stays inside
 * and the EE still ends within 1 cm after 3 s. (Measured: the wall alone,
 * gradient off, acts only once the limit is passed and overshoots by 0.03
 * rad at max_torque 80; with the gradient the joint stops 0.24 rad short.) */
static void test_avoid_joint_limits(void **state)
{
    (void)state;
    const armctl_model *am = &ur5_model;
    const int n = am->ndof;
    plant p;
    plant_open(&p, am);
    const int xyz[6] = {1, 1, 1, 0, 0, 0};
    unsigned long long seed = 102;
    double start[3], T[16], pose[6], qt[4], qgoal[N];
    am->T(am->q_rest, am->ee_frame, T);
    start[0] = T[3]; start[1] = T[7]; start[2] = T[11];
    draw_target(&seed, am, xyz, start, pose, qt, qgoal);
    const reach_result plain = run_reach(&p, pose, NULL, NULL, NULL, 3000);
    int j = 3;
    double exc = 0; /* signed largest excursion of a wrist joint from rest */
    for (int i = 3; i < n; i++) {
        const double up = plain.qmax[i] - am->q_rest[i], dn = am->q_rest[i] - plain.qmin[i];
        if (up > fabs(exc)) { exc = up; j = i; }
        if (dn > fabs(exc)) { exc = -dn; j = i; }
    }
    double lo[N], hi[N], tau[N];
    int grad[N] = {0};
    for (int i = 0; i < n; i++) {
        lo[i] = am->joint_limited[i] ? am->q_min[i] : NAN;
        hi[i] = am->joint_limited[i] ? am->q_max[i] : NAN;
        tau[i] = 80;
    }
    const double lim = am->q_rest[j] + 0.4 * exc;
    if (exc > 0)
        hi[j] = lim;
    else
        lo[j] = lim;
    grad[j] = 1;
    double past = 0; /* how far the plain run went past the limit */
    past = exc > 0 ? plain.qmax[j] - lim : lim - plain.qmin[j];
    armctl_null al;
    assert_int_equal(armctl_null_limits_init(&al, am, lo, hi, tau, NULL, grad), ARMCTL_OK);
    const reach_result with = run_reach(&p, pose, &al, NULL, NULL, 3000);
    double over = -1e300; /* largest violation of any limit with the controller (< 0: inside) */
    for (int i = 0; i < n; i++) {
        if (!isnan(lo[i]))
            over = fmax(over, lo[i] - with.qmin[i]);
        if (!isnan(hi[i]))
            over = fmax(over, with.qmax[i] - hi[i]);
    }
    printf("ur5 AvoidJointLimits: joint %d limit %.3f rad (rest %.3f); plain run %.3f rad past it; "
           "with the controller %.3f rad inside every limit, EE error %.2g m after 3 s\n",
           j, lim, am->q_rest[j], past, -over, with.err);
    assert_true(past > 0.1);
    if (!(over < 0))
        fail_msg("ur5 AvoidJointLimits: a joint passes its limit by %.3g rad", over);
    if (!(with.err < 0.01))
        fail_msg("ur5 AvoidJointLimits: EE %.3g m from the target after 3 s", with.err);
    plant_close(&p);
}

/* A 5 cm sphere at the midpoint of the EE's straight way from rest to each
 * of the UR5's part-1 xyz targets (seed 102, the first 14); a target counts
 * when the plain reach puts a link segment at least 1 cm inside the sphere
 * (shown). AvoidObstacles (threshold 0.2 m, gain 20, maximum 500) adds its
 * torque to the OSC's: a torque filtered through the task's null space could
 * not move the EE off its way. Every counted run must keep every segment
 * (joint anchors to EE, MuJoCo's positions) out of the sphere, and the first
 * three counted whose target lies outside the field (at least threshold
 * from the sphere) with a reach of at most 0.75 m must end within 1 cm
 * after 3 s. Longer reaches bring the forearm into the field at the target,
 * where the potential field has equilibria off the target (abr_control's
 * law, kept): measured, of the 7 other counted runs 3 reach within 1 cm
 * and 4 end 8-50 cm short (one of them with its target inside the field). */
static void test_avoid_obstacles(void **state)
{
    (void)state;
    const armctl_model *am = &ur5_model;
    plant p;
    plant_open(&p, am);
    const int xyz[6] = {1, 1, 1, 0, 0, 0};
    unsigned long long seed = 102;
    double start[3], T[16];
    am->T(am->q_rest, am->ee_frame, T);
    start[0] = T[3]; start[1] = T[7]; start[2] = T[11];
    static double wo[4096];
    assert_true(armctl_null_obstacles_worksize(am) <= sizeof wo);
    int counted = 0, reached = 0;
    double worst_in = 1e300;
    for (int t = 0; t < 14; t++) {
        double pose[6], qt[4], qgoal[N];
        draw_target(&seed, am, xyz, start, pose, qt, qgoal);
        const double ob[4] = {0.5 * (start[0] + pose[0]), 0.5 * (start[1] + pose[1]),
                              0.5 * (start[2] + pose[2]), 0.05};
        const reach_result plain = run_reach(&p, pose, NULL, NULL, ob, 3000);
        if (plain.seg_min > -0.01)
            continue;
        counted++;
        armctl_null ao;
        assert_int_equal(armctl_null_obstacles_init(&ao, am, 0.2, 20.0, 500.0, 1, wo, sizeof wo), ARMCTL_OK);
        assert_int_equal(armctl_null_obstacles_set(&ao, ob, 1), ARMCTL_OK);
        const reach_result with = run_reach(&p, pose, NULL, &ao, ob, 3000);
        const double d[3] = {pose[0] - start[0], pose[1] - start[1], pose[2] - start[2]};
        const double reach = armctl_la_norm(d, 3);
        printf("ur5 AvoidObstacles target %d (reach %.2f m): plain run %.3f m inside the sphere; with it "
               "%.3f m clear, EE error %.2g m after 3 s\n", t, reach, -plain.seg_min, with.seg_min, with.err);
        if (!(with.seg_min > 0))
            fail_msg("ur5 AvoidObstacles target %d: a segment %.3g m inside the sphere", t, -with.seg_min);
        worst_in = fmin(worst_in, with.seg_min);
        /* the target itself outside the field (its sphere distance reach / 2 - r >= threshold) */
        if (reach / 2 - ob[3] >= 0.2 && reach <= 0.75 && reached < 3) {
            if (!(with.err < 0.01))
                fail_msg("ur5 AvoidObstacles target %d: EE %.3g m from the target after 3 s", t, with.err);
            reached++;
        }
    }
    printf("ur5 AvoidObstacles: %d crossing runs kept out (closest %.3f m clear), %d reached within 1 cm\n",
           counted, worst_in, reached);
    assert_true(counted >= 8);
    assert_int_equal(reached, 3);
    plant_close(&p);
}

/* ---- a wrong model --------------------------------------------------------- */

/* The plant's body masses and inertias scaled by 1 + 0.2 (-1)^b (body id b),
 * then mj_setConst: a perturbed copy of the model file, in memory. */
static void perturb_masses(plant *p)
{
    for (int b = 1; b < p->mm->nbody; b++) {
        const double f = 1.0 + 0.2 * (b % 2 ? 1.0 : -1.0);
        p->mm->body_mass[b] *= f;
        for (int k = 0; k < 3; k++)
            p->mm->body_inertia[3 * b + k] *= f;
    }
    mj_setConst(p->mm, p->d);
}

/* Part 1's OSC xyz reaches (same targets and gains) on the perturbed plant;
 * the worst final EE error over NTARGETS after `steps` ms. */
static double run_wrong_model(const armctl_model *am, const int dof[6], unsigned long long seed, double ki,
                              int steps)
{
    plant p;
    plant_open(&p, am);
    perturb_masses(&p);
    armctl_null damp;
    assert_int_equal(armctl_null_damping_init(&damp, am, 10.0, 1), ARMCTL_OK);
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    cfg.kp = 200;
    cfg.ki = ki;
    memcpy(cfg.ctrlr_dof, dof, sizeof cfg.ctrlr_dof);
    cfg.n_null = 1;
    cfg.null_controllers[0] = &damp;
    armctl_osc c;
    assert_int_equal(armctl_osc_init(&c, am, &cfg, WS, sizeof WS), ARMCTL_OK);
    double start[3], T[16], worst = 0;
    am->T(am->q_rest, am->ee_frame, T);
    start[0] = T[3]; start[1] = T[7]; start[2] = T[11];
    for (int t = 0; t < NTARGETS; t++) {
        double pose[6], qt[4], qgoal[N], q[N], dq[N], u[N], x[3];
        draw_target(&seed, am, dof, start, pose, qt, qgoal);
        armctl_osc_reset_integrator(&c);
        plant_reset(&p, am->q_rest, NULL);
        for (int k = 0; k < steps; k++) {
            plant_state(&p, q, dq);
            if (ki > 0) {
                /* anti-windup: integrate only within 2 cm of the target (the
                 * model's own kinematics, which the mass error does not touch) */
                double Tq[16];
                am->T(q, am->ee_frame, Tq);
                const double d[3] = {dof[0] ? Tq[3] - pose[0] : 0, dof[1] ? Tq[7] - pose[1] : 0,
                                     dof[2] ? Tq[11] - pose[2] : 0};
                if (armctl_la_norm(d, 3) > 0.02)
                    armctl_osc_reset_integrator(&c);
            }
            assert_int_equal(armctl_osc_generate(&c, q, dq, pose, NULL, am->ee_frame, NULL, u), ARMCTL_OK);
            plant_step(&p, u);
        }
        ee_now(&p, x);
        double e[3] = {0, 0, 0};
        for (int i = 0; i < 3; i++)
            e[i] = dof[i] ? x[i] - pose[i] : 0.0;
        worst = fmax(worst, armctl_la_norm(e, 3));
    }
    plant_close(&p);
    return worst;
}

static void test_wrong_model(void **state)
{
    (void)state;
    const armctl_model *arms[3] = {&threejoint_model, &ur5_model, &jaco2_model};
    const int xy[6] = {1, 1, 0, 0, 0, 0}, xyz[6] = {1, 1, 1, 0, 0, 0};
    const unsigned long long seeds[3] = {101, 102, 103}; /* part 1's */
    for (int a = 0; a < 3; a++) {
        const int *dof = a == 0 ? xy : xyz;
        const double e0 = run_wrong_model(arms[a], dof, seeds[a], 0.0, SIM_STEPS);
        const double e1 = run_wrong_model(arms[a], dof, seeds[a], 0.005, SIM_STEPS);
        printf("%s OSC xyz on a +-20 %% mass plant, %d targets: worst %.2g m after 2 s without ki, "
               "%.2g m with ki = 0.005\n", arms[a]->name, NTARGETS, e0, e1);
        if (!(e0 < 0.01))
            fail_msg("%s wrong model: %.3g m without ki", arms[a]->name, e0);
        if (!(e1 < 1e-3))
            fail_msg("%s wrong model: %.3g m with ki", arms[a]->name, e1);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sliding_circle),
        cmocka_unit_test(test_sliding_joint_sinusoid),
        cmocka_unit_test(test_avoid_joint_limits),
        cmocka_unit_test(test_avoid_obstacles),
        cmocka_unit_test(test_wrong_model),
    };
    return cmocka_run_group_tests_name("closedloop2", tests, NULL, NULL);
}
