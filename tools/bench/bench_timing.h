/* bench_timing: the clock and the statistics behind every `make bench` line
 * (`bench: NAME median_us=X p99_us=Y ...`), so all benchmarks mean the same
 * thing by median and p99.
 *
 * Header-only (static inline), so a benchmark in any folder includes it with
 * -Itools/bench and links nothing extra. Benchmarks only: it reads the OS
 * clock. Statistics: median = middle sample (mean of the middle two for an
 * even count); p99 = nearest-rank 99th percentile, the smallest sample that
 * at least 99 % of the samples do not exceed, t[ceil(0.99 n) - 1]. */
#ifndef ARMCTL_BENCH_TIMING_H
#define ARMCTL_BENCH_TIMING_H

#include <stdlib.h>
#include <time.h>

/* CLOCK_MONOTONIC now, in microseconds. */
static inline double bench_now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e6 * (double)ts.tv_sec + 1e-3 * (double)ts.tv_nsec;
}

/* qsort comparator for doubles, ascending. */
static inline int bench_cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sort t[n] (n >= 1) in place; *med and *p99 as defined above. */
static inline void bench_stats(double *t, int n, double *med, double *p99)
{
    int k;
    qsort(t, (size_t)n, sizeof *t, bench_cmp_double);
    *med = (n % 2) ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    k = (99 * n + 99) / 100 - 1;   /* ceil(0.99 n) - 1 in integers */
    *p99 = t[k < 0 ? 0 : k];
}

#endif
