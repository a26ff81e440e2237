/* mj_ref: the in-process MuJoCo 2.2 run the lockstep test compares armsim
 * against, with nothing of armsim in it (plain mj_* calls).
 *
 *   mj_ref MODEL.xml NSTEPS DT
 *
 * Resets to the keyframe "rest", then for k = 0..NSTEPS prints state k in
 * fake_ctrl's log format ("seq utime q.. dq..", %a) and, for k < NSTEPS,
 * sets ctrl = fake_script_tau(k) and calls mj_step. For models whose joints
 * are all arm joints driven by gear-1 motors in joint order (the UR5). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <mujoco/mujoco.h>
#include "fake_script.h"

int main(int argc, char **argv)
{
    char err[1000] = "";
    mjModel *m;
    mjData *d;
    long n;
    double dt, tau[64];
    int key;
    if (argc != 4) {
        fprintf(stderr, "usage: mj_ref MODEL.xml NSTEPS DT\n");
        return 2;
    }
    n = atol(argv[2]);
    dt = atof(argv[3]);
    m = mj_loadXML(argv[1], NULL, err, sizeof err);
    if (!m || m->nu > 64 || m->nu != m->nv) {
        fprintf(stderr, "mj_ref: %s: %s\n", argv[1], m ? "needs one motor per dof" : err);
        return 2;
    }
    m->opt.timestep = dt;
    d = mj_makeData(m);
    key = mj_name2id(m, mjOBJ_KEY, "rest");
    if (key >= 0)
        mj_resetDataKeyframe(m, d, key);
    mj_forward(m, d);
    for (long k = 0; k <= n; k++) {
        printf("%ld %lld", k, (long long)llround((double)k * dt * 1e6));
        for (int i = 0; i < m->nq; i++)
            printf(" %a", d->qpos[i]);
        for (int i = 0; i < m->nv; i++)
            printf(" %a", d->qvel[i]);
        printf("\n");
        if (k == n)
            break;
        fake_script_tau(k, m->nu, tau);
        for (int i = 0; i < m->nu; i++)
            d->ctrl[i] = tau[i];
        mj_step(m, d);
    }
    mj_deleteData(d);
    mj_deleteModel(m);
    return 0;
}
