/* Shared by the plain C loops of the benchmark: the helpers every loop needs.
 * Each loop is one translation unit compiled with cc -O2; this header only
 * holds static inline functions, so it may be included by each. */
#ifndef SLIDINGMODE_BENCH_COMMON_H
#define SLIDINGMODE_BENCH_COMMON_H

#include <stdlib.h>
#include <time.h>

/* sign(x) with sign(0) = 0, as slidingmode.numerics.sign */
static inline double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

/* argv[*at] is a count n, then n numbers: return them (and n), advance *at */
static inline const double *take(char **argv, int *at, int *count) {
    *count = atoi(argv[(*at)++]);
    double *v = malloc(sizeof(double) * (*count > 0 ? *count : 1));
    for (int i = 0; i < *count; i++) v[i] = atof(argv[(*at)++]);
    return v;
}

/* CPU seconds of this process, for timing one run */
static inline double cpu_seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

#endif
