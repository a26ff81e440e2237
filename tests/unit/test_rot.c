/* armctl_rot unit tests: identities (R R^T = I, det R = 1, q (x) q* = 1),
 * every Euler code against a product of elementary rotations written out
 * here, gimbal lock for every code, slerp edge cases, rotation vectors and
 * error codes. Tolerance 1e-12 on unit-size quantities (a few dozen flops of
 * angles of order 1); exact where the arithmetic is exact. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "armctl/rot.h"
#include "testutil.h"

#define TOL 1e-12

static void elem(char axis, double a, double R[9])
{
    const double c = cos(a), s = sin(a);
    memset(R, 0, 9 * sizeof *R);
    if (axis == 'x') {
        R[0] = 1; R[4] = c; R[5] = -s; R[7] = s; R[8] = c;
    } else if (axis == 'y') {
        R[0] = c; R[2] = s; R[4] = 1; R[6] = -s; R[8] = c;
    } else {
        R[0] = c; R[1] = -s; R[3] = s; R[4] = c; R[8] = 1;
    }
}

static void mul3(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int k = 0; k < 3; k++)
                s += A[3 * i + k] * B[3 * k + j];
            C[3 * i + j] = s;
        }
}

/* Reference: 'r' codes multiply left to right, 's' codes right to left. */
static void compose(const char *code, const double e[3], double R[9])
{
    double A[9], B[9], C[9], T[9];
    elem(code[1], e[0], A);
    elem(code[2], e[1], B);
    elem(code[3], e[2], C);
    if (code[0] == 'r') {
        mul3(A, B, T);
        mul3(T, C, R);
    } else {
        mul3(C, B, T);
        mul3(T, A, R);
    }
}

/* distance between two quaternions as rotations (q and -q are equal) */
static double qdist(const double a[4], const double b[4])
{
    double m = 0, p = 0;
    for (int i = 0; i < 4; i++) {
        if (fabs(a[i] - b[i]) > m) m = fabs(a[i] - b[i]);
        if (fabs(a[i] + b[i]) > p) p = fabs(a[i] + b[i]);
    }
    return m < p ? m : p;
}

static void check_rotation(const double R[9])
{
    double RT[9], P[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            RT[3 * i + j] = R[3 * j + i];
    mul3(R, RT, P);
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    assert_true(maxdiff(P, I, 9) < TOL);
    const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                       R[2] * (R[3] * R[7] - R[4] * R[6]);
    assert_true(fabs(det - 1.0) < TOL);
}

static void random_quat(unsigned long long *s, double q[4])
{
    double r[4];
    for (int i = 0; i < 4; i++)
        r[i] = 2 * urand(s) - 1;
    assert_int_equal(armctl_rot_quat_normalize(r, q), ARMCTL_OK);
}

static void test_axes_names(void **state)
{
    (void)state;
    for (int a = 0; a < ARMCTL_ROT_NAXES; a++) {
        const char *name = armctl_rot_axes_name(a);
        assert_non_null(name);
        assert_int_equal(armctl_rot_axes_from_string(name), a);
        for (int b = 0; b < a; b++)
            assert_string_not_equal(name, armctl_rot_axes_name(b));
    }
    assert_null(armctl_rot_axes_name(-1));
    assert_null(armctl_rot_axes_name(ARMCTL_ROT_NAXES));
    assert_int_equal(armctl_rot_axes_from_string("rxxz"), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_axes_from_string("RXYZ"), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_axes_from_string(""), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_axes_from_string(NULL), ARMCTL_EINVAL);
}

/* With a length, a code is exactly its bytes: a NUL inside or a longer or
 * shorter buffer is not a code (Python passes "rxyz\0junk" with len 9). */
static void test_axes_from_chars(void **state)
{
    (void)state;
    static const char junk[] = "rxyz\0junk";
    assert_int_equal(armctl_rot_axes_from_string(junk), armctl_rot_axes_from_string("rxyz"));
    assert_int_equal(armctl_rot_axes_from_chars(junk, sizeof junk - 1), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_axes_from_chars(junk, 5), ARMCTL_EINVAL);   /* "rxyz\0" */
    assert_int_equal(armctl_rot_axes_from_chars(junk, 3), ARMCTL_EINVAL);   /* "rxy" */
    assert_int_equal(armctl_rot_axes_from_chars(junk, 0), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_axes_from_chars(NULL, 4), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_axes_from_chars("rxyzsxyz", 4), armctl_rot_axes_from_string("rxyz"));
    for (int a = 0; a < ARMCTL_ROT_NAXES; a++)
        assert_int_equal(armctl_rot_axes_from_chars(armctl_rot_axes_name(a), 4), a);
}

/* [-pi, pi): in-range angles unchanged bit for bit, pi itself goes to -pi,
 * multiples of 2pi come back, NaN and Inf give NaN. */
static void test_wrap_angle(void **state)
{
    (void)state;
    const double in_range[] = {0.0, -0.0, 1.0, -3.0, -ARMCTL_PI, 3.1415926535897927};
    for (size_t i = 0; i < sizeof in_range / sizeof in_range[0]; i++)
        assert_true(armctl_rot_wrap_angle(in_range[i]) == in_range[i]);
    assert_true(armctl_rot_wrap_angle(ARMCTL_PI) == -ARMCTL_PI);
    unsigned long long st = 7;
    for (int k = 0; k < 10000; k++) {
        const double a = (urand(&st) - 0.5) * 200.0, w = armctl_rot_wrap_angle(a);
        assert_true(w >= -ARMCTL_PI && w < ARMCTL_PI);
        const double turns = (a - w) / (2.0 * ARMCTL_PI);
        assert_true(fabs(turns - round(turns)) < 1e-12);
    }
    assert_true(isnan(armctl_rot_wrap_angle(NAN)));
    assert_true(isnan(armctl_rot_wrap_angle(INFINITY)));
    assert_true(isnan(armctl_rot_wrap_angle(-INFINITY)));
}

static void test_quat_mul_conj(void **state)
{
    (void)state;
    /* i j = k, j k = i, k i = j, i i = -1, exactly */
    const double i[4] = {0, 1, 0, 0}, j[4] = {0, 0, 1, 0}, k[4] = {0, 0, 0, 1};
    double o[4];
    armctl_rot_quat_mul(i, j, o);
    assert_true(o[0] == 0 && o[1] == 0 && o[2] == 0 && o[3] == 1);
    armctl_rot_quat_mul(j, k, o);
    assert_true(o[0] == 0 && o[1] == 1 && o[2] == 0 && o[3] == 0);
    armctl_rot_quat_mul(k, i, o);
    assert_true(o[0] == 0 && o[1] == 0 && o[2] == 1 && o[3] == 0);
    armctl_rot_quat_mul(i, i, o);
    assert_true(o[0] == -1 && o[1] == 0 && o[2] == 0 && o[3] == 0);

    unsigned long long s = 12345;
    for (int t = 0; t < 500; t++) {
        double a[4], b[4], ab[4], c[4], Ra[9], Rb[9], Rab[9], RaRb[9];
        random_quat(&s, a);
        random_quat(&s, b);
        armctl_rot_quat_conj(a, c);
        armctl_rot_quat_mul(a, c, o);
        const double one[4] = {1, 0, 0, 0};
        assert_true(maxdiff(o, one, 4) < TOL);
        /* R(a (x) b) = R(a) R(b): the Hamilton convention */
        armctl_rot_quat_mul(a, b, ab);
        armctl_rot_quat_to_mat(a, Ra);
        armctl_rot_quat_to_mat(b, Rb);
        armctl_rot_quat_to_mat(ab, Rab);
        mul3(Ra, Rb, RaRb);
        assert_true(maxdiff(Rab, RaRb, 9) < TOL);
        check_rotation(Ra);
        /* aliasing: out == a */
        double a2[4];
        memcpy(a2, a, sizeof a2);
        armctl_rot_quat_mul(a2, b, a2);
        assert_true(maxdiff(a2, ab, 4) == 0.0);
    }
}

static void test_mat_quat_round_trip(void **state)
{
    (void)state;
    unsigned long long s = 99;
    for (int t = 0; t < 1000; t++) {
        double q[4], R[9], q2[4];
        random_quat(&s, q);
        armctl_rot_quat_to_mat(q, R);
        assert_int_equal(armctl_rot_mat_to_quat(R, q2), ARMCTL_OK);
        assert_true(q2[0] >= 0.0);
        assert_true(qdist(q, q2) < TOL);
    }
    /* half turns about each axis and a diagonal: w = 0, the trace branch is useless */
    const double axes[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    for (int a = 0; a < 4; a++) {
        double q[4], R[9], q2[4];
        assert_int_equal(armctl_rot_quat_from_axis_angle(axes[a], ARMCTL_PI, q), ARMCTL_OK);
        armctl_rot_quat_to_mat(q, R);
        assert_int_equal(armctl_rot_mat_to_quat(R, q2), ARMCTL_OK);
        assert_true(qdist(q, q2) < TOL);
    }
    /* any scale of q is the same rotation: |q|^2 under/overflowing must not give I */
    {
        unsigned long long s2 = 7;
        double qu[4], qs[4], Ru[9], Rs[9];
        random_quat(&s2, qu);
        armctl_rot_quat_to_mat(qu, Ru);
        const double scales[] = {1e-170, 1e-300, 1e170, 1e300};
        for (int k = 0; k < 4; k++) {
            for (int i = 0; i < 4; i++)
                qs[i] = qu[i] * scales[k];
            armctl_rot_quat_to_mat(qs, Rs);
            assert_true(maxdiff(Rs, Ru, 9) < 1e-14);
        }
        const double zero[4] = {0, 0, 0, 0}, inf[4] = {1, INFINITY, 0, 0};
        armctl_rot_quat_to_mat(zero, Rs);
        assert_true(Rs[0] == 1 && Rs[4] == 1 && Rs[8] == 1 && Rs[1] == 0 && Rs[5] == 0);
        armctl_rot_quat_to_mat(inf, Rs);
        for (int i = 0; i < 9; i++)
            assert_true(isnan(Rs[i]));
    }
    /* analytic: 90 deg about z */
    const double Rz[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
    double q[4];
    assert_int_equal(armctl_rot_mat_to_quat(Rz, q), ARMCTL_OK);
    const double qz[4] = {sqrt(0.5), 0, 0, sqrt(0.5)};
    assert_true(maxdiff(q, qz, 4) < 1e-15);
    /* identity maps to [1,0,0,0] exactly */
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    assert_int_equal(armctl_rot_mat_to_quat(I, q), ARMCTL_OK);
    assert_true(q[0] == 1 && q[1] == 0 && q[2] == 0 && q[3] == 0);
}

static void test_euler_all_codes(void **state)
{
    (void)state;
    unsigned long long s = 7;
    for (int a = 0; a < ARMCTL_ROT_NAXES; a++) {
        const char *code = armctl_rot_axes_name(a);
        for (int t = 0; t < 100; t++) {
            double e[3], R[9], Rref[9], e2[3], R2[9], q[4], Rq[9], e3[3];
            for (int i = 0; i < 3; i++)
                e[i] = (2 * urand(&s) - 1) * ARMCTL_PI;
            assert_int_equal(armctl_rot_euler_to_mat(e, a, R), ARMCTL_OK);
            compose(code, e, Rref);
            assert_true(maxdiff(R, Rref, 9) < TOL);
            check_rotation(R);
            /* matrix -> euler -> matrix (angles themselves are not unique) */
            assert_int_equal(armctl_rot_mat_to_euler(R, a, e2), ARMCTL_OK);
            assert_int_equal(armctl_rot_euler_to_mat(e2, a, R2), ARMCTL_OK);
            assert_true(maxdiff(R, R2, 9) < TOL);
            /* euler -> quaternion agrees with the matrix */
            assert_int_equal(armctl_rot_euler_to_quat(e, a, q), ARMCTL_OK);
            assert_true(q[0] >= 0);
            armctl_rot_quat_to_mat(q, Rq);
            assert_true(maxdiff(Rq, Rref, 9) < TOL);
            assert_int_equal(armctl_rot_quat_to_euler(q, a, e3), ARMCTL_OK);
            assert_true(maxdiff(e3, e2, 3) < 1e-9); /* atan2 of O(1) entries */
        }
    }
    /* the two headline conventions, analytically */
    const double e[3] = {0.3, -0.4, 1.1};
    double R[9], A[9], B[9], C[9], T[9], P[9];
    elem('x', 0.3, A); elem('y', -0.4, B); elem('z', 1.1, C);
    mul3(A, B, T); mul3(T, C, P);
    armctl_rot_euler_to_mat(e, armctl_rot_axes_from_string("rxyz"), R);
    assert_true(maxdiff(R, P, 9) < 1e-15);
    mul3(C, B, T); mul3(T, A, P);
    armctl_rot_euler_to_mat(e, armctl_rot_axes_from_string("sxyz"), R);
    assert_true(maxdiff(R, P, 9) < 1e-15);
}

static void test_gimbal_lock(void **state)
{
    (void)state;
    unsigned long long s = 4242;
    for (int a = 0; a < ARMCTL_ROT_NAXES; a++) {
        const char *code = armctl_rot_axes_name(a);
        const int proper = code[1] == code[3]; /* e.g. zyz: lock at 0 and pi */
        const double mids[2] = {proper ? 0.0 : ARMCTL_PI / 2, proper ? ARMCTL_PI : -ARMCTL_PI / 2};
        for (int m = 0; m < 2; m++)
            for (int t = 0; t < 20; t++) {
                double e[3], R[9], e2[3], R2[9];
                e[0] = (2 * urand(&s) - 1) * ARMCTL_PI;
                e[1] = mids[m];
                e[2] = (2 * urand(&s) - 1) * ARMCTL_PI;
                compose(code, e, R);
                assert_int_equal(armctl_rot_mat_to_euler(R, a, e2), ARMCTL_OK);
                /* transformations.py's convention: all of the coupled angle goes in
                 * the first static-frame angle, the other is exactly 0 */
                assert_true(e2[code[0] == 'r' ? 0 : 2] == 0.0);
                assert_true(isfinite(e2[0]) && isfinite(e2[1]) && isfinite(e2[2]));
                armctl_rot_euler_to_mat(e2, a, R2);
                assert_true(maxdiff(R, R2, 9) < TOL);
            }
    }
}

static void test_slerp(void **state)
{
    (void)state;
    unsigned long long s = 2024;
    double q0[4], q1[4], out[4], nq1[4];
    random_quat(&s, q0);
    random_quat(&s, q1);
    assert_int_equal(armctl_rot_slerp(q0, q1, 0.0, out), ARMCTL_OK);
    assert_memory_equal(out, q0, sizeof q0);
    assert_int_equal(armctl_rot_slerp(q0, q1, 1.0, out), ARMCTL_OK);
    assert_memory_equal(out, q1, sizeof q1);
    /* midpoint: half the angle from each end; antipodal copy of q1 gives the same rotation */
    const double ang = armctl_rot_quat_angle(q0, q1);
    for (int i = 0; i < 4; i++)
        nq1[i] = -q1[i];
    for (int f10 = 1; f10 < 10; f10++) {
        const double f = f10 / 10.0;
        double o2[4];
        assert_int_equal(armctl_rot_slerp(q0, q1, f, out), ARMCTL_OK);
        assert_int_equal(armctl_rot_slerp(q0, nq1, f, o2), ARMCTL_OK);
        assert_true(qdist(out, o2) < TOL);
        assert_true(fabs(armctl_rot_quat_angle(q0, out) - f * ang) < 1e-11);
        assert_true(fabs(armctl_rot_quat_angle(out, q1) - (1 - f) * ang) < 1e-11);
    }
    /* exactly antipodal = the same rotation: q0 back */
    double nq0[4];
    for (int i = 0; i < 4; i++)
        nq0[i] = -q0[i];
    assert_int_equal(armctl_rot_slerp(q0, nq0, 0.5, out), ARMCTL_OK);
    assert_true(maxdiff(out, q0, 4) < 1e-15);
    /* nearly equal: finite, close to q0 */
    double q2[4];
    for (int i = 0; i < 4; i++)
        q2[i] = q0[i] + 1e-14 * (i + 1);
    assert_int_equal(armctl_rot_slerp(q0, q2, 0.5, out), ARMCTL_OK);
    for (int i = 0; i < 4; i++)
        assert_true(isfinite(out[i]));
    assert_true(maxdiff(out, q0, 4) < 1e-13);
    /* small but resolvable angle: still on the great circle, unit norm */
    const double ax[3] = {0.3, -0.2, 0.9};
    double d[4];
    armctl_rot_quat_from_axis_angle(ax, 1e-7, d);
    armctl_rot_quat_mul(d, q0, q2);
    assert_int_equal(armctl_rot_slerp(q0, q2, 0.25, out), ARMCTL_OK);
    assert_true(fabs(armctl_rot_quat_angle(q0, out) - 0.25e-7) < 1e-15);
    /* below the old 1 - |d| < 4 eps cut-off (8e-8 rad): still interpolated, not q0 */
    for (int e = 8; e <= 14; e += 2) {
        const double th = pow(10.0, -e);
        armctl_rot_quat_from_axis_angle(ax, th, d);
        armctl_rot_quat_mul(d, q0, q2);
        assert_int_equal(armctl_rot_slerp(q0, q2, 0.25, out), ARMCTL_OK);
        assert_true(fabs(armctl_rot_quat_angle(q0, out) - 0.25 * th) < 1e-15);
        assert_true(fabs(armctl_rot_quat_angle(out, q2) - 0.75 * th) < 1e-15);
    }
    /* errors */
    const double z[4] = {0, 0, 0, 0};
    assert_int_equal(armctl_rot_slerp(q0, q1, -0.1, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_slerp(q0, q1, 1.1, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_slerp(z, q1, 0.5, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_slerp(q0, q1, NAN, out), ARMCTL_ENONFINITE);
}

static void test_rotvec(void **state)
{
    (void)state;
    unsigned long long s = 5;
    { /* the axis length does not matter, however small or large */
        const double ax[3] = {0.3, -0.2, 0.9}, scales[4] = {1e-200, 1e-170, 1e170, 1e200};
        double q1[4], qs[4], a[3];
        assert_int_equal(armctl_rot_quat_from_axis_angle(ax, 0.7, q1), ARMCTL_OK);
        for (int k = 0; k < 4; k++) {
            for (int i = 0; i < 3; i++)
                a[i] = ax[i] * scales[k];
            assert_int_equal(armctl_rot_quat_from_axis_angle(a, 0.7, qs), ARMCTL_OK);
            assert_true(maxdiff(q1, qs, 4) < 1e-15);
        }
    }
    const double scales[5] = {0.0, 1e-12, 1e-6, 0.5, 3.0};
    for (int k = 0; k < 5; k++)
        for (int t = 0; t < 50; t++) {
            double v[3], q[4], v2[3], qa[4];
            double n = 0;
            for (int i = 0; i < 3; i++) {
                v[i] = 2 * urand(&s) - 1;
                n += v[i] * v[i];
            }
            n = sqrt(n);
            for (int i = 0; i < 3; i++)
                v[i] *= scales[k] / n;
            assert_int_equal(armctl_rot_quat_from_rotvec(v, q), ARMCTL_OK);
            assert_int_equal(armctl_rot_quat_from_axis_angle(v, scales[k], qa), ARMCTL_OK);
            assert_true(maxdiff(q, qa, 4) < 1e-15);
            assert_int_equal(armctl_rot_quat_to_rotvec(q, v2), ARMCTL_OK);
            for (int i = 0; i < 3; i++) /* relative accuracy even for tiny angles */
                assert_true(fabs(v2[i] - v[i]) <= 1e-14 * scales[k] + 1e-300);
            /* -q is the same rotation: same rotation vector */
            double nq[4] = {-q[0], -q[1], -q[2], -q[3]};
            assert_int_equal(armctl_rot_quat_to_rotvec(nq, v2), ARMCTL_OK);
            for (int i = 0; i < 3; i++)
                assert_true(fabs(v2[i] - v[i]) <= 1e-14 * scales[k] + 1e-300);
            if (scales[k] > 0)
                assert_true(fabs(armctl_rot_quat_angle((double[4]){1, 0, 0, 0}, q) - scales[k]) <
                            1e-14 * scales[k] + 1e-300);
        }
    const double z[3] = {0, 0, 0};
    double q[4];
    assert_int_equal(armctl_rot_quat_from_axis_angle(z, 0.0, q), ARMCTL_OK);
    assert_true(q[0] == 1 && q[1] == 0 && q[2] == 0 && q[3] == 0);
    assert_int_equal(armctl_rot_quat_from_axis_angle(z, 0.1, q), ARMCTL_EINVAL);
}

static void test_errors(void **state)
{
    (void)state;
    const double e[3] = {0.1, NAN, 0.2}, R[9] = {1, 0, 0, 0, INFINITY, 0, 0, 0, 1};
    const double qn[4] = {NAN, 0, 0, 0}, qz[4] = {0, 0, 0, 0}, qok[4] = {1, 0, 0, 0};
    const double v[3] = {0, INFINITY, 0};
    double out[9];
    const int rxyz = armctl_rot_axes_from_string("rxyz");
    assert_int_equal(armctl_rot_euler_to_mat(e, rxyz, out), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_rot_euler_to_quat(e, rxyz, out), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_rot_mat_to_euler(R, rxyz, out), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_rot_mat_to_quat(R, out), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_rot_quat_to_euler(qn, rxyz, out), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_rot_quat_to_euler(qz, rxyz, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_quat_normalize(qn, out), ARMCTL_ENONFINITE);
    assert_int_equal(armctl_rot_quat_normalize(qz, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_quat_to_rotvec(qz, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_quat_from_rotvec(v, out), ARMCTL_ENONFINITE);
    assert_true(isnan(armctl_rot_quat_angle(qn, qok)));
    const double eok[3] = {0, 0, 0};
    assert_int_equal(armctl_rot_euler_to_mat(eok, -1, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_euler_to_mat(eok, ARMCTL_ROT_NAXES, out), ARMCTL_EINVAL);
    assert_int_equal(armctl_rot_mat_to_euler(out, 99, out), ARMCTL_EINVAL);
    /* orthonormality is not checked (no tolerance to pick); a non-rotation still
     * gives a unit quaternion with w >= 0 */
    const double Z[9] = {0};
    assert_int_equal(armctl_rot_mat_to_quat(Z, out), ARMCTL_OK);
    assert_true(out[0] >= 0 && fabs(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] +
                                    out[3] * out[3] - 1) < 1e-15);
    /* tiny and huge quaternions normalise without under/overflow */
    const double tiny[4] = {1e-300, 1e-300, 0, 0}, huge[4] = {1e300, 0, 1e300, 0};
    assert_int_equal(armctl_rot_quat_normalize(tiny, out), ARMCTL_OK);
    assert_true(fabs(out[0] - sqrt(0.5)) < 1e-15 && fabs(out[1] - sqrt(0.5)) < 1e-15);
    assert_int_equal(armctl_rot_quat_normalize(huge, out), ARMCTL_OK);
    assert_true(fabs(out[0] - sqrt(0.5)) < 1e-15 && fabs(out[2] - sqrt(0.5)) < 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_axes_names),  cmocka_unit_test(test_axes_from_chars),
        cmocka_unit_test(test_wrap_angle),  cmocka_unit_test(test_quat_mul_conj),
        cmocka_unit_test(test_mat_quat_round_trip), cmocka_unit_test(test_euler_all_codes),
        cmocka_unit_test(test_gimbal_lock), cmocka_unit_test(test_slerp),
        cmocka_unit_test(test_rotvec),      cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests_name("rot", tests, NULL, NULL);
}
