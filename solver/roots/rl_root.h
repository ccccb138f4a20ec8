/* rl_root.h: root finders for h(t) = f(q + V t) on a span [t0, t1].
 *
 * A type table, one file per method (root_march.c, root_bisect.c,
 * root_interval.c), so tests and benchmarks loop over rl_root_methods[].
 * The caller supplies h as callbacks: value, value with exact derivative,
 * and an interval enclosure of value and derivative over a t-interval.
 * Methods that need only values ignore the rest.
 *
 * Contract of solve(): writes at most `max` roots to `roots`, sorted by t,
 * each inside [t0, t1], and returns how many it found (it never writes past
 * `max`; if there were more, stats->truncated is set).  Counts of function
 * evaluations and iterations go to *stats (which may be NULL).
 *   march:    the book's marching with step opts->dt and regula falsi
 *             (SPEC section 2): returns the roots of the sign-change intervals
 *             in order; with opts->first_only the first one only.  Stops a
 *             refinement when |tau_{k+1} - tau_k| <= eps or |h| <= eps
 *             (opts->stop selects either or both).  stats: steps, divisions.
 *             Counting conventions (the book's) are in root.c/root_march.c.
 *   bisect:   the same brackets, refined by halving until the bracket is no
 *             wider than eps (RL_STOP_DELTA) or |h(mid)| <= eps
 *             (RL_STOP_RESIDUAL).  stats: steps, divisions = halvings.
 *   interval: subdivision of [t0,t1] with interval Newton where the
 *             derivative enclosure excludes 0; isolates every root to width
 *             <= eps (or to the precision of t where eps is below it).
 *             Flags: RL_ROOT_CERTIFIED a unique simple root; 0 a sign change
 *             of a continuous h proven in the box; RL_ROOT_MULTIPLE no sign
 *             change but h' changes sign and H contains 0 (a double root or a
 *             pair closer than the box: the tangent case); RL_ROOT_UNRESOLVED
 *             a span it cannot decide (a pole, a domain edge or jump of h, a
 *             box beyond the precision of its evaluation, the work cap):
 *             NOT a root, the caller reports the span [t - err, t + err].
 *             Never misses a root of the real function (inclusion property):
 *             every root is in a returned box.
 */
#ifndef RL_ROOT_H
#define RL_ROOT_H

#include <stdbool.h>

#include "rl_expr.h"
#include "rl_interval.h"
#include "rl_vec.h"

typedef struct rl_root_fn {
    double (*h)(void *ctx, double t);
    double (*hd)(void *ctx, double t, double *dh);                        /* value, dh/dt */
    rl_interval (*hiv)(void *ctx, rl_interval t, rl_interval *dh);        /* dh may be NULL */
    void *ctx;
    /* Optional: hiv that also sets *flags to the RL_IV_* bits of rl_expr.h
     * (nonzero: h may be discontinuous or unbounded on t, so a sign change
     * proves nothing).  NULL: every box counts as continuous. */
    rl_interval (*hiv_flags)(void *ctx, rl_interval t, rl_interval *dh, int *flags);
    /* Optional: h(t) in doubles and *err, a certified bound on its error
     * (INFINITY: none; then hiv at the point).  A cheaper point enclosure. */
    double (*h_err)(void *ctx, double t, double *err);
    /* Optional: h_err at the point a solver is about to report as a root;
     * the callbacks may keep what they computed there (rl_expr_kept). */
    double (*h_err_keep)(void *ctx, double t, double *err);
    /* Optional (explicit surfaces): h(t) in doubles and *err from a static
     * bound b = {E, LX, LZ} of a region that holds (x, z) at t exactly and
     * as computed: E bounds the rounding of f's value at any point of
     * doubles there (rl_expr_round_bound), LX, LZ |df/dx|, |df/dz|.  keep:
     * as h_err_keep (f's gradient kept, rl_expr_kept). */
    double (*h_bound)(void *ctx, double t, const double *b, bool keep, double *err);
} rl_root_fn;

enum { RL_STOP_DELTA = 1, RL_STOP_RESIDUAL = 2 };   /* opts.stop bits: any set bit that holds stops */

typedef struct rl_root_opts {
    double dt;        /* march/bisect step; <= 0: (t1 - t0) / 1000 */
    double eps;       /* tolerance in t (and |h| for the residual test) */
    int stop;         /* RL_STOP_* bits; 0 means both */
    int max_iter;     /* per root refinement; 0: 200 */
    bool first_only;  /* stop after the first root */
    double span;      /* interval: the length its tangent judgement is relative to, for a caller
                         that searches parts of a longer span (solver/accel); <= 0: t1 - t0 */
} rl_root_opts;

enum {
    RL_ROOT_CERTIFIED = 1,   /* a unique simple root proven in [t - err, t + err] */
    RL_ROOT_UNRESOLVED = 2,  /* cannot exclude a root here, nor prove one: a span, not a root */
    RL_ROOT_MULTIPLE = 4     /* an extremum of h touching 0 within precision (tangent) */
};

typedef struct rl_root {
    double t;
    double err;  /* half-width of the bracket that holds the root */
    int flags;
} rl_root;

typedef struct rl_root_stats {
    long evals;      /* point evaluations of h (and hd) */
    long iv_evals;   /* interval evaluations */
    long steps;      /* march steps */
    long divisions;  /* bracket refinements (regula falsi / halvings / Newton) */
    bool truncated;  /* more roots than `max` */
} rl_root_stats;

typedef struct rl_root_method {
    const char *name;
    bool needs_interval;   /* uses fn->hiv */
    int (*solve)(const rl_root_fn *fn, double t0, double t1, const rl_root_opts *opts,
                 rl_root *roots, int max, rl_root_stats *stats);
} rl_root_method;

extern const rl_root_method rl_root_march;
extern const rl_root_method rl_root_bisect;
extern const rl_root_method rl_root_interval;
/* march and bisect take at most this many steps of dt on one span; the rest
 * of a longer span is one RL_ROOT_UNRESOLVED root (an undecided span, never
 * a hit), so a tiny dt in a huge box ends with a clear answer. */
#define RL_ROOT_MAX_STEPS (1L << 24)

extern const rl_root_method *const rl_root_methods[]; /* NULL-terminated; by name: rl_method.h */

/* h(t) of an expression along a ray, the function every root finder of an
 * implicit or explicit surface is given: implicit h = f(q + V t), explicit
 * h = (q + V t).y - f(x, z), with exact derivative and interval enclosure
 * from the same tree.  rl_expr_ray_fn wraps a context that outlives it. */
typedef struct rl_expr_kept {
    bool valid;
    double t, f, g[2];
} rl_expr_kept;

/* kept (may be NULL): where h_err_keep last ran (explicit surfaces), f and
 * its gradient at that t, bit for bit rl_expr_eval_grad's at the point
 * rl_v3_at(r.q, r.v, t), so that a hit reported there needs no
 * evaluation of its own for its normal. */
typedef struct rl_expr_ray {
    const rl_expr *f;
    bool is_explicit;
    rl_ray r;
    rl_expr_kept *kept;
} rl_expr_ray;

rl_root_fn rl_expr_ray_fn(const rl_expr_ray *c);
double rl_expr_ray_h(const rl_expr_ray *c, double t);
/* The enclosure of h over t; flags (may be NULL) gets the RL_IV_* bits. */
rl_interval rl_expr_ray_iv(const rl_expr_ray *c, rl_interval t, int *flags);

#endif
