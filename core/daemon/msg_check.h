/* msg_check: validate decoded armlcm messages before anything uses them.
 *
 * DESIGN.md "LCM rules": a message whose joint count or values (NaN, Inf,
 * out of range) are wrong is dropped and counted per reason in STATUS; it
 * never reaches the controller. Each armctl_msg_check_<type>() returns
 * ARMCTL_OK or a named status and, if `reason` is not NULL, stores the
 * matching armctl_msg_reason (the index of STATUS's rejected_* counters):
 *   ARMCTL_ESIZE      <- ARMCTL_MSG_JOINT_COUNT (n outside 1..16 or != ndof)
 *   ARMCTL_ENONFINITE <- ARMCTL_MSG_NONFINITE   (NaN/Inf in a field in use)
 *   ARMCTL_ERANGE     <- ARMCTL_MSG_RANGE       (value outside its documented range)
 *   ARMCTL_EINVAL     <- ARMCTL_MSG_INVALID     (unknown enum/op/kind, boolean not 0/1,
 *                                                inconsistent mask)
 * Only fields the message's kind/mode/op uses are checked; unused fields and
 * array entries at or past n are ignored, as the .lcm files document.
 * The checks know nothing of a particular arm beyond what the caller passes:
 * `ndof` (expected joint count, or 0 to accept any n in 1..16) and `nframes`
 * (frame-table size, or 0 to check only ref_frame >= -1). Joint limits and
 * staleness depend on the model and the clock and are the daemon's job.
 * Pure functions: no allocation, no state, thread-safe. */
#ifndef ARMCTL_MSG_CHECK_H
#define ARMCTL_MSG_CHECK_H

#include "armctl/path.h"
#include "armctl/status.h"
#include "armlcm_command_t.h"
#include "armlcm_control_t.h"
#include "armlcm_driver_status_t.h"
#include "armlcm_gains_t.h"
#include "armlcm_hand_t.h"
#include "armlcm_obstacles_t.h"
#include "armlcm_path_request_t.h"
#include "armlcm_sim_command_t.h"
#include "armlcm_state_t.h"
#include "armlcm_status_t.h"
#include "armlcm_target_t.h"

/* Why a message was rejected; the numbers are status_t's REASON_* consts. */
enum armctl_msg_reason {
    ARMCTL_MSG_OK          = ARMLCM_STATUS_T_REASON_NONE,
    ARMCTL_MSG_SIZE        = ARMLCM_STATUS_T_REASON_SIZE,
    ARMCTL_MSG_FINGERPRINT = ARMLCM_STATUS_T_REASON_FINGERPRINT,
    ARMCTL_MSG_JOINT_COUNT = ARMLCM_STATUS_T_REASON_JOINT_COUNT,
    ARMCTL_MSG_NONFINITE   = ARMLCM_STATUS_T_REASON_NONFINITE,
    ARMCTL_MSG_RANGE       = ARMLCM_STATUS_T_REASON_RANGE,
    ARMCTL_MSG_STALE       = ARMLCM_STATUS_T_REASON_STALE,
    ARMCTL_MSG_INVALID     = ARMLCM_STATUS_T_REASON_INVALID,
    ARMCTL_MSG_ORDER       = ARMLCM_STATUS_T_REASON_ORDER,
    ARMCTL_MSG_AUTH        = ARMLCM_STATUS_T_REASON_AUTH   /* msg_auth.h */
};

/* Number of armctl_msg_reason values (for counter arrays). */
#define ARMCTL_MSG_NREASONS 10

/* Largest |norm - 1| accepted for a quaternion in TARGET/PATH (the daemon normalises). */
#define ARMCTL_MSG_QUAT_TOL 1e-3

/* Number of Euler axis codes (ids 0..23, table in lcmtypes/target_t.lcm). */
#define ARMCTL_MSG_NAXES 24

/* Static name of a reason ("joint_count" ...), "unknown" if out of range; never NULL. */
const char *armctl_msg_reason_name(int reason);

/* STATE: n in 1..16 (== ndof if ndof > 0), q/dq finite, has_tau 0/1, tau finite if has_tau. */
int armctl_msg_check_state(const armlcm_state_t *m, int ndof, int *reason);
/* COMMAND: mode HOLD/TORQUE, n as for state, tau finite in TORQUE mode (ignored in HOLD). */
int armctl_msg_check_command(const armlcm_command_t *m, int ndof, int *reason);
/* TARGET: kind TASK (finite pose, mask with >= 1 DOF, orientation given iff
 * orientation DOF are masked in, unit quaternion, axes 0..23, ref_frame in
 * -1..nframes-1) or JOINT (n as for state, q/dq finite). */
int armctl_msg_check_target(const armlcm_target_t *m, int ndof, int nframes, int *reason);
/* PATH: as TARGET for mask/frame/orientation; 0 < max_velocity, start and
 * target velocity in [0, max], with an orientation max_angular_velocity
 * finite and >= 0 (0 = no limit); profile ids and their parameters; a > 0, dt > 0;
 * and the profiles build (armctl_msg_path_profiles), else ARMCTL_MSG_RANGE. */
int armctl_msg_check_path_request(const armlcm_path_request_t *m, int nframes, int *reason);
/* The planner's position and velocity profiles a PATH asks for, from the
 * core constructors (their status and err_arg on failure; ARMCTL_EINVAL for an
 * unknown profile id). A FromPoints pos points into *m, which must outlive it. */
int armctl_msg_path_profiles(const armlcm_path_request_t *m, armctl_path_pos_profile *pos,
                             armctl_path_vel_profile *vel);
/* GAINS: every gain finite and >= 0; with use_vmax: vmax, kp, ko, kv > 0; n as for state. */
int armctl_msg_check_gains(const armlcm_gains_t *m, int ndof, int *reason);
/* CONTROL: op one of OP_*; controller one of CONTROLLER_* for OP_SWITCH_CONTROLLER. */
int armctl_msg_check_control(const armlcm_control_t *m, int *reason);
/* STATUS (for clients): known mode/controller/fault/reason/channel ids, finite
 * statistics and tracking figures (errors and speed >= 0). */
int armctl_msg_check_status(const armlcm_status_t *m, int *reason);
/* DRIVER (for clients and tests): known clock/mode/cause/hand ids, mode SAFE
 * iff a cause is given, n in 1..16, n_hand in 0..hand_t.NMAX, hand_q finite,
 * reason id known, counters >= 0. */
int armctl_msg_check_driver_status(const armlcm_driver_status_t *m, int *reason);
/* SIM: op one of OP_*; MARKERS: n_markers 0..MAX_MARKERS, known kinds, finite
 * positions (and ends for capsules), radius > 0, colours in [0, 1]; WRENCH:
 * wrench_body -1 or 1..nbody-1 (nbody 0: any >= 1 accepted), finite wrench. */
int armctl_msg_check_sim_command(const armlcm_sim_command_t *m, int nbody, int *reason);
/* HAND: mode one of MODE_*; POSITION: n in 1..NMAX and == n_hand (if n_hand > 0),
 * q finite and, where q_min/q_max are given (both not NULL, length n; limited[i]
 * != 0 or limited NULL), within [q_min, q_max]. */
int armctl_msg_check_hand(const armlcm_hand_t *m, int n_hand, const int *limited,
                          const double *q_min, const double *q_max, int *reason);
/* OBSTACLES: n in 0..MAX_OBSTACLES (else RANGE), centres finite, radii finite and > 0. */
int armctl_msg_check_obstacles(const armlcm_obstacles_t *m, int *reason);

#endif
