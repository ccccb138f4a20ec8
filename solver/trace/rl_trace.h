/* rl_trace.h: rays against the objects of a scene (SPEC section 2).
 *
 * The three steps: every root on the line, sorted; drop t < 0; the first
 * root inside the bounds is the hit.  rl_object_line_hits exposes step 1 with
 * each root flagged, so reports can show what was dropped and why.
 *
 *   rl_object_line_hits(s, k, ray, opts, hits, max, st)  step 1 for object k:
 *       roots on the line, sorted by t, each with point, normal, error bound
 *       and flags (BEHIND: t < 0, OUTSIDE: fails psi).  Closed forms return
 *       the whole line; numeric kinds search t >= tmin inside the object's
 *       box.  Returns the count written (at most max).  A direction whose
 *       length is far from 1 (beyond 2^+-32) is rescaled by a power of two
 *       (exact) for the solvers and t mapped back, so any finite nonzero
 *       direction is solved as well as a unit one; a result that is not
 *       finite becomes RL_HIT_UNRESOLVED, a normal that is zero or not
 *       finite RL_HIT_NORMAL_UNDEFINED (N = n = 0): never NaN.
 *   rl_scene_first_hit(s, ray, opts, &hit, st)  nearest valid hit over all
 *       objects with t >= opts->tmin; false on a miss
 *   rl_scene_all_hits(s, ray, opts, hits, max, st)   every valid hit with
 *       t >= tmin, sorted by t (the `--all` list)
 *   rl_scene_first_hit_spans(s, ray, opts, &hit, &spans, st)
 *   rl_scene_all_hits_spans(s, ray, opts, hits, max, &spans, st)
 *       the same, and every span of t the solvers could not decide (a pole,
 *       a jump, a box beyond the precision of its evaluation, a work or
 *       list cap: RL_HIT_UNRESOLVED roots) goes to *spans (may be NULL): for
 *       a first hit those that begin before it (a root may hide there), on a
 *       miss all.  Such a span is never a hit.  A full list grows its last
 *       span rather than drop one.  st->undecided counts the spans.
 *   rl_hit_spawn(hit, dir)   a secondary ray from the hit, its origin moved
 *       off the surface along the normal, to the side `dir` goes, by twice
 *       the hit's error bound (not a fixed epsilon): it cannot find its own
 *       surface again at t ~ 0.
 *   rl_trace_resolve_opts(s, obj, opts, &out)   per-object settings over
 *       scene defaults over the caller's: what a solver will actually use
 */
#ifndef RL_TRACE_H
#define RL_TRACE_H

#include <stdbool.h>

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

typedef struct rl_trace_opts {
    rl_solve_opts solve;  /* method, dt, eps, starts */
    double tmin;          /* rays start here (0 for primary rays) */
    bool first_only;      /* a first-hit query: numeric methods may stop early */
} rl_trace_opts;

typedef struct rl_trace_stats {
    long evals, iv_evals, iters, steps, divisions;
    long starts, rejected;    /* parametric multi-start */
    long unresolved;
    long undecided;           /* spans reported by the *_spans queries */
} rl_trace_stats;

/* Spans of t on one ray where no solver could decide whether a root is. */
#define RL_MAX_SPANS 16
typedef struct rl_span { int obj; double t0, t1; } rl_span;
typedef struct rl_spans { rl_span s[RL_MAX_SPANS]; int n; } rl_spans;

/* The resolved settings a surface's solver runs with. */
typedef struct rl_solve_cfg {
    const char *method;
    double dt, eps;
    int nu, nv;
    int stop;           /* RL_STOP_* bits of rl_root.h; 0: both */
} rl_solve_cfg;

/* One entry per surface kind, one file per kind (surf_*.c). */
typedef struct rl_surface_type {
    const char *name;
    int (*line_hits)(const rl_object *o, rl_ray r, const rl_solve_cfg *cfg, const rl_trace_opts *opts,
                     rl_hit *hits, int max, rl_trace_stats *st);
} rl_surface_type;

extern const rl_surface_type *const rl_surface_types[RL_SURF_KIND_COUNT];

#define RL_MAX_HITS 64

int rl_object_line_hits(const rl_scene *s, int k, rl_ray r, const rl_trace_opts *opts, rl_hit *hits,
                        int max, rl_trace_stats *st);
bool rl_scene_first_hit(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hit,
                        rl_trace_stats *st);
int rl_scene_all_hits(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                      rl_trace_stats *st);
bool rl_scene_first_hit_spans(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hit,
                              rl_spans *spans, rl_trace_stats *st);
int rl_scene_all_hits_spans(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                            rl_spans *spans, rl_trace_stats *st);
rl_ray rl_hit_spawn(const rl_hit *h, rl_vec3 dir);
void rl_trace_resolve_opts(const rl_scene *s, const rl_object *o, const rl_trace_opts *opts, rl_solve_cfg *out);

/* Helpers for surface files. */
void rl_hit_fill(rl_hit *h, const rl_object *o, rl_ray r, double t, double err_t, rl_vec3 N);
void rl_hits_sort(rl_hit *h, int n);

#endif
