/* root_bisect.c: the march's brackets, refined by halving.
 *
 * Each halving evaluates the midpoint m_k (k = 1, 2, ...) and keeps the half
 * whose ends differ in sign.  Stopping: RL_STOP_DELTA holds when the bracket
 * is no wider than eps, RL_STOP_RESIDUAL when |h(m_k)| <= eps; any selected
 * test that holds stops (0 = both).  stats->divisions counts halvings: the
 * book's "halving the same interval to the same tolerance takes 14
 * iterations" for Example 1.7 ([4.5, 4.6], eps = 1e-6) is the residual test,
 * which stops at m_14 (the width test alone needs 17).  The returned t is the
 * last midpoint; err is the distance to the far end of the final bracket.
 */
#include "root_impl.h"

#include <math.h>

static void refine_halve(const rl_root_fn *fn, double a, double b, double ha, double hb,
                         const rl_root_opts *o, rl_root *out, rl_root_stats *st)
{
    (void)hb;
    double m = 0.5 * (a + b);
    for (int k = 1; k <= o->max_iter; k++) {
        m = 0.5 * (a + b);
        if (!(a < m && m < b))
            break;  /* the bracket is two adjacent doubles */
        double hm = fn->h(fn->ctx, m);
        st->evals++;
        st->divisions++;
        if (hm == 0) {
            a = b = m;
            break;
        }
        if ((ha < 0) == (hm < 0)) {
            a = m;
            ha = hm;
        } else {
            b = m;
        }
        bool width = b - a <= o->eps, resid = fabs(hm) <= o->eps;
        if (((o->stop & RL_STOP_DELTA) && width) || ((o->stop & RL_STOP_RESIDUAL) && resid))
            break;
    }
    out->t = m;
    out->err = fmax(m - a, b - m);
    out->flags = 0;
}

static int solve_bisect(const rl_root_fn *fn, double t0, double t1, const rl_root_opts *opts,
                        rl_root *roots, int max, rl_root_stats *stats)
{
    return rl_root_scan(fn, t0, t1, opts, refine_halve, roots, max, stats);
}

const rl_root_method rl_root_bisect = {"bisect", false, solve_bisect};
