/* armctl path profiles: the shapes (position profiles) and speed ramps
 * (velocity profiles) the planner in path.c combines.
 *
 * Position profiles are plain data plus one evaluation function, so a
 * profile can be copied into the planner and evaluated without allocating.
 * Every constructor checks abr_control's contract step(0) = [0,0,0],
 * step(1) = [1,1,1] (to ARMCTL_PATH_PROFILE_TOL) and reports the bad
 * argument by name in err_arg. FromPoints and user shapes keep pointers to
 * caller memory instead of copying it (no fixed capacity, no heap). Values
 * are bounded (path.h, ARMCTL_PATH_MAX_*) so that planning cannot overflow.
 *
 * Velocity profiles are described by a normalised shape g(tau) on [0, 1]
 * with a closed-form integral, so the planner can compute ramp distances
 * and the reachable cruise speed exactly; the discrete ramp
 * (armctl_path_vel_ramp) reproduces abr_control's sampling. */
#include "armctl/path.h"
#include "armctl/la.h"
#include "armctl/rot.h"   /* ARMCTL_PI */

#include <assert.h>
#include <math.h>
#include <string.h>

#define PATH_SQRT2 1.41421356237309504880

static void pos_clear(armctl_path_pos_profile *p, int kind, int n_sample_points)
{
    memset(p, 0, sizeof *p);
    p->kind = kind;
    p->n_sample_points = n_sample_points;
    p->err_arg = NULL;
}

/* Shape evaluation without the range check (t is already in [0, 1]);
 * ARMCTL_OK, or a user step's failure (negative status). */
static int pos_eval(const armctl_path_pos_profile *p, double t, double out[3])
{
    switch (p->kind) {
    case ARMCTL_PATH_POS_LINEAR:
        out[0] = out[1] = out[2] = t;
        break;
    case ARMCTL_PATH_POS_SIN:
        for (int i = 0; i < 3; i++)
            out[i] = p->sin_on[i] ? sin(p->sin_cycles[i] * t * ARMCTL_PI / 2.0) : t;
        break;
    case ARMCTL_PATH_POS_ELLIPSE: {
        /* y = b sqrt(1 - (t - 1/2)^2 / (1/4)); [u, w] = sqrt(2) [t, y] Rot(-pi/4)
         * as a row vector, which simplifies to u = t - y, w = t + y. */
        double r = 1.0 - (t - 0.5) * (t - 0.5) / 0.25;
        double y = p->horz_stretch * sqrt(r > 0.0 ? r : 0.0);
        int third = 3 - p->plane[0] - p->plane[1];
        out[p->plane[0]] = t - y;
        out[p->plane[1]] = t + y;
        out[third] = t;
        break;
    }
    case ARMCTL_PATH_POS_POINTS: {
        const double *tt = p->times, *pp = p->points;
        int m = p->n_points, lo = 0, hi = m - 1;
        if (t <= tt[0]) {
            memcpy(out, pp, 3 * sizeof(double));
            break;
        }
        if (t >= tt[m - 1]) {
            memcpy(out, pp + 3 * (m - 1), 3 * sizeof(double));
            break;
        }
        while (hi - lo > 1) {
            assert(tt[lo] <= t && t < tt[hi]);
            int mid = (lo + hi) / 2;
            if (tt[mid] <= t)
                lo = mid;
            else
                hi = mid;
        }
        double w = (t - tt[lo]) / (tt[hi] - tt[lo]);
        for (int i = 0; i < 3; i++)
            out[i] = pp[3 * lo + i] + w * (pp[3 * hi + i] - pp[3 * lo + i]);
        break;
    }
    case ARMCTL_PATH_POS_USER: {
        /* preset: a step that reports success without writing gives NaN, not
         * whatever the caller's stack held */
        out[0] = out[1] = out[2] = NAN;
        int rc = p->step(p->user, t, out);
        if (rc)
            return rc < 0 ? rc : ARMCTL_EINVAL;
        break;
    }
    default:
        assert(!"unknown position profile kind");
    }
    return ARMCTL_OK;
}

/* Shared tail of every constructor: sample count and the endpoint contract. */
static int pos_finish(armctl_path_pos_profile *p, const char *shape_arg)
{
    double a[3], b[3];
    if (p->n_sample_points < 2) {
        p->err_arg = "n_sample_points";
        return ARMCTL_EINVAL;
    }
    int rc = pos_eval(p, 0.0, a);
    if (!rc)
        rc = pos_eval(p, 1.0, b);
    if (rc) {
        p->err_arg = shape_arg;
        return rc;
    }
    if (!armctl_la_all_finite(a, 3) || !armctl_la_all_finite(b, 3)) {
        p->err_arg = shape_arg;
        return ARMCTL_ENONFINITE;
    }
    for (int i = 0; i < 3; i++)
        if (fabs(a[i]) > ARMCTL_PATH_PROFILE_TOL || fabs(b[i] - 1.0) > ARMCTL_PATH_PROFILE_TOL) {
            p->err_arg = shape_arg;
            return ARMCTL_EINVAL;
        }
    return ARMCTL_OK;
}

int armctl_path_pos_linear(armctl_path_pos_profile *p, int n_sample_points)
{
    assert(p);
    pos_clear(p, ARMCTL_PATH_POS_LINEAR, n_sample_points);
    return pos_finish(p, "step");
}

/* Axis letter -> index, or -1. */
static int axis_index(char c)
{
    return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1;
}

int armctl_path_pos_sin(armctl_path_pos_profile *p, const char *axes,
                        const double cycles[3], int n_sample_points)
{
    assert(p && cycles);
    pos_clear(p, ARMCTL_PATH_POS_SIN, n_sample_points);
    if (!axes) {
        p->err_arg = "axes";
        return ARMCTL_EINVAL;
    }
    for (const char *c = axes; *c; c++) {
        int i = axis_index(*c);
        if (i < 0 || p->sin_on[i]) {   /* unknown letter or repeated axis */
            p->err_arg = "axes";
            return ARMCTL_EINVAL;
        }
        p->sin_on[i] = 1;
    }
    if (!armctl_la_all_finite(cycles, 3)) {
        p->err_arg = "cycles";
        return ARMCTL_ENONFINITE;
    }
    for (int i = 0; i < 3; i++)
        p->sin_cycles[i] = 4.0 * (cycles[i] - 1.0) + 1.0;   /* abr_control's remapping */
    return pos_finish(p, "cycles");
}

int armctl_path_pos_ellipse(armctl_path_pos_profile *p, double horz_stretch,
                            const char *plane, int n_sample_points)
{
    assert(p);
    pos_clear(p, ARMCTL_PATH_POS_ELLIPSE, n_sample_points);
    if (!isfinite(horz_stretch)) {
        p->err_arg = "horz_stretch";
        return ARMCTL_ENONFINITE;
    }
    if (!plane || strlen(plane) != 2 || axis_index(plane[0]) < 0 || axis_index(plane[1]) < 0
        || plane[0] == plane[1]) {
        p->err_arg = "plane";
        return ARMCTL_EINVAL;
    }
    if (fabs(horz_stretch) > ARMCTL_PATH_MAX_STRETCH) {
        p->err_arg = "horz_stretch";
        return ARMCTL_ERANGE;
    }
    p->horz_stretch = horz_stretch;
    p->plane[0] = axis_index(plane[0]);
    p->plane[1] = axis_index(plane[1]);
    return pos_finish(p, "horz_stretch");
}

int armctl_path_pos_points(armctl_path_pos_profile *p, const double times[],
                           const double points[], int m, int n_sample_points)
{
    assert(p);
    pos_clear(p, ARMCTL_PATH_POS_POINTS, n_sample_points);
    if (m < 2 || !times) {
        p->err_arg = "x";
        return ARMCTL_EINVAL;
    }
    if (!points) {
        p->err_arg = "y";
        return ARMCTL_EINVAL;
    }
    if (!armctl_la_all_finite(times, m)) {
        p->err_arg = "x";
        return ARMCTL_ENONFINITE;
    }
    if (!armctl_la_all_finite(points, 3 * m)) {
        p->err_arg = "y";
        return ARMCTL_ENONFINITE;
    }
    for (int i = 0; i < 3 * m; i++)
        if (fabs(points[i]) > ARMCTL_PATH_MAX_SHAPE) {
            p->err_arg = "y";
            return ARMCTL_ERANGE;
        }
    for (int i = 1; i < m; i++)
        if (!(times[i] > times[i - 1])) {
            p->err_arg = "x";
            return ARMCTL_EINVAL;
        }
    if (times[0] > ARMCTL_PATH_PROFILE_TOL || times[m - 1] < 1.0 - ARMCTL_PATH_PROFILE_TOL) {
        p->err_arg = "x";   /* the times must cover [0, 1] */
        return ARMCTL_EINVAL;
    }
    p->times = times;
    p->points = points;
    p->n_points = m;
    return pos_finish(p, "y");
}

int armctl_path_pos_user(armctl_path_pos_profile *p, armctl_path_step_fn step,
                         void *user, int n_sample_points)
{
    assert(p);
    pos_clear(p, ARMCTL_PATH_POS_USER, n_sample_points);
    if (!step) {
        p->err_arg = "step";
        return ARMCTL_EINVAL;
    }
    p->step = step;
    p->user = user;
    return pos_finish(p, "step");
}

int armctl_path_pos_step(const armctl_path_pos_profile *p, double t, double out[3])
{
    assert(p && out);
    if (isnan(t))
        return ARMCTL_ENONFINITE;
    if (t < 0.0 || t > 1.0)
        return ARMCTL_EINVAL;
    int rc = pos_eval(p, t, out);
    if (rc)
        return rc;
    return armctl_la_all_finite(out, 3) ? ARMCTL_OK : ARMCTL_ENONFINITE;
}

/* ---- velocity profiles --------------------------------------------------- */

static int vel_common(armctl_path_vel_profile *v, int kind, double dt, double a)
{
    memset(v, 0, sizeof *v);
    v->kind = kind;
    v->err_arg = NULL;
    if (!isfinite(dt)) {
        v->err_arg = "dt";
        return ARMCTL_ENONFINITE;
    }
    if (!(dt > 0.0)) {
        v->err_arg = "dt";
        return ARMCTL_EINVAL;
    }
    if (!isfinite(a)) {
        v->err_arg = "acceleration";
        return ARMCTL_ENONFINITE;
    }
    if (!(a > 0.0)) {
        v->err_arg = "acceleration";
        return ARMCTL_EINVAL;
    }
    if (a < ARMCTL_PATH_MIN_ACCELERATION || a > ARMCTL_PATH_MAX_ACCELERATION) {
        v->err_arg = "acceleration";   /* path.h: the bounds that keep planning finite */
        return ARMCTL_ERANGE;
    }
    v->dt = dt;
    v->acceleration = a;
    return ARMCTL_OK;
}

int armctl_path_vel_linear(armctl_path_vel_profile *v, double dt, double acceleration)
{
    assert(v);
    int rc = vel_common(v, ARMCTL_PATH_VEL_LINEAR, dt, acceleration);
    if (rc)
        return rc;
    v->shape_mean = 0.5;
    return ARMCTL_OK;
}

int armctl_path_vel_gaussian(armctl_path_vel_profile *v, double dt, double acceleration,
                             double n_sigma)
{
    assert(v);
    int rc = vel_common(v, ARMCTL_PATH_VEL_GAUSSIAN, dt, acceleration);
    if (rc)
        return rc;
    if (!isfinite(n_sigma)) {
        v->err_arg = "n_sigma";
        return ARMCTL_ENONFINITE;
    }
    /* Below ~1e-3 the constants lose digits (the shape is then the
     * parabola tau (2 - tau) anyway); above ~37 e^(n^2/2) overflows in the
     * shape and e^(-n^2/2) underflows. */
    if (!(n_sigma >= ARMCTL_PATH_MIN_N_SIGMA && n_sigma <= ARMCTL_PATH_MAX_N_SIGMA)) {
        v->err_arg = "n_sigma";
        return ARMCTL_EINVAL;
    }
    v->n_sigma = n_sigma;
    v->g_h = 0.5 * n_sigma * n_sigma;
    v->g_eh = exp(-v->g_h);
    v->g_den = -expm1(-v->g_h);
    v->g_erfc = erfc(n_sigma / PATH_SQRT2);
    v->g_k = sqrt(ARMCTL_PI / 2.0) / n_sigma;
    v->shape_mean = armctl_path_vel_shape_integral(v, 1.0);
    return ARMCTL_OK;
}

static double clamp01(double x)
{
    return x < 0.0 ? 0.0 : x > 1.0 ? 1.0 : x;
}

double armctl_path_vel_shape(const armctl_path_vel_profile *v, double tau)
{
    assert(v);
    tau = clamp01(tau);
    if (v->kind == ARMCTL_PATH_VEL_LINEAR)
        return tau;
    /* (e^(-h (tau-1)^2) - e^(-h)) / (1 - e^(-h)), h = n^2/2, written with
     * expm1 so that it stays accurate for small n:
     * numerator = e^(-h) expm1(h tau (2 - tau)), denominator = -expm1(-h). */
    return v->g_eh * expm1(v->g_h * tau * (2.0 - tau)) / v->g_den;
}

/* 8-point Gauss-Legendre nodes and weights on [-1, 1] (positive half). */
static const double GL_X[4] = { 0.18343464249564980494, 0.52553240991632898582,
                                0.79666647741362673959, 0.96028985649753623168 };
static const double GL_W[4] = { 0.36268378337836198297, 0.31370664587788728734,
                                0.22238103445337447054, 0.10122853629037625915 };

double armctl_path_vel_shape_integral(const armctl_path_vel_profile *v, double tau)
{
    assert(v);
    tau = clamp01(tau);
    if (v->kind == ARMCTL_PATH_VEL_LINEAR)
        return 0.5 * tau * tau;
    /* g's numerator is e^(-h) expm1(h u (2 - u)), so the integral is
     *   [int_{1-tau}^1 e^(-h w^2) dw - e^(-h) tau] / den,
     *   int_{1-tau}^1 e^(-h w^2) dw = sqrt(pi/2)/n (erfc(n(1-tau)/sqrt2) - erfc(n/sqrt2)).
     * erfc keeps its relative precision where both terms are tiny (erf's
     * 1 - 1 lost everything there: negative values near tau = 0 for
     * n_sigma ~ 10, issue 16). The subtraction of e^(-h) tau still cancels
     * where h tau is small (the integrand is then ~ e^(-h) h u (2 - u)): there
     * 8-point Gauss-Legendre on the non-negative expm1 form is exact to
     * rounding (x = h u (2 - u) <= 2 h tau <= 1: a polynomial-like integrand,
     * the degree-16 remainder ~ 1/16! relative). */
    if (v->g_h * tau <= 0.5) {
        double half = 0.5 * tau, sum = 0.0;
        for (int i = 0; i < 4; i++)
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                double u = half * (1.0 + sgn * GL_X[i]);
                sum += GL_W[i] * expm1(v->g_h * u * (2.0 - u));
            }
        return v->g_eh * half * sum / v->g_den;
    }
    double gauss = v->g_k * (erfc(v->n_sigma * (1.0 - tau) / PATH_SQRT2) - v->g_erfc);
    double r = (gauss - v->g_eh * tau) / v->g_den;
    return r > 0.0 ? r : 0.0;   /* (h tau > 1/2: r is well above rounding) */
}

double armctl_path_vel_ramp_time(const armctl_path_vel_profile *v, double v0, double v1)
{
    assert(v);
    return fabs(v1 - v0) / v->acceleration;
}

double armctl_path_vel_ramp_distance(const armctl_path_vel_profile *v, double v0, double v1)
{
    assert(v);
    double lo = v0 < v1 ? v0 : v1;
    return armctl_path_vel_ramp_time(v, v0, v1) * (lo + fabs(v1 - v0) * v->shape_mean);
}

int armctl_path_vel_ramp(const armctl_path_vel_profile *v, double v0, double v1,
                         double out[], size_t cap, int *n)
{
    assert(v && n && (out || cap == 0));
    *n = 0;
    if (!isfinite(v0) || !isfinite(v1))
        return ARMCTL_ENONFINITE;
    if (v0 < 0.0 || v1 < 0.0)
        return ARMCTL_EINVAL;
    /* n = int(T/dt) as abr_control; the 1e-9 guards T/dt = 999.9999999999 */
    double steps = armctl_path_vel_ramp_time(v, v0, v1) / v->dt;
    if (steps + 1e-9 >= 2147483647.0)
        return ARMCTL_ESIZE;
    int count = (int)floor(steps + 1e-9);
    *n = count;
    for (int k = 0; k < count && (size_t)k < cap; k++) {
        double tau = count == 1 ? 1.0 : (double)k / (double)(count - 1);
        out[k] = v1 >= v0 ? v0 + (v1 - v0) * armctl_path_vel_shape(v, tau)
                          : v1 + (v0 - v1) * armctl_path_vel_shape(v, 1.0 - tau);
    }
    return ARMCTL_OK;
}
