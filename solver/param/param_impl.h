/* param_impl.h: internals shared by the parametric solvers (not installed).
 *
 * The multi-start methods differ only in their local run (one start to
 * convergence); the grid of starts, the periodic wrap (1.139), the t-span
 * filter, the merging of runs that reach the same point on the line and the
 * sort live in param.c so every method obeys the same contract.
 *
 *   rl_param_opts_resolve(o, iter)   copy of *o (NULL: book defaults) with
 *                                    zero fields replaced by the defaults
 *   rl_param_wrap(fn, &u, &v)        wrap periodic parameters (1.139)
 *   rl_param_inside(fn, u, v, tol)   (u, v) in the domain, tol absolute
 *   rl_param_grid(fn, o, &nu, &nv)   start grid size (o->nu, o->nv or rule)
 *   rl_param_grid_point(fn, nu, nv, k, &u, &v)   k-th start, u-major
 *   rl_param_residual(fn, q, V, x, r, pu, pv, st)  r = p(u,v) - q - V t
 *                                    (the right side of 1.138b); returns J
 *   rl_param_t_error(fn, q, V, x, st)  error estimate of t at a converged x
 *   rl_param_insert(sols, n, max, s, tol, st)   merge-or-insert, sorted by t
 *                                    (tol 0: by the err of both); returns
 *                                    the new count; an unresolved solution
 *                                    is joined only to another (their hull)
 *   rl_param_resort(sols, n, i)      sols[i], whose t changed, moved to its
 *                                    place in the order by t
 *   rl_param_multistart(...)         the driver of newton and gradient
 *   rl_param_inflate(x)              x widened on both sides by 2 % of its
 *                                    width and a few ulps: the box the interval
 *                                    method's Krawczyk test runs on, so that a
 *                                    solution on a face two boxes share is
 *                                    certified by both (param_interval.c); the
 *                                    patch tree stores its leaves' enclosures
 *                                    over the same widened patch
 */
#ifndef RL_PARAM_IMPL_H
#define RL_PARAM_IMPL_H

#include <math.h>

#include "rl_param.h"

rl_param_opts rl_param_opts_resolve(const rl_param_opts *o, int default_iter);
void rl_param_wrap(const rl_param_fn *fn, double *u, double *v);
bool rl_param_inside(const rl_param_fn *fn, double u, double v, double tol);
void rl_param_grid(const rl_param_fn *fn, const rl_param_opts *o, int *nu, int *nv);
void rl_param_grid_point(const rl_param_fn *fn, int nu, int nv, int k, double *u, double *v);
double rl_param_residual(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const double x[3],
                         double r[3], rl_vec3 *pu, rl_vec3 *pv, rl_param_stats *st);
double rl_param_t_error(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const double x[3],
                        rl_param_stats *st);
int rl_param_insert(rl_param_sol *sols, int n, int max, const rl_param_sol *s, double tol,
                    rl_param_stats *st);
void rl_param_resort(rl_param_sol *sols, int n, int i);
int rl_param_multistart(const rl_param_method *m, const rl_param_fn *fn, rl_vec3 q, rl_vec3 V,
                        double t0, double t1, const rl_param_opts *opts, rl_param_sol *sols,
                        int max, rl_param_stats *stats);

#define RL_PARAM_INFLATE 0.02

static inline rl_interval rl_param_inflate(rl_interval x)
{
    double w = rl_iv_width(x), m = fabs(rl_iv_mid(x));
    double d = RL_PARAM_INFLATE * w + 4 * 2.220446049250313e-16 * m + 1e-300;
    return rl_iv(x.lo - d, x.hi + d);
}

#endif
