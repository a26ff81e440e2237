/* Controllers (osc.h, nullspace.h, joint.h) checked against answers that do
 * not come from the code under test: identities of the control law (J = I
 * gives Lambda = M; the projector annihilates the task; zero error leaves
 * only compensation; vmax caps the commanded task speed; the integrator sums
 * once per call), descent of the orientation error along the commanded
 * acceleration, the singular branch, and every bad-input status. The
 * numpy oracle over random states is tests/controllers/test_oracle.py. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "armctl/joint.h"
#include "armctl/la.h"
#include "armctl/osc.h"
#include "armctl/rot.h"
#include "jaco2.h"
#include "threejoint.h"
#include "ur5.h"
#include "testutil.h"

#define N ARMCTL_NMAX
/* workspace big enough for every controller over a 16-joint arm */
static double WS[8192];

/* M^-1 of the last step's inertia (c->M, armature included), independently of the step. */
static void minv_of(const armctl_osc *c, double Minv[])
{
    assert_int_equal(armctl_la_inv_spd(c->M, c->n, Minv), ARMCTL_OK);
}

static void osc_init_ok(armctl_osc *c, const armctl_model *m, const armctl_osc_config *cfg)
{
    assert_true(armctl_osc_worksize(m) <= sizeof WS);
    assert_int_equal(armctl_osc_init(c, m, cfg, WS, sizeof WS), ARMCTL_OK);
}

/* Pose [x y z a b g] of frame f at q ('rxyz'), from T alone. */
static void pose_of(const armctl_model *m, int f, const double q[], double pose[6])
{
    double T[16];
    assert_int_equal(m->T(q, f, T), 0);
    const double R[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
    pose[0] = T[3]; pose[1] = T[7]; pose[2] = T[11];
    assert_int_equal(armctl_rot_mat_to_euler(R, armctl_rot_axes_from_string("rxyz"), pose + 3),
                     ARMCTL_OK);
}

/* J = I: Lambda^-1 = M^-1, so Lambda = M (to the conditioning of M). */
static void test_lambda_identity_jacobian(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    unsigned long long s = 1;
    double q[6], M[36], Minv[36], I[36], Mx[36], work[512];
    assert_true(armctl_osc_lambda_work(6, 6) <= 512);
    for (int t = 0; t < 20; t++) {
        rand_q(&s, m, q);
        m->M(q, M);
        assert_int_equal(armctl_la_inv_spd(M, 6, Minv), ARMCTL_OK);
        armctl_la_identity(6, I);
        int sing = -1;
        double det;
        assert_int_equal(armctl_osc_lambda(I, 6, 6, Minv, 1e-3, 0, Mx, &sing, &det, work),
                         ARMCTL_OK);
        for (int i = 0; i < 36; i++)
            assert_true(fabs(Mx[i] - M[i]) < 1e-10 * maxabs(M, 36));
        /* the branch follows |det M^-1| against the threshold */
        assert_int_equal(sing, fabs(det) >= 1e-3 ? 0 : 1);
    }
    /* exactly singular Lambda^-1 (a zero row in J): the pinv branch, finite */
    double Js[12] = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    int sing;
    double det;
    m->M(q, M);
    armctl_la_inv_spd(M, 6, Minv);
    assert_int_equal(armctl_osc_lambda(Js, 2, 6, Minv, 1e-3, 0, Mx, &sing, &det, work), ARMCTL_OK);
    assert_int_equal(sing, 1);
    assert_true(det == 0.0);
    /* pinv of diag(Minv_00, 0) is diag(1 / Minv_00, 0) */
    assert_true(fabs(Mx[0] * Minv[0] - 1.0) < 1e-14 && Mx[1] == 0 && Mx[2] == 0 && Mx[3] == 0);
    /* strict (Floating's) comparison: |det| equal to the threshold takes the pinv */
    double D[4] = {1e-3, 0, 0, 1}, E2[4] = {1, 0, 0, 1};
    assert_int_equal(armctl_osc_lambda(E2, 2, 2, D, 1e-3, 1, Mx, &sing, &det, work), ARMCTL_OK);
    assert_int_equal(sing, 1);
    assert_int_equal(armctl_osc_lambda(E2, 2, 2, D, 1e-3, 0, Mx, &sing, &det, work), ARMCTL_OK);
    assert_int_equal(sing, 0);
}

/* Js M^-1 N u = 0 for any u, for several ctrlr_dof subsets (invertible branch). */
static void test_projector_annihilates_task(void **state)
{
    (void)state;
    const armctl_model *arms[2] = {&ur5_model, &jaco2_model};
    const int subsets[][6] = {{1, 1, 1, 0, 0, 0}, {1, 1, 1, 1, 1, 1}, {0, 1, 0, 1, 0, 1},
                              {1, 0, 0, 0, 0, 0}, {0, 0, 0, 1, 1, 1}};
    unsigned long long s = 7;
    for (int a = 0; a < 2; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        armctl_null damp;
        assert_int_equal(armctl_null_damping_init(&damp, m, 2.0, 1), ARMCTL_OK);
        for (size_t k = 0; k < sizeof subsets / sizeof subsets[0]; k++) {
            armctl_osc_config cfg;
            armctl_osc_config_default(&cfg);
            memcpy(cfg.ctrlr_dof, subsets[k], sizeof cfg.ctrlr_dof);
            cfg.n_null = 1;
            cfg.null_controllers[0] = &damp;
            armctl_osc c;
            osc_init_ok(&c, m, &cfg);
            int tested = 0;
            for (int t = 0; t < 40 && tested < 8; t++) {
                double q[N], dq[N], tgt[6], u[N], x[N], Nu[N], Mi[N], y[6];
                rand_q(&s, m, q);
                for (int i = 0; i < n; i++)
                    dq[i] = urand(&s) - 0.5;
                for (int i = 0; i < 6; i++)
                    tgt[i] = urand(&s) - 0.5;
                assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u),
                                 ARMCTL_OK);
                if (c.singular)
                    continue;
                tested++;
                double Minv[N * N];
                minv_of(&c, Minv);
                for (int r = 0; r < 5; r++) {
                    for (int i = 0; i < n; i++)
                        x[i] = 10 * (urand(&s) - 0.5);
                    armctl_osc_project(&c, x, Nu);
                    armctl_la_mv(Minv, Nu, n, n, Mi);
                    armctl_la_mv(c.Js, Mi, c.ntask, n, y);
                    /* scale: the same product without the projector */
                    double ref[6];
                    armctl_la_mv(Minv, x, n, n, Mi);
                    armctl_la_mv(c.Js, Mi, c.ntask, n, ref);
                    assert_true(maxabs(y, c.ntask) <= 1e-10 * maxabs(ref, c.ntask));
                }
            }
            assert_true(tested >= 4);
        }
    }
}

/* target = the current pose, dq = 0: u is the compensation alone (g, or 0). */
static void test_zero_error_only_compensation(void **state)
{
    (void)state;
    const armctl_model *arms[3] = {&threejoint_model, &ur5_model, &jaco2_model};
    unsigned long long s = 3;
    for (int a = 0; a < 3; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        armctl_osc_config cfg;
        armctl_osc_config_default(&cfg);
        cfg.kp = 50;
        if (n == 3) {
            const int d[6] = {1, 1, 0, 0, 0, 1};
            memcpy(cfg.ctrlr_dof, d, sizeof d);
        } else {
            for (int i = 0; i < 6; i++)
                cfg.ctrlr_dof[i] = 1;
        }
        for (int alg = 0; alg < 2; alg++)
            for (int use_g = 0; use_g < 2; use_g++) {
                cfg.orientation_algorithm = alg;
                cfg.use_g = use_g;
                armctl_osc c;
                osc_init_ok(&c, m, &cfg);
                double q[N], dq[N] = {0}, tgt[6], u[N], g[N];
                rand_q(&s, m, q);
                pose_of(m, m->ee_frame, q, tgt);
                assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u),
                                 ARMCTL_OK);
                m->g(q, g);
                const double scale = maxabs(g, n) > 1 ? maxabs(g, n) : 1;
                for (int i = 0; i < n; i++)
                    assert_true(fabs(u[i] - (use_g ? g[i] : 0.0)) < 1e-11 * scale);
                /* and the training signal is u without gravity: ~0 */
                assert_true(maxabs(armctl_osc_training_signal(&c), n) < 1e-11 * scale);
            }
    }
}

/* vmax: with dq = 0 and no g, u = -Js^T Lambda e_s, so the gained error is
 * e_s = -Js M^-1 u; the commanded task speed |e_s| / kv per block is
 * exactly vmax when the error is large and kp |e| / kv when small. */
static void test_vmax_caps_task_velocity(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    const int n = 6;
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    for (int i = 0; i < 6; i++)
        cfg.ctrlr_dof[i] = 1;
    cfg.kp = 100;
    cfg.ko = 60;
    cfg.use_g = 0;
    cfg.use_vmax = 1;
    cfg.vmax[0] = 0.5;
    cfg.vmax[1] = 1.2;
    armctl_osc c;
    osc_init_ok(&c, m, &cfg);
    const double kv = sqrt(160.0);
    assert_true(c.cfg.kv == kv);
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0}, pose[6], tgt[6], u[6], Mu[6], es[6];
    pose_of(m, m->ee_frame, q, pose);
    const double dpos[2] = {0.4, 0.002}, dang[2] = {1.0, 0.001};
    for (int big = 0; big < 2; big++) {
        memcpy(tgt, pose, sizeof tgt);
        tgt[0] += dpos[big] * 0.6;
        tgt[2] -= dpos[big] * 0.8;
        tgt[4] += dang[big];
        assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u), ARMCTL_OK);
        assert_int_equal(c.singular, 0);
        double Minv[36];
        minv_of(&c, Minv);
        armctl_la_mv(Minv, u, n, n, Mu);
        armctl_la_mv(c.Js, Mu, 6, n, es);
        for (int i = 0; i < 6; i++)
            es[i] = -es[i];
        const double vp = armctl_la_norm(es, 3) / kv, vo = armctl_la_norm(es + 3, 3) / kv;
        if (big == 0) {
            assert_true(fabs(vp - 0.5) < 1e-9);
            assert_true(fabs(vo - 1.2) < 1e-9);
        } else {
            /* below the cap: plain gains, kp |e| / kv and ko |e_o| / kv */
            assert_true(fabs(vp - 100 * dpos[big] / kv) < 1e-9);
            assert_true(vp < 0.5 && vo < 1.2);
        }
        /* direction: e = x - target, so the commanded velocity -e_s / kv points
         * at the target, along (0.6, 0, -0.8) */
        assert_true(es[0] < 0 && es[2] > 0);
        assert_true(fabs(es[0] / es[2] + 0.75) < 1e-9 && fabs(es[1]) < 1e-9 * fabs(es[0]));
    }
}

/* One small step along the commanded acceleration M^-1 u reduces the angle to
 * the target, for both algorithms, on all three arms. */
static void test_orientation_algorithms_reduce_error(void **state)
{
    (void)state;
    const armctl_model *arms[3] = {&threejoint_model, &ur5_model, &jaco2_model};
    const int rx = armctl_rot_axes_from_string("rxyz");
    unsigned long long s = 11;
    for (int a = 0; a < 3; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        for (int alg = 0; alg < 2; alg++) {
            armctl_osc_config cfg;
            armctl_osc_config_default(&cfg);
            const int ori3[6] = {0, 0, 0, 0, 0, 1}, ori6[6] = {0, 0, 0, 1, 1, 1};
            memcpy(cfg.ctrlr_dof, n == 3 ? ori3 : ori6, sizeof cfg.ctrlr_dof);
            cfg.use_g = 0;
            cfg.orientation_algorithm = alg;
            armctl_osc c;
            osc_init_ok(&c, m, &cfg);
            int checked = 0;
            for (int t = 0; t < 60 && checked < 10; t++) {
                double q[N], dq[N] = {0}, tgt[6], u[N], qdd[N], T[16], qt[4], qc[4], q2[N];
                rand_q(&s, m, q);
                double qs[N];
                memcpy(qs, q, sizeof qs);
                for (int i = 0; i < n; i++)
                    qs[i] += 0.6 * (urand(&s) - 0.5); /* target: pose at a nearby q */
                pose_of(m, m->ee_frame, qs, tgt);
                assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u),
                                 ARMCTL_OK);
                if (c.singular)
                    continue;
                double Minv[N * N];
                minv_of(&c, Minv);
                armctl_la_mv(Minv, u, n, n, qdd);
                armctl_rot_euler_to_quat(tgt + 3, rx, qt);
                m->T(q, m->ee_frame, T);
                const double R0[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
                armctl_rot_mat_to_quat(R0, qc);
                const double before = armctl_rot_quat_angle(qc, qt);
                if (before < 1e-3)
                    continue;
                const double h = 1e-3 / (maxabs(qdd, n) + 1e-300);
                for (int i = 0; i < n; i++)
                    q2[i] = q[i] + h * qdd[i];
                m->T(q2, m->ee_frame, T);
                const double R1[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
                armctl_rot_mat_to_quat(R1, qc);
                const double after = armctl_rot_quat_angle(qc, qt);
                assert_true(after < before);
                checked++;
            }
            assert_true(checked >= 5);
        }
    }
}

/* Singular poses (UR5 elbow straight, Jaco2 q1 = 0): pinv branch, finite u. */
static void test_singular_pose_finite(void **state)
{
    (void)state;
    const armctl_model *arms[2] = {&ur5_model, &jaco2_model};
    const int joint[2] = {2, 1};
    for (int a = 0; a < 2; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        armctl_null damp, rest;
        assert_int_equal(armctl_null_damping_init(&damp, m, 1.0, 1), ARMCTL_OK);
        assert_int_equal(armctl_null_resting_init(&rest, m, m->q_rest, NULL, 2.0, -1, 1),
                         ARMCTL_OK);
        armctl_osc_config cfg;
        armctl_osc_config_default(&cfg);
        for (int i = 0; i < 6; i++)
            cfg.ctrlr_dof[i] = 1;
        cfg.n_null = 2;
        cfg.null_controllers[0] = &damp;
        cfg.null_controllers[1] = &rest;
        cfg.kp = 100;
        armctl_osc c;
        osc_init_ok(&c, m, &cfg);
        double q[N], dq[N], tgt[6] = {0.3, 0.2, 0.5, 0.1, 0.2, 0.3}, u[N];
        memcpy(q, m->q_rest, sizeof(double) * n);
        q[joint[a]] = 0.0;
        for (int i = 0; i < n; i++)
            dq[i] = 0.1 * i;
        assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u), ARMCTL_OK);
        assert_int_equal(c.singular, 1);
        assert_true(fabs(c.det) < 1e-3);
        assert_true(armctl_la_all_finite(u, n));
        assert_true(maxabs(u, n) < 1e4);
    }
}

/* ki: E sums once per call; gained error (1 + k ki) e after k calls; reset restarts. */
static void test_integrator(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    cfg.ki = 0.25;
    cfg.use_g = 0;
    armctl_osc c;
    osc_init_ok(&c, m, &cfg);
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0}, tgt[6], u1[6], u2[6], u3[6], u0[6];
    pose_of(m, m->ee_frame, q, tgt);
    tgt[1] += 0.05;
    assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u1), ARMCTL_OK);
    assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u2), ARMCTL_OK);
    assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u3), ARMCTL_OK);
    for (int i = 0; i < 6; i++) {
        assert_true(fabs(u2[i] - u1[i] * 1.5 / 1.25) < 1e-12 * maxabs(u1, 6));
        assert_true(fabs(u3[i] - u1[i] * 1.75 / 1.25) < 1e-12 * maxabs(u1, 6));
    }
    /* a failed call does not advance it */
    double bad[6] = {NAN, 0, 0, 0, 0, 0};
    assert_int_equal(armctl_osc_generate(&c, bad, dq, tgt, NULL, m->ee_frame, NULL, u0),
                     ARMCTL_ENONFINITE);
    armctl_osc_reset_integrator(&c);
    assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u0), ARMCTL_OK);
    assert_memory_equal(u0, u1, sizeof u0);
}

/* Target-velocity branch: no joint damping, e += kv (xdot - v_target). With
 * v_target = xdot (the current task velocity) and zero pose error, u = g. */
static void test_target_velocity_branch(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    armctl_osc c;
    osc_init_ok(&c, m, &cfg);
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0.2, -0.1, 0.3, 0.1, 0, -0.2};
    double tgt[6], tv[6] = {0}, J[36], u[6], g[6];
    pose_of(m, m->ee_frame, q, tgt);
    m->J(q, m->ee_frame, NULL, J);
    armctl_la_mv(J, dq, 3, 6, tv);
    assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, tv, m->ee_frame, NULL, u), ARMCTL_OK);
    m->g(q, g);
    for (int i = 0; i < 6; i++)
        assert_true(fabs(u[i] - g[i]) < 1e-11 * maxabs(g, 6));
    /* whereas zero target velocity damps: u - g = -kv M dq exactly */
    double M[36], Mdq[6];
    assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u), ARMCTL_OK);
    m->M(q, M);
    armctl_la_mv(M, dq, 6, 6, Mdq);
    for (int i = 0; i < 6; i++)
        assert_true(fabs(u[i] - g[i] + sqrt(2.0) * Mdq[i]) < 1e-11 * maxabs(g, 6));
    /* armature (the shipped arms have none: a copy of the descriptor with some):
     * on by default, the damping uses M + diag(armature); off, plain M */
    const double arm[6] = {0.5, 0.4, 0.3, 0.2, 0.1, 0.05};
    armctl_model mm = ur5_model;
    mm.armature = arm;
    for (int use = 0; use < 2; use++) {
        cfg.use_armature = use;
        osc_init_ok(&c, &mm, &cfg);
        assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, mm.ee_frame, NULL, u), ARMCTL_OK);
        for (int i = 0; i < 6; i++)
            assert_true(fabs(u[i] - g[i] + sqrt(2.0) * (Mdq[i] + use * arm[i] * dq[i])) <
                        1e-11 * maxabs(g, 6));
        armctl_null d;
        double un[6], w[36];
        assert_int_equal(armctl_null_damping_init(&d, &mm, 2.0, use), ARMCTL_OK);
        assert_int_equal(armctl_null_generate(&d, q, dq, NULL, un, w), ARMCTL_OK);
        for (int i = 0; i < 6; i++)
            assert_true(fabs(un[i] + 2.0 * (Mdq[i] + use * arm[i] * dq[i])) < 1e-12);
    }
}

/* xyz_offset: the controlled point is T [offset; 1]; a target there gives zero position error. */
static void test_offset_and_ref_frame(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    cfg.use_g = 0;
    armctl_osc c;
    osc_init_ok(&c, m, &cfg);
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0}, T[16], tgt[6] = {0}, u[6];
    const double off[3] = {0.02, -0.05, 0.1};
    for (int f = 0; f < m->nframes; f++) {
        m->T(q, f, T);
        for (int i = 0; i < 3; i++)
            tgt[i] = T[4 * i + 3] + T[4 * i] * off[0] + T[4 * i + 1] * off[1] + T[4 * i + 2] * off[2];
        assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, f, off, u), ARMCTL_OK);
        if (!c.singular)
            assert_true(maxabs(u, 6) < 1e-12);
    }
}

static void test_null_controllers(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0.2, -0.1, 0.3, 0.1, 0, -0.2};
    double M[36], u[6], v[6], ref[6], work[36];
    m->M(q, M);
    armctl_null d;
    assert_int_equal(armctl_null_damping_init(&d, m, 3.0, 1), ARMCTL_OK);
    assert_int_equal(armctl_null_generate(&d, q, dq, NULL, u, work), ARMCTL_OK);
    for (int i = 0; i < 6; i++)
        v[i] = -3.0 * dq[i];
    armctl_la_mv(M, v, 6, 6, ref);
    for (int i = 0; i < 6; i++)
        assert_true(fabs(u[i] - ref[i]) < 1e-14 * maxabs(ref, 6));
    /* rest angles: wrap to [-pi, pi), masked joints have no position term */
    const double rest[6] = {0.3 + 1.5 * 3.141592653589793, 0, 0, -0.8 + 0.1, 0, 0};
    const int mask[6] = {1, 0, 0, 1, 0, 0};
    armctl_null r;
    assert_int_equal(armctl_null_resting_init(&r, m, rest, mask, 4.0, -1, 1), ARMCTL_OK);
    assert_true(r.kv == 2.0);
    assert_int_equal(armctl_null_generate(&r, q, dq, M, u, NULL), ARMCTL_OK);
    for (int i = 0; i < 6; i++)
        v[i] = -2.0 * dq[i];
    v[0] += 4.0 * (-0.5 * 3.141592653589793);
    v[3] += 4.0 * 0.1;
    armctl_la_mv(M, v, 6, 6, ref);
    for (int i = 0; i < 6; i++)
        assert_true(fabs(u[i] - ref[i]) < 1e-12 * maxabs(ref, 6));
    /* bad input */
    assert_int_equal(armctl_null_damping_init(&d, m, -1.0, 1), ARMCTL_EINVAL);
    assert_string_equal(armctl_null_err_arg(&d), "kv");
    assert_int_equal(armctl_null_damping_init(&d, m, NAN, 1), ARMCTL_ENONFINITE);
    double nrest[6] = {NAN, 0, 0, 0, 0, 0};
    assert_int_equal(armctl_null_resting_init(&r, m, nrest, mask, 1.0, -1, 1), ARMCTL_ENONFINITE);
    assert_string_equal(armctl_null_err_arg(&r), "rest_angles");
    const int mask2[6] = {0, 1, 1, 1, 1, 1};
    assert_int_equal(armctl_null_resting_init(&r, m, nrest, mask2, 1.0, -1, 1), ARMCTL_OK);
    assert_int_equal(armctl_null_resting_init(&r, m, rest, mask, -1.0, -1, 1), ARMCTL_EINVAL);
    double qn[6] = {0, NAN, 0, 0, 0, 0};
    assert_int_equal(armctl_null_generate(&d, qn, dq, M, u, NULL), ARMCTL_ENONFINITE);
}

/* Joint: u = M (kp wrap(target - q) + kv (v - dq)) + g, wrap as numpy. */
static void test_joint(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    const double PI = 3.141592653589793;
    armctl_joint_config cfg;
    armctl_joint_config_default(&cfg);
    cfg.kp = 9.0;
    armctl_joint c;
    assert_true(armctl_joint_worksize(m) <= sizeof WS);
    assert_int_equal(armctl_joint_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
    assert_true(c.cfg.kv == 3.0);
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0.2, -0.1, 0.3, 0.1, 0, -0.2};
    double tgt[6], tv[6] = {0.1, 0, 0, 0, 0, 0}, u[6], M[36], g[6], v[6], ref[6];
    const double d[6] = {1.5 * PI, -1.5 * PI, 0.2, -0.2, 2 * PI + 0.1, 0};
    const double w[6] = {-0.5 * PI, 0.5 * PI, 0.2, -0.2, 0.1, 0};
    for (int i = 0; i < 6; i++)
        tgt[i] = q[i] + d[i];
    assert_int_equal(armctl_joint_generate(&c, q, dq, tgt, tv, u), ARMCTL_OK);
    m->M(q, M);
    m->g(q, g);
    for (int i = 0; i < 6; i++)
        v[i] = 9.0 * w[i] + 3.0 * (tv[i] - dq[i]);
    armctl_la_mv(M, v, 6, 6, ref);
    for (int i = 0; i < 6; i++)
        assert_true(fabs(u[i] - ref[i] - g[i]) < 1e-12 * (maxabs(ref, 6) + maxabs(g, 6)));
    /* without gravity, with zero error and velocity: exactly 0 */
    cfg.account_for_gravity = 0;
    assert_int_equal(armctl_joint_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
    double z[6] = {0};
    assert_int_equal(armctl_joint_generate(&c, q, z, q, NULL, u), ARMCTL_OK);
    assert_true(maxabs(u, 6) == 0.0);
    /* errors */
    tgt[2] = NAN;
    assert_int_equal(armctl_joint_generate(&c, q, dq, tgt, NULL, u), ARMCTL_ENONFINITE);
    assert_string_equal(armctl_joint_err_arg(&c), "target");
    cfg.kp = -1;
    assert_int_equal(armctl_joint_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_EINVAL);
    cfg.kp = 1;
    assert_int_equal(armctl_joint_init(&c, m, &cfg, WS, armctl_joint_worksize(m) - 8), ARMCTL_ESIZE);
}

/* Floating: joint space u = g; task space J M^-1 (u - g) = 0 with u - g in
 * the range of M J^T... i.e. N g = g - u; dynamic adds exactly -M dq. */
static void test_floating(void **state)
{
    (void)state;
    const armctl_model *arms[2] = {&ur5_model, &jaco2_model};
    for (int a = 0; a < 2; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        double q[N], dq[N], u[N], u2[N], g[N], M[N * N], Minv[N * N], J[6 * N], x[N], y[3], Mdq[N];
        memcpy(q, m->q_rest, sizeof(double) * n);
        q[0] += 0.3;
        q[2] += 0.2;
        q[4] += 0.4; /* away from the Jaco2's near-singular rest wrist */
        for (int i = 0; i < n; i++)
            dq[i] = 0.1 * (i + 1);
        m->g(q, g);
        m->M(q, M);
        armctl_la_inv_spd(M, n, Minv);
        m->J(q, m->ee_frame, NULL, J);
        for (int ts = 0; ts < 2; ts++) {
            armctl_floating_config cfg;
            armctl_floating_config_default(&cfg);
            cfg.task_space = ts;
            armctl_floating c;
            assert_true(armctl_floating_worksize(m) <= sizeof WS);
            assert_int_equal(armctl_floating_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
            assert_int_equal(armctl_floating_generate(&c, q, NULL, u), ARMCTL_OK);
            if (!ts) {
                assert_memory_equal(u, g, sizeof(double) * n);
            } else {
                assert_int_equal(c.singular, 0);
                /* the task-space part: J M^-1 u = J M^-1 g (same EE acceleration as full g) */
                double d[N];
                for (int i = 0; i < n; i++)
                    d[i] = u[i] - g[i];
                armctl_la_mv(Minv, d, n, n, x);
                armctl_la_mv(J, x, 3, n, y);
                armctl_la_mv(Minv, g, n, n, x);
                double yg[3];
                armctl_la_mv(J, x, 3, n, yg);
                assert_true(maxabs(y, 3) < 1e-10 * maxabs(yg, 3));
                /* and u = J^T f for some f: u is in the range of J^T (n > 3) */
            }
            cfg.dynamic = 1;
            assert_int_equal(armctl_floating_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
            assert_int_equal(armctl_floating_generate(&c, q, dq, u2), ARMCTL_OK);
            armctl_la_mv(M, dq, n, n, Mdq);
            for (int i = 0; i < n; i++)
                assert_true(fabs(u2[i] - (u[i] - Mdq[i])) < 1e-12 * (maxabs(u, n) + 1));
            assert_int_equal(armctl_floating_generate(&c, q, NULL, u2), ARMCTL_EINVAL);
            assert_string_equal(armctl_floating_err_arg(&c), "dq");
        }
    }
}

static void test_osc_errors(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    armctl_osc_config cfg;
    armctl_osc c;
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0}, tgt[6] = {0}, u[6] = {7, 7, 7, 7, 7, 7};
#define INIT_FAILS(stmt, rc, arg)                                                 \
    do {                                                                          \
        armctl_osc_config_default(&cfg);                                          \
        stmt;                                                                     \
        assert_int_equal(armctl_osc_init(&c, m, &cfg, WS, sizeof WS), rc);        \
        assert_string_equal(armctl_osc_err_arg(&c), arg);                         \
    } while (0)
    INIT_FAILS(cfg.kp = NAN, ARMCTL_ENONFINITE, "kp");
    INIT_FAILS(cfg.kv = INFINITY, ARMCTL_ENONFINITE, "kv");
    INIT_FAILS(cfg.kp = -2, ARMCTL_EINVAL, "kp");
    INIT_FAILS((cfg.kp = 0, cfg.ko = 1, cfg.use_vmax = 1, cfg.vmax[0] = cfg.vmax[1] = 1),
               ARMCTL_EINVAL, "kp");
    INIT_FAILS((cfg.ko = 0, cfg.use_vmax = 1, cfg.vmax[0] = cfg.vmax[1] = 1), ARMCTL_EINVAL, "ko");
    INIT_FAILS((cfg.use_vmax = 1, cfg.vmax[0] = -1), ARMCTL_EINVAL, "vmax");
    INIT_FAILS((cfg.use_vmax = 1, cfg.vmax[1] = NAN), ARMCTL_ENONFINITE, "vmax");
    INIT_FAILS(cfg.ctrlr_dof[0] = cfg.ctrlr_dof[1] = cfg.ctrlr_dof[2] = 0, ARMCTL_EINVAL,
               "ctrlr_dof");
    INIT_FAILS(cfg.orientation_algorithm = 2, ARMCTL_EINVAL, "orientation_algorithm");
    INIT_FAILS(cfg.n_null = 1, ARMCTL_EINVAL, "null_controllers");
    INIT_FAILS(cfg.n_null = ARMCTL_OSC_NULL_MAX + 1, ARMCTL_EINVAL, "null_controllers");
    /* a null controller built for another arm */
    armctl_null other;
    armctl_null_damping_init(&other, &jaco2_model, 1.0, 1);
    INIT_FAILS((cfg.n_null = 1, cfg.null_controllers[0] = &other), ARMCTL_EINVAL, "null_controllers");
    /* more task DOF than joints */
    armctl_osc_config_default(&cfg);
    cfg.ctrlr_dof[3] = 1;
    assert_int_equal(armctl_osc_init(&c, &threejoint_model, &cfg, WS, sizeof WS), ARMCTL_EINVAL);
    assert_string_equal(armctl_osc_err_arg(&c), "ctrlr_dof");
    /* memory */
    armctl_osc_config_default(&cfg);
    assert_int_equal(armctl_osc_init(&c, m, &cfg, WS, armctl_osc_worksize(m) - 1), ARMCTL_ESIZE);
    assert_int_equal(armctl_osc_init(&c, m, &cfg, (char *)WS + 4, sizeof WS - 8), ARMCTL_ESIZE);
    assert_string_equal(armctl_osc_err_arg(&c), "mem");
    /* step inputs; u untouched */
    osc_init_ok(&c, m, &cfg);
    double bad[6];
    const double *good[4] = {q, dq, tgt, tgt};
    const char *names[5] = {"q", "dq", "target", "target_velocity", "xyz_offset"};
    for (int which = 0; which < 5; which++) {
        for (int v = 0; v < 2; v++) {
            const double *args[5] = {good[0], good[1], good[2], NULL, NULL};
            memcpy(bad, which < 4 ? good[which] : tgt, sizeof bad);
            bad[which == 4 ? 2 : 1] = v ? INFINITY : NAN;
            args[which] = bad;
            assert_int_equal(armctl_osc_generate(&c, args[0], args[1], args[2], args[3],
                                                 m->ee_frame, args[4], u),
                             ARMCTL_ENONFINITE);
            assert_string_equal(armctl_osc_err_arg(&c), names[which]);
        }
    }
    assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->nframes, NULL, u), ARMCTL_EINVAL);
    assert_string_equal(armctl_osc_err_arg(&c), "ref_frame");
    assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, -1, NULL, u), ARMCTL_EINVAL);
    for (int i = 0; i < 6; i++)
        assert_true(u[i] == 7.0);
#undef INIT_FAILS
}

/* Defaults: ko = kp, kv = sqrt(kp + ko), abr_control's ctrlr_dof, switches. */
static void test_defaults(void **state)
{
    (void)state;
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    assert_true(cfg.kp == 1 && cfg.ki == 0 && cfg.use_g == 1 && cfg.use_C == 0 && !cfg.use_vmax);
    assert_true(cfg.orientation_algorithm == 0 && cfg.use_armature == 1 && cfg.n_null == 0);
    const int d[6] = {1, 1, 1, 0, 0, 0};
    assert_memory_equal(cfg.ctrlr_dof, d, sizeof d);
    cfg.kp = 8;
    armctl_osc c;
    osc_init_ok(&c, &ur5_model, &cfg);
    assert_true(c.cfg.ko == 8 && c.cfg.kv == 4);
    cfg.ko = 1;
    osc_init_ok(&c, &ur5_model, &cfg);
    assert_true(c.cfg.kv == 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_lambda_identity_jacobian),
        cmocka_unit_test(test_projector_annihilates_task),
        cmocka_unit_test(test_zero_error_only_compensation),
        cmocka_unit_test(test_vmax_caps_task_velocity),
        cmocka_unit_test(test_orientation_algorithms_reduce_error),
        cmocka_unit_test(test_singular_pose_finite),
        cmocka_unit_test(test_integrator),
        cmocka_unit_test(test_target_velocity_branch),
        cmocka_unit_test(test_offset_and_ref_frame),
        cmocka_unit_test(test_null_controllers),
        cmocka_unit_test(test_joint),
        cmocka_unit_test(test_floating),
        cmocka_unit_test(test_osc_errors),
    };
    return cmocka_run_group_tests_name("osc", tests, NULL, NULL);
}
