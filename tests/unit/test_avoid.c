/* AvoidJointLimits and AvoidObstacles (avoid.h) against answers that do not
 * come from the code under test: the joint-limit torques worked out by hand
 * (wall, gradient, NaN sides, cross_zero's swapped limits, the model's
 * default limits); the obstacle torque rebuilt from the law with the
 * closest point found by bisection on the segment, its Jacobian by
 * central differences of T and M^-1 by inversion; the push points away
 * from the obstacle; clipping, gain, the rho floor; given to an OSC both
 * run through its projector; every bad-input status. The numpy oracle over
 * random states is tests/controllers/test_oracle2.py. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "armctl/avoid.h"
#include "armctl/la.h"
#include "armctl/osc.h"
#include "jaco2.h"
#include "testutil.h"
#include "threejoint.h"
#include "ur5.h"

#define N ARMCTL_NMAX
static double WS[8192], WO[4096];

static void gen(const armctl_null *c, const double q[], double u[])
{
    double dq[N] = {0}, w[N * N];
    assert_int_equal(armctl_null_generate(c, q, dq, NULL, u, w), ARMCTL_OK);
}

/* ---- AvoidJointLimits ---------------------------------------------------- */

static void test_limits_wall_and_gradient(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model; /* 6 joints */
    const double lo[6] = {0.0, -1.0, NAN, 0.0, 0.0, -2.0};
    const double hi[6] = {2.0, 1.0, 1.0, NAN, 2.0, 2.0};
    const double tau[6] = {5.0, 3.0, 2.0, 4.0, 100.0, 1.0};
    const int grad[6] = {0, 0, 0, 0, 1, 1};
    const double lo0[6] = {0.0, -1.0, NAN, 0.0, 0.0, -2.0};
    armctl_null c;
    assert_int_equal(armctl_null_limits_init(&c, m, lo, hi, tau, NULL, grad), ARMCTL_OK);
    double u[6];
    /* inside everywhere: the walls are silent; gradient joints:
     * j4 at 0.5 in [0, 2]: exp(2) - exp(1/1.5); j5 (tau 1): 1 - 1 = 0 */
    const double q1[6] = {1.0, 0.0, 0.0, 1.0, 0.5, 0.3};
    gen(&c, q1, u);
    assert_true(u[0] == 0 && u[1] == 0 && u[2] == 0 && u[3] == 0 && u[5] == 0);
    assert_true(fabs(u[4] - (exp(2.0) - exp(1.0 / 1.5))) < 1e-13);
    /* past a wall: +tau below, -tau above; a NaN side never pushes */
    const double q2[6] = {-0.1, 1.2, 5.0, -3.0, 2.5, -2.1};
    gen(&c, q2, u);
    assert_true(u[0] == 5.0 && u[1] == -3.0 && u[2] == -2.0 && u[3] == 4.0);
    /* a gradient joint past its upper limit: the wall -tau plus the lower
     * term min(exp(1/2.5), 100); j5 below: tau + (-min(exp(1/4.1), 1)) = 0 */
    assert_true(fabs(u[4] - (exp(1.0 / 2.5) - 100.0)) < 1e-13);
    assert_true(fabs(u[5] - 0.0) < 1e-15);
    /* the caller's arrays are untouched (abr_control shifts them by -pi in place) */
    assert_memory_equal(lo, lo0, sizeof lo);
    /* no limits at all: zero torque anywhere */
    const double nan6[6] = {NAN, NAN, NAN, NAN, NAN, NAN};
    assert_int_equal(armctl_null_limits_init(&c, m, nan6, nan6, NULL, NULL, grad), ARMCTL_OK);
    gen(&c, q2, u);
    assert_true(maxabs(u, 6) == 0.0);
}

/* cross_zero: the working range wraps, [5.5, ...) u (..., 0.8] given as
 * lo = 0.8, hi = 5.5 and swapped; inside the gap the push goes to the
 * nearer end, outside it nothing. */
static void test_limits_cross_zero(void **state)
{
    (void)state;
    const armctl_model *m = &threejoint_model;
    const double lo[3] = {0.8, 0.8, 0.0}, hi[3] = {5.5, 5.5, 1.0}, tau[3] = {2.0, 2.0, 2.0};
    const int cz[3] = {1, 1, 0};
    armctl_null c;
    assert_int_equal(armctl_null_limits_init(&c, m, lo, hi, tau, cz, NULL), ARMCTL_OK);
    assert_true(c.limits.lo[0] == 5.5 && c.limits.hi[0] == 0.8 && c.limits.lo[2] == 0.0);
    double u[3];
    const double qa[3] = {2.0, 5.0, 0.5}; /* gap near 0.8: push down; near 5.5: push up */
    gen(&c, qa, u);
    assert_true(u[0] == -2.0 && u[1] == 2.0 && u[2] == 0.0);
    const double qb[3] = {6.0, 0.5, 0.5}; /* in the working range */
    gen(&c, qb, u);
    assert_true(u[0] == 0.0 && u[1] == 0.0);
    /* lo > hi without cross_zero is refused */
    const int none[3] = {0, 0, 0};
    assert_int_equal(armctl_null_limits_init(&c, m, lo, hi, tau, none, NULL), ARMCTL_OK);
    assert_int_equal(armctl_null_limits_init(&c, m, hi, lo, tau, none, NULL), ARMCTL_EINVAL);
    assert_string_equal(armctl_null_err_arg(&c), "max_joint_angles");
}

/* Omitted limits: the model's where joint_limited, none elsewhere. */
static void test_limits_defaults(void **state)
{
    (void)state;
    const armctl_model *m = &jaco2_model;
    armctl_null c;
    assert_int_equal(armctl_null_limits_init(&c, m, NULL, NULL, NULL, NULL, NULL), ARMCTL_OK);
    int limited = 0;
    for (int i = 0; i < m->ndof; i++) {
        if (m->joint_limited[i]) {
            limited++;
            assert_true(c.limits.lo[i] == m->q_min[i] && c.limits.hi[i] == m->q_max[i]);
        } else {
            assert_true(isnan(c.limits.lo[i]) && isnan(c.limits.hi[i]));
        }
        assert_true(c.limits.tau[i] == 1.0 && !c.limits.gradient[i] && !c.limits.cross_zero[i]);
    }
    assert_true(limited >= 2);
    double q[N], u[N];
    for (int i = 0; i < m->ndof; i++)
        q[i] = m->joint_limited[i] ? m->q_max[i] + 0.1 : 100.0;
    gen(&c, q, u);
    for (int i = 0; i < m->ndof; i++)
        assert_true(u[i] == (m->joint_limited[i] ? -1.0 : 0.0));
}

static void test_limits_errors(void **state)
{
    (void)state;
    const armctl_model *m = &threejoint_model;
    armctl_null c;
    const double ok[3] = {0, 0, 0}, inf[3] = {0, INFINITY, 0}, neg[3] = {1, -1, 1}, nan3[3] = {1, NAN, 1};
    const int two[3] = {0, 2, 0};
    assert_int_equal(armctl_null_limits_init(&c, m, inf, NULL, NULL, NULL, NULL), ARMCTL_ENONFINITE);
    assert_string_equal(armctl_null_err_arg(&c), "min_joint_angles");
    assert_int_equal(armctl_null_limits_init(&c, m, NULL, inf, NULL, NULL, NULL), ARMCTL_ENONFINITE);
    assert_string_equal(armctl_null_err_arg(&c), "max_joint_angles");
    assert_int_equal(armctl_null_limits_init(&c, m, ok, ok, neg, NULL, NULL), ARMCTL_EINVAL);
    assert_string_equal(armctl_null_err_arg(&c), "max_torque");
    assert_int_equal(armctl_null_limits_init(&c, m, ok, ok, nan3, NULL, NULL), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_null_limits_init(&c, m, ok, ok, NULL, two, NULL), ARMCTL_EINVAL);
    assert_string_equal(armctl_null_err_arg(&c), "cross_zero");
    assert_int_equal(armctl_null_limits_init(&c, m, ok, ok, NULL, NULL, two), ARMCTL_EINVAL);
    assert_string_equal(armctl_null_err_arg(&c), "gradient");
    assert_int_equal(armctl_null_limits_init(&c, m, ok, ok, NULL, NULL, NULL), ARMCTL_OK);
    double q[3] = {0, NAN, 0}, dq[3] = {0}, u[3];
    assert_int_equal(armctl_null_generate(&c, q, dq, NULL, u, NULL), ARMCTL_ENONFINITE);
}

/* ---- AvoidObstacles ------------------------------------------------------ */

static int anchor_of(const armctl_model *m, int j)
{
    char name[128];
    const size_t len = strlen(m->joint_names[j]);
    assert_true(len + 8 < sizeof name);
    memcpy(name, m->joint_names[j], len);
    memcpy(name + len, ":anchor", 8);
    for (int f = 0; f < m->nframes; f++)
        if (strcmp(m->frame_names[f], name) == 0)
            return f;
    fail_msg("no anchor frame for %s", m->joint_names[j]);
    return -1;
}

static void seg_ends(const armctl_model *m, const double q[], int i, double p1[3], double p2[3])
{
    double T[16];
    m->T(q, anchor_of(m, i), T);
    p1[0] = T[3]; p1[1] = T[7]; p1[2] = T[11];
    m->T(q, i + 1 < m->ndof ? anchor_of(m, i + 1) : m->ee_frame, T);
    p2[0] = T[3]; p2[1] = T[7]; p2[2] = T[11];
}

/* World position of the point at body coordinates off of frame f. */
static void point_at(const armctl_model *m, const double q[], int f, const double off[3], double p[3])
{
    double T[16];
    m->T(q, f, T);
    for (int r = 0; r < 3; r++)
        p[r] = T[4 * r + 3] + T[4 * r] * off[0] + T[4 * r + 1] * off[1] + T[4 * r + 2] * off[2];
}

/* The law of avoid.h rebuilt independently: closest point by bisection on
 * t in [0, 1] (the sign of d/dt |v - p(t)|^2), its Jacobian by central
 * differences of T (h = 1e-6), M^-1 by inversion. */
static void expected_obstacle_torque(const armctl_model *m, const double q[], const double *obst,
                                     int count, double thr, double gain, double maxv, double u[])
{
    const int n = m->ndof;
    double acc[N] = {0}, M[N * N], Minv[N * N];
    m->M(q, M);
    assert_int_equal(armctl_la_inv_spd(M, n, Minv), ARMCTL_OK);
    for (int k = 0; k < count; k++) {
        const double *v = obst + 4 * k;
        for (int i = 0; i < n; i++) {
            double p1[3], p2[3], c[3];
            seg_ends(m, q, i, p1, p2);
            /* bisection on the sign of (v - p(t)) . d, decreasing in t */
            double a = 0, b = 1, g0 = 0, g1 = 0;
            for (int j = 0; j < 3; j++) {
                g0 += (v[j] - p1[j]) * (p2[j] - p1[j]);
                g1 += (v[j] - p2[j]) * (p2[j] - p1[j]);
            }
            if (g0 <= 0)
                b = 0;
            else if (g1 >= 0)
                a = 1;
            for (int it = 0; it < 200 && a < b; it++) {
                const double tm = 0.5 * (a + b);
                double gm = 0;
                for (int j = 0; j < 3; j++)
                    gm += (v[j] - (p1[j] + tm * (p2[j] - p1[j]))) * (p2[j] - p1[j]);
                if (gm > 0)
                    a = tm;
                else
                    b = tm;
            }
            const double t = 0.5 * (a + b);
            double vc[3];
            for (int j = 0; j < 3; j++) {
                c[j] = p1[j] + t * (p2[j] - p1[j]);
                vc[j] = v[j] - c[j];
            }
            double rho = armctl_la_norm(vc, 3) - v[3];
            if (rho < thr / 50)
                rho = thr / 50;
            if (!(rho < thr))
                continue;
            /* body coordinates of c in joint i's anchor frame, then d c / d q by differences */
            const int f = anchor_of(m, i);
            double T[16], off[3], Jc[3 * N];
            m->T(q, f, T);
            for (int j = 0; j < 3; j++)
                off[j] = T[j] * (c[0] - T[3]) + T[4 + j] * (c[1] - T[7]) + T[8 + j] * (c[2] - T[11]);
            for (int col = 0; col < n; col++) {
                double qp[N], qm[N], pp[3], pm[3];
                memcpy(qp, q, sizeof(double) * n);
                memcpy(qm, q, sizeof(double) * n);
                qp[col] += 1e-6;
                qm[col] -= 1e-6;
                point_at(m, qp, f, off, pp);
                point_at(m, qm, f, off, pm);
                for (int r = 0; r < 3; r++)
                    Jc[r * n + col] = (pp[r] - pm[r]) / 2e-6;
            }
            double X[3 * N], A[9], Lam[9], F[3], fl[3], w[64];
            armctl_la_mul(Jc, Minv, 3, n, n, X);
            armctl_la_mul_nt(X, Jc, 3, n, 3, A);
            assert_int_equal(armctl_la_pinv(A, 3, 3, 0.01, Lam, w), ARMCTL_OK);
            for (int j = 0; j < 3; j++)
                F[j] = 0.02 * (1 / rho - 1 / thr) / pow(rho, 1.5) * vc[j] / rho;
            armctl_la_mv(Lam, F, 3, 3, fl);
            for (int r = 0; r < 3; r++)
                for (int col = 0; col < n; col++)
                    acc[col] -= Jc[r * n + col] * fl[r];
        }
    }
    for (int i = 0; i < n; i++) {
        const double x = gain * acc[i];
        u[i] = x > maxv ? maxv : x < -maxv ? -maxv : x;
    }
}

static void obst_init_ok(armctl_null *c, const armctl_model *m, double thr, double gain, double maxv)
{
    assert_true(armctl_null_obstacles_worksize(m) <= sizeof WO);
    assert_int_equal(armctl_null_obstacles_init(c, m, thr, gain, maxv, 1, WO, sizeof WO), ARMCTL_OK);
}

static void test_obstacles_match_law(void **state)
{
    (void)state;
    const armctl_model *arms[3] = {&threejoint_model, &ur5_model, &jaco2_model};
    unsigned long long s = 17;
    for (int a = 0; a < 3; a++) {
        const armctl_model *m = arms[a];
        const int n = m->ndof;
        armctl_null c;
        obst_init_ok(&c, m, 0.2, 1.0, 1e9);
        double q[N], u[N], ref[N];
        for (int i = 0; i < n; i++)
            q[i] = m->q_rest[i] + 0.5 * (urand(&s) - 0.5);
        gen(&c, q, u); /* no obstacles */
        assert_true(maxabs(u, n) == 0.0);
        int active = 0;
        for (int t = 0; t < 12; t++) {
            /* obstacles near a random point of a random segment: inside and outside the threshold */
            double ob[12];
            const int count = 1 + t % 3;
            for (int k = 0; k < count; k++) {
                double p1[3], p2[3];
                const int i = (int)(urand(&s) * n);
                seg_ends(m, q, i, p1, p2);
                const double tt = urand(&s);
                for (int j = 0; j < 3; j++)
                    ob[4 * k + j] = p1[j] + tt * (p2[j] - p1[j]) + 0.25 * (urand(&s) - 0.5);
                ob[4 * k + 3] = 0.05 * urand(&s);
            }
            assert_int_equal(armctl_null_obstacles_set(&c, ob, count), ARMCTL_OK);
            gen(&c, q, u);
            expected_obstacle_torque(m, q, ob, count, 0.2, 1.0, 1e9, ref);
            /* tolerance: the central differences (h = 1e-6) */
            assert_true(maxdiff(u, ref, n) <= 1e-6 * (maxabs(ref, n) + 1e-3));
            active += maxabs(ref, n) > 0;
        }
        assert_true(active >= 6);
    }
}

/* One obstacle just off the middle of the UR5's forearm: the commanded
 * acceleration of the closest point, J_c M^-1 u, points away from the
 * centre; gain scales, maximum clips; the rho floor bounds the push when the
 * centre sits on the segment. */
static void test_obstacles_push_away_and_clip(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    const int n = 6;
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, p1[3], p2[3], u[6], u2[6];
    const int seg = 2;
    seg_ends(m, q, seg, p1, p2);
    double mid[3], dir[3] = {0, 0, 1}, ob[4];
    for (int j = 0; j < 3; j++)
        mid[j] = 0.5 * (p1[j] + p2[j]);
    for (int j = 0; j < 3; j++)
        ob[j] = mid[j] + 0.12 * dir[j];
    ob[3] = 0.02;
    armctl_null c;
    obst_init_ok(&c, m, 0.2, 1.0, 1e9);
    assert_int_equal(armctl_null_obstacles_set(&c, ob, 1), ARMCTL_OK);
    gen(&c, q, u);
    assert_true(maxabs(u, n) > 0);
    /* the closest point moves away: (v - c) . J_c M^-1 u < 0 */
    double M[36], Minv[36], a[6], J[36], T[16], off[3], vc[3], cp[3], t;
    m->M(q, M);
    armctl_la_inv_spd(M, n, Minv);
    armctl_la_mv(Minv, u, n, n, a);
    double d[3], w[3];
    for (int j = 0; j < 3; j++) {
        d[j] = p2[j] - p1[j];
        w[j] = ob[j] - p1[j];
    }
    t = armctl_la_dot(w, d, 3) / armctl_la_dot(d, d, 3);
    assert_true(t > 0 && t < 1);
    const int f = anchor_of(m, seg);
    m->T(q, f, T);
    for (int j = 0; j < 3; j++) {
        cp[j] = p1[j] + t * d[j];
        vc[j] = ob[j] - cp[j];
    }
    for (int j = 0; j < 3; j++)
        off[j] = T[j] * (cp[0] - T[3]) + T[4 + j] * (cp[1] - T[7]) + T[8 + j] * (cp[2] - T[11]);
    m->J(q, f, off, J);
    double acc[3];
    armctl_la_mv(J, a, 3, n, acc);
    assert_true(armctl_la_dot(vc, acc, 3) < -0.1 * armctl_la_norm(vc, 3) * armctl_la_norm(acc, 3));
    /* gain is linear, maximum clips every entry */
    obst_init_ok(&c, m, 0.2, 3.0, 1e9);
    assert_int_equal(armctl_null_obstacles_set(&c, ob, 1), ARMCTL_OK);
    gen(&c, q, u2);
    for (int i = 0; i < n; i++)
        assert_true(fabs(u2[i] - 3.0 * u[i]) <= 1e-13 * maxabs(u, n) * 3);
    const double cap = 0.5 * maxabs(u, n);
    obst_init_ok(&c, m, 0.2, 1.0, cap);
    assert_int_equal(armctl_null_obstacles_set(&c, ob, 1), ARMCTL_OK);
    gen(&c, q, u2);
    for (int i = 0; i < n; i++)
        assert_true(u2[i] == (u[i] > cap ? cap : u[i] < -cap ? -cap : u[i]));
    /* centre 1 cm off the segment, radius 3 cm: rho is floored at threshold / 50 */
    for (int j = 0; j < 3; j++)
        ob[j] = mid[j] + 0.01 * dir[j];
    ob[3] = 0.03;
    obst_init_ok(&c, m, 0.2, 1.0, 1e9);
    assert_int_equal(armctl_null_obstacles_set(&c, ob, 1), ARMCTL_OK);
    gen(&c, q, u2);
    assert_true(armctl_la_all_finite(u2, n));
    double ref[6];
    expected_obstacle_torque(m, q, ob, 1, 0.2, 1.0, 1e9, ref);
    assert_true(maxdiff(u2, ref, n) <= 1e-6 * maxabs(ref, n));
    /* far away (beyond threshold + r from every segment): nothing */
    const double far[4] = {5, 5, 5, 0.1};
    assert_int_equal(armctl_null_obstacles_set(&c, far, 1), ARMCTL_OK);
    gen(&c, q, u2);
    assert_true(maxabs(u2, n) == 0.0);
}

static void test_obstacles_errors(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    armctl_null c, d;
    assert_int_equal(armctl_null_obstacles_init(&c, m, NAN, 1, 1, 1, WO, sizeof WO), ARMCTL_ENONFINITE);
    assert_string_equal(armctl_null_err_arg(&c), "threshold");
    assert_int_equal(armctl_null_obstacles_init(&c, m, 0, 1, 1, 1, WO, sizeof WO), ARMCTL_EINVAL);
    assert_int_equal(armctl_null_obstacles_init(&c, m, 0.2, INFINITY, 1, 1, WO, sizeof WO), ARMCTL_ENONFINITE);
    assert_string_equal(armctl_null_err_arg(&c), "gain");
    assert_int_equal(armctl_null_obstacles_init(&c, m, 0.2, 1, -1, 1, WO, sizeof WO), ARMCTL_EINVAL);
    assert_string_equal(armctl_null_err_arg(&c), "maximum");
    assert_int_equal(armctl_null_obstacles_init(&c, m, 0.2, 1, 1, 1, WO, armctl_null_obstacles_worksize(m) - 1),
                     ARMCTL_ESIZE);
    assert_int_equal(armctl_null_obstacles_init(&c, m, 0.2, 1, 1, 1, (char *)WO + 4, sizeof WO - 8), ARMCTL_ESIZE);
    assert_string_equal(armctl_null_err_arg(&c), "mem");
    obst_init_ok(&c, m, 0.2, 1, 500);
    double ob[4 * (ARMCTL_MAX_OBSTACLES + 1)];
    for (int i = 0; i < 4 * (ARMCTL_MAX_OBSTACLES + 1); i++)
        ob[i] = 1.0 + i;
    assert_int_equal(armctl_null_obstacles_set(&c, ob, ARMCTL_MAX_OBSTACLES), ARMCTL_OK);
    assert_int_equal(armctl_null_obstacles_set(&c, ob, ARMCTL_MAX_OBSTACLES + 1), ARMCTL_ESIZE);
    assert_int_equal(armctl_null_obstacles_set(&c, ob, -1), ARMCTL_ESIZE);
    assert_string_equal(armctl_null_err_arg(&c), "obstacles");
    ob[3] = -0.1;
    assert_int_equal(armctl_null_obstacles_set(&c, ob, 1), ARMCTL_EINVAL);
    ob[3] = 0.1;
    ob[1] = NAN;
    assert_int_equal(armctl_null_obstacles_set(&c, ob, 1), ARMCTL_ENONFINITE);
    assert_int_equal(c.obst.n_obstacles, ARMCTL_MAX_OBSTACLES); /* the old list is kept */
    assert_int_equal(armctl_null_damping_init(&d, m, 1.0, 1), ARMCTL_OK);
    assert_int_equal(armctl_null_obstacles_set(&d, ob, 0), ARMCTL_EINVAL);
}

/* Both kinds as OSC null-space controllers: the OSC's torque changes by
 * exactly N u_c (N the OSC's projector, u_c the controller alone with the
 * OSC's M), so the task acceleration J_s M^-1 u is the same with and without. */
static void test_through_osc(void **state)
{
    (void)state;
    const armctl_model *m = &ur5_model;
    const int n = 6;
    double q[6] = {0.3, -1.2, 1.4, -0.8, -1.5, 0.4}, dq[6] = {0.1, 0, -0.2, 0.3, 0, 0.1};
    double tgt[6] = {0.2, 0.3, 0.5, 0, 0, 0}, u0[6], u1[6], uc[6], Nu[6], p1[3], p2[3];
    armctl_null lim, obs;
    const double lo[6] = {0.4, -2, -2, -2, -2, -2}, hi[6] = {2, 2, 2, 2, 2, 2}, tau[6] = {3, 3, 3, 3, 3, 3};
    assert_int_equal(armctl_null_limits_init(&lim, m, lo, hi, tau, NULL, NULL), ARMCTL_OK);
    obst_init_ok(&obs, m, 0.2, 1.0, 500);
    seg_ends(m, q, 3, p1, p2);
    const double ob[4] = {p1[0] + 0.05, p1[1], p1[2] + 0.05, 0.02};
    assert_int_equal(armctl_null_obstacles_set(&obs, ob, 1), ARMCTL_OK);
    const armctl_null *list[2] = {&lim, &obs};
    for (int k = 0; k < 2; k++) {
        armctl_osc_config cfg;
        armctl_osc_config_default(&cfg);
        cfg.kp = 50;
        armctl_osc c;
        assert_int_equal(armctl_osc_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
        assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u0), ARMCTL_OK);
        cfg.n_null = 1;
        cfg.null_controllers[0] = list[k];
        assert_int_equal(armctl_osc_init(&c, m, &cfg, WS, sizeof WS), ARMCTL_OK);
        assert_int_equal(armctl_osc_generate(&c, q, dq, tgt, NULL, m->ee_frame, NULL, u1), ARMCTL_OK);
        double M[36], w[36];
        m->M(q, M);
        assert_int_equal(armctl_null_generate(list[k], q, dq, M, uc, w), ARMCTL_OK);
        assert_true(maxabs(uc, n) > 0.1);
        armctl_osc_project(&c, uc, Nu);
        for (int i = 0; i < n; i++)
            assert_true(fabs(u1[i] - u0[i] - Nu[i]) <= 1e-12 * (maxabs(u0, n) + maxabs(uc, n)));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_limits_wall_and_gradient),
        cmocka_unit_test(test_limits_cross_zero),
        cmocka_unit_test(test_limits_defaults),
        cmocka_unit_test(test_limits_errors),
        cmocka_unit_test(test_obstacles_match_law),
        cmocka_unit_test(test_obstacles_push_away_and_clip),
        cmocka_unit_test(test_obstacles_errors),
        cmocka_unit_test(test_through_osc),
    };
    return cmocka_run_group_tests_name("avoid", tests, NULL, NULL);
}
