/* armctl_null: secondary (null-space) controllers, abr_control's Damping and
 * RestingConfig (reference abr_control.md 2.5).
 *
 * A null-space controller is a small plain-data struct (no work memory: its
 * joint vectors are fixed arrays of ARMCTL_NMAX) that turns (q, dq) into a
 * joint torque. On its own it is just that torque; given to an OSC
 * (armctl/osc.h) its torque is filtered through the OSC's null-space
 * projector, in the order the list gives. Both use the joint-space inertia:
 * the OSC passes its own M (with armature, if it adds it), a standalone call
 * passes M = NULL and the controller computes it into caller work memory.
 *
 *   Damping:        u = -kv M dq
 *   RestingConfig:  u = M (kp qe - kv dq), qe_i = wrap(rest_i - q_i) where
 *                   mask_i is set, else 0 (the damping acts on every joint);
 *                   wrap(x) = ((x + pi) mod 2 pi) - pi with numpy's floor
 *                   modulo, so in [-pi, pi) (pi itself only by rounding).
 * No heap, no static state; the struct is read-only during generate, so one
 * controller may serve several OSCs and threads.
 *
 * Extension (controllers part 2, armctl/avoid.h): AvoidJointLimits and
 * AvoidObstacles are armctl_null kinds too, implemented in their own
 * modules. Such a kind sets `generate_fn`, which armctl_null_generate calls
 * after its finiteness check (Damping and RestingConfig leave it NULL), and
 * keeps its data in the `limits` / `obstacles` members. An AvoidObstacles
 * controller writes scratch into its caller-owned workspace during
 * generate: it serves one OSC / thread at a time. */
#ifndef ARMCTL_NULLSPACE_H
#define ARMCTL_NULLSPACE_H

#include <stddef.h>

#include "armctl/model.h"
#include "armctl/status.h"

enum armctl_null_kind {
    ARMCTL_NULL_DAMPING = 1,
    ARMCTL_NULL_RESTING = 2,
    ARMCTL_NULL_JOINT_LIMITS = 3,  /* armctl/avoid.h */
    ARMCTL_NULL_OBSTACLES = 4      /* armctl/avoid.h */
};

struct armctl_null;
/* A kind's step (see armctl_null_generate): q, dq already checked finite. */
typedef int (*armctl_null_fn)(const struct armctl_null *c, const double q[], const double dq[],
                              const double M[], double u[], double work[]);

/* AvoidJointLimits data (armctl/avoid.h), in the arm's own q convention. */
typedef struct armctl_null_limits {
    double lo[ARMCTL_NMAX], hi[ARMCTL_NMAX]; /* (ndof) limits after the cross_zero swap; NaN = none */
    double tau[ARMCTL_NMAX];                 /* (ndof) max_torque, >= 0 */
    int cross_zero[ARMCTL_NMAX];             /* (ndof) 0/1 */
    int gradient[ARMCTL_NMAX];               /* (ndof) 0/1 */
} armctl_null_limits;

/* AvoidObstacles data (armctl/avoid.h); the arrays live in the caller's workspace. */
typedef struct armctl_null_obstacles {
    double threshold, gain, maximum;         /* m, -, N.m (clip) */
    int n_obstacles;                         /* 0..ARMCTL_MAX_OBSTACLES */
    double *obstacles;                       /* (ARMCTL_MAX_OBSTACLES x 4) [x y z r] */
    int seg_frame[ARMCTL_NMAX + 1];          /* (ndof + 1) anchor frame of joint i, then EE */
    double *P, *L, *J, *X, *pw, *Mw;         /* scratch: (ndof+1) x 3, nn, 6n, 3n, pinv work, nn */
} armctl_null_obstacles;

typedef struct armctl_null {
    const armctl_model *m;
    int kind;                      /* armctl_null_kind */
    double kp, kv;                 /* resolved gains (RestingConfig: kv default sqrt(kp)) */
    int use_armature;              /* standalone M: M + diag(armature) */
    double rest[ARMCTL_NMAX];      /* (ndof) rest angles, rad; read where mask is set */
    int mask[ARMCTL_NMAX];         /* (ndof) 1: joint has a rest angle (abr's non-None) */
    const char *err_arg;           /* after a failed init: name of the bad argument */
    /* extension (armctl/avoid.h) */
    armctl_null_fn generate_fn;    /* kinds implemented outside nullspace.c; NULL otherwise */
    armctl_null_limits limits;     /* ARMCTL_NULL_JOINT_LIMITS */
    armctl_null_obstacles obst;    /* ARMCTL_NULL_OBSTACLES */
} armctl_null;

/* Damping null-space controller u = -kv M dq. kv finite and >= 0, else
 * ARMCTL_ENONFINITE / ARMCTL_EINVAL (err_arg "kv"). use_armature: the
 * standalone M includes the model's armature (abr_control has none: 1 is
 * armctl's default, see README). */
int armctl_null_damping_init(armctl_null *c, const armctl_model *m, double kv, int use_armature);
/* RestingConfig u = M (kp qe - kv dq). rest (ndof, rad) is read where mask
 * (ndof, 0/1; NULL = every joint) is set; kv < 0 means the default sqrt(kp).
 * ARMCTL_ENONFINITE for NaN/Inf gains or a used rest angle, ARMCTL_EINVAL for
 * kp < 0 or kv < 0 after defaulting (err_arg names it). */
int armctl_null_resting_init(armctl_null *c, const armctl_model *m, const double rest[],
                             const int mask[], double kp, double kv, int use_armature);
/* Doubles of work a standalone generate (M == NULL) needs: ndof * ndof. */
size_t armctl_null_work(const armctl_model *m);
/* u (ndof) = this controller's torque at (q, dq). M (ndof x ndof) is the
 * inertia to use, or NULL to compute it (then work holds armctl_null_work
 * doubles; else work may be NULL). ARMCTL_ENONFINITE for NaN/Inf q or dq. */
int armctl_null_generate(const armctl_null *c, const double q[] /* ndof */,
                         const double dq[] /* ndof */, const double M[] /* ndof x ndof */,
                         double u[] /* ndof */, double work[]);
/* Size of armctl_null, for bindings that treat it as opaque. */
size_t armctl_null_sizeof(void);
/* Name of the bad argument after a failed init (NULL if none). */
const char *armctl_null_err_arg(const armctl_null *c);

#endif
