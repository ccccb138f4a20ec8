/* param_newton.c: linearization (book 1.138b), multi-start.
 *
 * At (t, u, v) the surface is replaced by its tangent plane, spanned by
 * p_u and p_v at p(u, v); where the ray meets that plane is the next
 * iterate: dt V - du p_u - dv p_v = p(u,v) - q - V t, a 3x3 solve
 * (rl_solve3).  That is Newton's method on F = p(u,v) - q - V t = 0,
 * quadratic near a simple solution.  Periodic parameters are wrapped after
 * each step (1.139); the non-periodic one is not, so a run may converge to
 * a solution of the unbounded surface outside the domain (the book's q'_4,
 * q'_5, q'_6), which the driver flags.
 *
 * Stop when |[dt du dv]| <= eps (the step) or |F| <= eps (J <= eps^2: on
 * the surface to eps already).  A run that settles at J > eps is rejected:
 * a fixed point of the steps, or a period-2 cycle (|x_k - x_{k-2}| <= eps).
 * The book's "relative convergence at J = 3.827" from {0.1pi, 0.75pi} is
 * such a cycle of the undamped iteration, between (t 5.911, tau 7.128pi)
 * and (t 5.490, tau 6.458pi), both at J = 3.8274; grad J is not zero at
 * either, so it is no local minimum of J, and the book printed the even
 * iterate.  Detecting the cycle ends the run in ~40 steps instead of the
 * whole budget.
 *
 * Undamped (opts->damped false) the iteration is the book's, step for step,
 * and reproduces its start -> solution table.  Damped, a Newton step that
 * would raise J is replaced by the Levenberg-Marquardt step
 * (A^T A + mu I) d = A^T F, which descends J (a 3x3 solve as well) and lets
 * mu shrink back to Newton; that turns the cycle into a solution and keeps
 * runs nearer their start.  Either way a system rl_solve3 refuses (the ray
 * tangent to the surface, a singular point of p) takes the damped step.
 */
#include <math.h>
#include <stddef.h>

#include "param_impl.h"
#include "rl_linalg.h"

#define NEWTON_DEFAULT_ITER 100

static void jacobian(rl_vec3 V, rl_vec3 pu, rl_vec3 pv, double A[9])
{
    double c[3][3] = {{V.x, V.y, V.z}, {-pu.x, -pu.y, -pu.z}, {-pv.x, -pv.y, -pv.z}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            A[3 * i + j] = c[j][i];
}

/* Minimises |A d - F|^2 + mu |d|^2. */
static bool lm_step(const double A[9], const double F[3], double mu, double d[3])
{
    double N[9], g[3];
    for (int i = 0; i < 3; i++) {
        g[i] = 0;
        for (int k = 0; k < 3; k++)
            g[i] += A[3 * k + i] * F[k];
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int k = 0; k < 3; k++)
                s += A[3 * k + i] * A[3 * k + j];
            N[3 * i + j] = s + (i == j ? mu : 0);
        }
    }
    return rl_solve3(N, g, d, NULL) == RL_OK;
}

static double norm3(const double a[3]) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

typedef struct iterate {
    double x[3], F[3], J;
    rl_vec3 pu, pv;
} iterate;

static void take(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const iterate *a,
                 const double d[3], iterate *b, rl_param_stats *st)
{
    for (int i = 0; i < 3; i++)
        b->x[i] = a->x[i] + d[i];
    rl_param_wrap(fn, &b->x[1], &b->x[2]);
    b->J = rl_param_residual(fn, q, V, b->x, b->F, &b->pu, &b->pv, st);
}

/* Damped steps from *cur until one lowers J; *mu grows as they fail.
 * Returns false when none can: the step vanished (a minimum) or the
 * budget ran out. */
static bool damped_step(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const double A[9],
                        const iterate *cur, double *mu, double eps, int *it, int max_iter,
                        double d[3], iterate *next, rl_param_stats *st)
{
    if (*mu == 0)
        *mu = 1e-3 * (A[0] * A[0] + A[4] * A[4] + A[8] * A[8]) + 1e-300;
    for (;;) {
        if (*it >= max_iter || !(*mu < 1e300) || !lm_step(A, cur->F, *mu, d))
            return false;
        take(fn, q, V, cur, d, next, st);
        if (next->J < cur->J) {
            *mu = *mu * 0.1 < 1e-12 ? 0 : *mu * 0.1;
            return true;
        }
        if (norm3(d) <= eps)
            return false;
        *mu *= 10;
        (*it)++;
    }
}

static int newton_run(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const rl_param_opts *opts,
                      double x[3], double *Jout, int *iters, rl_param_stats *st)
{
    rl_param_opts o = rl_param_opts_resolve(opts, NEWTON_DEFAULT_ITER);
    iterate cur, next;
    double back2[3] = {NAN, NAN, NAN}, back1[3] = {NAN, NAN, NAN};
    for (int i = 0; i < 3; i++)
        cur.x[i] = x[i];
    cur.J = rl_param_residual(fn, q, V, cur.x, cur.F, &cur.pu, &cur.pv, st);
    double mu = 0, A[9], d[3];
    int it = 0, out = RL_PRUN_DIVERGED;
    for (;;) {
        if (!isfinite(cur.J))
            break;
        if (cur.J <= o.eps * o.eps) {
            out = RL_PRUN_CONVERGED;
            break;
        }
        if (it >= o.max_iter)
            break;
        jacobian(V, cur.pu, cur.pv, A);
        bool newton = mu == 0 && rl_solve3(A, cur.F, d, NULL) == RL_OK;
        if (newton) {
            take(fn, q, V, &cur, d, &next, st);
            if (o.damped && !(next.J < cur.J) && norm3(d) > o.eps)
                newton = false;
        }
        if (!newton && !damped_step(fn, q, V, A, &cur, &mu, o.eps, &it, o.max_iter, d, &next, st)) {
            if (it < o.max_iter)
                out = cur.J <= o.eps ? RL_PRUN_CONVERGED : RL_PRUN_LOCAL_MIN;
            break;
        }
        if (!o.damped)
            mu = 0; /* the damped step only got past a singular system */
        it++;
        for (int i = 0; i < 3; i++) {
            back2[i] = back1[i];
            back1[i] = cur.x[i];
        }
        cur = next;
        double cyc[3] = {cur.x[0] - back2[0], cur.x[1] - back2[1], cur.x[2] - back2[2]};
        if (norm3(d) <= o.eps || norm3(cyc) <= o.eps) {
            out = cur.J <= o.eps ? RL_PRUN_CONVERGED : RL_PRUN_LOCAL_MIN;
            break;
        }
    }
    if (st)
        st->iters += it;
    if (iters)
        *iters = it;
    for (int i = 0; i < 3; i++)
        x[i] = cur.x[i];
    *Jout = cur.J;
    return out;
}

static int newton_solve(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, double t0, double t1,
                        const rl_param_opts *opts, rl_param_sol *sols, int max,
                        rl_param_stats *stats)
{
    return rl_param_multistart(&rl_param_newton, fn, q, V, t0, t1, opts, sols, max, stats);
}

const rl_param_method rl_param_newton = {
    .name = "newton",
    .guaranteed = false,
    .solve = newton_solve,
    .run = newton_run,
};
