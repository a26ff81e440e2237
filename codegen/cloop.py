"""The loop formulation of osc_terms: world-frame recursive algorithms as compact C loops
over per-arm constant tables (gen.py's "loop" choice for long arms).

Why: straight-line code runs at its size. Past ~8 joints the fused call's
straight-line text (and its stages') outgrows the 64 KiB L1 instruction cache
and its time jumps (tools/bench/README.md, bench-scaling); every constant of a
random arm is dense anyway, so folding buys little there. These loops are the
same algorithms as world.py (FK in kinematics.py's order, world inertias about
the origin, composites, F_i = Ic_i S_i, M_ij = S_j . F_i, g, RNEA with q'' = 0)
over numbers read from tables, a few KiB of code whatever n is, fixed-size
stack arrays, no heap, no state. The tables hold the IR's numbers rounded as
program.nmat/nvec round them, so results equal the symbolic ones to rounding.
"""
import string

import numpy as np

from .program import snapf
from .rotations import quat2mat

LOOP = string.Template("""\
/* ---- loop formulation of osc_terms (codegen/cloop.py): constant tables, then the loops. */
#define ${G}_NB_ $nb
static const double ${name}_lbq_[$nb][9] = {$bq};      /* body rotation in its parent */
static const double ${name}_lbt_[$nb][3] = {$bt};      /* body position in its parent */
static const int ${name}_lbj_[${nb1}] = {$bj};        /* joints of body b: lbj_[b] .. lbj_[b+1]-1 */
static const double ${name}_lbm_[$nb][10] = {$bm};     /* mass, COM (body), inertia about COM xx xy xz yy yz zz; */
                                                        /* mass 0: fixed to the world or massless */
static const double ${name}_ljx_[$n][6] = {$jx};       /* joint axis, anchor (body frame) */
static const double ${name}_ljr_[$n] = {$jr};          /* joint ref */
static const double ${name}_lg_[3] = {$grav};

/* c = A b for 3 x 3 row-major A, B (c may not alias). */
static void ${name}_lmm_(const double *A, const double *B, double *C)
{
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

/* y = A x for 3 x 3 row-major A. */
static void ${name}_lmv_(const double *A, const double *x, double *y)
{
    int i;
    for (i = 0; i < 3; ++i)
        y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}

static void ${name}_lcross_(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Spatial inertia I = (m, h, I_O upper xx xy xz yy yz zz) times motion (w, v) -> force (n, f). */
static void ${name}_limul_(const double *I, const double *mv, double *F)
{
    const double *h = I + 1, *O = I + 4, *w = mv, *v = mv + 3;
    double t[3];
    F[0] = O[0] * w[0] + O[1] * w[1] + O[2] * w[2];
    F[1] = O[1] * w[0] + O[3] * w[1] + O[4] * w[2];
    F[2] = O[2] * w[0] + O[4] * w[1] + O[5] * w[2];
    ${name}_lcross_(h, v, t);
    F[0] += t[0]; F[1] += t[1]; F[2] += t[2];
    ${name}_lcross_(h, w, t);
    F[3] = I[0] * v[0] - t[0];
    F[4] = I[0] * v[1] - t[1];
    F[5] = I[0] * v[2] - t[2];
}

/* World inertia about the origin (m, h, I_O upper) of body constants lm at world pose R (9), p. */
static void ${name}_linertia_(const double *lm, const double *R, const double *p, double *I)
{
    const double m = lm[0], *Ic0 = lm + 4;
    const double IC[9] = {Ic0[0], Ic0[1], Ic0[2], Ic0[1], Ic0[3], Ic0[4], Ic0[2], Ic0[4], Ic0[5]};
    double c[3], RI[9];
    ${name}_lmv_(R, lm + 1, c);
    c[0] += p[0]; c[1] += p[1]; c[2] += p[2];
    ${name}_lmm_(R, IC, RI);
    {   /* I_O = R I_c R^T + m (|c|^2 E - c c^T), upper triangle */
        const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        const double mc0 = m * c[0], mc1 = m * c[1], mc2 = m * c[2];
#define ${G}_RIR_(r, s) (RI[3 * (r)] * R[3 * (s)] + RI[3 * (r) + 1] * R[3 * (s) + 1] + RI[3 * (r) + 2] * R[3 * (s) + 2])
        I[0] = m;
        I[1] = mc0; I[2] = mc1; I[3] = mc2;
        I[4] = ${G}_RIR_(0, 0) + m * cc - mc0 * c[0];
        I[5] = ${G}_RIR_(0, 1) - mc0 * c[1];
        I[6] = ${G}_RIR_(0, 2) - mc0 * c[2];
        I[7] = ${G}_RIR_(1, 1) + m * cc - mc1 * c[1];
        I[8] = ${G}_RIR_(1, 2) - mc1 * c[2];
        I[9] = ${G}_RIR_(2, 2) + m * cc - mc2 * c[2];
#undef ${G}_RIR_
    }
}

static double ${name}_ldot6_(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5];
}

/* One OSC step by loops: as ${name}_osc_terms (which calls it for this arm). One forward
 * pass over the bodies does FK (kinematics.py's order), the motion axes, twists and bias
 * accelerations, each body's world inertia and RNEA force, so that the out-of-order core
 * overlaps one body's inertia and force with the next body's FK (separate passes were
 * latency-bound on each pass's chain); one backward pass does composites, F_i = Ic_i S_i,
 * g and C dq; then the n^2 dot products of M. */
static int ${name}_losc_(const double *q, const double *dq, int frame, const double *offset,
    double *T, double *J, double *M, double *g, double *cdq)
{
    double X[12 * ${G}_NB_], Z[3 * $n], A[3 * $n], S[6 * $n], F[6 * $n];
    double Ib[10 * ${G}_NB_], Fb[6 * ${G}_NB_];   /* per body: world inertia, RNEA force */
    double R[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}, p[3] = {0.0, 0.0, 0.0}, R2[9], t[3], u[3];
    double V[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, Ac[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    const int dyn = M || g || cdq, vel = cdq != 0;
    int b, i, j, k;
    if (frame < 0 || frame >= ${name}_NFRAMES_)
        return -1;
    for (b = 0; b < ${G}_NB_; ++b) {
        ${name}_lmv_(R, ${name}_lbt_[b], t);
        p[0] += t[0]; p[1] += t[1]; p[2] += t[2];
        ${name}_lmm_(R, ${name}_lbq_[b], R2);
        for (k = 0; k < 9; ++k)
            R[k] = R2[k];
        for (j = ${name}_lbj_[b]; j < ${name}_lbj_[b + 1]; ++j) {
            const double *ax = ${name}_ljx_[j], *jp = ${name}_ljx_[j] + 3;
            double *z = Z + 3 * j, *a = A + 3 * j, *s = S + 6 * j;
            ${name}_lmv_(R, ax, z);
            ${name}_lmv_(R, jp, a);
            a[0] += p[0]; a[1] += p[1]; a[2] += p[2];
            if (${name}_jtype_[j] == 0) {
                const double c = cos(q[j] - ${name}_ljr_[j]), sn = sin(q[j] - ${name}_ljr_[j]), C = 1.0 - c;
                const double x = ax[0], y = ax[1], w = ax[2];
                const double Q[9] = {c + x * x * C, x * y * C - w * sn, x * w * C + y * sn,
                                     x * y * C + w * sn, c + y * y * C, y * w * C - x * sn,
                                     x * w * C - y * sn, y * w * C + x * sn, c + w * w * C};
                ${name}_lmm_(R, Q, R2);
                for (k = 0; k < 9; ++k)
                    R[k] = R2[k];
                ${name}_lmv_(R, jp, t);
                p[0] = a[0] - t[0]; p[1] = a[1] - t[1]; p[2] = a[2] - t[2];
                s[0] = z[0]; s[1] = z[1]; s[2] = z[2];            /* motion axis (z; a x z) */
                ${name}_lcross_(a, z, s + 3);
            } else {
                const double d = q[j] - ${name}_ljr_[j];
                p[0] += z[0] * d; p[1] += z[1] * d; p[2] += z[2] * d;
                s[0] = s[1] = s[2] = 0.0;                         /* (0; z) */
                s[3] = z[0]; s[4] = z[1]; s[5] = z[2];
            }
            if (vel) {   /* bias acceleration += (V x S) dq, V += S dq */
                double sd[6];
                ${name}_lcross_(V, s, sd);
                ${name}_lcross_(V, s + 3, t);
                ${name}_lcross_(V + 3, s, u);
                sd[3] = t[0] + u[0]; sd[4] = t[1] + u[1]; sd[5] = t[2] + u[2];
                for (k = 0; k < 6; ++k) {
                    Ac[k] += sd[k] * dq[j];
                    V[k] += s[k] * dq[j];
                }
            }
        }
        for (k = 0; k < 9; ++k)
            X[12 * b + k] = R[k];
        X[12 * b + 9] = p[0]; X[12 * b + 10] = p[1]; X[12 * b + 11] = p[2];
        if (!dyn)
            continue;
        if (${name}_lbm_[b][0] == 0.0) {   /* world-fixed or massless */
            for (k = 0; k < 10; ++k)
                Ib[10 * b + k] = 0.0;
            for (k = 0; k < 6; ++k)
                Fb[6 * b + k] = 0.0;
            continue;
        }
        ${name}_linertia_(${name}_lbm_[b], R, p, Ib + 10 * b);
        if (vel) {   /* RNEA force I Ac + V x* (I V) */
            double Iv[6], Ia[6];
            double *fb = Fb + 6 * b;
            ${name}_limul_(Ib + 10 * b, Ac, Ia);
            ${name}_limul_(Ib + 10 * b, V, Iv);
            ${name}_lcross_(V, Iv, t);
            ${name}_lcross_(V + 3, Iv + 3, u);
            fb[0] = Ia[0] + t[0] + u[0]; fb[1] = Ia[1] + t[1] + u[1]; fb[2] = Ia[2] + t[2] + u[2];
            ${name}_lcross_(V, Iv + 3, t);
            fb[3] = Ia[3] + t[0]; fb[4] = Ia[4] + t[1]; fb[5] = Ia[5] + t[2];
        }
    }
    if (dyn) {   /* backward: composites Icb, RNEA sum f; F_i, g_i, cdq_i of each joint */
        double Icb[10] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        double f[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        const double *gv = ${name}_lg_;
        for (b = ${G}_NB_ - 1; b >= 0; --b) {
            double W[6];
            for (k = 0; k < 10; ++k)
                Icb[k] += Ib[10 * b + k];
            if (vel)
                for (k = 0; k < 6; ++k)
                    f[k] += Fb[6 * b + k];
            ${name}_lcross_(Icb + 1, gv, W);
            W[3] = Icb[0] * gv[0]; W[4] = Icb[0] * gv[1]; W[5] = Icb[0] * gv[2];
            for (j = ${name}_lbj_[b]; j < ${name}_lbj_[b + 1]; ++j) {
                const double *s = S + 6 * j;
                if (M)
                    ${name}_limul_(Icb, s, F + 6 * j);
                if (g)
                    g[j] = -${name}_ldot6_(s, W);
                if (cdq)
                    cdq[j] = ${name}_ldot6_(s, f);
            }
        }
    }
    if (M)
        for (i = 0; i < $n; ++i)
            for (j = 0; j <= i; ++j)
                M[$n * i + j] = M[$n * j + i] = ${name}_ldot6_(S + 6 * j, F + 6 * i);
    if (T || J) {
        double Tf[16];
        ${name}_frame_T_(X, A, frame, Tf);
        if (T)
            for (k = 0; k < 16; ++k)
                T[k] = Tf[k];
        if (J) {
            const double pt[3] = {Tf[3], Tf[7], Tf[11]};
            ${name}_jac_(Z, A, pt, ${name}_fnj_[frame], J);
            if (offset) {
                double r[3];
                for (i = 0; i < 3; ++i)
                    r[i] = Tf[4 * i] * offset[0] + Tf[4 * i + 1] * offset[1] + Tf[4 * i + 2] * offset[2];
                ${name}_shift_(J, r);
            }
        }
    }
    return 0;
}
""")


def _f(fnum, xs):
    return ", ".join(fnum(x) for x in xs)


def loop_source(name, arm, nframes, fnum):
    """The loop formulation's C text (lines) for arm (codegen.ir.Arm); fnum prints a double."""
    n, nb = arm.ndof, len(arm.bodies)
    bq, bt, bj, bm, jx, jr = [], [], [0], [], [], []
    first = next(bi for bi, b in enumerate(arm.bodies) if b.joints)
    for bi, b in enumerate(arm.bodies):
        bq.append("{%s}" % _f(fnum, [snapf(x) for row in quat2mat(b.quat) for x in row]))
        bt.append("{%s}" % _f(fnum, [snapf(x) for x in b.pos]))
        bj.append(bj[-1] + len(b.joints))
        moving = bi >= first and b.mass != 0.0
        I = np.array(b.inertia, dtype=float)
        vals = [b.mass] + list(b.com) + [I[0][0], I[0][1], I[0][2], I[1][1], I[1][2], I[2][2]] if moving else [0.0] * 10
        bm.append("{%s}" % _f(fnum, [snapf(x) for x in vals]))
        for j in b.joints:
            jx.append("{%s}" % _f(fnum, [snapf(x) for x in list(j.axis) + list(j.pos)]))
            jr.append(fnum(j.ref))
    text = LOOP.substitute(name=name, G=name.upper(), n=n, nb=nb, nb1=nb + 1, bq=", ".join(bq), bt=", ".join(bt),
                           bj=", ".join(str(x) for x in bj), bm=", ".join(bm), jx=", ".join(jx),
                           jr=", ".join(jr), grav=_f(fnum, arm.gravity))
    return ["#define %s_NFRAMES_ %d" % (name, nframes)] + text.split("\n")
