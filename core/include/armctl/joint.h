/* armctl_joint and armctl_floating: joint-space control and gravity
 * compensation, as abr_control's Joint and Floating (reference
 * abr_control.md 2.2, 2.4), with armctl's +g sign.
 *
 *   Joint:    u = M (kp qe + kv (target_velocity - dq)) [+ g],
 *             qe = ((target - q + pi) mod 2 pi) - pi (numpy's floor modulo)
 *   Floating: joint space u = g; task space u = J^T Jbar^T g with J the EE's
 *             linear rows, Jbar = M^-1 J^T Lambda, Lambda = inv(J M^-1 J^T)
 *             if |det| > 1e-3 (strict, as abr_control's Floating) else its
 *             pinv (rcond 1e-4); dynamic: u -= M dq.
 * M is M + diag(armature) when use_armature is set (default). Caller memory
 * sized by the *_worksize query and carved by *_init; no heap, no static
 * state. Ball joints (abr_control's `quaternions`) do not exist in armctl's
 * arms. */
#ifndef ARMCTL_JOINT_H
#define ARMCTL_JOINT_H

#include <stddef.h>

#include "armctl/model.h"
#include "armctl/status.h"

typedef struct armctl_joint_config {
    double kp;                /* 1/s^2, default 1 */
    double kv;                /* 1/s; < 0 = sqrt(kp) (default -1) */
    int account_for_gravity;  /* add g, default 1 */
    int use_armature;         /* M + diag(armature), default 1 */
} armctl_joint_config;

typedef struct armctl_joint {
    const armctl_model *m;
    armctl_joint_config cfg;  /* kv resolved */
    const char *err_arg;      /* after a failed call: name of the bad argument */
    double *M, *g;            /* workspace: n x n, n */
} armctl_joint;

/* abr_control's defaults (listed in the struct). */
void armctl_joint_config_default(armctl_joint_config *cfg);
/* Bytes of caller memory a Joint controller over this arm needs. */
size_t armctl_joint_worksize(const armctl_model *m);
/* ARMCTL_ENONFINITE NaN/Inf gain, ARMCTL_EINVAL kp < 0, ARMCTL_ESIZE small or
 * unaligned mem or a bad ndof; err_arg names it. */
int armctl_joint_init(armctl_joint *c, const armctl_model *m, const armctl_joint_config *cfg,
                      void *mem, size_t size);
/* u (ndof) for state (q, dq), joint target (ndof, rad) and target_vel (ndof,
 * NULL = zeros). ARMCTL_ENONFINITE for NaN/Inf input (err_arg "q", "dq",
 * "target", "target_velocity"); u unchanged on failure. */
int armctl_joint_generate(armctl_joint *c, const double q[], const double dq[],
                          const double target[], const double target_vel[], double u[]);

typedef struct armctl_floating_config {
    int dynamic;              /* add -M dq, default 0 */
    int task_space;           /* compensate through the EE's task space, default 0 */
    int use_armature;         /* M + diag(armature) (dynamic and task_space), default 1 */
} armctl_floating_config;

typedef struct armctl_floating {
    const armctl_model *m;
    armctl_floating_config cfg;
    int singular;             /* last task-space step took the pinv branch */
    const char *err_arg;
    double *J, *M, *Minv, *g, *Mx, *JbarT, *lw;  /* 6n, nn, nn, n, 9, 3n, lambda work */
} armctl_floating;

/* Defaults: all off except use_armature. */
void armctl_floating_config_default(armctl_floating_config *cfg);
/* Bytes of caller memory a Floating controller over this arm needs. */
size_t armctl_floating_worksize(const armctl_model *m);
/* ARMCTL_ESIZE small or unaligned mem or a bad ndof. */
int armctl_floating_init(armctl_floating *c, const armctl_model *m,
                         const armctl_floating_config *cfg, void *mem, size_t size);
/* u (ndof) at q; dq (ndof) is read only when dynamic (may be NULL otherwise).
 * ARMCTL_ENONFINITE NaN/Inf input or result, ARMCTL_ESINGULAR M not SPD. */
int armctl_floating_generate(armctl_floating *c, const double q[], const double dq[], double u[]);

/* sizeof / err_arg for opaque bindings. */
size_t armctl_joint_sizeof(void);
size_t armctl_joint_config_sizeof(void);
size_t armctl_floating_sizeof(void);
size_t armctl_floating_config_sizeof(void);
const char *armctl_joint_err_arg(const armctl_joint *c);
const char *armctl_floating_err_arg(const armctl_floating *c);

#endif
