/* rl_param.h: ray / parametric surface intersection, q + V t = p(u, v).
 *
 * Solvers of J(t,u,v) = |q + V t - p(u,v)|^2 (SPEC section 2, book 1.137-1.139)
 * as a type table, one file per method:
 *   newton:    linearization (1.138b), a 3x3 solve per step, multi-start
 *   gradient:  descent on J (1.138a) with a backtracking line search, multi-start
 *   interval:  guaranteed: subdivision of the (t,u,v) box with interval Newton /
 *              Krawczyk; finds every solution in the box or flags the box
 *              unresolved.
 * The caller gives p as callbacks (value with exact partials; an interval
 * enclosure of value and partials over a (u,v) box) and the domain.
 *
 * Contract of solve(): solutions with t in [t0, t1] (t1 may be +INFINITY),
 * J <= eps at convergence (local minima with J > eps rejected and counted),
 * periodic parameters wrapped (1.139) into [min, min + period), duplicates
 * along the ray merged (|t_i - t_j| <= merge_tol, by default within both
 * error bounds; an in-domain
 * representative is kept over an outside one), sorted by t; at most `max`
 * written (the smallest t kept, stats->truncated set), count returned.  A
 * negative return is -RL_EINVAL: eps not positive, t0 > t1 or NaN, or (for
 * the interval method) an infinite span the surface's enclosure cannot close.
 * opts may be NULL (book defaults: eps 1e-6, t_start 0, default grid).
 *
 * The multi-start methods (newton, gradient) start at t = t_start, on an
 * nu x nv grid of (u0, v0) over the domain (both ends included, as the book's
 * nine starts; a periodic parameter whose domain spans a whole period drops
 * the end that repeats the start); nu = nv = 0 picks the grid by the sampling
 * rule in param.c.  They are local: they find the solutions whose basin holds
 * a start, on the whole line in u where u is not periodic, so solutions whose
 * (u,v) leave the domain are returned too, flagged RL_PSOL_OUTSIDE, for the
 * caller's bound check (SPEC step 3) and to report them, as the book does.
 * The interval method searches the box [t0,t1] x domain only: it returns
 * every solution there (none flagged OUTSIDE), each RL_PSOL_CERTIFIED (a
 * unique solution proven within t +- err) or RL_PSOL_UNRESOLVED (a box of
 * width <= eps, or left when the box budget ran out, that could be neither
 * excluded nor certified: tangency, a singular point of p, a cluster).
 * With opts->tree the interval method starts from the tree's patches
 * instead of the whole box: the same contract, fewer boxes.
 * run() is one local run of a multi-start method from x = [t u v], the
 * caller owning the loop over starts (tests and the book's start table).
 */
#ifndef RL_PARAM_H
#define RL_PARAM_H

#include <stdbool.h>

#include "rl_interval.h"
#include "rl_vec.h"

typedef struct rl_param_fn {
    /* p(u,v) and its partials dp/du, dp/dv (exact). pu/pv may be NULL. */
    void (*eval)(void *ctx, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv);
    /* interval enclosures over the box u x v; partial outputs may be NULL. */
    void (*eval_iv)(void *ctx, rl_interval u, rl_interval v, rl_interval p[3],
                    rl_interval pu[3], rl_interval pv[3]);
    void *ctx;
    double umin, umax, vmin, vmax;   /* domain */
    double uperiod, vperiod;         /* 0: not periodic; else wrap into [min, min+period) */
    /* Optional (NULL: none): enclosures over the box u x v of a normal
     * field G parallel to p_u x p_v, nonzero where the surface is regular
     * (a parametrization's poles included), and of its partials G_u, G_v:
     * what a certified (Krawczyk) test of a system holding the normal
     * needs (solver/effects/curved_cert.c). */
    void (*normal_iv)(void *ctx, rl_interval u, rl_interval v, rl_interval G[3], rl_interval Gu[3],
                      rl_interval Gv[3]);
    /* Optional (NULL: none): p at the point (u, v) of doubles, p[i] within
     * err[i] of the exact value (certified), with pu, pv (may be NULL) as
     * eval's; false where it has no bound (the caller asks eval_iv then).
     * Why: a point enclosure of a few times a value's cost, where eval_iv
     * at a point costs five or six (param_interval.c's Krawczyk centres
     * and its final proof). */
    bool (*eval_err)(void *ctx, double u, double v, double p[3], double err[3], rl_vec3 *pu, rl_vec3 *pv);
} rl_param_fn;

typedef struct rl_param_opts {
    double eps;        /* step and residual tolerance (book: 1e-6) */
    int max_iter;      /* per start; 0: the method's own (newton 100, gradient 5000);
                          interval: box budget in thousands, 0: 200 */
    int nu, nv;        /* start grid; 0: sampling rule */
    double t_start;    /* t0 of every start (book: 0) */
    double merge_tol;  /* |t_i - t_j| that counts as one point; 0: within the
                          error bounds, 4 (err_i + err_j) + rounding */
    bool damped;       /* newton: Levenberg-Marquardt step where a Newton step would
                          raise J; false: the book's undamped iteration */
    bool first_only;   /* interval: a first-hit query; stop once the earliest
                          solution is certified (or found unresolved) */
    const struct rl_param_tree *tree;  /* interval: a patch hierarchy built from
                          this fn (rl_param_tree.h) to start from; NULL: the
                          whole box, as the method always did */
    double t_before;   /* interval, first_only, > t0: an any-hit query up to
                          here; a solution proven unique in a box inside
                          [t0, t_before) x domain is returned as that box,
                          unpolished, and ends the search; 0: off */
} rl_param_opts;

enum { RL_PSOL_OUTSIDE = 1, RL_PSOL_CERTIFIED = 2, RL_PSOL_UNRESOLVED = 4 };

typedef struct rl_param_sol {
    double t, u, v;
    double J;          /* residual at convergence */
    double err;        /* |t - t_true|: a bound for CERTIFIED (half the box), else an
                          estimate (the t-part of one more Newton step) */
    int flags;
    int start;         /* index of the first start that reached it (-1: interval method) */
    bool has_partials; /* pu, pv are p_u, p_v at (u, v) (the interval method,
                          from the evaluation that gave J); false: not set */
    rl_vec3 pu, pv;
} rl_param_sol;

typedef struct rl_param_stats {
    long starts, converged, rejected_local_min, diverged, merged;
    long evals, iv_evals, iters;
    bool truncated;
} rl_param_stats;

/* Outcome of one local run. */
enum {
    RL_PRUN_CONVERGED = 0,  /* J <= eps: a solution */
    RL_PRUN_LOCAL_MIN,      /* settled at J > eps: steps vanished, or a period-2 cycle
                               (the book's "relative convergence", J = 3.827) */
    RL_PRUN_DIVERGED        /* iteration budget spent, or the iterate left the finite numbers */
};

typedef struct rl_param_method {
    const char *name;
    bool guaranteed;
    int (*solve)(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, double t0, double t1,
                 const rl_param_opts *opts, rl_param_sol *sols, int max, rl_param_stats *stats);
    /* one local run from x = [t u v], updated in place (periodic parameters
     * wrapped); *J gets the final residual, *iters (may be NULL) the steps;
     * returns RL_PRUN_*.  NULL for the interval method.  stats may be NULL. */
    int (*run)(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const rl_param_opts *opts,
               double x[3], double *J, int *iters, rl_param_stats *stats);
} rl_param_method;

extern const rl_param_method rl_param_newton;
extern const rl_param_method rl_param_gradient;
extern const rl_param_method rl_param_interval;
extern const rl_param_method *const rl_param_methods[]; /* NULL-terminated */

#endif
