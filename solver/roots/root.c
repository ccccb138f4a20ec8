/* root.c: the root finder table, and the sign-change scan march and bisect share.
 *
 * The scan is the book's "method of trials" (SPEC section 2): grid points
 * t_i = t0 + i dt, computed by multiplication rather than by adding dt, so
 * the grid does not drift (45 steps of 0.1 land on 4.5, not 4.4999...).  The
 * last step is cut at t1, so the whole span is searched: Example 1.7's
 * errata 3 (dt = 1.43 and 1.84 find the fifth root) depends on it.  A grid
 * point where h is exactly 0 is a root of its own (err 0); a NaN breaks a
 * bracket rather than making one.
 *
 * Counting (the book's): stats->steps is i of the interval [t_i, t_i+1]
 * examined last, i.e. the steps taken to reach its left end; with
 * first_only and Example 1.7 at dt = 0.1 that is 45 (t = 4.5).
 */
#include "root_impl.h"

#include <math.h>
#include <string.h>

const rl_root_method *const rl_root_methods[] = {&rl_root_march, &rl_root_bisect, &rl_root_interval, NULL};

rl_root_opts rl_root_opts_resolve(const rl_root_opts *opts, double t0, double t1)
{
    rl_root_opts o = {0};
    if (opts)
        o = *opts;
    if (!(o.dt > 0))
        o.dt = (t1 - t0) / 1000;
    if (!(o.eps > 0))
        o.eps = 1e-9;
    if (o.stop == 0)
        o.stop = RL_STOP_DELTA | RL_STOP_RESIDUAL;
    if (o.max_iter <= 0)
        o.max_iter = 200;
    return o;
}

static bool push(rl_root *roots, int max, int *n, rl_root r, rl_root_stats *st)
{
    if (*n < max)
        roots[*n] = r;
    else
        st->truncated = true;
    (*n)++;
    return *n < max || !st->truncated;
}

int rl_root_scan(const rl_root_fn *fn, double t0, double t1, const rl_root_opts *opts,
                 rl_root_refine_fn refine, rl_root *roots, int max, rl_root_stats *stats)
{
    rl_root_stats dummy;
    rl_root_stats *st = stats ? stats : &dummy;
    memset(st, 0, sizeof *st);
    if (!(t0 <= t1))
        return 0;
    rl_root_opts o = rl_root_opts_resolve(opts, t0, t1);
    int n = 0;
    double ta = t0, ha = fn->h(fn->ctx, t0);
    st->evals++;
    if (ha == 0) {
        rl_root r = {t0, 0, 0};
        push(roots, max, &n, r, st);
        if (o.first_only)
            return 1;
    }
    for (long i = 0; ta < t1; i++) {
        if (i >= RL_ROOT_MAX_STEPS) {
            /* the work cap: the rest of the span is reported undecided */
            rl_root r = {0.5 * ta + 0.5 * t1, 0.5 * (t1 - ta), RL_ROOT_UNRESOLVED};
            push(roots, max, &n, r, st);
            break;
        }
        double tb = t0 + (double)(i + 1) * o.dt;
        if (tb > t1)
            tb = t1;
        double hb = fn->h(fn->ctx, tb);
        st->evals++;
        st->steps = i;
        rl_root r = {tb, 0, 0};
        bool found = false;
        if (hb == 0) {
            found = true;
        } else if ((ha < 0 && hb > 0) || (ha > 0 && hb < 0)) {
            refine(fn, ta, tb, ha, hb, &o, &r, st);
            found = true;
        }
        if (found) {
            if (!push(roots, max, &n, r, st) || o.first_only)
                break;
        }
        ta = tb;
        ha = hb;
    }
    return n < max ? n : max;
}
