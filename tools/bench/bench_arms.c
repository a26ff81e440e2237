/* bench_arms: time one generated arm's dynamics against MuJoCo 2.2 in one process.
 *
 * Usage: bench_arm_<arm> MODEL.xml [batches]
 *
 * The generated descriptor (ARM_DESC, set with -D at build time) and MuJoCo
 * run on the same MJCF file at the same random states (joints off the arm
 * chain, e.g. the Jaco2's fingers, stay at qpos0 with zero velocity). Timed:
 * the generated M, g, Cdq, Cv (v = another state's q), J(EE), T(EE), dJ(EE) and C (when generated), and
 * the fused osc_terms(EE), against exactly mj_kinematics + mj_comPos + mj_crb
 * + mj_fullM + mj_jacSite + mj_rne(flg_acc=0) (the baseline), and, for
 * information, the same sequence with mj_comVel added (without it mj_rne's
 * velocity product uses stale cvel, so that baseline is cheaper than a
 * correct one).
 *
 * Trade-off in the timing: calls are timed in batches of BATCH consecutive
 * calls over different states (per-call time = batch time / BATCH), because
 * clock_gettime costs tens of ns, comparable to the smallest functions. The
 * median and p99 are over batches, so p99 is a tail of batch means, not of
 * single calls. The fused call and the MuJoCo baselines are timed in
 * alternating batches so that the ratio compares them under the same load. Before timing, one state is cross-checked (M, g + Cdq, J)
 * against MuJoCo and the largest differences are printed, so the comparison
 * is known to be between equal computations.
 *
 * Prints `bench: <arm>_<fn> median_us=X p99_us=Y [vs=... ratio=R] ...` lines.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "armctl/model.h"
#include "armctl/rot.h"    /* ARMCTL_PI */
#include "bench_timing.h"  /* the clock and median/p99 every bench line shares */

#ifndef ARM_DESC
#error "build with -DARM_DESC=<generated descriptor symbol>"
#endif
extern const armctl_model ARM_DESC;

#define NSTATES 256   /* distinct random states cycled through */
#define BATCH 16      /* calls per timed batch */
#define NMAX 16

typedef struct {
    const armctl_model *arm;
    const mjModel *m;
    mjData *d;
    int n, ee, ee_site;
    int qadr[NMAX], dofadr[NMAX];
    double q[NSTATES][NMAX], dq[NSTATES][NMAX];
    /* outputs (written by every timed call, so none is optimised away) */
    double T[16], J[6 * NMAX], dJ[6 * NMAX], M[NMAX * NMAX], C[NMAX * NMAX], g[NMAX], c[NMAX];
    double *mjM, *jacp, *jacr, *bias; /* MuJoCo side, nv-sized */
    double sink;
} bench;


/* Uniform in [lo, hi) from a caller-held xorshift64 state. */
static double uniform(unsigned long long *s, double lo, double hi)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return lo + (hi - lo) * (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* Load MuJoCo state k into the chain joints. The other joints were set to
 * qpos0 with zero velocity once in main and nothing changes them, so the
 * baseline pays only for the n writes the generated code's q/dq arguments
 * replace. */
static void mj_set_state(bench *b, int k)
{
    int i;
    for (i = 0; i < b->n; i++) {
        b->d->qpos[b->qadr[i]] = b->q[k][i];
        b->d->qvel[b->dofadr[i]] = b->dq[k][i];
    }
}

enum fn { F_M, F_G, F_CDQ, F_CV, F_J, F_T, F_OSC, F_DJ, F_C, F_MJSEQ, F_MJSEQ_VEL };

static void call(bench *b, enum fn f, int k)
{
    const armctl_model *a = b->arm;
    const double *q = b->q[k], *dq = b->dq[k];
    switch (f) {
    case F_M: a->M(q, b->M); break;
    case F_G: a->g(q, b->g); break;
    case F_CDQ: a->Cdq(q, dq, b->c); break;
    case F_CV: a->Cv(q, dq, b->q[(k + 1) % NSTATES], b->c); break;
    case F_J: a->J(q, b->ee, NULL, b->J); break;
    case F_T: a->T(q, b->ee, b->T); break;
    case F_OSC: a->osc_terms(q, dq, b->ee, NULL, b->T, b->J, b->M, b->g, b->c); break;
    case F_DJ: a->dJ(q, dq, b->ee, NULL, b->dJ); break;
    case F_C: a->C(q, dq, b->C); break;
    case F_MJSEQ:
    case F_MJSEQ_VEL:
        mj_set_state(b, k);
        mj_kinematics(b->m, b->d);
        mj_comPos(b->m, b->d);
        if (f == F_MJSEQ_VEL) mj_comVel(b->m, b->d);
        mj_crb(b->m, b->d);
        mj_fullM(b->m, b->mjM, b->d->qM);
        mj_jacSite(b->m, b->d, b->jacp, b->jacr, b->ee_site);
        mj_rne(b->m, b->d, 0, b->bias);
        break;
    }
}

/* Time the nf functions fs[] over `batches` rounds; each round runs one batch
 * of every function in turn, so functions compared with each other see the
 * same machine load (the machine is shared). Per-call median and p99 in us. */
static void time_fns(bench *b, const enum fn *fs, int nf, int batches, double *med, double *p99)
{
    double *s = malloc(sizeof(double) * (size_t)batches * (size_t)nf);
    int i, j, r, k = 0;
    if (!s) { fprintf(stderr, "bench_arms: out of memory\n"); exit(1); }
    for (r = 0; r < nf; r++)
        for (i = 0; i < 200; i++) call(b, fs[r], i % NSTATES); /* warm caches and branch predictors */
    for (i = 0; i < batches; i++) {
        for (r = 0; r < nf; r++) {
            double t0 = bench_now_us();
            for (j = 0; j < BATCH; j++) {
                call(b, fs[r], (k + j) % NSTATES);
            }
            s[r * batches + i] = (bench_now_us() - t0) / BATCH;
        }
        k = (k + BATCH) % NSTATES;
        b->sink += b->M[0] + b->g[0] + b->c[0] + b->J[0] + b->T[3] + b->dJ[0] + b->C[0] + b->bias[0] + b->mjM[0];
    }
    for (r = 0; r < nf; r++) {
        bench_stats(s + r * batches, batches, &med[r], &p99[r]);
    }
    free(s);
}

/* Largest |ours - MuJoCo| of M, g + Cdq and J(EE) at state k (MuJoCo with mj_comVel). */
static void cross_check(bench *b, int k, double *eM, double *eb, double *eJ)
{
    int n = b->n, nv = b->m->nv, i, j;
    *eM = *eb = *eJ = 0.0;
    call(b, F_MJSEQ_VEL, k);
    call(b, F_OSC, k);
    for (i = 0; i < n; i++) {
        double bi = b->bias[b->dofadr[i]];
        *eb = fmax(*eb, fabs(b->g[i] + b->c[i] - bi));
        for (j = 0; j < n; j++) {
            double mij = b->mjM[b->dofadr[i] * nv + b->dofadr[j]];
            if (i == j) mij -= b->m->dof_armature[b->dofadr[i]]; /* armature is plant, not M */
            *eM = fmax(*eM, fabs(b->M[i * n + j] - mij));
        }
        for (j = 0; j < 3; j++) {
            *eJ = fmax(*eJ, fabs(b->J[j * n + i] - b->jacp[j * nv + b->dofadr[i]]));
            *eJ = fmax(*eJ, fabs(b->J[(3 + j) * n + i] - b->jacr[j * nv + b->dofadr[i]]));
        }
    }
}

int main(int argc, char **argv)
{
    static bench b; /* large; main's storage, not shared state */
    char err[1000];
    const char *ee_name;
    unsigned long long rng = 0x9E3779B97F4A7C15ULL;
    int batches = argc > 2 ? atoi(argv[2]) : 4000;
    int i, k;
    double med, p99, mj_med, mj_p99, mjv_med, mjv_p99, eM, eb, eJ;
    const char *name;
    static const struct { enum fn f; const char *suffix; } fns[] = {
        {F_M, "M"}, {F_G, "g"}, {F_CDQ, "Cdq"}, {F_CV, "Cv"}, {F_J, "J_EE"}, {F_T, "T_EE"},
        {F_DJ, "dJ_EE"}, {F_C, "C"},
    };

    if (argc < 2) {
        fprintf(stderr, "usage: %s MODEL.xml [batches]\n", argv[0]);
        return 2;
    }
    b.arm = &ARM_DESC;
    name = b.arm->name;
    b.n = b.arm->ndof;
    b.ee = b.arm->ee_frame;
    if (b.n > NMAX) { fprintf(stderr, "bench_arms: ndof %d > %d\n", b.n, NMAX); return 1; }
    b.m = mj_loadXML(argv[1], NULL, err, sizeof err);
    if (!b.m) { fprintf(stderr, "bench_arms: %s: %s\n", argv[1], err); return 1; }
    b.d = mj_makeData(b.m);
    ee_name = b.arm->frame_names[b.ee];
    b.ee_site = mj_name2id(b.m, mjOBJ_SITE, ee_name);
    if (b.ee_site < 0) { fprintf(stderr, "bench_arms: no site %s in %s\n", ee_name, argv[1]); return 1; }
    for (i = 0; i < b.n; i++) {
        int jid = mj_name2id(b.m, mjOBJ_JOINT, b.arm->joint_names[i]);
        if (jid < 0) { fprintf(stderr, "bench_arms: no joint %s\n", b.arm->joint_names[i]); return 1; }
        b.qadr[i] = b.m->jnt_qposadr[jid];
        b.dofadr[i] = b.m->jnt_dofadr[jid];
    }
    for (k = 0; k < NSTATES; k++)
        for (i = 0; i < b.n; i++) {
            b.q[k][i] = uniform(&rng, -ARMCTL_PI, ARMCTL_PI);
            if (b.arm->joint_types[i] == ARMCTL_JOINT_SLIDE) b.q[k][i] *= 0.1;
            b.dq[k][i] = uniform(&rng, -2.0, 2.0);
        }
    b.mjM = calloc((size_t)(b.m->nv * b.m->nv), sizeof(double));
    b.jacp = calloc((size_t)(3 * b.m->nv), sizeof(double));
    b.jacr = calloc((size_t)(3 * b.m->nv), sizeof(double));
    b.bias = calloc((size_t)b.m->nv, sizeof(double));
    if (!b.mjM || !b.jacp || !b.jacr || !b.bias) { fprintf(stderr, "bench_arms: out of memory\n"); return 1; }

    mju_copy(b.d->qpos, b.m->qpos0, b.m->nq);
    mju_zero(b.d->qvel, b.m->nv);
    cross_check(&b, 0, &eM, &eb, &eJ);

    for (i = 0; i < (int)(sizeof fns / sizeof fns[0]); i++) {
        if (fns[i].f == F_DJ && !b.arm->dJ) continue;
        if (fns[i].f == F_C && !b.arm->C) continue;
        time_fns(&b, &fns[i].f, 1, batches, &med, &p99);
        printf("bench: %s_%s median_us=%.4f p99_us=%.4f ndof=%d\n", name, fns[i].suffix, med, p99, b.n);
    }
    {
        /* the fused call and both baselines, interleaved */
        const enum fn cmp[3] = {F_OSC, F_MJSEQ, F_MJSEQ_VEL};
        double md[3], pp[3];
        time_fns(&b, cmp, 3, batches, md, pp);
        med = md[0]; p99 = pp[0];
        mj_med = md[1]; mj_p99 = pp[1];
        mjv_med = md[2]; mjv_p99 = pp[2];
    }
    printf("bench: %s_mujoco_sequence median_us=%.4f p99_us=%.4f nv=%d\n", name, mj_med, mj_p99, b.m->nv);
    printf("bench: %s_mujoco_sequence_comvel median_us=%.4f p99_us=%.4f nv=%d\n", name, mjv_med, mjv_p99, b.m->nv);
    printf("bench: %s_osc_terms median_us=%.4f p99_us=%.4f vs=mujoco_sequence ratio=%.2f "
           "ratio_comvel=%.2f maxdiff_M=%.2g maxdiff_bias=%.2g maxdiff_J=%.2g\n",
           name, med, p99, mj_med / med, mjv_med / med, eM, eb, eJ);
    if (b.sink == 12345.6789) printf("#\n"); /* keeps every output live */
    free(b.mjM); free(b.jacp); free(b.jacr); free(b.bias);
    mj_deleteData(b.d);
    mj_deleteModel((mjModel *)b.m);
    return 0;
}
