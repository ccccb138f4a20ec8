/* util_roots.c: root lists of two runs of the same ray compared (util.h). */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>

#include "util.h"

bool test_same_root(const rl_hit *a, const rl_hit *b, double rel)
{
    return fabs(a->t - b->t) <= a->err_t + b->err_t + rel * fabs(a->t);
}

int test_lost_roots(const char *what, const rl_hit *a, int na, const rl_hit *b, int nb, int ray, uint64_t seed)
{
    int lost = 0;
    for (int i = 0; i < na; i++) {
        if (!(a[i].flags & RL_HIT_CERTIFIED))
            continue;
        bool found = false;
        for (int j = 0; j < nb && !found; j++)
            found = test_same_root(&a[i], &b[j], 1e-15);
        if (!found) {
            fprintf(stderr, "ray %d: %s root t = %.17g (err %.3g) (seed %llu)\n", ray, what, a[i].t, a[i].err_t,
                    (unsigned long long)seed);
            lost++;
        }
    }
    return lost;
}
