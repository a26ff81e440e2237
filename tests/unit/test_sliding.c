/* Sliding (sliding.h) against answers that do not come from the code under
 * test: on the sliding surface (s = 0, no acceleration demand) the torque is
 * the generated C(q, dq) dq + g (the descriptor's own Cdq, not the C v
 * product); the reference velocity dq_r = dq - s reproduces the commanded
 * task velocity through J, and J ddq_r + Jdot dq_r the commanded task
 * acceleration (where J has full row rank); the joint-space law written out
 * with M, C, g; the planar arm's rank-2 Jacobian; every bad-input status.
 * The numpy oracle over random states is tests/controllers/test_oracle2.py. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "armctl/la.h"
#include "armctl/sliding.h"
#include "jaco2.h"
#include "testutil.h"
#include "threejoint.h"
#include "ur5.h"

#define N ARMCTL_NMAX
static double WS[4096];

static void init_ok(armctl_sliding *c, const armctl_model *m, int cartesian)
{
    armctl_sliding_config cfg;
    armctl_sliding_config_default(&cfg);
    cfg.cartesian = cartesian;
    assert_true(armctl_sliding_worksize(m) <= sizeof WS);
    assert_int_equal(armctl_sliding_init(c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
}

static void test_defaults(void **state)
{
    (void)state;
    armctl_sliding_config cfg;
    armctl_sliding_config_default(&cfg);
    assert_true(cfg.kd == 160.0 && cfg.lamb == 30.0 && cfg.cartesian == 1 && cfg.use_armature == 1);
}

/* Joint space on the surface: q = q_d, dq = v_d, a_d = 0 -> s = 0, dq_r = dq,
 * ddq_r = 0, u = C(q, dq) dq + g = Cdq + g. Off the surface, the law written out. */
static void test_joint_space(void **state)
{
    (void)state;
    const armctl_model *arms[3] = {&threejoint_model, &ur5_model, &jaco2_model};
    unsigned long long s = 5;
    for (int a = 0; a < 3; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        armctl_sliding c;
        init_ok(&c, m, 0);
        for (int t = 0; t < 20; t++) {
            double q[N], dq[N], u[N], cdq[N], g[N], qd[N], vd[N], ad[N];
            rand_q(&s, m, q);
            for (int i = 0; i < n; i++)
                dq[i] = urand(&s) - 0.5;
            assert_int_equal(armctl_sliding_generate(&c, q, dq, q, dq, NULL, 0, NULL, u), ARMCTL_OK);
            m->Cdq(q, dq, cdq);
            m->g(q, g);
            for (int i = 0; i < n; i++)
                assert_true(fabs(u[i] - cdq[i] - g[i]) <= 1e-12 * (maxabs(g, n) + maxabs(cdq, n) + 1));
            assert_true(maxabs(armctl_sliding_s(&c), n) == 0.0);
            /* off the surface: u = M (a - lamb (dq - v)) + C (v - lamb (q - qd)) + g - kd s */
            for (int i = 0; i < n; i++) {
                qd[i] = q[i] + urand(&s) - 0.5;
                vd[i] = urand(&s) - 0.5;
                ad[i] = 2 * urand(&s) - 1;
            }
            assert_int_equal(armctl_sliding_generate(&c, q, dq, qd, vd, ad, 0, NULL, u), ARMCTL_OK);
            double M[N * N], C[N * N], x[N], y[N], r[N], sv[N], ref[N];
            m->M(q, M);
            m->C(q, dq, C);
            for (int i = 0; i < n; i++) {
                x[i] = ad[i] - 30.0 * (dq[i] - vd[i]);
                r[i] = vd[i] - 30.0 * (q[i] - qd[i]);
                sv[i] = dq[i] - r[i];
            }
            armctl_la_mv(M, x, n, n, y);
            armctl_la_mv(C, r, n, n, ref);
            for (int i = 0; i < n; i++)
                ref[i] += y[i] + g[i] - 160.0 * sv[i];
            assert_true(maxdiff(u, ref, n) <= 1e-12 * maxabs(ref, n));
            assert_true(maxdiff(armctl_sliding_s(&c), sv, n) <= 1e-15 * maxabs(sv, n));
        }
    }
}

/* Cartesian: J (dq - s) = v_d + lamb (x_d - x) (J J+ = I at full row rank),
 * for the EE and for other frames with an offset; and on the surface with
 * a_d = Jdot-free data, u - g - C dq_r = M ddq_r reproduces the commanded
 * acceleration J ddq_r = a_d + lamb (v_d - xdot) - Jdot dq_r. */
static void test_cartesian_reference(void **state)
{
    (void)state;
    const armctl_model *arms[2] = {&ur5_model, &jaco2_model};
    unsigned long long s = 9;
    for (int a = 0; a < 2; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        armctl_sliding c;
        init_ok(&c, m, 1);
        int checked = 0;
        for (int t = 0; t < 40; t++) {
            double q[N], dq[N], u[N], xd[3], vd[3], ad[3], off[3], T[16], J[6 * N], dJ[6 * N];
            rand_q(&s, m, q);
            for (int i = 0; i < n; i++)
                dq[i] = urand(&s) - 0.5;
            for (int i = 0; i < 3; i++) {
                xd[i] = urand(&s) - 0.5;
                vd[i] = urand(&s) - 0.5;
                ad[i] = urand(&s) - 0.5;
                off[i] = 0.1 * (urand(&s) - 0.5);
            }
            const int f = t % 2 ? m->ee_frame : (int)(urand(&s) * m->nframes);
            assert_int_equal(armctl_sliding_generate(&c, q, dq, xd, vd, ad, f, off, u), ARMCTL_OK);
            m->J(q, f, off, J);
            m->dJ(q, dq, f, off, dJ);
            double U[9], sv[3], V[N * N], w[6 * N * 4];
            assert_true(armctl_la_svd_work(3, n) <= sizeof w / sizeof w[0]);
            assert_int_equal(armctl_la_svd(J, 3, n, U, sv, V, w), ARMCTL_OK);
            if (!(sv[0] > 0 && sv[2] >= 0.05 * sv[0]))
                continue; /* near a singularity J J+ = I holds only loosely */
            checked++;
            m->T(q, f, T);
            double x[3], dqr[N], v[3], want[3];
            for (int i = 0; i < 3; i++)
                x[i] = T[4 * i + 3] + T[4 * i] * off[0] + T[4 * i + 1] * off[1] + T[4 * i + 2] * off[2];
            for (int i = 0; i < n; i++)
                dqr[i] = dq[i] - armctl_sliding_s(&c)[i];
            armctl_la_mv(J, dqr, 3, n, v);
            for (int i = 0; i < 3; i++)
                want[i] = vd[i] + 30.0 * (xd[i] - x[i]);
            assert_true(maxdiff(v, want, 3) <= 1e-10 * maxabs(want, 3));
            /* the acceleration: ddq_r = M^-1 (u - g - C dq_r + kd s) */
            double M[N * N], C[N * N], g[N], r[N], cr[N], ddqr[N], acc[3], jd[3], xdot[3];
            m->M(q, M);
            m->C(q, dq, C);
            m->g(q, g);
            armctl_la_mv(C, dqr, n, n, cr);
            for (int i = 0; i < n; i++)
                r[i] = u[i] - g[i] - cr[i] + 160.0 * armctl_sliding_s(&c)[i];
            assert_int_equal(armctl_la_inv_spd(M, n, M), ARMCTL_OK);
            armctl_la_mv(M, r, n, n, ddqr);
            armctl_la_mv(J, ddqr, 3, n, acc);
            armctl_la_mv(dJ, dqr, 3, n, jd);
            armctl_la_mv(J, dq, 3, n, xdot);
            for (int i = 0; i < 3; i++)
                want[i] = ad[i] + 30.0 * (vd[i] - xdot[i]) - jd[i];
            assert_true(maxdiff(acc, want, 3) <= 1e-8 * maxabs(want, 3));
        }
        assert_true(checked >= 20);
    }
}

/* The planar threejoint: J's z row is zero (rank 2); the pinv serves x-y and
 * ignores z; the torque is finite. (Before la's Jacobi SVD skipped
 * noise-level columns, this 3 x 3 SVD cycled to ARMCTL_ENOCONV.) */
static void test_cartesian_planar(void **state)
{
    (void)state;
    const armctl_model *m = &threejoint_model;
    armctl_sliding c;
    init_ok(&c, m, 1);
    double q[3] = {0.4, 0.9, -0.6}, dq[3] = {0.1, -0.2, 0.3}, xd[3] = {1.0, 1.2, 5.0}, u[3];
    double J[18], T[16], dqr[3], v[3];
    assert_int_equal(armctl_sliding_generate(&c, q, dq, xd, NULL, NULL, m->ee_frame, NULL, u),
                     ARMCTL_OK);
    assert_true(armctl_la_all_finite(u, 3));
    m->J(q, m->ee_frame, NULL, J);
    m->T(q, m->ee_frame, T);
    assert_true(maxabs(J + 6, 3) == 0.0);
    for (int i = 0; i < 3; i++)
        dqr[i] = dq[i] - armctl_sliding_s(&c)[i];
    armctl_la_mv(J, dqr, 3, 3, v);
    assert_true(fabs(v[0] - 30.0 * (xd[0] - T[3])) < 1e-10 && fabs(v[1] - 30.0 * (xd[1] - T[7])) < 1e-10);
    assert_true(v[2] == 0.0);
}

/* dq_r = pinv(J) (v_d + lamb (x_d - x)) with la's SVD pinv (numpy's cut at
 * rcond 1e-15) as the yardstick: at regular poses (sliding.c's QR path), and
 * with the UR5's elbow straight and the Jaco2's wrist at its singularity,
 * where J loses rank (the SVD path). */
static void test_cartesian_pinv_paths(void **state)
{
    (void)state;
    const armctl_model *arms[2] = {&ur5_model, &jaco2_model};
    const int sing_joint[2] = {2, 1};
    unsigned long long s = 21;
    for (int a = 0; a < 2; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        armctl_sliding c;
        init_ok(&c, m, 1);
        for (int t = 0; t < 20; t++) {
            double q[N], dq[N], xd[3], vd[3], u[N], J[6 * N], Jp[3 * N], T[16], w[1024], b[3], want[N];
            rand_q(&s, m, q);
            if (t % 2)
                q[sing_joint[a]] = 0.0;
            for (int i = 0; i < n; i++)
                dq[i] = urand(&s) - 0.5;
            for (int i = 0; i < 3; i++) {
                xd[i] = urand(&s) - 0.5;
                vd[i] = urand(&s) - 0.5;
            }
            assert_int_equal(armctl_sliding_generate(&c, q, dq, xd, vd, NULL, m->ee_frame, NULL, u), ARMCTL_OK);
            assert_true(armctl_la_all_finite(u, n));
            m->J(q, m->ee_frame, NULL, J);
            m->T(q, m->ee_frame, T);
            assert_true(armctl_la_pinv_work(3, n) <= sizeof w / sizeof w[0]);
            assert_int_equal(armctl_la_pinv(J, 3, n, 1e-15, Jp, w), ARMCTL_OK);
            for (int i = 0; i < 3; i++)
                b[i] = vd[i] + 30.0 * (xd[i] - T[4 * i + 3]);
            armctl_la_mv(Jp, b, n, 3, want);
            double got[N];
            for (int i = 0; i < n; i++)
                got[i] = dq[i] - armctl_sliding_s(&c)[i];
            assert_true(maxdiff(got, want, n) <= 1e-9 * (maxabs(want, n) + 1));
        }
    }
}

static void test_errors(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    armctl_sliding_config cfg;
    armctl_sliding c;
    armctl_sliding_config_default(&cfg);
    cfg.kd = NAN;
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_ENONFINITE);
    assert_string_equal(armctl_sliding_err_arg(&c), "kd");
    cfg.kd = -1;
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_EINVAL);
    cfg.kd = 1;
    cfg.lamb = INFINITY;
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_ENONFINITE);
    assert_string_equal(armctl_sliding_err_arg(&c), "lamb");
    cfg.lamb = -2;
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_EINVAL);
    cfg.lamb = 3;
    cfg.cartesian = 2;
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_EINVAL);
    assert_string_equal(armctl_sliding_err_arg(&c), "cartesian");
    cfg.cartesian = 1;
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, WS, armctl_sliding_worksize(m) - 1), ARMCTL_ESIZE);
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, (char *)WS + 4, sizeof WS - 8), ARMCTL_ESIZE);
    assert_string_equal(armctl_sliding_err_arg(&c), "mem");
    armctl_model no_cv = *m;   /* a hand-made descriptor without the C(q, dq) v product */
    no_cv.Cv = NULL;
    assert_int_equal(armctl_sliding_init(&c, &no_cv, &cfg, WS, sizeof WS), ARMCTL_EINVAL);
    assert_string_equal(armctl_sliding_err_arg(&c), "arm");
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0}, t[6] = {0.3, 0.1, 0.4}, u[6];
    assert_int_equal(armctl_sliding_generate(&c, q, dq, t, NULL, NULL, m->ee_frame, NULL, u), ARMCTL_OK);
    double s0[6];
    memcpy(s0, armctl_sliding_s(&c), sizeof s0);
    for (int i = 0; i < 6; i++)
        u[i] = 7;
    const char *names[6] = {"q", "dq", "target", "target_velocity", "target_acc", "offset"};
    for (int which = 0; which < 6; which++) {
        double bad[6];
        const double *args[6] = {q, dq, t, NULL, NULL, NULL};
        memcpy(bad, which < 2 ? args[which] : t, sizeof bad);
        bad[which == 0 ? 3 : 1] = which % 2 ? INFINITY : NAN;
        args[which] = bad;
        assert_int_equal(armctl_sliding_generate(&c, args[0], args[1], args[2], args[3], args[4],
                                                 m->ee_frame, args[5], u), ARMCTL_ENONFINITE);
        assert_string_equal(armctl_sliding_err_arg(&c), names[which]);
    }
    assert_int_equal(armctl_sliding_generate(&c, q, dq, t, NULL, NULL, m->nframes, NULL, u), ARMCTL_EINVAL);
    assert_string_equal(armctl_sliding_err_arg(&c), "ref_frame");
    assert_int_equal(armctl_sliding_generate(&c, q, dq, t, NULL, NULL, -1, NULL, u), ARMCTL_EINVAL);
    for (int i = 0; i < 6; i++)
        assert_true(u[i] == 7.0);
    assert_memory_equal(s0, armctl_sliding_s(&c), sizeof s0);
    /* joint space reads ndof entries and ignores frame and offset */
    cfg.cartesian = 0;
    assert_int_equal(armctl_sliding_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
    double tq[6] = {0, 0, 0, 0, 0, NAN};
    assert_int_equal(armctl_sliding_generate(&c, q, dq, tq, NULL, NULL, -1, NULL, u), ARMCTL_ENONFINITE);
    tq[5] = 0;
    assert_int_equal(armctl_sliding_generate(&c, q, dq, tq, NULL, NULL, -1, NULL, u), ARMCTL_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_joint_space),
        cmocka_unit_test(test_cartesian_reference),
        cmocka_unit_test(test_cartesian_planar),
        cmocka_unit_test(test_cartesian_pinv_paths),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests_name("sliding", tests, NULL, NULL);
}
