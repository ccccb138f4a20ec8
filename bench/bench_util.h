/* bench_util.h: what every benchmark program times and sorts with, header
 * only (each bench_*.c is built on its own against the libraries).
 *
 *   bench_now()              monotonic wall clock, seconds
 *   bench_cmp_double(a, b)   qsort order of doubles (NaN not expected)
 */
#ifndef BENCH_UTIL_H
#define BENCH_UTIL_H

#include <time.h>

static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static inline int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif
