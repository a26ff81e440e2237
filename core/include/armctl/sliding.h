/* armctl_sliding: sliding control (Slotine & Li 1987) as abr_control's
 * Sliding (reference abr_control.md 2.3), with armctl's +g.
 *
 *   Cartesian (3-D position target x_d of a point `offset` on `frame`):
 *     J = linear rows of the point's Jacobian, x its position, xdot = J dq,
 *     J+ = pinv(J) (rcond 1e-15: numpy 1.x's default, abr_control's),
 *     dq_r = J+ (v_d + lamb (x_d - x)), ddq_r = J+ (a_d + lamb (v_d - xdot) - Jdot dq_r)
 *   joint space (target q_d, ndof; no angle wrapping, as abr_control):
 *     dq_r = v_d - lamb (q - q_d), ddq_r = a_d - lamb (dq - v_d)
 *   s = dq - dq_r (abr_control's adaptation signal, kept after each step)
 *   u = M ddq_r + C(q, dq) dq_r + g - kd s
 * g is the torque that HOLDS the arm: abr_control adds its own g here,
 * whose sign is the opposite (README.md, differences). C(q, dq) dq_r is the
 * descriptor's Cv (C is never formed). M is M + diag(armature) when
 * use_armature is set (default).
 *
 * Memory: armctl_sliding_worksize(m) bytes of caller memory (8-byte
 * aligned), carved by armctl_sliding_init; a step allocates nothing and
 * touches no static state. */
#ifndef ARMCTL_SLIDING_H
#define ARMCTL_SLIDING_H

#include <stddef.h>

#include "armctl/model.h"
#include "armctl/status.h"

/* Cut-off of the Cartesian mode's pinv(J) (numpy < 2's default rcond). */
#define ARMCTL_SLIDING_PINV_RCOND 1e-15

typedef struct armctl_sliding_config {
    double kd;          /* N.m s/rad, on s (joint space), default 160 */
    double lamb;        /* 1/s, default 30 */
    int cartesian;      /* 1: 3-D position target (default); 0: joint-space target */
    int use_armature;   /* M + diag(armature), default 1 */
} armctl_sliding_config;

typedef struct armctl_sliding {
    const armctl_model *m;
    armctl_sliding_config cfg;
    int n;                              /* ndof */
    const char *err_arg;                /* after a failed call: name of the bad argument */
    double s[ARMCTL_NMAX];              /* (ndof) dq - dq_r of the last successful step */
    /* workspace, carved from the caller's memory by init */
    double *T, *J, *dJ, *M, *g;         /* 16, 6n, 6n, nn, n */
    double *Jp, *pw;                    /* n x 3 pinv(J) or J^T's QR factors, armctl_la_pinv_work(3, n) */
} armctl_sliding;

/* abr_control's defaults (listed in the struct). */
void armctl_sliding_config_default(armctl_sliding_config *cfg);
/* Bytes of caller memory a Sliding controller over this arm needs. */
size_t armctl_sliding_worksize(const armctl_model *m);
/* ARMCTL_ENONFINITE NaN/Inf kd or lamb, ARMCTL_EINVAL kd < 0, lamb < 0,
 * cartesian not 0/1 or a descriptor without Cv, ARMCTL_ESIZE small or
 * unaligned mem or a bad ndof; err_arg names it ("kd", "lamb", "cartesian",
 * "mem", "arm"). */
int armctl_sliding_init(armctl_sliding *c, const armctl_model *m,
                        const armctl_sliding_config *cfg, void *mem, size_t size);
/* u (ndof, N.m) for state (q, dq). Cartesian: target, target_vel,
 * target_acc are 3-D (m, m/s, m/s^2) for the point offset (3, frame
 * coordinates, NULL = origin) of frame; joint space: ndof each (rad...) and
 * frame / offset are ignored. target_vel / target_acc NULL = zeros.
 * ARMCTL_ENONFINITE NaN/Inf input or result (err_arg "q", "dq", "target",
 * "target_velocity", "target_acc", "offset"), ARMCTL_EINVAL unknown frame
 * ("ref_frame"), a pinv status ("q"). On failure u and s are unchanged. */
int armctl_sliding_generate(armctl_sliding *c, const double q[], const double dq[],
                            const double target[], const double target_vel[],
                            const double target_acc[], int frame, const double offset[3],
                            double u[] /* ndof */);
/* s = dq - dq_r of the last successful step (ndof). */
const double *armctl_sliding_s(const armctl_sliding *c);
/* sizeof / err_arg for opaque bindings. */
size_t armctl_sliding_sizeof(void);
size_t armctl_sliding_config_sizeof(void);
const char *armctl_sliding_err_arg(const armctl_sliding *c);

#endif
