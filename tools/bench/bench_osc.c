/* bench_osc: one OSC step of the C core on one generated arm.
 *
 * Usage: bench_osc_<arm> [batches]   (ARM_DESC set with -D at build time)
 *
 * The step timed is what tools/bench/bench_osc.py's numpy baseline does:
 * 6-DOF control of the EE ([x y z a b g], kp = 100, ko = kp, kv = sqrt(kp +
 * ko), no vmax, use_g) with one Damping(kv = 10) null-space controller, at
 * 256 random states (q uniform in +-pi, dq in +-1, targets the EE pose at
 * another random q) chosen so that the singular branch is not taken (the
 * run fails if a timed step takes it). Calls are timed in batches of BATCH
 * consecutive calls over different states (per-call = batch / BATCH); median
 * and p99 are over batches (bench_timing.h).
 *
 * Prints `bench: <arm>_osc_step_c median_us=X p99_us=Y`; bench_osc.py adds
 * `vs=<arm>_osc_step_numpy ratio=R`. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "armctl/osc.h"
#include "armctl/rot.h"
#include "bench_timing.h"

#ifndef ARM_DESC
#error "build with -DARM_DESC=<generated descriptor symbol>"
#endif
extern const armctl_model ARM_DESC;

#define NSTATES 256
#define BATCH 16
#define NMAX ARMCTL_NMAX

static double q[NSTATES][NMAX], dq[NSTATES][NMAX], tgt[NSTATES][6];
static double ws[8192];

static double urand(unsigned long long *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

int main(int argc, char **argv)
{
    const armctl_model *m = &ARM_DESC;
    const int n = m->ndof, batches = argc > 1 ? atoi(argv[1]) : 4000;
    const int rx = armctl_rot_axes_from_string("rxyz");
    armctl_null damp;
    armctl_osc c;
    armctl_osc_config cfg;
    unsigned long long s = 88172645463325252ULL;
    double u[NMAX], sink = 0;

    if (armctl_null_damping_init(&damp, m, 10.0, 1))
        return 1;
    armctl_osc_config_default(&cfg);
    cfg.kp = 100;
    for (int i = 0; i < 6; i++)
        cfg.ctrlr_dof[i] = 1;
    cfg.n_null = 1;
    cfg.null_controllers[0] = &damp;
    if (armctl_osc_worksize(m) > sizeof ws || armctl_osc_init(&c, m, &cfg, ws, sizeof ws)) {
        fprintf(stderr, "bench_osc: init failed\n");
        return 1;
    }
    for (int k = 0; k < NSTATES;) {
        double T[16], qt[NMAX];
        for (int i = 0; i < n; i++) {
            q[k][i] = -3.141592653589793 + 6.283185307179586 * urand(&s);
            dq[k][i] = -1.0 + 2.0 * urand(&s);
            qt[i] = -3.141592653589793 + 6.283185307179586 * urand(&s);
        }
        m->T(qt, m->ee_frame, T);
        const double R[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
        tgt[k][0] = T[3]; tgt[k][1] = T[7]; tgt[k][2] = T[11];
        armctl_rot_mat_to_euler(R, rx, tgt[k] + 3);
        if (armctl_osc_generate(&c, q[k], dq[k], tgt[k], NULL, m->ee_frame, NULL, u))
            return 1;
        if (!c.singular) /* keep only states of the regular branch */
            k++;
    }
    double *t = malloc(sizeof(double) * (size_t)batches), med, p99;
    if (!t)
        return 1;
    int singular = 0;
    for (int b = 0; b < batches; b++) {
        const int k0 = (b * BATCH) % NSTATES;
        const double t0 = bench_now_us();
        for (int j = 0; j < BATCH; j++) {
            const int k = (k0 + j) % NSTATES;
            armctl_osc_generate(&c, q[k], dq[k], tgt[k], NULL, m->ee_frame, NULL, u);
            singular |= c.singular;
            sink += u[0];
        }
        t[b] = (bench_now_us() - t0) / BATCH;
    }
    bench_stats(t, batches, &med, &p99);
    free(t);
    if (singular || !isfinite(sink)) {
        fprintf(stderr, "bench_osc: a timed step took the singular branch\n");
        return 1;
    }
    printf("bench: %s_osc_step_c median_us=%.4f p99_us=%.4f\n", m->name, med, p99);
    return 0;
}
