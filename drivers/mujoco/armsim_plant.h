/* armsim_plant: the simulated arm of armsim, one MuJoCo 2.2 model + data.
 *
 * It knows which joints are the arm (the chain from the world to the EE
 * site, in qpos order: the q of STATE and of the generated dynamics) and
 * which hang off it (the Jaco2's fingers), and turns a driver action into
 * MuJoCo inputs before each mj_step:
 *   torque : tau on the arm's actuators (ctrl = tau / gear, clamped by the
 *            model's ctrlrange as a real motor would be; qfrc_applied for an
 *            arm joint without an actuator), the model's own damping;
 *   safe   : zero torque plus joint damping (`safe_damping`, N.m.s/rad).
 * The off-chain joints are held by a stiff joint-space PD towards a target
 * (their reference pose, or what hand_t asks for) on every such joint,
 * actuated or not. Both dampings are put into the model's dof_damping, which
 * MuJoCo's Euler integrator treats implicitly, so they are stable at any dt
 * and gain; the PD's spring is jnt_stiffness towards qpos_spring.
 *
 * Setup (armsim_plant_open) allocates (mj_loadXML, mj_makeData) and may run
 * codegen's converter for URDF / DH models; everything after it is
 * allocation-free and runs on the tick. */
#ifndef ARMSIM_PLANT_H
#define ARMSIM_PLANT_H

#include <mujoco/mujoco.h>

#define ARMSIM_NMAX 16   /* arm joints (state_t.NMAX) */
#define ARMSIM_HMAX 8    /* hand joints (hand_t.NMAX) */

/* Stiff PD of the held hand joints: spring N.m/rad and implicit damping N.m.s/rad.
 * With damping c and stiffness k the held joint settles like x' = -(k/c) x
 * (time constant 10 ms), stable while dt k / c < 2 (dt up to 20 ms). */
#define ARMSIM_HAND_KP 100.0
#define ARMSIM_HAND_KV 1.0

typedef struct armsim_plant {
    mjModel *m;
    mjData *d;
    int n;                          /* arm joints */
    int jnt[ARMSIM_NMAX];           /* their joint ids, qpos order */
    int qadr[ARMSIM_NMAX], dadr[ARMSIM_NMAX];
    int act[ARMSIM_NMAX];           /* actuator driving each (-1: qfrc_applied) */
    double gear[ARMSIM_NMAX];       /* that actuator's gear[0] */
    double damping0[ARMSIM_NMAX];   /* the model's own dof_damping of the arm dofs */
    int nh;                         /* off-chain (hand) joints */
    int hjnt[ARMSIM_HMAX], hqadr[ARMSIM_HMAX], hdadr[ARMSIM_HMAX];
    int hact[ARMSIM_HMAX];          /* actuator on each hand joint, -1 if none (held at 0) */
    int hlimited[ARMSIM_HMAX];
    double hmin[ARMSIM_HMAX], hmax[ARMSIM_HMAX];  /* ranges (used where hlimited) */
    double href[ARMSIM_HMAX];       /* reference pose: qpos0 (the closed hand) */
    double hopen[ARMSIM_HMAX];      /* open pose: range end farthest from href */
    double htarget[ARMSIM_HMAX];    /* current PD target */
    int hand_commanded;             /* 0: held at href, 1: following hand_t */
    int key_rest;                   /* keyframe "rest" id, -1 if none */
    int ee_site, ee_body;
    double safe_damping;
    double wrench[6];               /* external wrench (xfrc_applied), world */
    int wrench_body;                /* -1: none */
    double tau_applied[ARMSIM_NMAX];/* joint torque applied in the last step */
    char path[1024];                /* the MJCF file MuJoCo loaded */
} armsim_plant;

/* Resolve `arm` (a shipped arm name in models_dir, or a model file: MJCF .xml,
 * URDF .urdf or DH .toml, the latter two converted with
 * `python -m codegen.convert` run by `python` in `repo`, into tmpdir) into an
 * MJCF path. Returns 0, or -1 with a message in err. Runs a process: setup only. */
int armsim_resolve_model(const char *arm, const char *models_dir, const char *repo,
                         const char *python, const char *tmpdir, char *out, size_t outlen,
                         char *err, size_t errlen);

/* Load the MJCF at path, set the time step dt (s, > 0), find the arm chain
 * (world -> site "EE"), reset to rest. safe_damping >= 0. Returns 0, or -1
 * with a message in err (load error, no EE site, too many joints, a ball or
 * free joint). */
int armsim_plant_open(armsim_plant *p, const char *path, double dt, double safe_damping,
                      char *err, size_t errlen);
void armsim_plant_close(armsim_plant *p);

/* Reset to rest (keyframe "rest", else qpos0), zero velocity, time 0 kept
 * as it is (the caller keeps its own clock), wrench cleared, hand held. */
void armsim_plant_reset(armsim_plant *p);

/* One step of dt: tau (n entries) if tau != NULL, else the safe action. */
void armsim_plant_step(armsim_plant *p, const double *tau);

/* Hand: hold at the reference pose (mode 0), open (1), close (2), or go to q
 * (3; nh entries, already validated). */
void armsim_plant_hand(armsim_plant *p, int mode, const double *q);

/* External wrench on body (1..nbody-1) or none (body -1). */
void armsim_plant_wrench(armsim_plant *p, int body, const double w[6]);

/* q, dq of the arm (n each) and the hand's positions (nh). */
void armsim_plant_read(const armsim_plant *p, double *q, double *dq, double *hand_q);

#endif
