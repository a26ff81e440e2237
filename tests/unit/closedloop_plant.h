/* closedloop_plant: the MuJoCo 2.2 plant the in-process closed-loop tests
 * (test_closedloop, test_closedloop2) drive, and their target rule.
 *
 * Plant: sim/models/NAME.xml (MODELS_DIR) at its 1 ms timestep, torques
 * through the model's motors with their ctrlrange lifted (this checks the
 * control law; saturating to tau_max is the daemon's job). Joints outside the
 * arm chain (the Jaco2's fingers) are held rigid at qpos0 by a stiff PD:
 * HOLD_KP N m/rad through qfrc_applied and HOLD_KD N m s/rad of joint damping,
 * which MuJoCo's Euler integrator treats implicitly (HOLD_KD = HOLD_KP * dt),
 * as the generated model assumes (side branches are lumped). Failures are
 * cmocka failures. */
#ifndef ARMCTL_CLOSEDLOOP_PLANT_H
#define ARMCTL_CLOSEDLOOP_PLANT_H

#include <mujoco/mujoco.h>

#include "armctl/model.h"

#define HOLD_KP 1e5
#define HOLD_KD 100.0

typedef struct {
    mjModel *mm;
    mjData *d;
    const armctl_model *am;
    int n, site;
    int qadr[ARMCTL_NMAX], vadr[ARMCTL_NMAX], act[ARMCTL_NMAX];
    int nhold, hq[32], hv[32];
    double href[32], hkp[32];
} plant;

/* Load am's model file, map its arm joints and motors, lift their ctrlrange, hold the rest. */
void plant_open(plant *p, const armctl_model *am);
/* Free the MuJoCo model and data. */
void plant_close(plant *p);
/* mj_resetData, then the arm joints at q and dq (NULL: at rest), then mj_forward. */
void plant_reset(plant *p, const double q[], const double dq[]);
/* The arm joints' q and dq now. */
void plant_state(const plant *p, double q[], double dq[]);
/* One mj_step with torques u on the arm's motors (and the hold on the rest). */
void plant_step(plant *p, const double u[]);
/* MuJoCo's own EE site pose (after mj_forward): position and quaternion. */
void plant_ee(plant *p, double x[3], double quat[4]);
/* Next accepted target pose [x y z a b g] (rxyz), its quaternion and a configuration
 * reaching it, drawn with urand_lcg(s): see the rule at its definition. */
void draw_target(unsigned long long *s, const armctl_model *m, const int dof[6],
                 const double start[3], double pose[6], double quat[4], double qgoal[]);

#endif
