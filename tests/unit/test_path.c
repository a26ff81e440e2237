/* Unit tests of armctl_path (planner) and its profiles: analytic cases,
 * closed forms checked against quadrature, exact endpoints, error statuses,
 * and that init/generate/next/sample never touch the heap. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "armctl/path.h"
#include "armctl/rot.h"
#include "alloc_count.h"
#include "testutil.h"

/* |a - b| <= tol, printing both values on failure (cmocka 1.1 has no double assert). */
#define assert_near(a, b, tol) do { double a_ = (a), b_ = (b); \
        if (!(fabs(a_ - b_) <= (tol))) \
            fail_msg("%s = %.17g, expected %.17g +- %g", #a, a_, b_, (double)(tol)); } while (0)

#define NS 1000
static double mem_[NS * 4];   /* planner table; test-only static storage */

static double dist3(const double *a, const double *b)
{
    double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

static void test_pos_profiles(void **state)
{
    (void)state;
    armctl_path_pos_profile p;
    double out[3];
    assert_int_equal(armctl_path_pos_linear(&p, 10), ARMCTL_OK);
    assert_int_equal(armctl_path_pos_step(&p, 0.3, out), ARMCTL_OK);
    assert_true(out[0] == 0.3 && out[1] == 0.3 && out[2] == 0.3);
    assert_int_equal(armctl_path_pos_step(&p, 1.5, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_path_pos_step(&p, NAN, out), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_path_pos_linear(&p, 1), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "n_sample_points");

    /* SinCurve: cycles 2 -> c' = 5; caller's array untouched */
    double cyc[3] = { 2.0, 1.0, 3.0 };
    assert_int_equal(armctl_path_pos_sin(&p, "xz", cyc, 100), ARMCTL_OK);
    assert_true(cyc[0] == 2.0 && cyc[1] == 1.0 && cyc[2] == 3.0);
    assert_int_equal(armctl_path_pos_step(&p, 0.5, out), ARMCTL_OK);
    assert_near(out[0], sin(5.0 * 0.5 * ARMCTL_PI / 2.0), 1e-15);
    assert_near(out[1], 0.5, 0.0);
    assert_near(out[2], sin(9.0 * 0.5 * ARMCTL_PI / 2.0), 1e-15);
    double bad[3] = { 1.5, 1.0, 1.0 };
    assert_int_equal(armctl_path_pos_sin(&p, "x", bad, 100), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "cycles");
    assert_int_equal(armctl_path_pos_sin(&p, "xx", cyc, 100), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "axes");
    assert_int_equal(armctl_path_pos_sin(&p, "q", cyc, 100), ARMCTL_EINVAL);

    /* Ellipse: the reference value step(0.25), b = 0.5, plane xy */
    assert_int_equal(armctl_path_pos_ellipse(&p, 0.5, "xy", 100), ARMCTL_OK);
    assert_int_equal(armctl_path_pos_step(&p, 0.25, out), ARMCTL_OK);
    assert_near(out[0], 0.25 - 0.5 * sqrt(0.75), 1e-15);
    assert_near(out[0], -0.1830127, 1e-7);
    assert_near(out[1], 0.6830127, 1e-7);
    assert_near(out[2], 0.25, 0.0);
    assert_int_equal(armctl_path_pos_ellipse(&p, 0.5, "xx", 100), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "plane");
    assert_int_equal(armctl_path_pos_ellipse(&p, INFINITY, "xy", 100), ARMCTL_ENONFINITE);

    /* FromPoints: linear between points */
    const double tt[3] = { 0.0, 0.5, 1.0 };
    const double pts[9] = { 0, 0, 0, 0.2, 0.8, 0.4, 1, 1, 1 };
    assert_int_equal(armctl_path_pos_points(&p, tt, pts, 3, 50), ARMCTL_OK);
    assert_int_equal(armctl_path_pos_step(&p, 0.25, out), ARMCTL_OK);
    assert_near(out[0], 0.1, 1e-15);
    assert_near(out[1], 0.4, 1e-15);
    assert_near(out[2], 0.2, 1e-15);
    const double tbad[3] = { 0.0, 0.5, 0.5 };
    assert_int_equal(armctl_path_pos_points(&p, tbad, pts, 3, 50), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "x");
    const double pbad[9] = { 0, 0, 0, 0.2, 0.8, 0.4, 1, 1, 0.9 };
    assert_int_equal(armctl_path_pos_points(&p, tt, pbad, 3, 50), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "y");
}

static int half_step(void *user, double t, double out[3])
{
    (void)user;
    out[0] = out[1] = out[2] = 0.5 * t;   /* breaks step(1) = 1 */
    return 0;
}

static int square_step(void *user, double t, double out[3])
{
    int *calls = user;
    ++*calls;
    out[0] = t * t;
    out[1] = t;
    out[2] = sqrt(t);
    return 0;
}

static void test_user_profile(void **state)
{
    (void)state;
    armctl_path_pos_profile p;
    int calls = 0;
    assert_int_equal(armctl_path_pos_user(&p, half_step, NULL, 100), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "step");
    assert_int_equal(armctl_path_pos_user(&p, square_step, &calls, 100), ARMCTL_OK);
    assert_int_equal(calls, 2);   /* the contract check */
}

/* Simpson's rule, n even. */
static double simpson(const armctl_path_vel_profile *v, double a, double b, int n)
{
    double h = (b - a) / n, s = armctl_path_vel_shape(v, a) + armctl_path_vel_shape(v, b);
    for (int i = 1; i < n; i++)
        s += (i % 2 ? 4.0 : 2.0) * armctl_path_vel_shape(v, a + i * h);
    return s * h / 3.0;
}

static void test_vel_profiles(void **state)
{
    (void)state;
    armctl_path_vel_profile g, l;
    static double ramp[2000];
    int n;
    assert_int_equal(armctl_path_vel_gaussian(&g, 1e-3, 1.0, 3.0), ARMCTL_OK);
    assert_int_equal(armctl_path_vel_linear(&l, 1e-3, 1.0), ARMCTL_OK);

    assert_int_equal(armctl_path_vel_ramp(&g, 0.0, 1.0, ramp, 2000, &n), ARMCTL_OK);
    assert_int_equal(n, 1000);
    double sum = 0.0;
    for (int k = 0; k < n; k++)
        sum += ramp[k] * 1e-3;
    assert_near(sum, 0.41018, 5e-6);   /* abr_control's verified value */
    assert_near(ramp[0], 0.0, 1e-15);
    assert_near(ramp[n - 1], 1.0, 1e-15);

    assert_int_equal(armctl_path_vel_ramp(&l, 0.0, 1.0, ramp, 2000, &n), ARMCTL_OK);
    assert_int_equal(n, 1000);
    sum = 0.0;
    for (int k = 0; k < n; k++)
        sum += ramp[k] * 1e-3;
    assert_near(sum, 0.5, 1e-12);

    /* v0 == v1: a zero-length ramp, no division by zero */
    assert_int_equal(armctl_path_vel_ramp(&g, 0.7, 0.7, ramp, 2000, &n), ARMCTL_OK);
    assert_int_equal(n, 0);
    /* size query */
    assert_int_equal(armctl_path_vel_ramp(&g, 0.2, 0.7, NULL, 0, &n), ARMCTL_OK);
    assert_int_equal(n, 500);
    assert_int_equal(armctl_path_vel_ramp(&g, -0.2, 0.7, NULL, 0, &n), ARMCTL_EINVAL);
    assert_int_equal(armctl_path_vel_ramp(&g, NAN, 0.7, NULL, 0, &n), ARMCTL_ENONFINITE);

    /* closed-form integrals against quadrature */
    for (double tau = 0.0; tau <= 1.0; tau += 0.125) {
        assert_near(armctl_path_vel_shape_integral(&g, tau), simpson(&g, 0.0, tau, 2000), 1e-12);
        assert_near(armctl_path_vel_shape_integral(&l, tau), 0.5 * tau * tau, 1e-15);
    }
    assert_near(g.shape_mean, 0.41009018, 1e-8);
    /* peak acceleration of the Gaussian ramp is 1.84 a for n_sigma = 3 */
    double peak = 0.0;
    for (int i = 0; i < 100000; i++) {
        double tau = i / 100000.0, h = 1e-6;
        double acc = (armctl_path_vel_shape(&g, tau + h) - armctl_path_vel_shape(&g, tau)) / h;
        peak = acc > peak ? acc : peak;
    }
    assert_near(peak, 3.0 * exp(-0.5) / (1.0 - exp(-4.5)), 1e-5);
    assert_near(peak, 1.84, 5e-3);

    assert_int_equal(armctl_path_vel_gaussian(&g, 1e-3, 0.0, 3.0), ARMCTL_EINVAL);
    assert_string_equal(g.err_arg, "acceleration");
    assert_int_equal(armctl_path_vel_gaussian(&g, -1e-3, 1.0, 3.0), ARMCTL_EINVAL);
    assert_string_equal(g.err_arg, "dt");
    assert_int_equal(armctl_path_vel_gaussian(&g, 1e-3, 1.0, 0.0), ARMCTL_EINVAL);
    assert_string_equal(g.err_arg, "n_sigma");
    assert_int_equal(armctl_path_vel_linear(&l, NAN, 1.0), ARMCTL_ENONFINITE);
}

static void make_planner(armctl_path *p, int gaussian, const char *axes)
{
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    assert_int_equal(armctl_path_pos_linear(&pos, 10), ARMCTL_OK);
    if (gaussian)
        assert_int_equal(armctl_path_vel_gaussian(&vel, 1e-3, 1.0, 3.0), ARMCTL_OK);
    else
        assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, 1.0), ARMCTL_OK);
    assert_int_equal(armctl_path_init(p, &pos, &vel, axes, mem_, sizeof mem_), ARMCTL_OK);
}

static void test_linear_reach(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    double row[12];
    make_planner(&p, 0, NULL);
    armctl_path_request_default(&r);
    r.target_position[0] = 0.05;   /* abr_control: 0.2 m/s after a 0.1 m/s search, misses the end */
    r.max_velocity = 1.0;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    /* v^2 = a L (linear ramps, zero end speeds) */
    assert_near(armctl_path_cruise_velocity(&p), sqrt(0.05), 1e-14);
    assert_near(armctl_path_time_to_converge(&p), 2.0 * sqrt(0.05), 1e-14);
    assert_int_equal(armctl_path_row_len(&p), 6);
    int n = armctl_path_n_timesteps(&p);
    assert_int_equal(n, (int)ceil(2.0 * sqrt(0.05) / 1e-3) + 1);
    double last[6] = { 0 }, vmax = 0.0;
    for (int k = 0; k < n + 5; k++) {
        assert_int_equal(armctl_path_next(&p, row), ARMCTL_OK);
        double sp = sqrt(row[3] * row[3] + row[4] * row[4] + row[5] * row[5]);
        vmax = sp > vmax ? sp : vmax;
        assert_true(fabs(row[1]) <= 1e-15 && fabs(row[2]) <= 1e-15);
        memcpy(last, row, sizeof last);
    }
    assert_true(vmax <= sqrt(0.05) + 1e-12);
    assert_true(last[0] == 0.05 && last[1] == 0.0 && last[2] == 0.0);   /* exactly the target */
    assert_near(last[3], 0.0, 1e-15);
}

static void test_cruise_and_antiparallel(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    double row[6];
    make_planner(&p, 1, "sxyz");
    armctl_path_request_default(&r);
    for (int i = 0; i < 3; i++) {
        r.start_position[i] = 0.3;
        r.target_position[i] = 0.3 - 0.4;   /* direction exactly -(1,1,1)/sqrt3 */
    }
    r.max_velocity = 2.0;
    r.start_velocity = 0.1;
    r.target_velocity = 0.3;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    double L = 0.4 * sqrt(3.0), I = p.vel.shape_mean, vc = armctl_path_cruise_velocity(&p);
    /* the ramps alone cover L at the chosen cruise speed */
    double d = (vc - 0.1) * (0.1 + (vc - 0.1) * I) + (vc - 0.3) * (0.3 + (vc - 0.3) * I);
    assert_true(vc < 2.0);
    assert_near(d, L, 1e-12);
    int n = armctl_path_n_timesteps(&p);
    assert_int_equal(armctl_path_sample(&p, 0.0, row), ARMCTL_OK);
    assert_near(sqrt(row[3] * row[3] + row[4] * row[4] + row[5] * row[5]), 0.1, 1e-14);
    for (int k = 0; k < n; k++) {
        assert_int_equal(armctl_path_next(&p, row), ARMCTL_OK);
        for (int i = 0; i < 3; i++) {
            assert_false(isnan(row[i]));
            assert_near(row[i], row[0], 1e-12);   /* on the diagonal line */
        }
    }
    assert_true(dist3(row, r.target_position) == 0.0);
    assert_near(sqrt(row[3] * row[3] + row[4] * row[4] + row[5] * row[5]), 0.3, 1e-14);
}

static void test_reorientation(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    double row[12], q[4], qt[4];
    make_planner(&p, 1, NULL);
    armctl_path_request_default(&r);
    r.orientation = ARMCTL_PATH_ORIENT_EULER;
    memset(r.start_orientation, 0, sizeof r.start_orientation);
    memset(r.target_orientation, 0, sizeof r.target_orientation);
    r.target_orientation[2] = (ARMCTL_PI / 2);   /* Euler rxyz (0,0,0) -> (0,0,pi/2) */
    r.max_velocity = 1.0;   /* rad/s */
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    assert_int_equal(armctl_path_row_len(&p), 12);
    assert_true(p.pure_rot);
    int n = armctl_path_n_timesteps(&p);
    double prev = 10.0, integ = 0.0;
    assert_int_equal(armctl_rot_euler_to_quat(r.target_orientation, 0 + p.axes, qt), ARMCTL_OK);
    for (int k = 0; k < n; k++) {
        double t = armctl_path_row_time(&p, k), tn = armctl_path_row_time(&p, k + 1);
        assert_int_equal(armctl_path_next(&p, row), ARMCTL_OK);
        assert_true(row[0] == 0.0 && row[3] == 0.0);
        assert_int_equal(armctl_path_sample_quat(&p, t, q), ARMCTL_OK);
        double ang = armctl_rot_quat_angle(q, qt);
        assert_true(ang <= prev + 1e-15);
        prev = ang;
        assert_true(fabs(row[11]) <= 1.0 + 1e-12);
        if (k < n - 1) {
            double nx[12];
            assert_int_equal(armctl_path_sample(&p, tn, nx), ARMCTL_OK);
            integ += 0.5 * (row[11] + nx[11]) * (tn - t);   /* trapezoid of omega_z */
        }
    }
    assert_near(prev, 0.0, 1e-12);
    assert_near(row[8], (ARMCTL_PI / 2), 1e-12);
    assert_near(integ, (ARMCTL_PI / 2), 1e-6);
}

static void test_bad_input(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    make_planner(&p, 0, NULL);
    armctl_path_request_default(&r);
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_EINVAL);   /* zero distance */
    assert_string_equal(p.err_arg, "target_position");
    r.target_position[1] = 0.2;
    r.max_velocity = 0.0;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "max_velocity");
    r.max_velocity = 1.0;
    r.start_velocity = 1.5;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ERANGE);
    assert_string_equal(p.err_arg, "start_velocity");
    r.start_velocity = 0.0;
    r.target_velocity = 1.5;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ERANGE);
    assert_string_equal(p.err_arg, "target_velocity");
    r.target_velocity = 1.0;   /* 0 -> 1 m/s needs 0.5 m at 1 m/s^2, the path is 0.2 m */
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ERANGE);
    assert_string_equal(p.err_arg, "target_velocity");
    r.target_velocity = 0.0;
    r.start_position[2] = NAN;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ENONFINITE);
    assert_string_equal(p.err_arg, "start_position");
    r.start_position[2] = 0.0;
    r.orientation = ARMCTL_PATH_ORIENT_QUAT;
    double qbad[4] = { 1.0, 2e-3, 0.0, 0.0 };   /* |q| - 1 = 2e-6 */
    r.start_orientation[0] = 1.0;
    memcpy(r.target_orientation, qbad, sizeof qbad);
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "target_orientation");
    double row[12];
    assert_int_equal(armctl_path_next(&p, row), ARMCTL_ESTATE);
    assert_int_equal(armctl_path_n_timesteps(&p), 0);

    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    armctl_path_pos_linear(&pos, 10);
    armctl_path_vel_linear(&vel, 1e-3, 1.0);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, "rxyy", mem_, sizeof mem_), ARMCTL_EINVAL);
    assert_string_equal(p.err_arg, "axes");
    assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, mem_, 10), ARMCTL_ESIZE);
}

/* A rejected request loses nothing: the plan that was running keeps
 * streaming the same rows, and its shape table is untouched. */
static void test_failed_generate_keeps_plan(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r, bad;
    static double before[2000 * 6];
    double row[12];
    make_planner(&p, 1, NULL);
    armctl_path_request_default(&r);
    r.target_position[0] = 0.2;
    r.target_position[1] = -0.1;
    r.max_velocity = 0.5;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    const int n = armctl_path_n_timesteps(&p);
    assert_true(n > 10 && n <= 2000);
    assert_int_equal(armctl_path_write(&p, before, 2000), ARMCTL_OK);
    for (int k = 0; k < n / 2; k++)   /* part-way through the path */
        assert_int_equal(armctl_path_next(&p, row), ARMCTL_OK);
    double table[10 * 4];
    memcpy(table, p.table, sizeof table);

    /* each fails at a different stage: validation, orientation, shape length, schedule */
    for (int c = 0; c < 4; c++) {
        bad = r;
        const char *arg = NULL;
        int want = 0;
        if (c == 0) {
            bad.max_velocity = -1.0;
            arg = "max_velocity", want = ARMCTL_EINVAL;
        } else if (c == 1) {
            bad.orientation = ARMCTL_PATH_ORIENT_QUAT;
            bad.start_orientation[0] = 1.0;
            bad.target_orientation[0] = 2.0;
            arg = "target_orientation", want = ARMCTL_EINVAL;
        } else if (c == 2) {
            /* another line (its shape would overwrite the table), too short
             * to reach 0.5 m/s from rest: rejected after the shape is measured */
            bad.target_position[0] = 0.0;
            bad.target_position[1] = 0.0;
            bad.target_position[2] = 1e-3;
            bad.target_velocity = 0.5;
            arg = "target_velocity", want = ARMCTL_ERANGE;
        } else {
            bad.target_position[2] = INFINITY;
            arg = "target_position", want = ARMCTL_ENONFINITE;
        }
        assert_int_equal(armctl_path_generate(&p, &bad), want);
        assert_string_equal(armctl_path_err_arg(&p), arg);
        assert_int_equal(armctl_path_n_timesteps(&p), n);
        assert_memory_equal(p.table, table, sizeof table);
    }
    for (int k = n / 2; k < n; k++) {   /* the stream resumes where it was */
        assert_int_equal(armctl_path_next(&p, row), ARMCTL_OK);
        assert_memory_equal(row, before + 6 * k, 6 * sizeof(double));
    }
    assert_true(dist3(row, r.target_position) == 0.0);
}

static void test_sample_matches_next_and_write(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    static double buf[3000 * 12];
    double row[12], s[12];
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    assert_int_equal(armctl_path_pos_ellipse(&pos, 0.5, "xz", NS), ARMCTL_OK);
    assert_int_equal(armctl_path_vel_gaussian(&vel, 1e-3, 2.0, 3.0), ARMCTL_OK);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, "rzyx", mem_, sizeof mem_), ARMCTL_OK);
    armctl_path_request_default(&r);
    r.target_position[0] = 0.3;
    r.target_position[1] = -0.2;
    r.target_position[2] = 0.4;
    r.max_velocity = 0.5;
    r.orientation = ARMCTL_PATH_ORIENT_QUAT;
    double qt[4] = { 0.5, 0.5, -0.5, 0.5 };
    r.start_orientation[0] = 1.0;
    memcpy(r.target_orientation, qt, sizeof qt);
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    int n = armctl_path_n_timesteps(&p);
    assert_true(n < 3000);
    assert_int_equal(armctl_path_write(&p, buf, (size_t)n - 1), ARMCTL_ESIZE);
    assert_int_equal(armctl_path_write(&p, buf, 3000), ARMCTL_OK);
    for (int k = 0; k < n; k++) {
        assert_int_equal(armctl_path_next(&p, row), ARMCTL_OK);
        assert_int_equal(armctl_path_sample(&p, armctl_path_row_time(&p, k), s), ARMCTL_OK);
        assert_memory_equal(row, s, sizeof row);
        assert_memory_equal(row, buf + 12 * k, sizeof row);
    }
    assert_true(dist3(row, r.target_position) == 0.0);
    double q[4];
    armctl_path_sample_quat(&p, 1e9, q);
    assert_near(armctl_rot_quat_angle(q, qt), 0.0, 1e-12);
    /* integrated velocity reproduces the position (the velocity is analytic) */
    double x[3] = { 0, 0, 0 };
    for (int k = 0; k + 1 < n; k++) {
        double dt = armctl_path_row_time(&p, k + 1) - armctl_path_row_time(&p, k);
        for (int i = 0; i < 3; i++)
            x[i] += 0.5 * (buf[12 * k + 3 + i] + buf[12 * (k + 1) + 3 + i]) * dt;
    }
    assert_true(dist3(x, r.target_position) < 2e-3);
}

/* ---- angular speed limit --------------------------------------------- */

/* Stream the whole plan from row 0; returns the peak |omega| (columns 9..11)
 * and leaves the last row in last. */
static double stream_peak_omega(armctl_path *p, double last[12])
{
    double peak = 0.0;
    armctl_path_reset(p);
    for (int k = 0; k < armctl_path_n_timesteps(p); k++) {
        assert_int_equal(armctl_path_next(p, last), ARMCTL_OK);
        double w = sqrt(last[9] * last[9] + last[10] * last[10] + last[11] * last[11]);
        peak = w > peak ? w : peak;
    }
    return peak;
}

/* A 1 mm move with a 90 degree turn: today's ~55 rad/s, and the limit. */
static void set_short_turn(armctl_path_request *r, double dist)
{
    armctl_path_request_default(r);
    r->target_position[0] = dist;
    r->orientation = ARMCTL_PATH_ORIENT_EULER;
    r->target_orientation[2] = (ARMCTL_PI / 2);
}

static void test_angular_limit_short_turn(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    double last[12];
    make_planner(&p, 1, NULL);
    set_short_turn(&r, 1e-3);
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    double before = stream_peak_omega(&p, last);
    assert_true(before > 50.0);   /* the review's finding: ~55 rad/s */
    r.max_angular_velocity = 1.0;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    double after = stream_peak_omega(&p, last);
    assert_true(after <= 1.0 + 1e-9);
    assert_near(after, 1.0, 1e-12);   /* it cruises at the limit */
    assert_near(armctl_path_cruise_velocity(&p), 1e-3 / (ARMCTL_PI / 2), 1e-15);
    assert_true(last[0] == 1e-3 && last[1] == 0.0 && last[2] == 0.0);
    assert_near(last[8], (ARMCTL_PI / 2), 1e-12);
    /* turning pi/2 at <= 1 rad/s takes at least pi/2 s */
    assert_true(armctl_path_time_to_converge(&p) >= (ARMCTL_PI / 2));
}

/* Many small moves with large turns, over three shapes, two ramps, Euler and
 * quaternion input and nonzero end speeds: |omega| never exceeds the limit
 * and the path still ends exactly on the target. */
static void test_angular_limit_random(void **state)
{
    (void)state;
    unsigned long long st = 0x9E3779B97F4A7C15ULL;
    const double cyc[3] = { 1.0, 2.0, 1.0 };
    int binding = 0;
    const int ncases = 200;
    for (int c = 0; c < ncases; c++) {
        armctl_path p;
        armctl_path_pos_profile pos;
        armctl_path_vel_profile vel;
        armctl_path_request r;
        double last[12], q0[4], q1[4], qr[4], ax[3], qe[4];
        if (c % 3 == 0)
            assert_int_equal(armctl_path_pos_linear(&pos, 10), ARMCTL_OK);
        else if (c % 3 == 1)
            assert_int_equal(armctl_path_pos_ellipse(&pos, 0.3, "xy", 200), ARMCTL_OK);
        else
            assert_int_equal(armctl_path_pos_sin(&pos, "y", cyc, 300), ARMCTL_OK);
        if (c % 2)
            assert_int_equal(armctl_path_vel_gaussian(&vel, 1e-3, 0.5 + 2.0 * urand(&st), 3.0), ARMCTL_OK);
        else
            assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, 0.5 + 2.0 * urand(&st)), ARMCTL_OK);
        assert_int_equal(armctl_path_init(&p, &pos, &vel, c % 4 ? "rxyz" : "szyx", mem_, sizeof mem_),
                         ARMCTL_OK);

        armctl_path_request_default(&r);
        double dir[3], dn = 0.0;
        for (int i = 0; i < 3; i++) {
            dir[i] = urand(&st) - 0.5;
            dn += dir[i] * dir[i];
        }
        dn = sqrt(dn);
        double dist = pow(10.0, -6.0 + 4.0 * urand(&st));   /* 1 um .. 10 mm */
        for (int i = 0; i < 3; i++) {
            r.start_position[i] = urand(&st) - 0.5;
            r.target_position[i] = r.start_position[i] + dist * dir[i] / dn;
        }
        /* random start (Shoemake), then a turn of 0.5 .. pi - 1e-3 rad about a random axis */
        double u1 = urand(&st), u2 = 2.0 * ARMCTL_PI * urand(&st),
               u3 = 2.0 * ARMCTL_PI * urand(&st);
        q0[0] = sqrt(u1) * cos(u3);
        q0[1] = sqrt(1.0 - u1) * sin(u2);
        q0[2] = sqrt(1.0 - u1) * cos(u2);
        q0[3] = sqrt(u1) * sin(u3);
        for (int i = 0; i < 3; i++)
            ax[i] = urand(&st) - 0.5;
        double angle = 0.5 + (ARMCTL_PI - 0.5 - 1e-3) * urand(&st);
        assert_int_equal(armctl_rot_quat_from_axis_angle(ax, angle, qr), ARMCTL_OK);
        armctl_rot_quat_mul(qr, q0, q1);
        if (c % 2) {
            r.orientation = ARMCTL_PATH_ORIENT_QUAT;
            memcpy(r.start_orientation, q0, sizeof q0);
            memcpy(r.target_orientation, q1, sizeof q1);
        } else {
            r.orientation = ARMCTL_PATH_ORIENT_EULER;
            assert_int_equal(armctl_rot_quat_to_euler(q0, p.axes, r.start_orientation), ARMCTL_OK);
            assert_int_equal(armctl_rot_quat_to_euler(q1, p.axes, r.target_orientation), ARMCTL_OK);
        }
        const double w = 0.2 + 4.8 * urand(&st);
        r.max_velocity = 0.2 + 1.8 * urand(&st);
        /* end speeds under the cruise limit (the arc is at least dist long) */
        double vlim = 0.5 * w * dist / angle;
        if (c % 5 == 1)
            r.start_velocity = vlim;
        if (c % 5 == 2)
            r.target_velocity = vlim;
        if (c % 5 == 3)
            r.start_velocity = r.target_velocity = 0.7 * vlim;

        assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
        double unlimited = stream_peak_omega(&p, last);
        r.max_angular_velocity = w;
        assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
        const double L = p.D, theta = p.theta;
        double peak = stream_peak_omega(&p, last);
        if (unlimited > w * (1.0 + 1e-9))
            binding++;
        if (!(peak <= w + 1e-9))
            fail_msg("case %d: peak |omega| %.17g > limit %.17g (dist %g, turn %g)", c, peak, w, dist, angle);
        assert_true(armctl_path_cruise_velocity(&p) <= w * L / theta * (1.0 + 1e-15));
        /* between the rows too: where the cruise starts and ends, and at random times */
        const double T = armctl_path_time_to_converge(&p);
        double row[12];
        for (int j = 0; j < 20; j++) {
            double t = j == 0 ? p.T_up : j == 1 ? p.T_up + p.T_c : T * urand(&st);
            assert_int_equal(armctl_path_sample(&p, t, row), ARMCTL_OK);
            assert_true(sqrt(row[9] * row[9] + row[10] * row[10] + row[11] * row[11]) <= w + 1e-9);
        }
        /* exactly on target */
        if (!(dist3(last, r.target_position) <= 1e-12))
            fail_msg("case %d: end %.3g from the target", c, dist3(last, r.target_position));
        assert_int_equal(armctl_path_sample_quat(&p, T, qe), ARMCTL_OK);
        assert_true(armctl_rot_quat_angle(qe, q1) < 1e-9);
        assert_int_equal(armctl_rot_euler_to_quat(last + 6, p.axes, qe), ARMCTL_OK);
        assert_true(armctl_rot_quat_angle(qe, q1) < 1e-9);
    }
    assert_true(binding >= ncases * 9 / 10);   /* the cases do exercise the limit */
}

/* A limit that does not bind changes nothing, bit for bit. */
static void test_angular_limit_not_binding(void **state)
{
    (void)state;
    static double a[4000 * 12], b[4000 * 12];
    armctl_path p;
    armctl_path_request r;
    const double limits[] = { 1.0, 5.0 + 1e-12, ARMCTL_PATH_MAX_SPEED };
    make_planner(&p, 1, NULL);
    for (int c = 0; c < 4; c++) {
        armctl_path_request_default(&r);
        r.orientation = ARMCTL_PATH_ORIENT_EULER;
        if (c == 0) {   /* 0.5 m, 0.1 rad: w L / theta = 5 w m/s > max_velocity 1 */
            r.target_position[0] = 0.3;
            r.target_position[1] = 0.4;
            r.target_orientation[1] = 0.1;
        } else if (c == 1) {   /* pure re-orientation: w >= max_velocity */
            r.target_orientation[2] = 1.0;
        } else if (c == 2) {   /* no rotation at all */
            r.target_position[2] = 1e-4;
            r.start_orientation[0] = r.target_orientation[0] = 0.7;
        } else {   /* no orientation: ignored */
            r.target_position[2] = 1e-4;
            r.orientation = ARMCTL_PATH_ORIENT_NONE;
        }
        assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
        const int n = armctl_path_n_timesteps(&p), len = armctl_path_row_len(&p);
        assert_true(n <= 4000);
        assert_int_equal(armctl_path_write(&p, a, 4000), ARMCTL_OK);
        double vc = armctl_path_cruise_velocity(&p);
        for (int j = 0; j < 3; j++) {
            r.max_angular_velocity = c >= 2 ? 1e-6 : limits[j];
            assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
            assert_int_equal(armctl_path_n_timesteps(&p), n);
            assert_true(armctl_path_cruise_velocity(&p) == vc);
            assert_int_equal(armctl_path_write(&p, b, 4000), ARMCTL_OK);
            assert_memory_equal(a, b, (size_t)n * len * sizeof(double));
        }
    }
}

static void test_angular_limit_bad_input(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    double last[12];
    make_planner(&p, 1, NULL);
    set_short_turn(&r, 1e-3);
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    const int n = armctl_path_n_timesteps(&p);

    /* bad values, with and without an orientation; the plan is kept */
    const double bad[] = { NAN, INFINITY, -INFINITY, -1.0, -1e-300 };
    const int want[] = { ARMCTL_ENONFINITE, ARMCTL_ENONFINITE, ARMCTL_ENONFINITE, ARMCTL_EINVAL,
                         ARMCTL_EINVAL };
    for (int o = 0; o < 2; o++)
        for (int i = 0; i < 5; i++) {
            armctl_path_request b = r;
            b.orientation = o ? ARMCTL_PATH_ORIENT_NONE : ARMCTL_PATH_ORIENT_EULER;
            b.max_angular_velocity = bad[i];
            assert_int_equal(armctl_path_generate(&p, &b), want[i]);
            assert_string_equal(armctl_path_err_arg(&p), "max_angular_velocity");
            assert_int_equal(armctl_path_n_timesteps(&p), n);
        }

    /* end speeds above v_eff = w L / theta (below max_velocity, which used to be the check) */
    const double veff = 1e-3 / (ARMCTL_PI / 2);
    r.max_angular_velocity = 1.0;
    r.start_velocity = 1.01 * veff;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ERANGE);
    assert_string_equal(armctl_path_err_arg(&p), "start_velocity");
    r.start_velocity = 0.0;
    r.target_velocity = 1.01 * veff;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ERANGE);
    assert_string_equal(armctl_path_err_arg(&p), "target_velocity");
    assert_int_equal(armctl_path_n_timesteps(&p), n);
    r.start_velocity = r.target_velocity = 0.99 * veff;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    assert_true(stream_peak_omega(&p, last) <= 1.0 + 1e-9);
    assert_near(sqrt(last[3] * last[3] + last[4] * last[4] + last[5] * last[5]), 0.99 * veff, 1e-15);

    /* a limit so low the path has more rows than an int counts, or underflows */
    r.start_velocity = r.target_velocity = 0.0;
    r.max_angular_velocity = 1e-300;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ESIZE);
    assert_string_equal(armctl_path_err_arg(&p), "max_angular_velocity");
    r.max_angular_velocity = 4.9406564584124654e-324;   /* w L / theta rounds to 0 */
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ERANGE);
    assert_string_equal(armctl_path_err_arg(&p), "max_angular_velocity");

    /* pure re-orientation: the limit caps max_velocity (both rad/s) */
    set_short_turn(&r, 0.0);
    r.max_velocity = 2.0;
    r.max_angular_velocity = 0.5;
    r.start_velocity = 0.6;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ERANGE);
    assert_string_equal(armctl_path_err_arg(&p), "start_velocity");
    r.start_velocity = 0.4;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    assert_true(p.pure_rot);
    assert_true(armctl_path_cruise_velocity(&p) == 0.5);
    assert_true(stream_peak_omega(&p, last) <= 0.5 + 1e-9);
    assert_near(last[8], (ARMCTL_PI / 2), 1e-12);
}

static void test_no_allocation(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    double row[12];
    double cyc[3] = { 1, 2, 1 };
    armctl_path_request_default(&r);
    r.target_position[0] = 0.4;
    r.target_position[2] = -0.3;
    r.orientation = ARMCTL_PATH_ORIENT_EULER;
    r.target_orientation[0] = 0.3;
    r.target_orientation[1] = -0.2;
    alloc_count_reset();
    assert_int_equal(armctl_path_pos_sin(&pos, "y", cyc, NS), ARMCTL_OK);
    assert_int_equal(armctl_path_vel_gaussian(&vel, 1e-3, 1.0, 3.0), ARMCTL_OK);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, "rxyz", mem_, sizeof mem_), ARMCTL_OK);
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    int n = armctl_path_n_timesteps(&p);
    for (int k = 0; k < n; k++)
        assert_int_equal(armctl_path_next(&p, row), ARMCTL_OK);
    for (int k = 0; k < 100; k++)
        assert_int_equal(armctl_path_sample(&p, 0.0137 * k, row), ARMCTL_OK);
    long allocs = alloc_count();
    assert_int_equal(allocs, 0);
    /* the counter itself sees this binary's allocations */
    alloc_count_reset();
    void *volatile m = malloc(8);
    free(m);
    assert_int_equal(alloc_count(), 1);
}


/* ---- issue 16 ------------------------------------------------------------ */

/* Simpson's rule over [0, tau] with n intervals, relative-accurate for the
 * smooth integrand (the shape is evaluated in its expm1 form). */
static double simpson_n(const armctl_path_vel_profile *v, double tau, int n)
{
    return simpson(v, 0.0, tau, n);
}

/* Defect 3: a wide Gaussian's integral was erf(a) - erf(b) with both ~1, so
 * near tau = 0 it was rounding noise, negative half the time. */
static void test_gaussian_wide_integral(void **state)
{
    (void)state;
    const double sig[] = { ARMCTL_PATH_MIN_N_SIGMA, 1.0, 3.0, 5.0, 10.0, 20.0, ARMCTL_PATH_MAX_N_SIGMA };
    const double taus[] = { 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 3e-3, 0.01, 0.02, 0.05, 0.1, 0.25,
                            0.5, 0.75, 0.9, 1.0 };
    for (size_t i = 0; i < sizeof sig / sizeof *sig; i++) {
        armctl_path_vel_profile g;
        assert_int_equal(armctl_path_vel_gaussian(&g, 1e-3, 1.0, sig[i]), ARMCTL_OK);
        for (size_t j = 0; j < sizeof taus / sizeof *taus; j++) {
            double I = armctl_path_vel_shape_integral(&g, taus[j]);
            double S = simpson_n(&g, taus[j], 20000);
            assert_true(I >= 0.0);
            if (!(fabs(I - S) <= 1e-10 * S + 1e-300))
                fail_msg("n_sigma %g tau %g: integral %.17g, quadrature %.17g", sig[i], taus[j], I, S);
        }
        /* non-decreasing on a fine grid (to rounding), ending at shape_mean */
        double prev = 0.0;
        for (int k = 0; k <= 20000; k++) {
            double I = armctl_path_vel_shape_integral(&g, k / 20000.0);
            if (!(I >= prev * (1.0 - 1e-13)))
                fail_msg("n_sigma %g: integral falls at tau %g: %.17g < %.17g", sig[i], k / 20000.0, I, prev);
            prev = I;
        }
        assert_near(prev, g.shape_mean, 0.0);
    }
    /* the documented range is what the constructor accepts */
    armctl_path_vel_profile g;
    assert_int_equal(armctl_path_vel_gaussian(&g, 1e-3, 1.0, 30.000001), ARMCTL_EINVAL);
    assert_string_equal(g.err_arg, "n_sigma");
    assert_int_equal(armctl_path_vel_gaussian(&g, 1e-3, 1.0, 0.00099), ARMCTL_EINVAL);
}

/* Defect 3 as the issue found it: a Gaussian(n_sigma = 10) path with an
 * orientation failed (here: hit an assert) after planning. */
static void test_gaussian_wide_with_orientation(void **state)
{
    (void)state;
    const double sig[] = { 10.0, 20.0, 30.0 };
    for (size_t i = 0; i < sizeof sig / sizeof *sig; i++) {
        armctl_path p;
        armctl_path_pos_profile pos;
        armctl_path_vel_profile vel;
        armctl_path_request r;
        double row[12], prev[12];
        assert_int_equal(armctl_path_pos_linear(&pos, 10), ARMCTL_OK);
        assert_int_equal(armctl_path_vel_gaussian(&vel, 1e-3, 1.0, sig[i]), ARMCTL_OK);
        assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, mem_, sizeof mem_), ARMCTL_OK);
        armctl_path_request_default(&r);
        r.target_position[0] = 0.3;
        r.target_position[1] = 0.2;
        r.orientation = ARMCTL_PATH_ORIENT_EULER;
        r.target_orientation[2] = 1.0;
        assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
        int n = armctl_path_n_timesteps(&p);
        assert_true(n > 100);
        for (int k = 0; k < n; k++) {
            assert_int_equal(armctl_path_next(&p, row), ARMCTL_OK);
            for (int c = 0; c < 12; c++)
                assert_true(isfinite(row[c]));
            if (k > 0) {
                assert_true(row[0] >= prev[0] && row[8] >= prev[8]);   /* never backwards */
            }
            memcpy(prev, row, sizeof row);
        }
        assert_near(row[0], 0.3, 0.0);
        assert_near(row[8], 1.0, 1e-12);
        assert_int_equal(armctl_path_sample(&p, 1e-9, row), ARMCTL_OK);
        assert_true(row[0] >= 0.0 && row[8] >= 0.0);
    }
}

/* Defect 4: every accepted value is bounded; just outside is ERANGE naming it. */
static void test_bounds(void **state)
{
    (void)state;
    armctl_path p;
    armctl_path_request r;
    armctl_path_vel_profile vel;
    armctl_path_pos_profile pos;
    const double up = 1.0 + 1e-12;

    assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, 1e308), ARMCTL_ERANGE);
    assert_string_equal(vel.err_arg, "acceleration");
    assert_int_equal(armctl_path_vel_gaussian(&vel, 1e-3, ARMCTL_PATH_MAX_ACCELERATION * up, 3.0), ARMCTL_ERANGE);
    assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, ARMCTL_PATH_MIN_ACCELERATION / up), ARMCTL_ERANGE);
    assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, 4.9406564584124654e-324), ARMCTL_ERANGE);
    assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, ARMCTL_PATH_MAX_ACCELERATION), ARMCTL_OK);
    assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, ARMCTL_PATH_MIN_ACCELERATION), ARMCTL_OK);

    assert_int_equal(armctl_path_pos_ellipse(&pos, 1e300, "xy", 10), ARMCTL_ERANGE);
    assert_string_equal(pos.err_arg, "horz_stretch");
    assert_int_equal(armctl_path_pos_ellipse(&pos, -ARMCTL_PATH_MAX_STRETCH * up, "xy", 10), ARMCTL_ERANGE);
    assert_int_equal(armctl_path_pos_ellipse(&pos, -ARMCTL_PATH_MAX_STRETCH, "xy", 10), ARMCTL_OK);
    const double tt[3] = { 0.0, 0.5, 1.0 };
    double pts[9] = { 0, 0, 0, 1e300, 0, 0, 1, 1, 1 };
    assert_int_equal(armctl_path_pos_points(&pos, tt, pts, 3, 10), ARMCTL_ERANGE);
    assert_string_equal(pos.err_arg, "y");
    pts[3] = ARMCTL_PATH_MAX_SHAPE;
    assert_int_equal(armctl_path_pos_points(&pos, tt, pts, 3, 10), ARMCTL_OK);

    make_planner(&p, 0, NULL);
    armctl_path_request_default(&r);
    r.target_position[0] = 1.0;
    r.orientation = ARMCTL_PATH_ORIENT_EULER;
    r.target_orientation[2] = 1.0;
    armctl_path_request b = r;
    b.max_velocity = 1e308;   /* the case: it used to plan a 2 s path with Inf omega */
    assert_int_equal(armctl_path_generate(&p, &b), ARMCTL_ERANGE);
    assert_string_equal(p.err_arg, "max_velocity");
    b.max_velocity = ARMCTL_PATH_MAX_SPEED * up;
    assert_int_equal(armctl_path_generate(&p, &b), ARMCTL_ERANGE);
    b = r;
    b.max_angular_velocity = 1e308;
    assert_int_equal(armctl_path_generate(&p, &b), ARMCTL_ERANGE);
    assert_string_equal(p.err_arg, "max_angular_velocity");
    b = r;
    b.start_position[1] = -ARMCTL_PATH_MAX_POSITION * up;
    assert_int_equal(armctl_path_generate(&p, &b), ARMCTL_ERANGE);
    assert_string_equal(p.err_arg, "start_position");
    b = r;
    b.target_position[2] = 1e200;   /* used to overflow the distance: ENONFINITE for a finite input */
    assert_int_equal(armctl_path_generate(&p, &b), ARMCTL_ERANGE);
    assert_string_equal(p.err_arg, "target_position");
    assert_int_equal(armctl_path_n_timesteps(&p), 0);
}

/* Plans at the bounds: every row finite, speeds and omega where the closed form puts them. */
static void check_extreme(armctl_path *p, const armctl_path_request *r, double vmax_expect,
                          double T_expect)
{
    double row[12];
    assert_int_equal(armctl_path_generate(p, r), ARMCTL_OK);
    assert_near(armctl_path_cruise_velocity(p), vmax_expect, 1e-9 * vmax_expect);
    assert_near(armctl_path_time_to_converge(p), T_expect, 1e-9 * T_expect);
    double L = p->D, wpeak = 0.0, vpeak = 0.0;
    int n = armctl_path_n_timesteps(p);
    for (int k = 0; k < n; k++) {
        assert_int_equal(armctl_path_next(p, row), ARMCTL_OK);
        for (int c = 0; c < 12; c++)
            assert_true(isfinite(row[c]));
        double v = sqrt(row[3] * row[3] + row[4] * row[4] + row[5] * row[5]);
        double w = sqrt(row[9] * row[9] + row[10] * row[10] + row[11] * row[11]);
        vpeak = v > vpeak ? v : vpeak;
        wpeak = w > wpeak ? w : wpeak;
    }
    assert_true(vpeak <= vmax_expect * (1.0 + 1e-12));
    assert_true(wpeak <= p->theta * vmax_expect / L * (1.0 + 1e-9));
    for (int i = 0; i < 3; i++)
        assert_near(row[i], r->target_position[i], 0.0);
}

static void test_bounds_extreme_plans(void **state)
{
    (void)state;
    static double big[4 * 20];
    armctl_path p;
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    armctl_path_request r;
    assert_int_equal(armctl_path_pos_linear(&pos, 20), ARMCTL_OK);

    /* fastest everything over 1 m: vc = sqrt(a L) = 1e3 < MAX_SPEED, T = 2 vc / a */
    assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, ARMCTL_PATH_MAX_ACCELERATION), ARMCTL_OK);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, big, sizeof big), ARMCTL_OK);
    armctl_path_request_default(&r);
    r.target_position[0] = 1.0;
    r.max_velocity = ARMCTL_PATH_MAX_SPEED;
    r.max_angular_velocity = ARMCTL_PATH_MAX_SPEED;
    r.orientation = ARMCTL_PATH_ORIENT_EULER;
    r.target_orientation[0] = 3.0;
    check_extreme(&p, &r, 1e3, 2e-3);

    /* across the whole position box at the top speed (cruises at MAX_SPEED) */
    assert_int_equal(armctl_path_vel_gaussian(&vel, 5e-2, ARMCTL_PATH_MAX_ACCELERATION,
                                              ARMCTL_PATH_MAX_N_SIGMA), ARMCTL_OK);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, big, sizeof big), ARMCTL_OK);
    for (int i = 0; i < 3; i++) {
        r.start_position[i] = -ARMCTL_PATH_MAX_POSITION;
        r.target_position[i] = ARMCTL_PATH_MAX_POSITION;
    }
    r.max_angular_velocity = 0.0;
    double L = 2e6 * sqrt(3.0), V = ARMCTL_PATH_MAX_SPEED, A = ARMCTL_PATH_MAX_ACCELERATION;
    /* ramps take V/A each and cover V/A * V * I; the cruise covers the rest */
    double T = 2.0 * V / A + (L - 2.0 * V / A * V * vel.shape_mean) / V;
    check_extreme(&p, &r, V, T);

    /* slowest acceleration, tiniest move with a half turn (omega = theta v / L, large but finite) */
    assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, ARMCTL_PATH_MIN_ACCELERATION), ARMCTL_OK);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, big, sizeof big), ARMCTL_OK);
    armctl_path_request_default(&r);
    r.target_position[1] = 1e3 * ARMCTL_PATH_MIN_DISTANCE;
    r.max_velocity = ARMCTL_PATH_MAX_SPEED;
    r.orientation = ARMCTL_PATH_ORIENT_EULER;
    r.target_orientation[2] = 3.1;
    double vc = sqrt(ARMCTL_PATH_MIN_ACCELERATION * 1e-6);
    check_extreme(&p, &r, vc, 2.0 * vc / ARMCTL_PATH_MIN_ACCELERATION);
}

/* Defect 5: a user step can fail; its status comes back and nothing it left in out is used. */
struct step_ctl {
    int calls, fail_at;   /* fail on call number fail_at (1-based), 0 = never */
    int status;           /* what a failing call returns */
    double t_fail;        /* also fail for t in (t_fail - 1e-3, t_fail + 1e-3) if t_fail >= 0 */
    int silent;           /* return 0 without writing out */
};

static int ctl_step(void *user, double t, double out[3])
{
    struct step_ctl *c = user;
    ++c->calls;
    if ((c->fail_at && c->calls == c->fail_at) || (c->t_fail >= 0.0 && fabs(t - c->t_fail) < 1e-3))
        return c->status;
    if (c->silent && t > 0.0 && t < 1.0)
        return 0;
    out[0] = t;
    out[1] = t * t;
    out[2] = t > 0.4 && t < 0.6 && c->status == 99 ? 1e300 : t;   /* 99: out of bounds mid-way */
    return 0;
}

static void test_user_step_failure(void **state)
{
    (void)state;
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    armctl_path p;
    armctl_path_request r;
    double out[3];
    struct step_ctl c = { 0, 1, ARMCTL_ENOCONV, -1.0, 0 };
    assert_int_equal(armctl_path_pos_user(&pos, ctl_step, &c, 50), ARMCTL_ENOCONV);
    assert_string_equal(pos.err_arg, "step");
    c = (struct step_ctl){ 0, 2, 7, -1.0, 0 };   /* a positive return is a failure too */
    assert_int_equal(armctl_path_pos_user(&pos, ctl_step, &c, 50), ARMCTL_EINVAL);

    c = (struct step_ctl){ 0, 0, ARMCTL_ESTATE, 0.5, 0 };
    assert_int_equal(armctl_path_pos_user(&pos, ctl_step, &c, 51), ARMCTL_OK);
    assert_int_equal(armctl_path_pos_step(&pos, 0.5, out), ARMCTL_ESTATE);
    assert_int_equal(armctl_path_pos_step(&pos, 0.25, out), ARMCTL_OK);
    assert_int_equal(armctl_path_vel_linear(&vel, 1e-3, 1.0), ARMCTL_OK);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, mem_, sizeof mem_), ARMCTL_OK);
    armctl_path_request_default(&r);
    r.target_position[0] = 0.2;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ESTATE);   /* t = 0.5 is sampled */
    assert_string_equal(p.err_arg, "pos_profile");
    assert_int_equal(armctl_path_n_timesteps(&p), 0);

    /* a failure while the table is written (after the plan checked out): plan dropped */
    c = (struct step_ctl){ 0, 0, ARMCTL_ENOCONV, -1.0, 0 };
    assert_int_equal(armctl_path_pos_user(&pos, ctl_step, &c, 51), ARMCTL_OK);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, mem_, sizeof mem_), ARMCTL_OK);
    c.calls = 0;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    assert_int_equal(c.calls, 2 * 49);   /* 49 inner samples, planned then written */
    c.calls = 0;
    c.fail_at = 49 + 10;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ENOCONV);
    assert_string_equal(p.err_arg, "pos_profile");
    assert_int_equal(armctl_path_n_timesteps(&p), 0);

    /* success without writing: the preset NaN, not stack garbage */
    c = (struct step_ctl){ 0, 0, 0, -1.0, 1 };
    assert_int_equal(armctl_path_pos_user(&pos, ctl_step, &c, 51), ARMCTL_OK);
    assert_int_equal(armctl_path_pos_step(&pos, 0.5, out), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, mem_, sizeof mem_), ARMCTL_OK);
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ENONFINITE);

    /* a finite shape beyond ARMCTL_PATH_MAX_SHAPE (defect 4) */
    c = (struct step_ctl){ 0, 0, 99, -1.0, 0 };
    assert_int_equal(armctl_path_pos_user(&pos, ctl_step, &c, 51), ARMCTL_OK);
    assert_int_equal(armctl_path_init(&p, &pos, &vel, NULL, mem_, sizeof mem_), ARMCTL_OK);
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_ERANGE);
    assert_string_equal(p.err_arg, "pos_profile");
}

/* armctl_path_plan_rows: the count generate would give, p untouched. */
static void test_plan_rows(void **state)
{
    (void)state;
    static armctl_path p, before;
    static double tb_before[NS * 4];
    armctl_path_request r;
    int n = -1;
    make_planner(&p, 1, NULL);
    armctl_path_request_default(&r);
    r.target_position[0] = 0.5;
    assert_int_equal(armctl_path_generate(&p, &r), ARMCTL_OK);
    memcpy(&before, &p, sizeof p);
    memcpy(tb_before, mem_, sizeof mem_);
    armctl_path_request r2 = r;
    r2.target_position[1] = 2.0;
    assert_int_equal(armctl_path_plan_rows(&p, &r2, &n), ARMCTL_OK);
    assert_memory_equal(&p, &before, sizeof p);
    assert_memory_equal(mem_, tb_before, sizeof mem_);
    assert_int_equal(armctl_path_generate(&p, &r2), ARMCTL_OK);
    assert_int_equal(n, armctl_path_n_timesteps(&p));
    r2.max_velocity = -1.0;
    assert_int_equal(armctl_path_plan_rows(&p, &r2, &n), ARMCTL_EINVAL);
    assert_string_equal(armctl_path_err_arg(&p), "max_velocity");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pos_profiles),
        cmocka_unit_test(test_user_profile),
        cmocka_unit_test(test_vel_profiles),
        cmocka_unit_test(test_linear_reach),
        cmocka_unit_test(test_cruise_and_antiparallel),
        cmocka_unit_test(test_reorientation),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_failed_generate_keeps_plan),
        cmocka_unit_test(test_sample_matches_next_and_write),
        cmocka_unit_test(test_angular_limit_short_turn),
        cmocka_unit_test(test_angular_limit_random),
        cmocka_unit_test(test_angular_limit_not_binding),
        cmocka_unit_test(test_angular_limit_bad_input),
        cmocka_unit_test(test_no_allocation),
        cmocka_unit_test(test_gaussian_wide_integral),
        cmocka_unit_test(test_gaussian_wide_with_orientation),
        cmocka_unit_test(test_bounds),
        cmocka_unit_test(test_bounds_extreme_plans),
        cmocka_unit_test(test_user_step_failure),
        cmocka_unit_test(test_plan_rows),
    };
    return cmocka_run_group_tests_name("path", tests, NULL, NULL);
}
