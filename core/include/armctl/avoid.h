/* armctl avoid: abr_control's AvoidJointLimits and AvoidObstacles
 * (reference abr_control.md 2.5) as armctl_null null-space controllers
 * (armctl/nullspace.h): run alone with armctl_null_generate, or given to an
 * OSC, which filters their torque through its null-space projector.
 *
 * AvoidJointLimits, per joint, in the arm's own q convention (no -pi shift):
 *   lo, hi = the limits, swapped where cross_zero; NaN = that side has none
 *   gradient: a_lo = min(exp(1 / (q - lo)), tau), a_hi = -min(exp(-1 / (q - hi)), tau)
 *   wall:     q < lo -> a_lo = tau; q > hi -> a_hi = -tau; for cross_zero
 *             joints the first also needs q > hi and |q - lo| <= |q - hi|,
 *             the second q < lo and |q - lo| >= |q - hi|
 *   u = a_lo + a_hi (a side without a limit gives 0): a raw torque, not
 *   multiplied by M.
 * AvoidObstacles (Khatib's potential field, as abr_control computes it):
 *   for each obstacle [x y z r] and each link segment i (joint i's anchor to
 *   joint i+1's, the last one to EE): c = the segment's point closest to the
 *   centre v (a zero-length segment is its point); rho = max(|v - c| - r,
 *   threshold / 50); if rho < threshold:
 *     F = 0.02 (1/rho - 1/threshold) rho^-1.5 (v - c) / rho
 *     J_c = linear rows of the Jacobian of c fixed in joint i's body (the
 *           offset Jacobian of joint i's anchor frame)
 *     u -= J_c^T pinv(J_c M^-1 J_c^T, rcond 0.01) F
 *   u = clip(gain u, -maximum, maximum).
 * M is the OSC's (with armature if it adds it) or, alone, the model's (+
 * armature when use_armature). Differences from abr_control: README.md. */
#ifndef ARMCTL_AVOID_H
#define ARMCTL_AVOID_H

#include <stddef.h>

#include "armctl/model.h"
#include "armctl/nullspace.h"
#include "armctl/status.h"

/* Most obstacles one AvoidObstacles controller holds. */
#define ARMCTL_MAX_OBSTACLES 16
/* abr_control's constants: field strength eta, Lambda_c's pinv cut-off, rho's floor (threshold / 50). */
#define ARMCTL_OBSTACLE_ETA 0.02
#define ARMCTL_OBSTACLE_RCOND 0.01
#define ARMCTL_OBSTACLE_RHO_MIN_DIV 50.0

/* AvoidJointLimits. lo, hi (ndof, rad or m; NULL = the model's q_min /
 * q_max where joint_limited, else none): NaN marks a side with no limit;
 * tau (ndof, >= 0, NULL = ones): max_torque; cross_zero, gradient (ndof,
 * 0/1, NULL = all 0). The caller's arrays are only read. ARMCTL_ENONFINITE
 * an infinite limit or a NaN/Inf tau; ARMCTL_EINVAL tau < 0, lo > hi on a
 * joint without cross_zero, a flag other than 0/1; ARMCTL_ESIZE bad ndof
 * (err_arg "min_joint_angles", "max_joint_angles", "max_torque",
 * "cross_zero", "gradient", "arm"). */
int armctl_null_limits_init(armctl_null *c, const armctl_model *m, const double lo[],
                            const double hi[], const double tau[], const int cross_zero[],
                            const int gradient[]);

/* Bytes of caller memory an AvoidObstacles controller over this arm needs. */
size_t armctl_null_obstacles_worksize(const armctl_model *m);
/* AvoidObstacles with no obstacles: threshold (m, > 0), gain (finite),
 * maximum (>= 0, the clip). mem: worksize bytes, 8-byte aligned, owned by
 * the caller for the controller's life (obstacles and scratch).
 * use_armature: a standalone generate's M includes the armature.
 * ARMCTL_ENONFINITE NaN/Inf parameter, ARMCTL_EINVAL threshold <= 0 or
 * maximum < 0 or an arm without joint anchor frames, ARMCTL_ESIZE small or
 * unaligned mem (err_arg "threshold", "gain", "maximum", "arm", "mem"). */
int armctl_null_obstacles_init(armctl_null *c, const armctl_model *m, double threshold,
                               double gain, double maximum, int use_armature, void *mem,
                               size_t size);
/* Replace the obstacles: count rows [x y z r] (m; r >= 0). On failure the
 * old list is kept. ARMCTL_ESIZE count outside 0..ARMCTL_MAX_OBSTACLES,
 * ARMCTL_ENONFINITE NaN/Inf, ARMCTL_EINVAL r < 0 or c not an AvoidObstacles. */
int armctl_null_obstacles_set(armctl_null *c, const double obstacles[] /* count x 4 */, int count);

#endif
