/* root_march.c: marching with proportional division (regula falsi), SPEC
 * section 2, as the book computes Example 1.7.
 *
 * In a bracket [a, b] the first split is tau_0 = (|h(b)| a + |h(a)| b) /
 * (|h(a)| + |h(b)|); the half whose ends differ in sign is kept and the
 * split repeated, giving tau_1, tau_2, ...  Stopping: RL_STOP_DELTA holds
 * when |tau_k+1 - tau_k| <= eps, RL_STOP_RESIDUAL when |h(tau_k+1)| <= eps;
 * any selected test that holds stops (opts->stop, 0 = both).
 *
 * Counting: stats->divisions counts the splits after tau_0, i.e. the k of
 * the tau_k returned, which is how the book counts: Example 1.7 at dt = 0.1,
 * eps = 1e-6 and the delta test gives tau_4 = 4.553155, |h| = 5.2e-9,
 * "4 divisions" (with both tests the residual stops one split earlier).
 *
 * The error bound: regula falsi often keeps one end of the bracket fixed, so
 * the bracket is a poor bound.  One extra evaluation at tau -+ 2 |last step|
 * towards the fixed end usually shows a sign change that proves a bracket of
 * that width; otherwise err is the bracket's half-width.
 */
#include "root_impl.h"

#include <math.h>

static void refine_falsi(const rl_root_fn *fn, double a, double b, double ha, double hb,
                         const rl_root_opts *o, rl_root *out, rl_root_stats *st)
{
    double tau = a, htau = ha, step = b - a;
    for (int k = 0; k <= o->max_iter; k++) {
        double prev = tau;
        tau = (fabs(hb) * a + fabs(ha) * b) / (fabs(ha) + fabs(hb));
        if (!isfinite(tau))  /* |h| = inf at a pole: inf / inf; halve instead */
            tau = 0.5 * a + 0.5 * b;
        htau = fn->h(fn->ctx, tau);
        st->evals++;
        if (k > 0)
            st->divisions++;
        step = fabs(tau - prev);
        if (htau == 0)
            break;
        if ((ha < 0) == (htau < 0)) {
            a = tau;
            ha = htau;
        } else {
            b = tau;
            hb = htau;
        }
        bool delta = k > 0 && step <= o->eps, resid = fabs(htau) <= o->eps;
        if (((o->stop & RL_STOP_DELTA) && delta) || ((o->stop & RL_STOP_RESIDUAL) && resid))
            break;
        if (a == b)
            break;
    }
    out->t = tau;
    out->flags = 0;
    out->err = fmax(tau - a, b - tau);
    if (htau == 0) {
        out->err = 0;
        return;
    }
    /* The end that did not move is the far one: probe just past tau towards it. */
    double far = tau - a > b - tau ? a : b, w = fmax(2 * step, 1e-15 * fabs(tau));
    double probe = far < tau ? tau - w : tau + w;
    if ((probe - far) * (tau - far) > 0) {
        double hp = fn->h(fn->ctx, probe);
        st->evals++;
        if ((hp < 0) != (htau < 0) && hp != 0 && !isnan(hp))
            out->err = w;
    }
}

static int solve_march(const rl_root_fn *fn, double t0, double t1, const rl_root_opts *opts,
                       rl_root *roots, int max, rl_root_stats *stats)
{
    return rl_root_scan(fn, t0, t1, opts, refine_falsi, roots, max, stats);
}

const rl_root_method rl_root_march = {"march", false, solve_march};
