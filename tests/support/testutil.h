/* testutil: helpers the cmocka tests share (header-only; every unit test is
 * compiled with -Itests/support). */
#ifndef ARMCTL_TESTUTIL_H
#define ARMCTL_TESTUTIL_H

#include <math.h>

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

#endif
