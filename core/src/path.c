/* armctl path planner: abr_control's PathPlanner as a closed-form,
 * allocation-free plan that is sampled on demand.
 *
 * Planning (armctl_path_generate) does three things:
 *   1. warps the shape onto the start -> target line: R rotates (1,1,1)/sqrt3
 *      onto the unit direction n and the shape is scaled by dist/sqrt3. R is
 *      Rodrigues' formula, except near n = -(1,1,1)/sqrt3 (where that formula
 *      divides by 1 + c -> 0): there R = R_rod(-a -> n) * R_pi, a rotation by
 *      pi about an axis perpendicular to a followed by a well-conditioned
 *      Rodrigues rotation;
 *   2. samples the warped shape at n_sample_points into the caller's table
 *      with the cumulative arc length (positions between samples are linear
 *      in arc length, as abr_control's interpolators);
 *   3. solves the speed schedule: ramp up v0 -> vc, cruise at vc, ramp down
 *      vc -> v1, where the ramps take |dv|/a and cover T (v_low + dv I)
 *      (I = integral of the shape). The cruise speed is the largest vc <= max
 *      with d_up(vc) + d_down(vc) <= L, from the quadratic
 *      2I vc^2 + (1-2I)(v0+v1) vc + (I-1)(v0^2+v1^2) - a L = 0.
 *      An angular limit lowers max first: the slerp angle is theta s / L,
 *      so omega = (theta / L) v and vc <= wmax L / theta bounds |omega| by
 *      wmax over the whole path (the speed never exceeds vc).
 * Sampling at time t evaluates the schedule in closed form (arc length s(t),
 * speed v(t)), finds the polyline segment containing s by bisection, and
 * SLERPs the orientation by f = s/L. Rows sit at k dt, except the last,
 * which is at the schedule's end time exactly and is the target exactly.
 * Trade-off: a row costs a bisection and a slerp (no precomputed rows), in
 * exchange for sampling at any t and memory of 4 doubles per shape sample. */
#include "armctl/path.h"
#include "armctl/la.h"
#include "armctl/rot.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* R (row-major 3x3) = rotation taking unit a onto unit b, Rodrigues' form
 * I + [v]x + [v]x^2 / (1 + c), v = a x b, c = a.b; requires 1 + c well above 0. */
static void rodrigues(const double a[3], const double b[3], double R[9])
{
    double v[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0] };
    double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    double k = 1.0 / (1.0 + c);
    double vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    assert(1.0 + c > 1e-3);
    /* [v]x^2 = v v^T - |v|^2 I */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = (i == j ? 1.0 - k * vv : 0.0) + k * v[i] * v[j];
    R[1] -= v[2]; R[2] += v[1];
    R[3] += v[2]; R[5] -= v[0];
    R[6] -= v[1]; R[7] += v[0];
}

/* R aligning a = (1,1,1)/sqrt3 onto unit n, defined for every n. */
static void align_rot(const double n[3], double R[9])
{
    const double s3 = 1.0 / sqrt(3.0);
    const double a[3] = { s3, s3, s3 };
    double c = s3 * (n[0] + n[1] + n[2]);
    if (1.0 + c >= 1e-2) {
        rodrigues(a, n, R);
        return;
    }
    /* n is near -a: rotate by pi about u = (1,-1,0)/sqrt2 (u.a = 0, so a ->
     * -a), P = 2 u u^T - I, then -a -> n by Rodrigues with c' = -c ~ 1. */
    const double P[9] = { 0.0, -1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0 };
    const double na[3] = { -s3, -s3, -s3 };
    double Q[9];
    rodrigues(na, n, Q);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = Q[3 * i] * P[j] + Q[3 * i + 1] * P[3 + j] + Q[3 * i + 2] * P[6 + j];
}

size_t armctl_path_worksize(const armctl_path_pos_profile *pos)
{
    assert(pos);
    return pos->n_sample_points < 2 ? 0 : (size_t)pos->n_sample_points * 4 * sizeof(double);
}

int armctl_path_init(armctl_path *p, const armctl_path_pos_profile *pos,
                     const armctl_path_vel_profile *vel, const char *axes,
                     void *mem, size_t size)
{
    assert(p && pos && vel);
    memset(p, 0, sizeof *p);
    p->pos = *pos;
    p->vel = *vel;
    p->err_arg = NULL;
    int id = armctl_rot_axes_from_string(axes ? axes : "rxyz");
    if (id < 0) {
        p->err_arg = "axes";
        return ARMCTL_EINVAL;
    }
    p->axes = id;
    if (pos->n_sample_points < 2) {
        p->err_arg = "n_sample_points";
        return ARMCTL_EINVAL;
    }
    if (!(vel->dt > 0.0) || !(vel->acceleration > 0.0)) {
        p->err_arg = "vel_profile";
        return ARMCTL_EINVAL;
    }
    if (!mem || size < armctl_path_worksize(pos)) {
        p->err_arg = "mem";
        return ARMCTL_ESIZE;
    }
    assert((uintptr_t)mem % sizeof(double) == 0);
    p->table = mem;
    p->n_pts = pos->n_sample_points;
    return ARMCTL_OK;
}

void armctl_path_request_default(armctl_path_request *r)
{
    assert(r);
    memset(r, 0, sizeof *r);
    r->max_velocity = 1.0;
    r->orientation = ARMCTL_PATH_ORIENT_NONE;   /* orientations all zero (Euler 0) */
}

/* Read one orientation of the request into a unit quaternion. */
static int read_orient(const armctl_path *p, int kind, const double in[4], double q[4])
{
    if (kind == ARMCTL_PATH_ORIENT_EULER) {
        if (!armctl_la_all_finite(in, 3))
            return ARMCTL_ENONFINITE;
        return armctl_rot_euler_to_quat(in, p->axes, q) < 0 ? ARMCTL_EINVAL : ARMCTL_OK;
    }
    if (!armctl_la_all_finite(in, 4))
        return ARMCTL_ENONFINITE;
    double nq = sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2] + in[3] * in[3]);
    if (fabs(nq - 1.0) > 1e-6)
        return ARMCTL_EINVAL;
    for (int i = 0; i < 4; i++)
        q[i] = in[i] / nq;
    return ARMCTL_OK;
}

/* p is the plan under construction (a copy), so failing changes nothing the caller holds. */
static int fail(armctl_path *p, const char *arg, int rc)
{
    p->err_arg = arg;
    return rc;
}

/* Speed checks shared by the three speeds. */
static int check_speed(armctl_path *p, const char *name, double v, double vmax)
{
    if (v < 0.0)
        return fail(p, name, ARMCTL_EINVAL);
    if (v > vmax)
        return fail(p, name, ARMCTL_ERANGE);
    return ARMCTL_OK;
}

/* The warped shape: point k of N is start + scale R step(k/(N-1)) (the last
 * exactly the target), cumulative arc length in *len. Written into tb
 * (N x 4: s, x, y, z) unless tb is NULL, so the plan can be checked before
 * the caller's table is touched. */
static int warp(const armctl_path *p, double *tb, double *len)
{
    const int N = p->n_pts;
    double d[3], R[9], sh[3], prev[3], cur[3], s = 0.0;
    for (int i = 0; i < 3; i++)
        d[i] = p->target[i] - p->start[i];
    const double dist = norm3(d);
    const double n[3] = { d[0] / dist, d[1] / dist, d[2] / dist }, scale = dist / sqrt(3.0);
    align_rot(n, R);
    memcpy(prev, p->start, sizeof prev);
    if (tb) {
        tb[0] = 0.0;
        memcpy(tb + 1, p->start, 3 * sizeof(double));
    }
    for (int k = 1; k < N; k++) {
        if (k == N - 1) {
            memcpy(cur, p->target, sizeof cur);   /* exact endpoint */
        } else {
            int rc = armctl_path_pos_step(&p->pos, (double)k / (double)(N - 1), sh);
            if (rc)
                return rc;   /* NaN/Inf, or a user step's own failure */
            for (int i = 0; i < 3; i++)
                if (fabs(sh[i]) > ARMCTL_PATH_MAX_SHAPE)
                    return ARMCTL_ERANGE;   /* path.h's bound: keeps the arc length finite */
            for (int i = 0; i < 3; i++)
                cur[i] = p->start[i] + scale * (R[3 * i] * sh[0] + R[3 * i + 1] * sh[1]
                                                + R[3 * i + 2] * sh[2]);
        }
        const double seg[3] = { cur[0] - prev[0], cur[1] - prev[1], cur[2] - prev[2] };
        s += norm3(seg);
        if (tb) {
            tb[4 * k] = s;
            memcpy(tb + 4 * k + 1, cur, sizeof cur);
        }
        memcpy(prev, cur, sizeof prev);
    }
    *len = s;
    return ARMCTL_OK;
}

/* Every |v[i]| <= bound. */
static int all_within(const double *v, int n, double bound)
{
    for (int i = 0; i < n; i++)
        if (!(fabs(v[i]) <= bound))
            return 0;
    return 1;
}

/* The request's numbers: finite, within path.h's bounds, speeds within
 * their ranges, known flags. */
static int validate(armctl_path *p, const armctl_path_request *req)
{
    int rc;
    if (!armctl_la_all_finite(req->start_position, 3))
        return fail(p, "start_position", ARMCTL_ENONFINITE);
    if (!armctl_la_all_finite(req->target_position, 3))
        return fail(p, "target_position", ARMCTL_ENONFINITE);
    if (!isfinite(req->max_velocity))
        return fail(p, "max_velocity", ARMCTL_ENONFINITE);
    if (!isfinite(req->start_velocity))
        return fail(p, "start_velocity", ARMCTL_ENONFINITE);
    if (!isfinite(req->target_velocity))
        return fail(p, "target_velocity", ARMCTL_ENONFINITE);
    if (!isfinite(req->max_angular_velocity))
        return fail(p, "max_angular_velocity", ARMCTL_ENONFINITE);
    if (!all_within(req->start_position, 3, ARMCTL_PATH_MAX_POSITION))
        return fail(p, "start_position", ARMCTL_ERANGE);
    if (!all_within(req->target_position, 3, ARMCTL_PATH_MAX_POSITION))
        return fail(p, "target_position", ARMCTL_ERANGE);
    if (!(req->max_velocity > 0.0))
        return fail(p, "max_velocity", ARMCTL_EINVAL);
    if (req->max_velocity > ARMCTL_PATH_MAX_SPEED)
        return fail(p, "max_velocity", ARMCTL_ERANGE);
    if (req->max_angular_velocity < 0.0)
        return fail(p, "max_angular_velocity", ARMCTL_EINVAL);
    if (req->max_angular_velocity > ARMCTL_PATH_MAX_SPEED)
        return fail(p, "max_angular_velocity", ARMCTL_ERANGE);
    if ((rc = check_speed(p, "start_velocity", req->start_velocity, req->max_velocity)))
        return rc;
    if ((rc = check_speed(p, "target_velocity", req->target_velocity, req->max_velocity)))
        return rc;
    if (req->flags & ~ARMCTL_PATH_ANGVEL_EULER_RATES)
        return fail(p, "flags", ARMCTL_EINVAL);
    p->flags = req->flags;
    return ARMCTL_OK;
}

/* The two orientations as unit quaternions on the short arc, and the turn
 * between them (angle theta about a fixed world axis). */
static int orientations(armctl_path *p, const armctl_path_request *req)
{
    int rc;
    p->has_orient = 0;
    p->theta = 0.0;
    if (req->orientation == ARMCTL_PATH_ORIENT_NONE)
        return ARMCTL_OK;
    if (req->orientation != ARMCTL_PATH_ORIENT_EULER && req->orientation != ARMCTL_PATH_ORIENT_QUAT)
        return fail(p, "orientation", ARMCTL_EINVAL);
    if ((rc = read_orient(p, req->orientation, req->start_orientation, p->q0)))
        return fail(p, "start_orientation", rc);
    if ((rc = read_orient(p, req->orientation, req->target_orientation, p->q1)))
        return fail(p, "target_orientation", rc);
    /* relative rotation in the world frame, q1 = q_rel (x) q0, on the short arc */
    double c0[4], qr[4];
    armctl_rot_quat_conj(p->q0, c0);
    armctl_rot_quat_mul(p->q1, c0, qr);
    if (qr[0] < 0.0)
        for (int i = 0; i < 4; i++) {
            qr[i] = -qr[i];
            p->q1[i] = -p->q1[i];
        }
    double sn = norm3(qr + 1);
    p->theta = 2.0 * atan2(sn, qr[0]);
    assert(p->theta >= 0.0 && p->theta <= ARMCTL_PI);   /* qr[0] >= 0: the short arc */
    if (sn > 0.0) {
        for (int i = 0; i < 3; i++)
            p->axis[i] = qr[1 + i] / sn;
    } else {
        p->axis[0] = 1.0;
        p->axis[1] = p->axis[2] = 0.0;
    }
    p->has_orient = 1;
    return ARMCTL_OK;
}

/* Start, target and the schedule's length p->D: the warped shape's arc
 * length, or theta for a pure re-orientation (the table itself is written
 * once the whole plan is valid). */
static int shape_length(armctl_path *p, const armctl_path_request *req)
{
    int rc;
    double d[3];
    for (int i = 0; i < 3; i++)
        d[i] = req->target_position[i] - req->start_position[i];
    double dist = norm3(d);
    if (!isfinite(dist))
        return fail(p, "target_position", ARMCTL_ENONFINITE);
    memcpy(p->start, req->start_position, sizeof p->start);
    memcpy(p->target, req->target_position, sizeof p->target);
    if (dist < ARMCTL_PATH_MIN_DISTANCE) {
        if (!p->has_orient || p->theta < ARMCTL_PATH_MIN_ANGLE)
            return fail(p, "target_position", ARMCTL_EINVAL);   /* nothing to do */
        p->pure_rot = 1;
        p->D = p->theta;
        memcpy(p->target, p->start, sizeof p->target);
        return ARMCTL_OK;
    }
    p->pure_rot = 0;
    if ((rc = warp(p, NULL, &p->D)))
        return fail(p, "pos_profile", rc);
    return ARMCTL_OK;
}

/* The speed schedule over p->D: cruise speed (lowered by an angular limit
 * that binds), ramp times and distances, row count. */
static int solve_schedule(armctl_path *p, const armctl_path_request *req)
{
    int rc;
    const armctl_path_vel_profile *vp = &p->vel;
    double a = vp->acceleration, I = vp->shape_mean, L = p->D;
    double v0 = req->start_velocity, v1 = req->target_velocity, vmax = req->max_velocity;
    const char *vmax_arg = "max_velocity";   /* the limit that set vmax (v_eff) */
    if (req->max_angular_velocity > 0.0 && p->has_orient && p->theta > 0.0) {
        /* omega = (theta / L) v on a position path; a pure re-orientation's
         * schedule is already in rad/s. Left alone unless it binds, so a
         * non-binding limit gives the very same plan. */
        double w = req->max_angular_velocity;
        double vw = p->pure_rot ? w : w * (L / p->theta);
        if (vw < vmax) {
            vmax = vw;
            vmax_arg = "max_angular_velocity";
        }
        if (!(vmax > 0.0))   /* w L / theta underflowed */
            return fail(p, "max_angular_velocity", ARMCTL_ERANGE);
        if ((rc = check_speed(p, "start_velocity", v0, vmax)))
            return rc;
        if ((rc = check_speed(p, "target_velocity", v1, vmax)))
            return rc;
    }
    double vlow = v0 > v1 ? v0 : v1;   /* the cruise can't be below either end speed */
    double dmin = armctl_path_vel_ramp_distance(vp, v0, vlow) + armctl_path_vel_ramp_distance(vp, vlow, v1);
    if (dmin > L * (1.0 + 1e-12))
        return fail(p, v0 > v1 ? "start_velocity" : "target_velocity", ARMCTL_ERANGE);
    double A = 2.0 * I, B = (1.0 - 2.0 * I) * (v0 + v1);
    double C = (I - 1.0) * (v0 * v0 + v1 * v1) - a * L;
    double disc = B * B - 4.0 * A * C;
    double vc = (-B + sqrt(disc > 0.0 ? disc : 0.0)) / (2.0 * A);
    if (!(vc >= vlow))
        vc = vlow;   /* rounding when d_min == L */
    if (vc > vmax)
        vc = vmax;
    assert(vc >= vlow && vc <= vmax);   /* v0, v1 <= vmax was checked above */
    if (!(vc > 0.0))   /* only when a * L underflows (a denormal acceleration) */
        return fail(p, "vel_profile", ARMCTL_ERANGE);
    p->v0 = v0;
    p->v1 = v1;
    p->vc = vc;
    p->T_up = armctl_path_vel_ramp_time(vp, v0, vc);
    p->T_down = armctl_path_vel_ramp_time(vp, vc, v1);
    p->d_up = armctl_path_vel_ramp_distance(vp, v0, vc);
    double d_down = armctl_path_vel_ramp_distance(vp, vc, v1);
    p->d_c = L - p->d_up - d_down;
    if (p->d_c < 0.0)
        p->d_c = 0.0;   /* rounding: the ramps alone cover L */
    p->T_c = p->d_c / vc;
    p->T_total = p->T_up + p->T_c + p->T_down;
    double steps = p->T_total / vp->dt;
    if (!(steps < 2147483000.0))
        return fail(p, vmax_arg, ARMCTL_ESIZE);   /* more rows than an int counts */
    p->K = (int)ceil(steps - 1e-9);
    if (p->K < 1)
        p->K = 1;
    return ARMCTL_OK;
}

/* Validate req and solve the plan into p (a copy of the caller's plan)
 * without writing the shape table; p->err_arg names the bad field. */
static int plan(armctl_path *p, const armctl_path_request *req)
{
    int rc;
    p->err_arg = NULL;
    if ((rc = validate(p, req)) || (rc = orientations(p, req)) || (rc = shape_length(p, req))
        || (rc = solve_schedule(p, req)))
        return rc;
    p->k = 0;
    p->seg = 0;
    p->planned = 1;
    return ARMCTL_OK;
}

int armctl_path_generate(armctl_path *p, const armctl_path_request *req)
{
    assert(p && req && p->table);
    armctl_path n = *p;   /* built aside: bad input leaves the caller's plan as it was */
    int rc = plan(&n, req);
    if (rc) {
        p->err_arg = n.err_arg;
        return rc;
    }
    if (!n.pure_rot) {
        double len;
        rc = warp(&n, n.table, &len);
        if (rc || len != n.D) {
            /* same computation as in plan(), so only a user step that is not
             * a pure function of t gets here; the table is overwritten now */
            p->planned = 0;
            p->err_arg = "pos_profile";
            return rc ? rc : ARMCTL_EINVAL;
        }
    }
    *p = n;
    return ARMCTL_OK;
}

int armctl_path_plan_rows(armctl_path *p, const armctl_path_request *req, int *n_rows)
{
    assert(p && req && n_rows && p->table);
    armctl_path n = *p;   /* plan() writes no table: p is left as it was */
    int rc = plan(&n, req);
    if (rc) {
        p->err_arg = n.err_arg;
        return rc;
    }
    *n_rows = n.K + 1;
    return ARMCTL_OK;
}

/* Arc length s and speed v at time t of the schedule. */
static void schedule(const armctl_path *p, double t, double *s, double *v)
{
    const armctl_path_vel_profile *vp = &p->vel;
    double t1 = p->T_up, t2 = p->T_up + p->T_c;
    if (t <= 0.0) {
        *s = 0.0;
        *v = p->v0;
    } else if (t < t1) {
        double tau = t / p->T_up, dv = p->vc - p->v0;
        *v = p->v0 + dv * armctl_path_vel_shape(vp, tau);
        *s = p->T_up * (p->v0 * tau + dv * armctl_path_vel_shape_integral(vp, tau));
    } else if (t < t2) {
        *v = p->vc;
        *s = p->d_up + p->vc * (t - t1);
    } else if (t < p->T_total) {
        /* mirror of a rising ramp v1 -> vc: v = v1 + dv g(1 - tau) */
        double tau = (t - t2) / p->T_down, dv = p->vc - p->v1;
        *v = p->v1 + dv * armctl_path_vel_shape(vp, 1.0 - tau);
        *s = p->d_up + p->d_c + p->T_down * (p->v1 * tau + dv * (vp->shape_mean
                                           - armctl_path_vel_shape_integral(vp, 1.0 - tau)));
    } else {
        *s = p->D;
        *v = p->v1;
    }
    if (*s > p->D)
        *s = p->D;
}

/* Position at arc length s and the unit tangent of its polyline segment.
 * *hint (may be NULL) is a segment index to start from: streaming passes
 * the previous row's segment, so a row costs O(1) instead of a bisection. */
static void curve(const armctl_path *p, double s, double pos[3], double tan[3], int *hint)
{
    const double *tb = p->table;
    int lo = 0, hi = p->n_pts - 1;
    if (hint && *hint >= 0 && *hint < hi && tb[4 * *hint] <= s) {
        lo = *hint;   /* walk forward from the hint while the next sample is <= s */
        while (lo + 1 < hi && tb[4 * (lo + 1)] <= s)
            lo++;
    } else {
        while (hi - lo > 1) {   /* tb[lo].s <= s, and s < tb[hi].s unless hi is last */
            assert(tb[4 * lo] <= s && (s < tb[4 * hi] || hi == p->n_pts - 1));
            int mid = (lo + hi) / 2;
            if (tb[4 * mid] <= s)
                lo = mid;
            else
                hi = mid;
        }
    }
    if (hint)
        *hint = lo;
    while (lo > 0 && !(tb[4 * (lo + 1)] > tb[4 * lo]))
        lo--;   /* zero-length segments at the end: use the last real one */
    const double *a = tb + 4 * lo, *b = a + 4;
    double len = b[0] - a[0];
    if (s >= p->D) {
        memcpy(pos, p->target, 3 * sizeof(double));   /* exactly the target */
    } else {
        double w = len > 0.0 ? (s - a[0]) / len : 0.0;
        for (int i = 0; i < 3; i++)
            pos[i] = a[1 + i] + w * (b[1 + i] - a[1 + i]);
    }
    for (int i = 0; i < 3; i++)
        tan[i] = len > 0.0 ? (b[1 + i] - a[1 + i]) / len : 0.0;
}

/* armctl_path_sample with a segment hint (NULL: bisection). */
static int sample_hint(const armctl_path *p, double t, double row[], int *hint)
{
    assert(p && row);
    if (!p->planned)
        return ARMCTL_ESTATE;
    if (isnan(t))
        return ARMCTL_ENONFINITE;
    if (t > p->T_total)
        t = p->T_total;
    double s, v, tan[3];
    schedule(p, t, &s, &v);
    if (p->pure_rot) {
        memcpy(row, p->start, 3 * sizeof(double));
        row[3] = row[4] = row[5] = 0.0;
    } else {
        curve(p, s, row, tan, hint);
        for (int i = 0; i < 3; i++)
            row[3 + i] = v * tan[i];
    }
    if (!p->has_orient)
        return ARMCTL_OK;
    /* orientation: slerp by the fraction of the schedule length covered */
    double f = s / p->D, q[4], fdot = v / p->D;
    if (f > 1.0)
        f = 1.0;
    int rc = armctl_rot_slerp(p->q0, p->q1, f, q);
    if (!rc)
        rc = armctl_rot_quat_to_euler(q, p->axes, row + 6);
    if (rc)
        return rc;
    if (!(p->flags & ARMCTL_PATH_ANGVEL_EULER_RATES)) {
        for (int i = 0; i < 3; i++)
            row[9 + i] = p->axis[i] * p->theta * fdot;   /* slerp turns at a constant axis */
        return ARMCTL_OK;
    }
    /* Euler-angle rates d(e)/dt = d(e)/df * df/dt by a central difference in f */
    const double h = 1e-6;
    double fa = f - h < 0.0 ? 0.0 : f - h, fb = f + h > 1.0 ? 1.0 : f + h, ea[3], eb[3], qa[4], qb[4];
    if ((rc = armctl_rot_slerp(p->q0, p->q1, fa, qa)) || (rc = armctl_rot_slerp(p->q0, p->q1, fb, qb))
        || (rc = armctl_rot_quat_to_euler(qa, p->axes, ea))
        || (rc = armctl_rot_quat_to_euler(qb, p->axes, eb)))
        return rc;
    for (int i = 0; i < 3; i++)
        row[9 + i] = p->theta > 0.0 ? armctl_rot_wrap_angle(eb[i] - ea[i]) / (fb - fa) * fdot : 0.0;
    return ARMCTL_OK;
}

int armctl_path_sample(const armctl_path *p, double t, double row[])
{
    return sample_hint(p, t, row, NULL);
}

int armctl_path_sample_quat(const armctl_path *p, double t, double q[4])
{
    assert(p && q);
    if (!p->planned || !p->has_orient)
        return ARMCTL_ESTATE;
    if (isnan(t))
        return ARMCTL_ENONFINITE;
    double s, v;
    schedule(p, t > p->T_total ? p->T_total : t, &s, &v);
    double f = s / p->D;
    return armctl_rot_slerp(p->q0, p->q1, f > 1.0 ? 1.0 : f, q);
}

int armctl_path_row_len(const armctl_path *p)
{
    assert(p);
    return p->has_orient ? 12 : 6;
}

int armctl_path_n_timesteps(const armctl_path *p)
{
    assert(p);
    return p->planned ? p->K + 1 : 0;
}

double armctl_path_time_to_converge(const armctl_path *p)
{
    assert(p);
    return p->planned ? p->T_total : 0.0;
}

double armctl_path_row_time(const armctl_path *p, int k)
{
    assert(p);
    if (k <= 0)
        return 0.0;
    return k >= p->K ? p->T_total : (double)k * p->vel.dt;
}

int armctl_path_write_times(const armctl_path *p, double out[], size_t n)
{
    assert(p);
    if (!p->planned)
        return ARMCTL_ESTATE;
    if (n < (size_t)p->K + 1)
        return ARMCTL_ESIZE;
    assert(out);
    for (int k = 0; k <= p->K; k++)
        out[k] = armctl_path_row_time(p, k);
    return ARMCTL_OK;
}

double armctl_path_cruise_velocity(const armctl_path *p)
{
    assert(p);
    return p->planned ? p->vc : 0.0;
}

int armctl_path_next(armctl_path *p, double row[])
{
    assert(p && row);
    if (!p->planned)
        return ARMCTL_ESTATE;
    if (p->k == 0)
        p->seg = 0;
    int rc = sample_hint(p, armctl_path_row_time(p, p->k), row, &p->seg);
    if (p->k < p->K)
        p->k++;
    return rc;
}

void armctl_path_reset(armctl_path *p)
{
    assert(p);
    p->k = 0;
    p->seg = 0;
}

int armctl_path_write(const armctl_path *p, double out[], size_t n_rows)
{
    assert(p);
    if (!p->planned)
        return ARMCTL_ESTATE;
    if (n_rows < (size_t)p->K + 1)
        return ARMCTL_ESIZE;
    assert(out);
    int len = armctl_path_row_len(p), seg = 0;
    for (int k = 0; k <= p->K; k++) {
        int rc = sample_hint(p, armctl_path_row_time(p, k), out + (size_t)k * len, &seg);
        if (rc)
            return rc;
    }
    return ARMCTL_OK;
}

const char *armctl_path_err_arg(const armctl_path *p) { return p->err_arg; }
const char *armctl_path_pos_err_arg(const armctl_path_pos_profile *p) { return p->err_arg; }
const char *armctl_path_vel_err_arg(const armctl_path_vel_profile *v) { return v->err_arg; }
size_t armctl_path_sizeof(void) { return sizeof(armctl_path); }
size_t armctl_path_pos_profile_sizeof(void) { return sizeof(armctl_path_pos_profile); }
size_t armctl_path_vel_profile_sizeof(void) { return sizeof(armctl_path_vel_profile); }
size_t armctl_path_request_sizeof(void) { return sizeof(armctl_path_request); }
