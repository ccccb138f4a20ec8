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
 * Contract of solve(): every solution with t in [t0, t1] and (u, v) inside
 * the domain after periodic wrap (1.139), J <= eps at convergence (local
 * minima with J > eps rejected and counted), duplicates along the ray merged
 * (|t_i - t_j| <= merge_tol), sorted by t; at most `max` written, count
 * returned.  The multi-start methods start at t = t_start (opts), on an
 * nu x nv grid of (u0, v0) over the domain (both ends included, as the book's
 * nine starts); nu = nv = 0 picks the grid by the sampling rule in the
 * implementation file.  Solutions whose (u,v) leave the non-periodic domain
 * are still returned, flagged RL_PSOL_OUTSIDE, so the caller can apply the
 * bound check (SPEC step 3) and report them, as the book does.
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
} rl_param_fn;

typedef struct rl_param_opts {
    double eps;        /* step and residual tolerance (book: 1e-6) */
    int max_iter;      /* per start; 0: 100 */
    int nu, nv;        /* start grid; 0: sampling rule */
    double t_start;    /* t0 of every start (book: 0) */
    double merge_tol;  /* 0: 1e3 * eps */
} rl_param_opts;

enum { RL_PSOL_OUTSIDE = 1, RL_PSOL_CERTIFIED = 2, RL_PSOL_UNRESOLVED = 4 };

typedef struct rl_param_sol {
    double t, u, v;
    double J;          /* residual at convergence */
    double err;        /* bound on |t - t_true| where known, else estimate */
    int flags;
    int start;         /* index of the first start that reached it (-1: interval method) */
} rl_param_sol;

typedef struct rl_param_stats {
    long starts, converged, rejected_local_min, diverged, merged;
    long evals, iv_evals, iters;
    bool truncated;
} rl_param_stats;

typedef struct rl_param_method {
    const char *name;
    bool guaranteed;
    int (*solve)(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, double t0, double t1,
                 const rl_param_opts *opts, rl_param_sol *sols, int max, rl_param_stats *stats);
} rl_param_method;

extern const rl_param_method rl_param_newton;
extern const rl_param_method rl_param_gradient;
extern const rl_param_method rl_param_interval;
extern const rl_param_method *const rl_param_methods[]; /* NULL-terminated */

const rl_param_method *rl_param_method_find(const char *name);

#endif
