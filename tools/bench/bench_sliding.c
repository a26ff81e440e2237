/* bench_sliding: one Cartesian Sliding step of the C core on one generated arm.
 *
 * Usage: bench_sliding_<arm> [batches]   (ARM_DESC set with -D at build time)
 *
 * The step timed is what tools/bench/bench_sliding.py's numpy baseline does:
 * abr_control's defaults (kd = 160, lamb = 30, cartesian), the EE's 3-D
 * position with target velocity and acceleration given, at 256 random
 * states (q uniform in +-pi, dq in +-1, targets the EE position at another
 * random q, velocity and acceleration in +-0.5). Calls are timed in batches
 * of BATCH consecutive calls over different states (per-call = batch /
 * BATCH); median and p99 are over batches (bench_timing.h).
 *
 * Prints `bench: <arm>_sliding_step_c median_us=X p99_us=Y`; bench_sliding.py
 * adds `vs=<arm>_sliding_step_numpy ratio=R`. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "armctl/sliding.h"
#include "bench_timing.h"

#ifndef ARM_DESC
#error "build with -DARM_DESC=<generated descriptor symbol>"
#endif
extern const armctl_model ARM_DESC;

#define NSTATES 256
#define BATCH 16
#define NMAX ARMCTL_NMAX

static double q[NSTATES][NMAX], dq[NSTATES][NMAX], tgt[NSTATES][3], tv[NSTATES][3], ta[NSTATES][3];
static double ws[4096];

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
    armctl_sliding c;
    armctl_sliding_config cfg;
    unsigned long long s = 88172645463325252ULL;
    double u[NMAX], sink = 0;

    armctl_sliding_config_default(&cfg);
    if (armctl_sliding_worksize(m) > sizeof ws || armctl_sliding_init(&c, m, &cfg, ws, sizeof ws)) {
        fprintf(stderr, "bench_sliding: init failed\n");
        return 1;
    }
    for (int k = 0; k < NSTATES; k++) {
        double T[16], qt[NMAX];
        for (int i = 0; i < n; i++) {
            q[k][i] = -3.141592653589793 + 6.283185307179586 * urand(&s);
            dq[k][i] = -1.0 + 2.0 * urand(&s);
            qt[i] = -3.141592653589793 + 6.283185307179586 * urand(&s);
        }
        m->T(qt, m->ee_frame, T);
        tgt[k][0] = T[3]; tgt[k][1] = T[7]; tgt[k][2] = T[11];
        for (int i = 0; i < 3; i++) {
            tv[k][i] = urand(&s) - 0.5;
            ta[k][i] = urand(&s) - 0.5;
        }
        if (armctl_sliding_generate(&c, q[k], dq[k], tgt[k], tv[k], ta[k], m->ee_frame, NULL, u))
            return 1;
    }
    double *t = malloc(sizeof(double) * (size_t)batches), med, p99;
    if (!t)
        return 1;
    for (int b = 0; b < batches; b++) {
        const int k0 = (b * BATCH) % NSTATES;
        const double t0 = bench_now_us();
        for (int j = 0; j < BATCH; j++) {
            const int k = (k0 + j) % NSTATES;
            armctl_sliding_generate(&c, q[k], dq[k], tgt[k], tv[k], ta[k], m->ee_frame, NULL, u);
            sink += u[0];
        }
        t[b] = (bench_now_us() - t0) / BATCH;
    }
    bench_stats(t, batches, &med, &p99);
    free(t);
    if (!isfinite(sink))
        return 1;
    printf("bench: %s_sliding_step_c median_us=%.4f p99_us=%.4f\n", m->name, med, p99);
    return 0;
}
