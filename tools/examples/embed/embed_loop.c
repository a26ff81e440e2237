/* embed_loop: armctl inside a 1 kHz control loop, the way firmware or a
 * custom real-time process would embed it, with MuJoCo 2.2 standing in for
 * the arm.
 *
 * Every tick (1 ms of simulated time, the model's timestep): read the state
 * (q, dq), run one OSC step (EE position, plus a Damping null-space
 * controller), write the torques, step the plant. The controller's memory
 * is one static block sized at start-up; the loop allocates nothing.
 *
 * Builds from an installed armctl alone (`make install PREFIX=...`):
 *   cc -std=c99 embed_loop.c $(pkg-config --cflags armctl) \
 *      -larmctl_ur5 $(pkg-config --libs armctl) -lmujoco -o embed_loop
 * (or `make` with the Makefile beside this file). Run:
 *   ./embed_loop $(pkg-config --variable=modeldir armctl)/ur5.xml [seconds]
 * Prints the final distance to the target; exits 0 if it is under 5 mm. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <mujoco/mujoco.h>

#include <armctl/arms/ur5.h>
#include <armctl/nullspace.h>
#include <armctl/osc.h>

static double work[4096]; /* controller workspace: doubles, so 8-byte aligned */

/* Distance (m) from the EE position in T (4 x 4) to target (3). */
static double distance(const double T[16], const double target[3])
{
    const double dx = T[3] - target[0], dy = T[7] - target[1], dz = T[11] - target[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s MODEL.xml [seconds]\n", argv[0]);
        return 2;
    }
    const double seconds = argc > 2 ? atof(argv[2]) : 3.0;
    const armctl_model *arm = &ur5_model;
    const int n = arm->ndof;

    char err[1000];
    mjModel *m = mj_loadXML(argv[1], NULL, err, sizeof err);
    if (!m) {
        fprintf(stderr, "embed_loop: %s\n", err);
        return 2;
    }
    mjData *d = mj_makeData(m);
    int qadr[ARMCTL_NMAX], vadr[ARMCTL_NMAX], act[ARMCTL_NMAX];
    for (int i = 0; i < n; i++) { /* the plant's joints and motors, by the descriptor's names */
        const int j = mj_name2id(m, mjOBJ_JOINT, arm->joint_names[i]);
        act[i] = mj_name2id(m, mjOBJ_ACTUATOR, arm->joint_names[i]);
        if (j < 0 || act[i] < 0) {
            fprintf(stderr, "embed_loop: no joint/motor %s in %s\n", arm->joint_names[i], argv[1]);
            return 2;
        }
        qadr[i] = m->jnt_qposadr[j];
        vadr[i] = m->jnt_dofadr[j];
        d->qpos[qadr[i]] = arm->q_rest[i];
    }
    mj_forward(m, d);

    armctl_null damping;
    armctl_osc osc;
    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg); /* x y z, use_g */
    cfg.kp = 100.0;
    cfg.n_null = 1;
    cfg.null_controllers[0] = &damping;
    if (armctl_null_damping_init(&damping, arm, 10.0, 1) ||
        armctl_osc_worksize(arm) > sizeof work ||
        armctl_osc_init(&osc, arm, &cfg, work, sizeof work)) {
        fprintf(stderr, "embed_loop: controller set-up failed\n");
        return 2;
    }

    /* target: 10 cm away from the rest posture's EE in each axis */
    double q[ARMCTL_NMAX], dq[ARMCTL_NMAX], u[ARMCTL_NMAX], T[16];
    for (int i = 0; i < n; i++)
        q[i] = arm->q_rest[i];
    arm->T(q, arm->ee_frame, T);
    const double target[6] = {T[3] + 0.1, T[7] - 0.1, T[11] + 0.1, 0, 0, 0};
    const double e0 = distance(T, target);

    const long ticks = (long)(seconds / m->opt.timestep + 0.5);
    for (long k = 0; k < ticks; k++) {
        for (int i = 0; i < n; i++) { /* read state */
            q[i] = d->qpos[qadr[i]];
            dq[i] = d->qvel[vadr[i]];
        }
        const int rc = armctl_osc_generate(&osc, q, dq, target, NULL, arm->ee_frame, NULL, u);
        if (rc) {
            fprintf(stderr, "embed_loop: tick %ld: %s (%s)\n", k, armctl_strerror(rc),
                    armctl_osc_err_arg(&osc));
            return 1;
        }
        for (int i = 0; i < n; i++) /* write torque (the motors saturate at ctrlrange) */
            d->ctrl[act[i]] = u[i];
        mj_step(m, d);
    }

    for (int i = 0; i < n; i++)
        q[i] = d->qpos[qadr[i]];
    arm->T(q, arm->ee_frame, T);
    const double e = distance(T, target);
    printf("embed_loop: %ld ticks at %.0f Hz, EE distance to target %.4g m at start, %.4g m at the end\n",
           ticks, 1.0 / m->opt.timestep, e0, e);
    mj_deleteData(d);
    mj_deleteModel(m);
    return e < 0.005 ? 0 : 1;
}
