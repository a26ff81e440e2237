/* armctld internals: the configuration, the loaded arm and the daemon's
 * state, shared by its modules (one idea per file):
 *
 *   daemon_cli.c     command line and --help                (armctld_cli_*)
 *   daemon_config.c  defaults and the GKeyFile config file   (armctld_config_*)
 *   daemon_arm.c     finding, generating and dlopen-ing the arm (armctld_arm_*)
 *   daemon_ctrl.c    the controllers, targets, paths, tracking (armctld_ctrl_*)
 *   daemon_safety.c  modes, faults, recovery, torque shaping   (armctld_safety_*)
 *   daemon_io.c      LCM: decoding, sequence rules, publishing (armctld_io_*)
 *   daemon_loop.c    the realtime and lockstep loops, stats    (armctld_loop_*)
 *   armctld.c        main: setup before the first tick, teardown after the last
 *
 * Everything a tick touches lives in one armctld struct allocated once at
 * start (it is large: two path tables), so a tick allocates nothing.
 * Functions return ARMCTL_OK or a negative armctl_status; the CLI and config
 * also write a one-line message naming what is wrong into err. */
#ifndef ARMCTLD_DAEMON_H
#define ARMCTLD_DAEMON_H

#include <stddef.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include <lcm/lcm.h>

#include "armctl/avoid.h"
#include "armctl/joint.h"
#include "armctl/model.h"
#include "armctl/osc.h"
#include "armctl/path.h"
#include "armctl/sliding.h"
#include "armlcm_arm_info_t.h"
#include "msg_auth.h"
#include "msg_check.h"

#define ARMCTLD_ERRLEN 512
#define ARMCTLD_PREFIX_MAX 48
#define ARMCTLD_STATS_WINDOW 1024     /* ticks the STATUS statistics cover */
#define ARMCTLD_STATUS_PERIOD_US 100000   /* STATUS at 10 Hz (and on every mode change) */
#define ARMCTLD_INFO_PERIOD_US 1000000    /* INFO at 1 Hz (and on every change) */
#define ARMCTLD_PATH_POINTS_MAX ARMLCM_PATH_REQUEST_T_MAX_SAMPLE_POINTS
#define ARMCTLD_JITTER_BINS 20000         /* 1 us bins of the --jitter-histogram (last = overflow) */

/* Controller ids are control_t's. */
#define ARMCTLD_FLOATING ARMLCM_CONTROL_T_CONTROLLER_FLOATING
#define ARMCTLD_OSC      ARMLCM_CONTROL_T_CONTROLLER_OSC
#define ARMCTLD_JOINT    ARMLCM_CONTROL_T_CONTROLLER_JOINT
#define ARMCTLD_SLIDING  ARMLCM_CONTROL_T_CONTROLLER_SLIDING

/* ---- configuration (daemon_config.c, daemon_cli.c) ------------------------- */
typedef struct armctld_config {
    char arm[1024];            /* --arm: NAME, MODEL_FILE or libNAME.so */
    int controller;            /* ARMCTLD_OSC (default), _JOINT, _SLIDING, _FLOATING */
    char prefix[ARMCTLD_PREFIX_MAX]; /* "" = the arm name in capitals */
    int lockstep;              /* --clock lockstep */
    double rate_hz;            /* control rate (realtime), 1000 */
    char lcm_url[512];         /* "" = $LCM_DEFAULT_URL, else LCM's default */
    char key_file[512];        /* --key: "" = no authentication (msg_auth.h) */
    /* gains and null space, as a GAINS message would carry them (n, rest_q,
     * rest_mask are completed from the arm once it is loaded) */
    double kp, ko, kv, ki;     /* OSC: 100, 100, 20, 0 */
    int use_vmax;
    double vmax[2];
    double null_damping_kv;    /* 10; 0 = off */
    double null_rest_kp, null_rest_kv;  /* 0 (off), 0 */
    int rest_set;              /* rest_q given (else the model's q_rest) */
    int rest_n;
    double rest_q[ARMCTL_NMAX];
    int rest_mask[ARMCTL_NMAX];
    double joint_kp, joint_kv; /* Joint: 100, 20 */
    double sliding_kd, sliding_lambda;  /* Sliding: 160, 30 (see sliding_inertia) */
    int sliding_inertia;       /* 1 (default): kd s applied as (kd / rho(M)) M s; 0: kd s as abr_control */
    /* avoidance (OSC only; CLI / config, gains_t has no fields for them) */
    double obst_threshold, obst_gain, obst_max;  /* AvoidObstacles: 0.2 m, 20, 500 N.m */
    int obst_null;             /* 1: through the OSC's null space; 0 (default): added to its torque */
    int joint_limits;          /* AvoidJointLimits in the OSC's null space (model limits), default off */
    double joint_limits_tau;   /* its max_torque, N.m, 10 */
    int joint_limits_gradient; /* its gradient option, default off */
    int ctrlr_dof[6];          /* task DOF a TARGET / PATH may control: all six */
    /* safety */
    int tau_max_n;             /* 0: the model's limits; 1: one value for all; else per joint */
    double tau_max[ARMCTL_NMAX];
    double tau_rate_max;       /* N.m/s per joint, 20000 */
    double stale_ms;           /* stale-state timeout, wall ms: 50 realtime, 500 lockstep */
    int stale_set;
    int recovery_ticks;        /* fresh valid ticks to leave HOLD, 100 */
    int ramp_ticks;            /* ticks over which torque ramps back in, 200 */
    double limit_margin;       /* rad (m) past the model's joint limits that faults, 0.05 */
    int max_overruns;          /* consecutive overruns that fault; 0 = never (default) */
    int sched_fifo;            /* SCHED_FIFO priority, 0 = do not ask */
    int mlock;                 /* mlockall(MCL_CURRENT | MCL_FUTURE) */
    double duration;           /* exit after this many seconds of control clock (< 0: run) */
    char jitter_file[512];     /* "" or where to write the whole run's jitter histogram at exit */
    int quiet;
} armctld_config;

/* Fill c with the documented defaults (--help prints the same numbers). */
void armctld_config_default(armctld_config *c);
/* Apply one option NAME (without "--") = VALUE to c; ARMCTL_EINVAL with err
 * naming the option and the bad value, or the unknown option. Shared by the
 * command line and the config file, so both accept exactly the same. */
int armctld_config_set(armctld_config *c, const char *name, const char *value, char *err, size_t errlen);
/* Read a GKeyFile (group [armctld], keys = option names) into c; ARMCTL_EIO
 * for an unreadable or malformed file, ARMCTL_EINVAL for a bad key or value
 * (err names the file, key and value). */
int armctld_config_load(armctld_config *c, const char *path, char *err, size_t errlen);
/* Whether option NAME takes no value (a flag such as quiet, mlock). */
int armctld_config_is_flag(const char *name);

/* Parse argv into c (--config FILE is read first wherever it appears, then
 * every other option in order, so the command line overrides the file).
 * Returns 0 to run, 1 if --help was printed, 2 after printing an error. */
int armctld_cli_parse(int argc, char **argv, armctld_config *c);
/* The --help text. */
void armctld_cli_usage(FILE *f);

/* ---- the arm (daemon_arm.c) --------------------------------------------------- */
typedef struct armctld_arm {
    const armctl_model *m;
    void *dl;                  /* dlopen handle */
    char so_path[1024];
    char name[128];
} armctld_arm;

/* Load the arm --arm names: a shipped NAME from $ARMCTL_BUILD/arms/NAME (or the
 * build tree armctld was built in), a libNAME.so, or a model file generated
 * once through armctl.arms' cache; then check the descriptor. ARMCTL_EIO
 * (not found / not loadable / codegen failed) or ARMCTL_EINVAL (descriptor
 * fails its checks), err says which. */
int armctld_arm_load(armctld_arm *a, const char *spec, char *err, size_t errlen);
/* Check a descriptor: its ABI (abi_version / struct_size against this build's model.h,
 * before any other field is read), then its sanity (ndof, nframes, ee_frame, arrays, functions). */
int armctld_arm_check(const armctl_model *m, char *err, size_t errlen);
void armctld_arm_close(armctld_arm *a);

/* ---- the daemon's state ---------------------------------------------------------- */

/* The active set point, in the form the controllers take. */
typedef struct armctld_target {
    int kind;                  /* 0 none, ARMLCM_TARGET_T_KIND_TASK or _JOINT */
    int dof[6];                /* task mask */
    int frame;                 /* frame id (resolved: never FRAME_EE) */
    double offset[3];
    double x[6];               /* [x y z a b g], Euler rxyz (the OSC's) */
    double xd[6];              /* target task velocity */
    double quat[4];            /* target orientation [w x y z] (has_orient) */
    int has_orient;
    double q[ARMCTL_NMAX], dq[ARMCTL_NMAX];   /* joint target */
} armctld_target;

/* One planned path (two of them: a new PATH is planned into the spare). */
typedef struct armctld_path_slot {
    armctl_path p;
    armlcm_path_request_t req; /* FromPoints profiles point into req */
    void *mem;
    size_t size;
} armctld_path_slot;

typedef struct armctld_stats {
    double compute_us[ARMCTLD_STATS_WINDOW];
    double jitter_us[ARMCTLD_STATS_WINDOW];
    double period_us[ARMCTLD_STATS_WINDOW];
    double scratch[ARMCTLD_STATS_WINDOW];   /* for medians */
    int n, head;
    int64_t *jitter_hist;      /* (ARMCTLD_JITTER_BINS) whole run, only with --jitter-histogram */
} armctld_stats;

typedef struct armctld {
    armctld_config cfg;
    armctld_arm arm;
    const armctl_model *m;
    int n;                     /* ndof */
    int64_t period_us;         /* configured control period */
    int64_t stale_us;

    /* LCM */
    lcm_t *lc;
    armctl_auth auth;          /* --key: signs COMMAND/STATUS, verifies every input */
    char ch_state[64], ch_command[64], ch_target[64], ch_path[64], ch_gains[64],
         ch_control[64], ch_obstacles[64], ch_status[64], ch_info[64];

    /* controllers (daemon_ctrl.c); workspaces carved from one block */
    armctl_osc osc;
    armctl_osc_config osc_cfg;
    armctl_joint joint;
    armctl_floating floating;
    armctl_null null_damping, null_rest;
    armctl_sliding sliding_cart, sliding_joint;   /* Cartesian (task target) and joint-space */
    armctl_null null_obst, null_limits;           /* AvoidObstacles (fed by OBSTACLES), AvoidJointLimits */
    double obst_u[ARMCTL_NMAX];                   /* AvoidObstacles' torque of this tick */
    void *ws;                  /* controller workspaces */
    double *nwork;             /* standalone null-space work (ndof x ndof) */
    int controller;            /* active ARMCTLD_* */
    armlcm_gains_t gains;      /* in effect (seq = accepted seq or -1) */
    armlcm_obstacles_t obstacles;
    armctld_target target;
    armctld_path_slot paths[2];
    int path_active;           /* index of the slot being followed, -1 none */
    int64_t path_t0_us;        /* control-clock start of the path */
    int path_step, path_steps;

    /* newest state */
    armlcm_state_t state;      /* newest accepted */
    int have_state;
    int state_new;             /* accepted since the last tick */
    int64_t state_recv_us;     /* wall time it was received */
    int64_t state_last_accept_us;
    int dup_pending;           /* lockstep: duplicate of the state just answered */

    /* mode and safety (daemon_safety.c) */
    int mode, prev_mode;
    int fault, fault_status;
    int fault_active;          /* the cause of HOLD has not been cleared (non-stale faults) */
    int hold_cause;            /* fault that put the daemon in HOLD */
    int fresh_ticks;           /* consecutive fresh valid ticks while in HOLD */
    int ramp_left;             /* ticks of torque ramp left */
    int consecutive_overruns;
    int64_t transition_tick, transition_utime, transition_state_age_us;
    double tau_max[ARMCTL_NMAX];
    double tau_prev[ARMCTL_NMAX];  /* last torque published in TORQUE mode (0 after HOLD) */
    double u[ARMCTL_NMAX];         /* controller output of this tick */

    /* sequence numbers of accepted client messages, -1 none */
    int64_t target_seq, path_seq, gains_seq, control_seq, obstacles_seq;
    int64_t rejected[ARMCTL_MSG_NREASONS];
    int last_reject_reason, last_reject_channel;

    /* tracking (every tick) */
    double error_pos, error_orient, error_joint, x[3], ee_speed;
    double xt[6];              /* the set point of the last compute (path row or target) */
    double J[6 * ARMCTL_NMAX], T[16];

    /* outputs */
    int64_t cmd_seq, status_seq, info_seq;
    int64_t ticks, overruns;
    int64_t last_status_us, last_info_us;   /* control clock */
    int info_dirty, status_now;
    unsigned char cmd_buf[512];
    int cmd_len;               /* encoded size of the last COMMAND (lockstep re-answer) */
    int64_t cmd_state_seq, cmd_state_utime;
    unsigned char status_buf[2048];
    unsigned char *info_buf;   /* strings: sized at start */
    size_t info_cap;
    armctld_stats stats;
    int64_t last_wake_us;

    /* start-up information */
    int64_t start_us;
} armctld;

/* ---- daemon_ctrl.c ------------------------------------------------------------ */
/* Build the controllers for d->m and the gains in d->gains (no allocation after
 * the workspace, which init allocates once). */
int armctld_ctrl_init(armctld *d, char *err, size_t errlen);
/* Re-initialise the controllers from gains g (already checked) without allocating. */
int armctld_ctrl_set_gains(armctld *d, const armlcm_gains_t *g);
/* Replace AvoidObstacles' spheres with o's (already checked); the old list is kept on failure. */
int armctld_ctrl_set_obstacles(armctld *d, const armlcm_obstacles_t *o);
/* Whether the active controller can use a TARGET of this kind / a PATH. */
int armctld_ctrl_accepts(const armctld *d, int kind);
/* Make t the active target (cancels a path); returns ARMCTL_OK or a status with *reason. */
int armctld_ctrl_set_target(armctld *d, const armlcm_target_t *t, int *reason);
/* Plan a PATH into the spare slot and switch to it; the old one is kept on failure. */
int armctld_ctrl_set_path(armctld *d, const armlcm_path_request_t *p, int64_t now_us, int *reason);
/* Switch controller: the new one holds the current pose; integrators reset. */
int armctld_ctrl_switch(armctld *d, int controller);
/* Compute d->u for the newest state at control time now_us (RUNNING: the
 * controller; IDLE: gravity compensation plus damping). Returns the
 * controller's status. */
int armctld_ctrl_compute(armctld *d, int64_t now_us);
/* The tracking figures (error_pos/orient/joint, x, ee_speed) of the newest
 * state against the set point of the last compute; run after the COMMAND is
 * out, since only STATUS needs them. */
void armctld_ctrl_track(armctld *d);
/* Free the workspaces and path tables. */
void armctld_ctrl_free(armctld *d);

/* ---- daemon_safety.c ------------------------------------------------------------ */
int armctld_safety_init(armctld *d, char *err, size_t errlen);
/* Enter mode (records the transition and asks for a STATUS at once). */
void armctld_safety_set_mode(armctld *d, int mode, int64_t now_us, int64_t wall_us);
/* Latch fault f (status_t FAULT_*) and enter HOLD. */
void armctld_safety_fault(armctld *d, int f, int status, int64_t now_us, int64_t wall_us);
/* Watchdog, run every wake-up: stale state -> HOLD. Returns 1 if stale. */
int armctld_safety_watchdog(armctld *d, int64_t now_us, int64_t wall_us);
/* Whether q is within the model's limits plus the margin. */
int armctld_safety_state_ok(const armctld *d, const armlcm_state_t *s);
/* One fresh valid tick in HOLD: count towards recovery, leave HOLD when allowed. */
void armctld_safety_fresh_tick(armctld *d, int64_t now_us, int64_t wall_us);
/* Shape d->u into tau: finite check, ramp, saturation, rate limit (per period_s). */
int armctld_safety_shape(armctld *d, double tau[], double period_s);
/* Apply a CONTROL op (already checked); returns ARMCTL_OK or a status with *reason. */
int armctld_safety_control(armctld *d, const armlcm_control_t *c, int64_t now_us, int64_t wall_us,
                           int *reason);

/* ---- daemon_io.c ----------------------------------------------------------------- */
/* Load the --key file if any, create LCM (before the first tick) and
 * subscribe every input channel. */
int armctld_io_open(armctld *d, char *err, size_t errlen);
void armctld_io_close(armctld *d);
/* Count a rejection on a channel (status_t CHANNEL_*). */
void armctld_io_reject(armctld *d, int channel, int reason);
/* Encode and publish a COMMAND for the newest state (HOLD or TORQUE tau). */
void armctld_io_publish_command(armctld *d, int mode, const double tau[], int64_t utime);
/* Publish the last COMMAND again, byte for byte (lockstep duplicate); with a
 * key, the same message under a new auth_counter and MAC. */
void armctld_io_republish_command(armctld *d);
void armctld_io_publish_status(armctld *d, int64_t now_us, int64_t wall_us);
void armctld_io_publish_info(armctld *d, int64_t now_us);

/* ---- daemon_loop.c ---------------------------------------------------------------- */
/* Wall time, CLOCK_MONOTONIC microseconds. */
int64_t armctld_wall_us(void);
/* Run until *stop or the duration; then publish the final HOLD. */
int armctld_loop_run(armctld *d, volatile sig_atomic_t *stop);
/* Write the jitter histogram (--jitter-histogram) to path: "jitter_us count" lines. */
int armctld_loop_write_jitter(const armctld *d, const char *path);
/* One control tick on the newest state at control time now_us. */
void armctld_loop_tick(armctld *d, int64_t now_us, int64_t wall_us, int64_t jitter_us);

#endif
