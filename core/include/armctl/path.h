/* armctl_path: velocity-limited reaching paths (abr_control's PathPlanner),
 * streamed into caller-owned memory.
 *
 * A path is a position profile (the shape, step(t): [0,1] -> R^3 with
 * step(0) = 0 and step(1) = 1) warped onto the start -> target line, walked
 * at a speed schedule built from a velocity profile (ramp up, cruise, ramp
 * down), with the orientation SLERPed in proportion to the arc length
 * covered. Differences from abr_control, on purpose:
 *   - the speed schedule is a closed-form function of time, so the path can
 *     be sampled at any t (armctl_path_sample) and the last row is exactly
 *     the target at exactly the target speed (no int() truncation miss);
 *   - the highest reachable cruise speed of a short path is solved for in
 *     closed form (not searched in 0.1 m/s steps); armctl_path_cruise_velocity
 *     reports it;
 *   - the start/target alignment has no singularity at n = -(1,1,1)/sqrt(3);
 *   - velocity is the analytic path velocity (speed x unit tangent), angular
 *     velocity the true world-frame omega (Euler-angle rates on request:
 *     ARMCTL_PATH_ANGVEL_EULER_RATES);
 *   - a pure re-orientation (same position, different orientation) is a
 *     valid path: the schedule then runs over the rotation angle (rad) with
 *     max/start/target velocity read as angular speeds (rad/s);
 *   - an optional angular speed limit (max_angular_velocity, off by default):
 *     the slerp angle is linear in the arc length, so omega = (theta/L) v and
 *     a short move with a large turn would spin as fast as the position path
 *     is short (abr_control: 90 deg over 1 mm peaks at ~55 rad/s); the limit
 *     lowers the cruise speed to max_angular_velocity L / theta instead;
 *   - nothing is allocated: the warped shape is sampled into a caller table
 *     (armctl_path_worksize bytes) and rows are produced on demand.
 * Trade-off: the shape is the polyline through n_sample_points samples (as
 * abr_control's interpolators), so the tangent is piecewise constant; more
 * sample points give a smoother tangent at 32 bytes each. */
#ifndef ARMCTL_PATH_H
#define ARMCTL_PATH_H

#include <stddef.h>
#include "armctl/status.h"

/* ---- position profiles (core/src/path_profiles.c) ----------------------- */

enum {
    ARMCTL_PATH_POS_LINEAR = 0,
    ARMCTL_PATH_POS_SIN,
    ARMCTL_PATH_POS_ELLIPSE,
    ARMCTL_PATH_POS_POINTS,
    ARMCTL_PATH_POS_USER
};

/* Tolerance of the step(0) = [0,0,0], step(1) = [1,1,1] contract check. */
#define ARMCTL_PATH_PROFILE_TOL 1e-6

/* Bounds of every accepted value (issue 16): within them no intermediate of
 * planning or sampling can overflow (positions 1e6 m and a shape of 1e4 give
 * arc lengths below 1e21; times acceleration 1e6 that stays far from
 * DBL_MAX; speeds up to 1e4 over lengths down to ARMCTL_PATH_MIN_DISTANCE
 * keep omega below 1e14), and a value outside them is refused with
 * ARMCTL_ERANGE naming it, by the constructor or by armctl_path_generate.
 *   |position coordinate|                      <= ARMCTL_PATH_MAX_POSITION (m)
 *   max, start, target and max angular speed   <= ARMCTL_PATH_MAX_SPEED (m/s, rad/s)
 *   acceleration in [ARMCTL_PATH_MIN_ACCELERATION, ARMCTL_PATH_MAX_ACCELERATION]
 *   Gaussian n_sigma in [ARMCTL_PATH_MIN_N_SIGMA, ARMCTL_PATH_MAX_N_SIGMA]
 *   |shape value| (any axis, any t)           <= ARMCTL_PATH_MAX_SHAPE (points,
 *       user shapes; an ellipse's |horz_stretch| <= ARMCTL_PATH_MAX_STRETCH) */
#define ARMCTL_PATH_MAX_POSITION 1e6
#define ARMCTL_PATH_MAX_SPEED 1e4
#define ARMCTL_PATH_MIN_ACCELERATION 1e-6
#define ARMCTL_PATH_MAX_ACCELERATION 1e6
#define ARMCTL_PATH_MIN_N_SIGMA 1e-3
#define ARMCTL_PATH_MAX_N_SIGMA 30.0
#define ARMCTL_PATH_MAX_SHAPE 1e4
#define ARMCTL_PATH_MAX_STRETCH 1e3

/* User shape: write step(t) for t in [0, 1] into out and return 0, or
 * return a negative armctl status (any other non-zero value counts as
 * ARMCTL_EINVAL) to fail the call that evaluated it (constructor,
 * armctl_path_pos_step or armctl_path_generate) with that status; out is
 * then ignored (it is preset to NaN, so a step that returns 0 without
 * writing fails with ARMCTL_ENONFINITE). Must not allocate if the path is
 * used from a real-time loop (it is called while planning only). */
typedef int (*armctl_path_step_fn)(void *user, double t, double out[3]);

/* Plain data, filled by one of the armctl_path_pos_* constructors. */
typedef struct armctl_path_pos_profile {
    int kind;                   /* ARMCTL_PATH_POS_* */
    int n_sample_points;        /* samples of the shape used by the planner (>= 2) */
    int sin_on[3];              /* SinCurve: 1 where the axis follows the sine */
    double sin_cycles[3];       /* SinCurve: remapped cycles c' = 4(c - 1) + 1 */
    double horz_stretch;        /* Ellipse: b (negative bulges the other way) */
    int plane[2];               /* Ellipse: axis indices (0 x, 1 y, 2 z) of the plane */
    const double *times;        /* FromPoints: m increasing times (caller-owned) */
    const double *points;       /* FromPoints: m x 3 row-major points (caller-owned) */
    int n_points;               /* FromPoints: m */
    armctl_path_step_fn step;   /* user shape */
    void *user;                 /* user shape's context */
    const char *err_arg;        /* after a failed constructor: name of the bad argument */
} armctl_path_pos_profile;

/* step(t) = [t, t, t]. abr_control's default n_sample_points is 10. */
int armctl_path_pos_linear(armctl_path_pos_profile *p, int n_sample_points);
/* Sine along the listed axes (a subset of "xyz", e.g. "x" or "xz"): component
 * sin(c' t pi/2) with c' = 4(c - 1) + 1, otherwise t; cycles[3] is per axis
 * x, y, z and is not modified. Non-integer cycles break step(1) = 1 -> EINVAL. */
int armctl_path_pos_sin(armctl_path_pos_profile *p, const char *axes,
                        const double cycles[3], int n_sample_points);
/* Half ellipse in `plane` ("xy", "yz", "xz", ...) with horizontal stretch b;
 * the bulge from the straight line is b*sqrt(2) in shape units, i.e.
 * b*sqrt(2/3)*distance once warped. |b| <= ARMCTL_PATH_MAX_STRETCH, else ARMCTL_ERANGE. */
int armctl_path_pos_ellipse(armctl_path_pos_profile *p, double horz_stretch,
                            const char *plane, int n_sample_points);
/* Linear interpolation through m >= 2 points at strictly increasing times
 * covering [0, 1]; |point coordinates| <= ARMCTL_PATH_MAX_SHAPE (else
 * ARMCTL_ERANGE, "y"). The arrays are NOT copied: they stay owned by the
 * caller, must outlive p and every planner initialised from it, and must
 * not change while a planner may still generate from them (a change after
 * construction bypasses the checks above; armctl.path_planners.FromPoints
 * copies its inputs for that reason). */
int armctl_path_pos_points(armctl_path_pos_profile *p, const double times[] /* m */,
                           const double points[] /* m x 3 */, int m, int n_sample_points);
/* A user shape; its contract is checked here (step(0), step(1) within 1e-6);
 * a failing step's status is returned (err_arg "step"). */
int armctl_path_pos_user(armctl_path_pos_profile *p, armctl_path_step_fn step,
                         void *user, int n_sample_points);
/* Shape value at t in [0, 1]; ARMCTL_EINVAL outside, ARMCTL_ENONFINITE on NaN,
 * a user step's own failure status. */
int armctl_path_pos_step(const armctl_path_pos_profile *p, double t, double out[3]);

/* ---- velocity profiles (core/src/path_profiles.c) ----------------------- */

enum { ARMCTL_PATH_VEL_LINEAR = 0, ARMCTL_PATH_VEL_GAUSSIAN };

/* A ramp from v0 to v1 takes T = |v1 - v0| / acceleration, so `acceleration`
 * is the mean acceleration; the Linear ramp's is constant, the Gaussian's
 * peaks at n_sigma e^(-1/2) / (1 - e^(-n_sigma^2/2)) times it (1.840 a for
 * n_sigma = 3). Normalised shape g(tau), tau = t/T in [0, 1]:
 *   Linear    g = tau
 *   Gaussian  g = (e^(-n^2 (tau-1)^2 / 2) - e^(-n^2/2)) / (1 - e^(-n^2/2))
 * A rising ramp is v0 + (v1 - v0) g(tau); a falling ramp is the time mirror
 * of the rising one, v1 + (v0 - v1) g(1 - tau) (abr_control's reversed ramp). */
typedef struct armctl_path_vel_profile {
    int kind;             /* ARMCTL_PATH_VEL_* */
    double dt;            /* planning time step (s) */
    double acceleration;  /* mean ramp acceleration (m/s^2, or rad/s^2) */
    double n_sigma;       /* Gaussian width (abr_control default 3) */
    double shape_mean;    /* integral of g over [0, 1]: 1/2 Linear, 0.41009 Gaussian(3) */
    double g_h, g_eh, g_den, g_erfc, g_k; /* Gaussian constants: n^2/2, e^-h, 1 - e^-h,
                                             erfc(n/sqrt2), sqrt(pi/2)/n */
    const char *err_arg;  /* after a failed constructor: name of the bad argument */
} armctl_path_vel_profile;

/* dt > 0, acceleration > 0 (else ARMCTL_EINVAL, err_arg names it) and in
 * [ARMCTL_PATH_MIN_ACCELERATION, ARMCTL_PATH_MAX_ACCELERATION] (else
 * ARMCTL_ERANGE); the Gaussian's n_sigma must be in [ARMCTL_PATH_MIN_N_SIGMA,
 * ARMCTL_PATH_MAX_N_SIGMA] = [1e-3, 30] (else ARMCTL_EINVAL), over all of
 * which its shape integral is accurate (relative 1e-12) and non-negative. */
int armctl_path_vel_linear(armctl_path_vel_profile *v, double dt, double acceleration);
int armctl_path_vel_gaussian(armctl_path_vel_profile *v, double dt, double acceleration,
                             double n_sigma);
/* Normalised shape g(tau), tau clamped to [0, 1]. */
double armctl_path_vel_shape(const armctl_path_vel_profile *v, double tau);
/* Integral of g over [0, tau], tau clamped to [0, 1]: closed form (erfc,
 * not erf, so nothing cancels near tau = 0 for a wide Gaussian), Gauss-Legendre
 * quadrature where the closed form would lose digits; never negative,
 * non-decreasing to rounding. */
double armctl_path_vel_shape_integral(const armctl_path_vel_profile *v, double tau);
/* Duration |v1 - v0| / acceleration of the ramp (s). */
double armctl_path_vel_ramp_time(const armctl_path_vel_profile *v, double v0, double v1);
/* Distance covered by the continuous ramp: T (min(v0,v1) + |v1 - v0| shape_mean). */
double armctl_path_vel_ramp_distance(const armctl_path_vel_profile *v, double v0, double v1);
/* abr_control's discrete ramp: n = int(T/dt) samples at tau = k/(n-1)
 * (n = 1 gives [v1], v0 == v1 gives n = 0). *n gets the count; out (capacity
 * cap, may be NULL when cap is 0, i.e. a size query) gets min(n, cap) samples.
 * ARMCTL_EINVAL on negative speeds, ARMCTL_ENONFINITE on NaN/Inf,
 * ARMCTL_ESIZE if n does not fit an int. */
int armctl_path_vel_ramp(const armctl_path_vel_profile *v, double v0, double v1,
                         double out[] /* cap */, size_t cap, int *n);

/* ---- the planner (core/src/path.c) -------------------------------------- */

enum { ARMCTL_PATH_ORIENT_NONE = 0, ARMCTL_PATH_ORIENT_EULER, ARMCTL_PATH_ORIENT_QUAT };

/* Request flags. */
#define ARMCTL_PATH_ANGVEL_EULER_RATES 1u  /* columns 9..11 = d/dt of the Euler angles, not omega */

/* Zero-size thresholds: a position change below this is no move (m), an
 * orientation change below this no rotation (rad). */
#define ARMCTL_PATH_MIN_DISTANCE 1e-9
#define ARMCTL_PATH_MIN_ANGLE 1e-9

/* Speed limits. v_eff, the cruise limit, is max_velocity, lowered when
 * max_angular_velocity > 0 and the path turns by theta > 0:
 *   position path:      v_eff = min(max_velocity, max_angular_velocity L / theta)
 *                       (L = arc length), so |omega| <= max_angular_velocity;
 *   pure re-orientation: v_eff = min(max_velocity, max_angular_velocity) (rad/s).
 * Without orientation, or with max_angular_velocity 0, v_eff = max_velocity.
 * The limit is on |omega|, also when the rows carry Euler-angle rates
 * (ARMCTL_PATH_ANGVEL_EULER_RATES), which can be larger near gimbal lock. */
typedef struct armctl_path_request {
    double start_position[3];     /* m */
    double target_position[3];    /* m */
    double max_velocity;          /* in (0, ARMCTL_PATH_MAX_SPEED] (m/s; rad/s for a pure re-orientation) */
    double start_velocity;        /* in [0, v_eff] */
    double target_velocity;       /* in [0, v_eff] */
    double max_angular_velocity;  /* rad/s in [0, ARMCTL_PATH_MAX_SPEED]; 0 = no limit */
    int orientation;              /* ARMCTL_PATH_ORIENT_*: how to read the next two */
    double start_orientation[4];  /* Euler (first 3, rad, planner's axes) or unit quat [w x y z] */
    double target_orientation[4];
    unsigned flags;               /* ARMCTL_PATH_ANGVEL_EULER_RATES */
} armctl_path_request;

/* The plan. Fields are readable; change them only through these functions. */
typedef struct armctl_path {
    armctl_path_pos_profile pos;  /* copies of the profiles */
    armctl_path_vel_profile vel;
    int axes;                     /* Euler axis code id (armctl_rot_axes_from_string) */
    double *table;                /* n_pts x 4: arc length s, x, y, z (caller memory) */
    int n_pts;
    int planned;                  /* 1 after a successful generate */
    int has_orient, pure_rot;
    unsigned flags;
    double start[3], target[3];
    double D;                     /* schedule length: arc length (m) or angle (rad) */
    double v0, vc, v1;            /* start, cruise, target speed */
    double T_up, T_c, T_down, T_total;
    double d_up, d_c;             /* distance of ramp up and cruise */
    double q0[4], q1[4];          /* start and target quaternions (shortest arc: q0.q1 >= 0) */
    double axis[3], theta;        /* world-frame rotation axis and angle from q0 to q1 */
    int K;                        /* index of the last row: rows k < K at k dt, row K at T_total */
    int k;                        /* streaming cursor */
    int seg;                      /* streaming hint: table segment of the last row */
    const char *err_arg;          /* after a failed generate: name of the bad argument */
} armctl_path;

/* Bytes of caller memory (8-byte aligned) for a planner over this profile. */
size_t armctl_path_worksize(const armctl_path_pos_profile *pos);
/* Bind profiles (copied), Euler axis code (NULL = "rxyz") and memory; no plan yet.
 * ARMCTL_EINVAL on an unknown axis code, ARMCTL_ESIZE if size is too small. */
int armctl_path_init(armctl_path *p, const armctl_path_pos_profile *pos,
                     const armctl_path_vel_profile *vel, const char *axes,
                     void *mem, size_t size);
/* Fill a request with defaults: all zeros (so Euler orientations 0 and
 * max_angular_velocity 0, no limit), max_velocity 1, orientation ARMCTL_PATH_ORIENT_NONE. */
void armctl_path_request_default(armctl_path_request *r);
/* Plan a path and rewind the cursor. On failure p->err_arg names the bad
 * field and the previous plan, if any, is kept unchanged (still streaming,
 * so a bad request loses nothing); the status says why:
 * ARMCTL_ENONFINITE NaN/Inf, ARMCTL_EINVAL max_velocity <= 0, negative speed
 * or max_angular_velocity, non-unit quaternion, zero distance without
 * rotation; ARMCTL_ERANGE a position coordinate above ARMCTL_PATH_MAX_POSITION
 * or a speed above ARMCTL_PATH_MAX_SPEED in magnitude, a shape value above
 * ARMCTL_PATH_MAX_SHAPE ("pos_profile"), a start or target speed above v_eff (err_arg
 * "start_velocity" / "target_velocity", also when it is the angular limit
 * that lowered v_eff), a v_eff that underflows to 0 ("max_angular_velocity"),
 * or a path too short to change from the start to the target speed at the
 * profile's acceleration (or a denormal acceleration), ARMCTL_ESIZE a path
 * of more rows than an int counts (err_arg the limit that set v_eff); a
 * failing user step's own status ("pos_profile"). A user step must be a pure
 * function of t: one whose samples change between the check and the write
 * (or that fails during the write) drops the plan (p->planned = 0,
 * "pos_profile"; ARMCTL_EINVAL or the step's status). */
int armctl_path_generate(armctl_path *p, const armctl_path_request *req);
/* The number of rows armctl_path_generate(p, req) would plan, into *n_rows,
 * without changing p (its table included): a caller that must allocate the
 * rows checks the count first. Same statuses as armctl_path_generate (err_arg
 * is set on p on failure, nothing else). */
int armctl_path_plan_rows(armctl_path *p, const armctl_path_request *req, int *n_rows);
/* Values in one row: 6 (pos, vel) or 12 (pos, vel, Euler angles, omega). */
int armctl_path_row_len(const armctl_path *p);
/* Number of rows of the planned path (0 before a plan). */
int armctl_path_n_timesteps(const armctl_path *p);
/* Time (s) of the last row, at which the target is reached exactly. */
double armctl_path_time_to_converge(const armctl_path *p);
/* Time (s) of row k (clamped to the last row). */
double armctl_path_row_time(const armctl_path *p, int k);
/* Times (s) of all rows into out; ARMCTL_ESIZE if n < n_timesteps. */
int armctl_path_write_times(const armctl_path *p, double out[] /* n */, size_t n);
/* The chosen cruise speed (<= v_eff; lower for a short path). */
double armctl_path_cruise_velocity(const armctl_path *p);
/* Row at time t (s), clamped to [0, time_to_converge]; ARMCTL_ESTATE before a
 * plan, ARMCTL_ENONFINITE for a NaN t. */
int armctl_path_sample(const armctl_path *p, double t, double row[] /* row_len */);
/* The current row, then advance; holds the last row once reached. */
int armctl_path_next(armctl_path *p, double row[] /* row_len */);
/* Rewind the streaming cursor to row 0. */
void armctl_path_reset(armctl_path *p);
/* Write all rows into out; ARMCTL_ESIZE if n_rows < n_timesteps. */
int armctl_path_write(const armctl_path *p, double out[] /* n_rows x row_len */, size_t n_rows);
/* Orientation quaternion [w x y z] at time t; ARMCTL_ESTATE without a plan with orientation. */
int armctl_path_sample_quat(const armctl_path *p, double t, double q[4]);
/* Name of the bad argument after a failed call (NULL if none), for bindings
 * that treat the structs as opaque. */
const char *armctl_path_err_arg(const armctl_path *p);
const char *armctl_path_pos_err_arg(const armctl_path_pos_profile *p);
const char *armctl_path_vel_err_arg(const armctl_path_vel_profile *v);
/* sizeof the structs, for bindings that treat them as opaque. */
size_t armctl_path_sizeof(void);
size_t armctl_path_pos_profile_sizeof(void);
size_t armctl_path_vel_profile_sizeof(void);
size_t armctl_path_request_sizeof(void);

#endif
