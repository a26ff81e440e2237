/* armctl_osc: operational space control (Khatib 1987) as abr_control's OSC
 * does it (reference abr_control.md 2.1), over the arm descriptor.
 *
 * One step, n = ndof, m = number of controlled task DOF (ctrlr_dof over
 * [x y z a b g]), J_s the controlled rows of the frame's Jacobian:
 *   Lambda^-1 = J_s M^-1 J_s^T; Lambda = inv(Lambda^-1) if |det| >= 1e-3,
 *               else pinv(Lambda^-1, rcond 1e-4)
 *   e = [x - x_target, orientation error] (all six filled when any of the
 *       block is controlled), integral: E += e, e += ki E
 *   gains: e = [kp kp kp ko ko ko] o e, or with vmax the desired task speed
 *       (kp/kv) |e| clipped to vmax per position / orientation block
 *   velocity: target_velocity all zero -> u = -kv M dq;
 *             else e += kv (xdot - target_velocity), u = 0
 *   u -= J_s^T Lambda e_s;   use_C: u += C(q,dq) dq;   training = u
 *   use_g: u += g (armctl's g HOLDS the arm: abr_control subtracts its g)
 *   null space: u += N u_c for each null controller, N = I - J_s^T Jbar^T,
 *               Jbar = M^-1 J_s^T Lambda.
 * How (same maths, cheaper): M = L L^T (Cholesky), W = L^-1 J_s^T,
 * Lambda^-1 = W^T W (exactly symmetric); in the regular branch Lambda stays
 * as the Cholesky factor of Lambda^-1 (its determinant decides the branch)
 * and is applied by solves; N u_c = u_c - J_s^T Lambda W^T L^-1 u_c is
 * applied without forming N. About 0.85 us per 6-DOF step with one null
 * controller (tools/bench/README.md).
 * M is M + diag(armature) when use_armature is set (default; abr_control
 * has no armature). Differences from abr_control are listed in README.md.
 *
 * Memory: armctl_osc_worksize(m) bytes of caller memory (8-byte aligned),
 * carved by armctl_osc_init; a step allocates nothing, keeps its stack frame
 * small (matrices live in the workspace) and touches no static state. */
#ifndef ARMCTL_OSC_H
#define ARMCTL_OSC_H

#include <stddef.h>

#include "armctl/model.h"
#include "armctl/nullspace.h"
#include "armctl/status.h"

/* Most null-space controllers one OSC runs. */
#define ARMCTL_OSC_NULL_MAX 8
/* abr_control's singularity handling: pinv below this |det Lambda^-1|, with this rcond. */
#define ARMCTL_OSC_DET_THRESHOLD 1e-3
#define ARMCTL_OSC_PINV_RCOND 1e-4

typedef struct armctl_osc_config {
    double kp;                  /* position gain (1/s^2), default 1 */
    double ko;                  /* orientation gain; < 0 = kp (default -1) */
    double kv;                  /* damping gain (1/s); < 0 = sqrt(kp + ko) (default -1) */
    double ki;                  /* integral gain (relative to kp/ko, as abr_control), default 0 */
    int use_vmax;               /* velocity limiting on/off, default 0 */
    double vmax[2];             /* [m/s, rad/s] limits when use_vmax, > = 0 */
    int ctrlr_dof[6];           /* 0/1 mask over [x y z a b g], default {1,1,1,0,0,0} */
    int use_g;                  /* add g, default 1 */
    int use_C;                  /* add C(q,dq) dq, default 0 */
    int orientation_algorithm;  /* 0 quaternion difference (default), 1 Caccavale 1997 */
    int use_armature;           /* M + diag(armature), default 1 */
    int n_null;                 /* null-space controllers in use, default 0 */
    const armctl_null *null_controllers[ARMCTL_OSC_NULL_MAX]; /* applied in order; must outlive the OSC */
} armctl_osc_config;

typedef struct armctl_osc {
    const armctl_model *m;
    armctl_osc_config cfg;      /* with ko and kv resolved */
    int n;                      /* ndof */
    int ntask;                  /* m = controlled task DOF */
    int dof[6];                 /* (ntask) indices into [x y z a b g] */
    int has_pos, has_ori;       /* any of ctrlr_dof[0:3] / [3:6] set */
    double sp, so;              /* vmax scales v_lin kv / kp, v_ang kv / ko */
    double E[6];                /* integrated error (ki != 0) */
    int axes;                   /* armctl_rot id of 'rxyz' */
    int singular;               /* last step took the pinv branch */
    int lx_mode;                /* last step: Mx holds the Cholesky factor of Lambda^-1, not Lambda */
    double det;                 /* last step's det(Lambda^-1) */
    const char *err_arg;        /* after a failed call: name of the bad argument */
    /* workspace, carved from the caller's memory by init */
    double *T, *J, *M, *L, *g, *cdq;        /* 16, 6n, nn, nn (Cholesky factor of M), n, n */
    double *Js, *Mx;                        /* 6n (m x n used), 36 (m x m: Lambda, or see lx_mode) */
    double *uc, *training, *tmp;            /* n, n, n */
    double *lw;                             /* armctl_osc_lambda_work(6, n) */
    double *W, *rl;                         /* n x m: L^-1 Js^T; n: 1 / L_ii */
    double rlx[6];                          /* lx_mode: 1 / diagonal of Lambda^-1's factor */
} armctl_osc;

/* Fill cfg with abr_control's defaults (listed in the struct). */
void armctl_osc_config_default(armctl_osc_config *cfg);
/* Bytes of caller memory an OSC over this arm needs. */
size_t armctl_osc_worksize(const armctl_model *m);
/* Check cfg, resolve defaults, carve mem (size bytes, 8-byte aligned) and zero
 * the integrator. ARMCTL_ENONFINITE NaN/Inf gain or vmax; ARMCTL_EINVAL a
 * negative gain, kp or ko <= 0 with vmax (they divide), a negative vmax, an
 * empty ctrlr_dof or more controlled DOF than joints, an unknown
 * orientation_algorithm, a bad n_null or a NULL / foreign null controller;
 * ARMCTL_ESIZE size too small or ndof outside 1..ARMCTL_NMAX. c->err_arg
 * names the argument. */
int armctl_osc_init(armctl_osc *c, const armctl_model *m, const armctl_osc_config *cfg,
                    void *mem, size_t size);
/* One control step: u (ndof, N.m) for state (q, dq) and target
 * [x y z a b g] (m and rad, Euler 'rxyz'; uncontrolled entries ignored).
 * target_vel (6, NULL = zeros), frame (id of the controlled frame, e.g.
 * m->ee_frame), offset (3, frame coordinates, NULL = origin: the controlled
 * point; orientation is the frame's own). ARMCTL_ENONFINITE NaN/Inf in an
 * input (err_arg "q", "dq", "target", "target_velocity", "xyz_offset"),
 * ARMCTL_EINVAL unknown frame ("ref_frame"), ARMCTL_ESINGULAR M not positive
 * definite ("q"), a null controller's status. On failure u is unchanged and
 * the integrator is not advanced. */
int armctl_osc_generate(armctl_osc *c, const double q[] /* ndof */, const double dq[] /* ndof */,
                        const double target[6], const double target_vel[6], int frame,
                        const double offset[3], double u[] /* ndof */);
/* The training signal of the last successful step (ndof): u before gravity and null space. */
const double *armctl_osc_training_signal(const armctl_osc *c);
/* y (ndof) = N x, the null-space projector of the last step (N = I - Js^T
 * Jbar^T, Jbar = Minv Js^T Lambda; what filters each null controller's
 * torque). y must not alias x. */
void armctl_osc_project(const armctl_osc *c, const double x[] /* ndof */, double y[] /* ndof */);
/* Zero the integrated error. */
void armctl_osc_reset_integrator(armctl_osc *c);
/* Task-space inertia of Js (m x n) under Minv (n x n, SPD): Mx (m x m) =
 * inv(Js Minv Js^T), or its pinv with rcond ARMCTL_OSC_PINV_RCOND when
 * |det| < det_threshold (abr_control's OSC: >= threshold inverts; its
 * Floating inverts only above: strict = 1). *singular = 1 if the pinv was
 * used, *det = the determinant. work: armctl_osc_lambda_work(m, n) doubles;
 * on return its first m n hold Js Minv. ARMCTL_ESIZE bad m or n. */
int armctl_osc_lambda(const double Js[] /* m x n */, int m, int n, const double Minv[] /* n x n */,
                      double det_threshold, int strict, double Mx[] /* m x m */, int *singular,
                      double *det, double work[]);
/* Doubles of work armctl_osc_lambda needs: m n + 2 m m + armctl_la_pinv_work(m, m). */
size_t armctl_osc_lambda_work(int m, int n);
/* Size of armctl_osc / armctl_osc_config, and err_arg, for opaque bindings. */
size_t armctl_osc_sizeof(void);
size_t armctl_osc_config_sizeof(void);
const char *armctl_osc_err_arg(const armctl_osc *c);

#endif
