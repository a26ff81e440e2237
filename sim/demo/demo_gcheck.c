/* demo_gcheck: compare the hand-written g(q) of demo_arm.c with MuJoCo.
 *
 * For N random postures q (uniform in [-pi, pi)^2, a fixed-seed LCG so runs
 * repeat) it sets qpos = q, qvel = 0, runs mj_forward and compares
 * demo_vertical2_g(q) with qfrc_bias, which at dq = 0 is exactly the gravity
 * holding torque. Prints one line
 *   gcheck: n=N max_rel_err=E max_abs_err_Nm=A tol=T -> PASS|FAIL
 * where the relative error of a sample is max_i |g_i - bias_i| / max_i |bias_i|.
 * Exit 0 on PASS, 1 on FAIL, 2 on usage / load errors.
 * Usage: demo_gcheck MODEL.xml [N=1000] [TOL=1e-12] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <mujoco/mujoco.h>

#include "demo_arm.h"

int main(int argc, char **argv)
{
    char err[1000] = "";
    mjModel *m;
    mjData *d;
    long n = 1000, k;
    double tol = 1e-12, max_rel = 0.0, max_abs = 0.0;
    unsigned long long state = 0x9e3779b97f4a7c15ULL;   /* LCG state: local, seeded */
    int i;

    if (argc < 2 || argc > 4) {
        fprintf(stderr, "usage: demo_gcheck MODEL.xml [N] [TOL]\n");
        return 2;
    }
    if (argc > 2)
        n = strtol(argv[2], NULL, 10);
    if (argc > 3)
        tol = strtod(argv[3], NULL);
    m = mj_loadXML(argv[1], NULL, err, sizeof err);
    if (m == NULL) {
        fprintf(stderr, "demo_gcheck: cannot load %s: %s\n", argv[1], err);
        return 2;
    }
    if (m->nq != 2 || m->nv != 2) {
        fprintf(stderr, "demo_gcheck: expected 2 joints, got nq=%d\n", m->nq);
        mj_deleteModel(m);
        return 2;
    }
    d = mj_makeData(m);
    for (k = 0; k < n; ++k) {
        double g[2], scale = 0.0, e = 0.0;
        for (i = 0; i < 2; ++i) {
            state = state * 6364136223846793005ULL + 1442695040888963407ULL;
            d->qpos[i] = ((double)(state >> 11) / 9007199254740992.0 * 2.0 - 1.0) * 3.14159265358979323846;
            d->qvel[i] = 0.0;
        }
        mj_forward(m, d);
        demo_vertical2_g(d->qpos, g);
        for (i = 0; i < 2; ++i) {
            if (fabs(d->qfrc_bias[i]) > scale)
                scale = fabs(d->qfrc_bias[i]);
            if (fabs(g[i] - d->qfrc_bias[i]) > e)
                e = fabs(g[i] - d->qfrc_bias[i]);
        }
        if (e > max_abs)
            max_abs = e;
        if (e / scale > max_rel || !isfinite(e / scale))
            max_rel = isfinite(e / scale) ? e / scale : INFINITY;
    }
    printf("gcheck: n=%ld max_rel_err=%.3e max_abs_err_Nm=%.3e tol=%.1e -> %s\n", n, max_rel,
           max_abs, tol, max_rel <= tol ? "PASS" : "FAIL");
    mj_deleteData(d);
    mj_deleteModel(m);
    return max_rel <= tol ? 0 : 1;
}
