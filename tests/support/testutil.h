/* testutil: helpers the cmocka tests share (header-only; every unit test is
 * compiled with -Itests/support). */
#ifndef ARMCTL_TESTUTIL_H
#define ARMCTL_TESTUTIL_H

#include <math.h>

#include "armctl/model.h"

/* xorshift64*: deterministic uniform doubles in [0, 1), so random cases
 * repeat; the state lives in the test. */
static inline double urand(unsigned long long *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

/* max_i |a[i] - b[i]| over n entries. */
static inline double maxdiff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        if (fabs(a[i] - b[i]) > m)
            m = fabs(a[i] - b[i]);
    return m;
}

/* max_i |a[i]| over n entries. */
static inline double maxabs(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        if (fabs(a[i]) > m)
            m = fabs(a[i]);
    return m;
}

/* A 64-bit LCG (Knuth's MMIX constants): uniform doubles in [0, 1). The
 * closed-loop tests draw their targets with it, so their cases stay fixed. */
static inline double urand_lcg(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* A uniform q inside m's joint limits (an unlimited joint in [-3, 3]), drawn with urand. */
static inline void rand_q(unsigned long long *s, const armctl_model *m, double q[])
{
    for (int i = 0; i < m->ndof; i++) {
        const double lo = m->joint_limited[i] ? m->q_min[i] : -3.0;
        const double hi = m->joint_limited[i] ? m->q_max[i] : 3.0;
        q[i] = lo + (hi - lo) * urand(s);
    }
}

#endif
