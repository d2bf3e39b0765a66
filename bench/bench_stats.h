/* bench_stats.h - medians and spreads of repeated benchmark runs, shared by
 * the programs of bench/ (each keeps its own clock: wall, monotonic or CPU). */
#ifndef AMX_BENCH_STATS_H
#define AMX_BENCH_STATS_H

#include <stdlib.h>

typedef struct stats {
    double median, min, max;
} stats;

static inline int bench_compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sorts v[n] (n >= 1) and returns its median (mean of the middle two for even n), min and max. */
static inline stats stats_of(double *v, unsigned n)
{
    qsort(v, n, sizeof *v, bench_compare_doubles);
    stats s = {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v[0], v[n - 1]};
    return s;
}

static inline double median(double *v, unsigned n) { return stats_of(v, n).median; }

#endif /* AMX_BENCH_STATS_H */
