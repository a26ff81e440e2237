/* bench_la: time the math kernel (armctl_la_*, armctl_rot_*) on the sizes an
 * arm controller uses, against MuJoCo 2.2's own C routines where MuJoCo has
 * the same operation (mju_cholFactor/mju_cholSolve, mju_mulMatMat,
 * mju_mat2Quat, mju_mulQuat).
 *
 * Calls are timed in batches over NIN different inputs (per-call time =
 * batch time / batch size; clock_gettime costs tens of ns, comparable to the
 * smallest functions), so median and p99 are over batch means. The batch
 * size is calibrated so a batch lasts about BATCH_US (1 call for the
 * microsecond routines): on this shared 2-core machine longer batches
 * catch scheduler preemptions and turn p99 into a measure of the load. Both
 * sides of a comparison do the same work: MuJoCo's Cholesky is in place, so
 * its input copy is timed too, as ours writes L from A.
 *
 * Prints `bench: NAME median_us=X p99_us=Y [vs=BASELINE ratio=R]`, ratio =
 * baseline median / ours (> 1: ours is faster). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "armctl/la.h"
#include "armctl/rot.h"
#include "bench_timing.h"

#define NIN 64
#define BATCH_MAX 32
#define BATCH_US 2.0 /* target batch length: short, so few batches see a preemption */
#define NBATCH 3000

typedef struct {
    double A[NIN][36], J[NIN][42], B[NIN][36], R[NIN][9], q[NIN][4], q2[NIN][4], b[NIN][6];
    double out[64], L[36], sink;
    double t[NBATCH]; /* batch times */
} inputs;

typedef void (*bench_fn)(inputs *in, int i);

/* median and p99 (us per call) of NBATCH batches */
static void run(inputs *in, bench_fn f, double *med, double *p99)
{
    double *t = in->t;
    const double w0 = bench_now_us();
    for (int w = 0; w < 200; w++) /* warm up caches and branch predictors; calibrate */
        f(in, w % NIN);
    const double per_call = (bench_now_us() - w0) / 200;
    int batch = (int)(BATCH_US / (per_call > 1e-3 ? per_call : 1e-3));
    batch = batch < 1 ? 1 : (batch > BATCH_MAX ? BATCH_MAX : batch);
    for (int k = 0; k < NBATCH; k++) {
        const double t0 = bench_now_us();
        for (int j = 0; j < batch; j++)
            f(in, (k * batch + j) % NIN);
        t[k] = (bench_now_us() - t0) / batch;
    }
    bench_stats(t, NBATCH, med, p99);
}

static void f_chol6(inputs *in, int i)
{
    armctl_la_chol(in->A[i], 6, in->L);
    armctl_la_chol_solve(in->L, 6, in->b[i], 1, in->out);
    in->sink += in->out[0];
}

static void f_mj_chol6(inputs *in, int i)
{
    memcpy(in->L, in->A[i], sizeof in->L);
    mju_cholFactor(in->L, 6, 0.0);
    mju_cholSolve(in->out, in->L, in->b[i], 6);
    in->sink += in->out[0];
}

static void f_inv_spd6(inputs *in, int i)
{
    armctl_la_inv_spd(in->A[i], 6, in->out);
    in->sink += in->out[0];
}

static void f_lu6(inputs *in, int i)
{
    int piv[6], sign;
    double LU[36];
    armctl_la_lu(in->B[i], 6, LU, piv, &sign);
    armctl_la_lu_solve(LU, piv, 6, in->b[i], 1, in->out);
    in->sink += in->out[0];
}

static void f_mul6(inputs *in, int i)
{
    armctl_la_mul(in->A[i], in->B[i], 6, 6, 6, in->out);
    in->sink += in->out[0];
}

static void f_mj_mul6(inputs *in, int i)
{
    mju_mulMatMat(in->out, in->A[i], in->B[i], 6, 6, 6);
    in->sink += in->out[0];
}

static void f_pinv6(inputs *in, int i)
{
    double work[6 * 6 * 3 + 6]; /* armctl_la_pinv_work(6, 6) */
    armctl_la_pinv(in->B[i], 6, 6, 1e-15, in->out, work);
    in->sink += in->out[0];
}

static void f_pinv6x7(inputs *in, int i)
{
    double work[36 + 42 + 6 + 42]; /* armctl_la_pinv_work(6, 7) */
    armctl_la_pinv(in->J[i], 6, 7, 1e-15, in->out, work);
    in->sink += in->out[0];
}

static void f_svd6x7(inputs *in, int i)
{
    double U[36], s[6], V[42], work[42]; /* armctl_la_svd_work(6, 7) */
    armctl_la_svd(in->J[i], 6, 7, U, s, V, work);
    in->sink += s[0];
}

static void f_mat2quat(inputs *in, int i)
{
    armctl_rot_mat_to_quat(in->R[i], in->out);
    in->sink += in->out[0];
}

static void f_mj_mat2quat(inputs *in, int i)
{
    mju_mat2Quat(in->out, in->R[i]);
    in->sink += in->out[0];
}

static void f_quatmul(inputs *in, int i)
{
    armctl_rot_quat_mul(in->q[i], in->q2[i], in->out);
    in->sink += in->out[0];
}

static void f_mj_quatmul(inputs *in, int i)
{
    mju_mulQuat(in->out, in->q[i], in->q2[i]);
    in->sink += in->out[0];
}

static void f_slerp(inputs *in, int i)
{
    armctl_rot_slerp(in->q[i], in->q2[i], 0.37, in->out);
    in->sink += in->out[0];
}

static void f_euler2quat(inputs *in, int i)
{
    armctl_rot_euler_to_quat(in->b[i], 22 /* rxyz */, in->out);
    in->sink += in->out[0];
}

static void report(const char *name, inputs *in, bench_fn f, const char *bname, bench_fn base)
{
    double med, p99;
    run(in, f, &med, &p99);
    if (base) {
        double bmed, bp99;
        run(in, base, &bmed, &bp99);
        printf("bench: %s median_us=%.4f p99_us=%.4f vs=%s ratio=%.2f\n", name, med, p99, bname,
               bmed / med);
    } else {
        printf("bench: %s median_us=%.4f p99_us=%.4f\n", name, med, p99);
    }
}

int main(void)
{
    static inputs in; /* large; main-only */
    srand(1);
    for (int k = 0; k < NIN; k++) {
        double G[36];
        for (int i = 0; i < 36; i++) {
            G[i] = 2.0 * rand() / RAND_MAX - 1.0;
            in.B[k][i] = 2.0 * rand() / RAND_MAX - 1.0;
        }
        armctl_la_mul_nt(G, G, 6, 6, 6, in.A[k]); /* SPD like an inertia matrix */
        for (int i = 0; i < 6; i++)
            in.A[k][i * 6 + i] += 1.0;
        for (int i = 0; i < 42; i++)
            in.J[k][i] = 2.0 * rand() / RAND_MAX - 1.0;
        for (int i = 0; i < 6; i++)
            in.b[k][i] = 2.0 * rand() / RAND_MAX - 1.0;
        double r[4], r2[4];
        for (int i = 0; i < 4; i++) {
            r[i] = 2.0 * rand() / RAND_MAX - 1.0;
            r2[i] = 2.0 * rand() / RAND_MAX - 1.0;
        }
        armctl_rot_quat_normalize(r, in.q[k]);
        armctl_rot_quat_normalize(r2, in.q2[k]);
        armctl_rot_quat_to_mat(in.q[k], in.R[k]);
    }
    if (armctl_rot_axes_from_string("rxyz") != 22) {
        fprintf(stderr, "bench_la: axis id of rxyz changed\n");
        return 1;
    }
    report("la_chol6", &in, f_chol6, "mju_cholFactor+mju_cholSolve", f_mj_chol6);
    report("la_inv_spd6", &in, f_inv_spd6, NULL, NULL);
    report("la_lu6", &in, f_lu6, NULL, NULL);
    report("la_mul6", &in, f_mul6, "mju_mulMatMat", f_mj_mul6);
    report("la_pinv6", &in, f_pinv6, NULL, NULL);
    report("la_pinv6x7", &in, f_pinv6x7, NULL, NULL);
    report("la_svd6x7", &in, f_svd6x7, NULL, NULL);
    report("rot_mat_to_quat", &in, f_mat2quat, "mju_mat2Quat", f_mj_mat2quat);
    report("rot_quat_mul", &in, f_quatmul, "mju_mulQuat", f_mj_quatmul);
    report("rot_slerp", &in, f_slerp, NULL, NULL);
    report("rot_euler_to_quat", &in, f_euler2quat, NULL, NULL);
    return in.sink == 12345.678 ? 2 : 0; /* keeps the results observable */
}
