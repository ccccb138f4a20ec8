/* cmp_arbiter.h: compare's independent arbiter (private to compare/).
 *
 * When the solver and POV-Ray disagree on a probe ray, each side's claim is
 * checked here with code that the solver's search does not run
 * (docs/validate.md, "The arbiter"): no solver/roots/, no solver/param/,
 * no interval evaluation of the expressions; only the expression trees'
 * nodes (read in long double with a running error bound), the quadric's
 * matrix (closed form in __float128) and the scene's numbers.
 *
 *   rl_arb_eval(e, x, xe, &err)    value of expression e at x (long double;
 *       xe[i] bounds the error of x[i]), with err a bound on
 *       |value - exact value at the exact x|; err is infinite where
 *       the bound cannot be had (a pole, a domain edge)
 *   rl_arb_prove(s, k, ray, t_lo, t_hi, &root)   proves that object k has a
 *       root on the ray with t in [t_lo, t_hi], inside its bounds (and
 *       domain): a sign change of f whose signs are certain (implicit,
 *       explicit, plane), the closed form (quadric), a degree argument on
 *       a small box around a long-double Newton solution (parametric).
 *       root gets t and how it was proven.  False: not proven (which is
 *       not a proof of absence).
 *   rl_arb_scan(s, ray, t0, t1, &root)   the earliest root of any object
 *       in [t0, t1] found by a second method: all roots of the closed form
 *       (quadric, plane), else a fine march (2^14 steps) that counts sign
 *       changes, each bracket narrowed by trisection (not root_interval.c's
 *       halving) and then proven by rl_arb_prove.  True when one is proven.
 *   rl_arb_prove_hit(s, ray, h, &root)   the solver's own hit h proven by
 *       rl_arb_prove on a bracket of 1e-6 (1 + |t|) around its t: the
 *       condition for upholding it against POV-Ray on a numeric object
 *   rl_arb_judge(s, ray, tmin, sol, pov, ev, n)   the rule: true when the
 *       solver is proven wrong, ev says why.  POV-Ray's point proven a root
 *       inside the bounds before the solver's first hit (or where the
 *       solver missed), or the scan proves a root before the solver's hit.
 */
#ifndef RL_CMP_ARBITER_H
#define RL_CMP_ARBITER_H

#include <stdbool.h>
#include <stddef.h>

#include "rl_compare.h"
#include "rl_expr.h"
#include "rl_trace.h"

typedef struct rl_arb_root {
    int obj;
    double t, t_lo, t_hi;   /* the proven root lies in [t_lo, t_hi] */
    char how[256];
} rl_arb_root;

long double rl_arb_eval(const rl_expr *e, const long double *x, const long double *xe, long double *err);
bool rl_arb_prove(const rl_scene *s, int k, rl_ray ray, double t_lo, double t_hi, rl_arb_root *root);
bool rl_arb_scan(const rl_scene *s, rl_ray ray, double t0, double t1, rl_arb_root *root);
bool rl_arb_prove_hit(const rl_scene *s, rl_ray ray, const rl_hit *h, rl_arb_root *root);
bool rl_arb_judge(const rl_scene *s, rl_ray ray, double tmin, const rl_hit *sol, const rl_pov_hit *pov,
                  char *ev, size_t n);

#endif
