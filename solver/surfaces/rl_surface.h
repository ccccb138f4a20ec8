/* rl_surface.h: what a surface kind is, one table entry per kind and one
 * file per kind (surf_*.c), so tests and benchmarks loop over all of them.
 *
 *   rl_surface_type_of(kind)   the kind's entry; never NULL for a valid kind
 *   rl_object_box(o, &lo, &hi) the object's box: its bounds box, else the
 *       kind's own (false: unbounded, e.g. a plane)
 *
 * Every entry fills every field (tests/test_surface.c fails on a gap); an
 * operation that does not apply to a kind returns false or 0:
 *   line_hits(o, ray, cfg, opts, hits, max, st)  step 1 of SPEC section 2:
 *       the roots on the line (closed forms) or on the ray's span inside the
 *       object's box (numeric kinds) with t >= opts->tmin, sorted by t, each
 *       with point, raw normal, error bound and flags; at most max.  cfg is
 *       resolved (rl_trace_resolve_opts): its method solves this kind.  A
 *       closed-form kind (family RL_FAMILY_CLOSED) reads nothing of cfg,
 *       and the tracer does not resolve one for it.
 *   any_hit(o, ray, cfg, tmin, tmax, st)  is there a valid hit (bounds
 *       applied) with tmin <= t < tmax, which may stop at the first one; on
 *       the ray as given (rl_scene_any_hit, the scene's shadow query, asks
 *       line_hits through the tracer's rescaling instead, so that it
 *       answers as the first-hit query does)
 *   residual(o, p, &f, &dist)   the surface's equation at p and the first
 *       order distance |f| / |grad f|; false for kinds with no equation in p
 *       alone (parametric, meshes, curves)
 *   box(o, &lo, &hi)            an enclosure of the whole surface (no bounds
 *       applied); false when there is none
 *   edge_dist(o, p, &d)         distance from p to the nearest boundary edge
 *       (polygons, mesh faces); false for kinds without edges
 *   grad_bound(o, lo, hi, &g)   a certified bound of |grad f| (implicit,
 *       explicit: over the box lo..hi) or of the partials of p(u, v)
 *       (parametric: over the domain), from interval enclosures; false for
 *       closed forms or when an enclosure is not finite
 *   params(o, &fn)              the surface as p(u, v) over a domain where the
 *       kind has parameters (parametric; explicit as [x f(x,z) z] over its
 *       box; an ellipsoid or sphere as Example 1.13's p(t, tau), t in
 *       [0, pi], tau in [0, 2 pi) periodic, normal outward); false otherwise
 *   behind(o, ray, tmin)        true only when line_hits on this ray reports
 *                               no root at t >= tmin: a quick look (a
 *                               plane's one root), false wherever that
 *                               would take a solve
 *   family                      which methods solve it (rl_method.h)
 *   surface                     false for casters that rays pass through
 *                               (polylines, points)
 */
#ifndef RL_SURFACE_H
#define RL_SURFACE_H

#include <stdbool.h>

#include "rl_method.h"
#include "rl_param.h"
#include "rl_scene.h"
#include "rl_vec.h"

enum {
    RL_HIT_BEHIND = 1,      /* t < tmin */
    RL_HIT_OUTSIDE = 2,     /* outside the object's bounds (psi < 0) */
    RL_HIT_TANGENT = 4,     /* double root within error (grazing) */
    RL_HIT_UNRESOLVED = 8,  /* undecided: a root could not be excluded nor proven in
                               [t - err_t, t + err_t]; a span, never a hit */
    RL_HIT_CERTIFIED = 16,  /* numeric: a unique root proven in [t-err, t+err] */
    RL_HIT_NORMAL_UNDEFINED = 32  /* singular point: no normal (N and n are 0) */
};

typedef struct rl_hit {
    int obj;
    double t;
    rl_vec3 p;
    rl_vec3 N;        /* raw normal: grad f (1.61a) or p_u x p_v (1.61b) */
    rl_vec3 n;        /* N^ */
    double err_t;     /* bound on |t - t_true| */
    double err;       /* bound on the hit point's error, scene units */
    double u, v;      /* parametric coordinates (parametric kind) */
    double residual;  /* |f| at the hit (numeric kinds), or J */
    int flags;
} rl_hit;

#define RL_MAX_HITS 64

/* A ray query: solver settings (unset fields: the object's, then the
 * scene's), where the ray starts, and whether only the first hit counts. */
typedef struct rl_trace_opts {
    rl_solve_opts solve;
    double tmin;          /* rays start here (0 for primary rays) */
    bool first_only;      /* a first-hit query: numeric methods may stop early */
} rl_trace_opts;

typedef struct rl_trace_stats {
    long evals, iv_evals, iters, steps, divisions;
    long starts, rejected;    /* parametric multi-start */
    long unresolved;
    long undecided;           /* spans reported by the *_spans queries */
} rl_trace_stats;

typedef struct rl_surface_type {
    const char *name;
    rl_family family;
    bool surface;
    int (*line_hits)(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                     rl_hit *hits, int max, rl_trace_stats *st);
    bool (*any_hit)(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, double tmin, double tmax,
                    rl_trace_stats *st);
    bool (*residual)(const rl_object *o, rl_vec3 p, double *f, double *dist);
    bool (*box)(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi);
    bool (*edge_dist)(const rl_object *o, rl_vec3 p, double *dist);
    bool (*grad_bound)(const rl_object *o, rl_vec3 lo, rl_vec3 hi, double *g);
    bool (*params)(const rl_object *o, rl_param_fn *fn);
    bool (*behind)(const rl_object *o, rl_ray r, double tmin);
} rl_surface_type;

const rl_surface_type *rl_surface_type_of(rl_surface_kind kind);
bool rl_object_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi);
/* A root a hit list may hold: not behind, not outside, not undecided. */
bool rl_hit_valid(const rl_hit *h);

#endif
