/* Nothing a control tick runs allocates: linear algebra, orientation maths and
 * a generated arm's dynamics (UR5: osc_terms, T, J, dJ, M, g, C, Cdq) are run
 * under the malloc-counting interposer (tests/support/alloc_count.h) and must
 * make zero heap calls, and so do the controllers (OSC with a null-space
 * stack, in the regular and the singular branch, Joint, Floating, the
 * null-space controllers alone). (The path planner and the LCM decode/check have their
 * own such tests in test_path.c and test_lcm_types.c.) */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "alloc_count.h"
#include "armctl/joint.h"
#include "armctl/la.h"
#include "armctl/osc.h"
#include "armctl/rot.h"
#include "ur5.h"
#include "armctl/avoid.h"   /* controllers part 2: test_part2_controllers_allocate_nothing */
#include "armctl/sliding.h"

/* A well-conditioned SPD 6x6 matrix and a general 6x7 one, built without heap. */
static void fill(double *A, int m, int n, double seed)
{
    for (int i = 0; i < m * n; i++)
        A[i] = sin(seed + 1.7 * i) + (i % (n + 1) == 0 ? 3.0 : 0.0);
}

static void test_la_allocates_nothing(void **state)
{
    double A[36], S[36], L[36], X[36], B[6], U[36], s[6], V[49], P[42], G[42], d[6], det, W[126];
    int piv[6], sign;
    (void)state;
    fill(A, 6, 6, 0.3);
    fill(G, 6, 7, 1.1);
    armctl_la_mul_nt(A, A, 6, 6, 6, S);              /* S = A A^T, SPD */
    for (int i = 0; i < 6; i++) { S[7 * i] += 1.0; B[i] = i - 2.5; }
    assert_true(armctl_la_pinv_work(6, 7) <= sizeof W / sizeof W[0]);
    alloc_count_reset();
    armctl_la_mul(A, S, 6, 6, 6, X);
    armctl_la_mul_tn(A, S, 6, 6, 6, X);
    assert_int_equal(armctl_la_chol(S, 6, L), ARMCTL_OK);
    assert_int_equal(armctl_la_chol_solve(L, 6, B, 1, d), ARMCTL_OK);
    assert_int_equal(armctl_la_inv_spd(S, 6, X), ARMCTL_OK);
    assert_int_equal(armctl_la_ldl(S, 6, L, d), ARMCTL_OK);
    assert_int_equal(armctl_la_lu(A, 6, L, piv, &sign), ARMCTL_OK);
    assert_int_equal(armctl_la_det(A, 6, &det), ARMCTL_OK);
    assert_int_equal(armctl_la_inv(A, 6, X), ARMCTL_OK);
    assert_int_equal(armctl_la_svd(G, 6, 7, U, s, V, W), ARMCTL_OK);
    assert_int_equal(armctl_la_pinv(G, 6, 7, 1e-4, P, W), ARMCTL_OK);
    assert_int_equal(alloc_count(), 0);
    assert_int_equal(alloc_count_frees(), 0);
}

static void test_rot_allocates_nothing(void **state)
{
    double q0[4] = {1, 0, 0, 0}, q1[4], q[4], R[9], e[3] = {0.3, -1.2, 2.0};
    int axes = armctl_rot_axes_from_string("rzyz");
    (void)state;
    assert_true(axes >= 0);
    alloc_count_reset();
    assert_int_equal(armctl_rot_euler_to_quat(e, axes, q1), ARMCTL_OK);
    assert_int_equal(armctl_rot_slerp(q0, q1, 0.37, q), ARMCTL_OK);
    armctl_rot_quat_to_mat(q, R);
    assert_int_equal(armctl_rot_mat_to_quat(R, q), ARMCTL_OK);
    assert_int_equal(armctl_rot_mat_to_euler(R, axes, e), ARMCTL_OK);
    armctl_rot_quat_mul(q, q1, q0);
    assert_int_equal(alloc_count(), 0);
}

static void test_generated_arm_allocates_nothing(void **state)
{
    const armctl_model *m = &ur5_model;
    double q[6] = {0.1, -1.2, 1.4, -0.3, 0.7, 2.0}, dq[6] = {0.5, -0.2, 0.3, 1.0, -0.7, 0.4};
    double off[3] = {0.01, 0.02, 0.1}, T[16], J[36], dJ[36], M[36], g[6], C[36], c[6];
    (void)state;
    alloc_count_reset();
    for (int k = 0; k < 100; k++) {
        q[k % 6] += 1e-3;
        assert_int_equal(m->osc_terms(q, dq, m->ee_frame, off, T, J, M, g, c), 0);
        assert_int_equal(m->T(q, m->ee_frame, T), 0);
        assert_int_equal(m->J(q, m->ee_frame, off, J), 0);
        assert_int_equal(m->dJ(q, dq, m->ee_frame, off, dJ), 0);
        m->M(q, M);
        m->g(q, g);
        m->C(q, dq, C);
        m->Cdq(q, dq, c);
    }
    assert_int_equal(alloc_count(), 0);
    assert_true(isfinite(M[0]) && M[0] > 0.0);
}

static void test_controllers_allocate_nothing(void **state)
{
    const armctl_model *m = &ur5_model;
    static double ws[2048]; /* workspace for every controller below */
    double q[6] = {0.1, -1.2, 1.4, -0.3, 0.7, 2.0}, dq[6] = {0.5, -0.2, 0.3, 1.0, -0.7, 0.4};
    double tgt[6] = {0.3, 0.2, 0.4, 0.1, -0.2, 0.3}, tv[6] = {0.1, 0, 0, 0, 0, 0.2}, u[6], w[36];
    const double off[3] = {0, 0, 0.05};
    const int mask[6] = {1, 1, 0, 1, 1, 1};
    armctl_null damp, rest;
    armctl_osc osc;
    armctl_osc_config cfg;
    armctl_joint jc;
    armctl_joint_config jcfg;
    armctl_floating fc;
    armctl_floating_config fcfg;
    (void)state;
    assert_true(armctl_osc_worksize(m) <= sizeof ws && armctl_joint_worksize(m) <= sizeof ws &&
                armctl_floating_worksize(m) <= sizeof ws);
    alloc_count_reset();
    assert_int_equal(armctl_null_damping_init(&damp, m, 2.0, 1), ARMCTL_OK);
    assert_int_equal(armctl_null_resting_init(&rest, m, m->q_rest, mask, 3.0, -1, 1), ARMCTL_OK);
    for (int variant = 0; variant < 4; variant++) {
        armctl_osc_config_default(&cfg);
        for (int i = 0; i < 6; i++)
            cfg.ctrlr_dof[i] = 1;
        cfg.kp = 100;
        cfg.ki = variant & 1 ? 0.1 : 0.0;
        cfg.use_vmax = variant & 1;
        cfg.vmax[0] = 0.5;
        cfg.vmax[1] = 1.0;
        cfg.use_C = variant >> 1;
        cfg.orientation_algorithm = variant >> 1;
        cfg.n_null = 2;
        cfg.null_controllers[0] = &damp;
        cfg.null_controllers[1] = &rest;
        assert_int_equal(armctl_osc_init(&osc, m, &cfg, ws, sizeof ws), ARMCTL_OK);
        for (int k = 0; k < 50; k++) {
            q[k % 6] += 1e-3;
            assert_int_equal(armctl_osc_generate(&osc, q, dq, tgt, k & 1 ? tv : NULL, m->ee_frame,
                                                 k & 2 ? off : NULL, u), ARMCTL_OK);
        }
        assert_int_equal(osc.singular, 0);
        double qs[6];
        memcpy(qs, q, sizeof qs);
        qs[2] = 0.0; /* elbow straight: the pinv branch */
        assert_int_equal(armctl_osc_generate(&osc, qs, dq, tgt, NULL, m->ee_frame, NULL, u), ARMCTL_OK);
        assert_int_equal(osc.singular, 1);
        armctl_osc_reset_integrator(&osc);
    }
    armctl_joint_config_default(&jcfg);
    assert_int_equal(armctl_joint_init(&jc, m, &jcfg, ws, sizeof ws), ARMCTL_OK);
    assert_int_equal(armctl_joint_generate(&jc, q, dq, tgt, NULL, u), ARMCTL_OK);
    assert_int_equal(armctl_joint_generate(&jc, q, dq, tgt, tv, u), ARMCTL_OK);
    for (int v = 0; v < 4; v++) {
        armctl_floating_config_default(&fcfg);
        fcfg.dynamic = v & 1;
        fcfg.task_space = v >> 1;
        assert_int_equal(armctl_floating_init(&fc, m, &fcfg, ws, sizeof ws), ARMCTL_OK);
        assert_int_equal(armctl_floating_generate(&fc, q, dq, u), ARMCTL_OK);
    }
    assert_int_equal(armctl_null_generate(&damp, q, dq, NULL, u, w), ARMCTL_OK);
    assert_int_equal(armctl_null_generate(&rest, q, dq, NULL, u, w), ARMCTL_OK);
    assert_int_equal(alloc_count(), 0);
    assert_int_equal(alloc_count_frees(), 0);
}


/* ---- controllers part 2: Sliding (both modes), AvoidJointLimits (wall and
 * gradient, cross_zero), AvoidObstacles (alone and in an OSC's null-space
 * stack, segments inside the threshold) ---------------------------------- */
static void test_part2_controllers_allocate_nothing(void **state)
{
    const armctl_model *m = &ur5_model;
    static double ws[2048], wo[1024];
    double q[6] = {0.1, -1.2, 1.4, -0.3, 0.7, 2.0}, dq[6] = {0.5, -0.2, 0.3, 1.0, -0.7, 0.4};
    double tgt[6] = {0.3, 0.2, 0.4, 0.1, -0.2, 0.3}, tv[6] = {0.1, 0, 0, 0, 0, 0.2}, u[6], w[36];
    const double off[3] = {0, 0, 0.05}, lo[6] = {0.2, -2, -2, -2, -2, -2}, hi[6] = {2, 2, 2, 2, 2, 1.9};
    const int cz[6] = {0, 0, 0, 0, 1, 0}, grad[6] = {1, 0, 1, 0, 0, 1};
    double T[16], ob[8];
    armctl_sliding sl;
    armctl_sliding_config scfg;
    armctl_null lim, obs;
    armctl_osc osc;
    armctl_osc_config cfg;
    (void)state;
    assert_true(armctl_sliding_worksize(m) <= sizeof ws && armctl_osc_worksize(m) <= sizeof ws &&
                armctl_null_obstacles_worksize(m) <= sizeof wo);
    m->T(q, m->ee_frame, T);
    ob[0] = T[3] + 0.05; ob[1] = T[7]; ob[2] = T[11]; ob[3] = 0.03; /* near the last segment */
    ob[4] = 0.0; ob[5] = 0.0; ob[6] = 0.3; ob[7] = 0.05;
    alloc_count_reset();
    for (int cart = 0; cart < 2; cart++) {
        armctl_sliding_config_default(&scfg);
        scfg.cartesian = cart;
        assert_int_equal(armctl_sliding_init(&sl, m, &scfg, ws, sizeof ws), ARMCTL_OK);
        for (int k = 0; k < 20; k++) {
            q[k % 6] += 1e-3;
            assert_int_equal(armctl_sliding_generate(&sl, q, dq, tgt, k & 1 ? tv : NULL, k & 2 ? tv : NULL,
                                                     m->ee_frame, k & 4 ? off : NULL, u), ARMCTL_OK);
        }
    }
    assert_int_equal(armctl_null_limits_init(&lim, m, lo, hi, NULL, cz, grad), ARMCTL_OK);
    assert_int_equal(armctl_null_obstacles_init(&obs, m, 0.2, 1.0, 500.0, 1, wo, sizeof wo), ARMCTL_OK);
    assert_int_equal(armctl_null_obstacles_set(&obs, ob, 2), ARMCTL_OK);
    assert_int_equal(armctl_null_generate(&lim, q, dq, NULL, u, NULL), ARMCTL_OK);
    assert_int_equal(armctl_null_generate(&obs, q, dq, NULL, u, w), ARMCTL_OK);
    assert_true(u[0] != 0.0); /* the obstacle is inside the threshold: the full path ran */
    armctl_osc_config_default(&cfg);
    cfg.kp = 100;
    cfg.n_null = 2;
    cfg.null_controllers[0] = &lim;
    cfg.null_controllers[1] = &obs;
    assert_int_equal(armctl_osc_init(&osc, m, &cfg, ws, sizeof ws), ARMCTL_OK);
    for (int k = 0; k < 20; k++) {
        q[k % 6] += 1e-3;
        assert_int_equal(armctl_osc_generate(&osc, q, dq, tgt, NULL, m->ee_frame, NULL, u), ARMCTL_OK);
    }
    assert_int_equal(alloc_count(), 0);
    assert_int_equal(alloc_count_frees(), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_la_allocates_nothing),
        cmocka_unit_test(test_rot_allocates_nothing),
        cmocka_unit_test(test_generated_arm_allocates_nothing),
        cmocka_unit_test(test_controllers_allocate_nothing),
        cmocka_unit_test(test_part2_controllers_allocate_nothing),
    };
    return cmocka_run_group_tests_name("noalloc", tests, NULL, NULL);
}
