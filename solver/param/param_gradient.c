/* param_gradient.c: gradient descent on J (book 1.138a), multi-start.
 *
 * J(t,u,v) = |F|^2 with F = p(u,v) - q - V t has the gradient
 * g = 2 [-V o F, p_u o F, p_v o F]; each step is x -= gamma g.  The book
 * leaves gamma open ("the hard part"); here it is chosen by backtracking
 * (Armijo): halve gamma until J drops by at least c gamma |g|^2, and let it
 * double after a success so that a run is not stuck with the smallest gamma
 * it ever needed.  The first gamma is 1 / (2 trace A^T A), the inverse of a
 * bound on the curvature of J along any direction near a solution, so the
 * first trial is already about the right length.
 *
 * Convergence is linear, at a rate set by the conditioning of
 * A = [V, -p_u, -p_v]: many more evaluations than newton (the bench shows
 * how many), but J never rises, so a run cannot cycle.  Stop when
 * |F| <= eps (J <= eps^2), or when the accepted step |gamma g| falls to
 * eps^2 or the line search finds no descent: then J <= eps is a solution,
 * J > eps a local minimum.
 */
#include <math.h>

#include "param_impl.h"

#define GRADIENT_DEFAULT_ITER 5000
#define ARMIJO_C 1e-4

static int gradient_run(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const rl_param_opts *opts,
                        double x[3], double *Jout, int *iters, rl_param_stats *st)
{
    rl_param_opts o = rl_param_opts_resolve(opts, GRADIENT_DEFAULT_ITER);
    double F[3], xn[3] = {0}, Fn[3];
    rl_vec3 pu, pv, pun, pvn;
    double J = rl_param_residual(fn, q, V, x, F, &pu, &pv, st);
    double gamma = 0;
    int it = 0, out = RL_PRUN_DIVERGED;
    while (isfinite(J)) {
        if (J <= o.eps * o.eps) {
            out = RL_PRUN_CONVERGED;
            break;
        }
        if (it >= o.max_iter)
            break;
        rl_vec3 Fv = rl_v3(F[0], F[1], F[2]);
        double g[3] = {-2 * rl_v3_dot(V, Fv), 2 * rl_v3_dot(pu, Fv), 2 * rl_v3_dot(pv, Fv)};
        double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
        if (gamma == 0)
            gamma = 0.5 / (rl_v3_len2(V) + rl_v3_len2(pu) + rl_v3_len2(pv) + 1e-300);
        double Jn = INFINITY;
        bool descent = false;
        for (int k = 0; k < 60 && g2 > 0; k++) {
            for (int i = 0; i < 3; i++)
                xn[i] = x[i] - gamma * g[i];
            rl_param_wrap(fn, &xn[1], &xn[2]);
            Jn = rl_param_residual(fn, q, V, xn, Fn, &pun, &pvn, st);
            if (Jn <= J - ARMIJO_C * gamma * g2) {
                descent = true;
                break;
            }
            gamma *= 0.5;
        }
        it++;
        double step = gamma * sqrt(g2);
        if (!descent || step <= o.eps * o.eps) {
            if (descent) { /* the last tiny step still counts */
                for (int i = 0; i < 3; i++)
                    x[i] = xn[i];
                J = Jn;
            }
            out = J <= o.eps ? RL_PRUN_CONVERGED : RL_PRUN_LOCAL_MIN;
            break;
        }
        for (int i = 0; i < 3; i++) {
            x[i] = xn[i];
            F[i] = Fn[i];
        }
        J = Jn;
        pu = pun;
        pv = pvn;
        gamma *= 2;
    }
    if (st)
        st->iters += it;
    if (iters)
        *iters = it;
    *Jout = J;
    return out;
}

static int gradient_solve(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, double t0, double t1,
                          const rl_param_opts *opts, rl_param_sol *sols, int max,
                          rl_param_stats *stats)
{
    return rl_param_multistart(&rl_param_gradient, fn, q, V, t0, t1, opts, sols, max, stats);
}

const rl_param_method rl_param_gradient = {
    .name = "gradient",
    .guaranteed = false,
    .solve = gradient_solve,
    .run = gradient_run,
};
