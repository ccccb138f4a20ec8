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
 *       box.  Returns the count written (at most max).
 *   rl_scene_first_hit(s, ray, opts, &hit, st)  nearest valid hit over all
 *       objects with t >= opts->tmin; false on a miss
 *   rl_scene_first_hit_in(s, ray, opts, set, &hit, st)   the same over the
 *       objects k with set[k] != 0 (set NULL: all)
 *   rl_scene_all_hits(s, ray, opts, hits, max, st)   every valid hit with
 *       t >= tmin, sorted by t (the `--all` list)
 *   rl_hit_spawn(hit, dir)   a secondary ray from the hit, its origin moved
 *       off the surface along the normal, to the side `dir` goes, by twice
 *       the hit's error bound (not a fixed epsilon): it cannot find its own
 *       surface again at t ~ 0.
 *   rl_scene_line_roots(s, ray, opts, hits, max, st)   step 1 over all
 *       objects: every root, flagged as rl_object_line_hits does, sorted by t
 *   rl_scene_any_hit(s, ray, opts, tmax, st)   is there a valid hit with
 *       opts->tmin <= t < tmax (a shadow ray: tmax the light's distance):
 *       rl_scene_first_hit's answer on the same ray (every root through the
 *       same rescaling, below), stopping at the first object that has one
 *   rl_trace_skip_box(o, &lo, &hi)   the box the queries test o against
 *       before its roots (computed at o's first query, widened past
 *       rounding): a line that misses it, or meets it only before tmin or
 *       after the best hit so far, does not ask o's solver; false when o has
 *       none (o is always asked)
 *       (the every-hit query uses the same test over [tmin, inf); only
 *       rl_scene_line_roots, which reports roots outside the bounds too,
 *       asks every object)
 *   A scene of more than 8 objects with a box (RL_TRACE_BVH_MIN) answers
 *       the first-hit, any-hit and every-hit queries through a bounding volume
 *       hierarchy over those boxes (trace_bvh.c: built at the scene's first
 *       query, rl_scene_changed drops it), with the same answers bit for
 *       bit, ties of t going to the lowest object index as in the loop;
 *       `accel off` (command line over `solver { }`) keeps the loop.  The
 *       counts in st are of the work done, which the hierarchy lessens.
 *   rl_scene_bvh_on(s, opts)   whether those queries with opts (NULL: the
 *       scene's settings) take the hierarchy, building it if not yet
 *   rl_trace_resolve_opts(s, obj, opts, &out)   what a solver will actually
 *       use: the caller's settings over the object's over the scene's; a
 *       method applies only to the kinds it solves (a mixed scene takes
 *       --method newton for its parametric objects and keeps the default
 *       for the rest), and an unset method is the default (interval)
 *
 * A direction whose length is far from 1 (beyond 2^+-32) is rescaled by a
 * power of two (exact) for the solvers and t mapped back, so any finite
 * nonzero direction is solved as well as a unit one; a result that is not
 * finite becomes RL_HIT_UNRESOLVED, a normal that is zero or not finite
 * RL_HIT_NORMAL_UNDEFINED (N = n = 0): never NaN.
 *
 *   rl_scene_first_hit_spans(s, ray, opts, &hit, &spans, st)
 *   rl_scene_all_hits_spans(s, ray, opts, hits, max, &spans, st)
 *       the same as first_hit / all_hits, and every span of t the solvers
 *       could not decide (a pole, a jump, a box beyond the precision of its
 *       evaluation, a work or list cap: RL_HIT_UNRESOLVED roots) goes to
 *       *spans (may be NULL): for a first hit those that begin before it (a
 *       root may hide there), on a miss all.  Such a span is never a hit.  A
 *       full list grows its last span rather than drop one.  st->undecided
 *       counts the spans.
 *
 * Hits, queries and the surface table are in rl_surface.h.
 */
#ifndef RL_TRACE_H
#define RL_TRACE_H

#include <stdbool.h>

#include "rl_scene.h"
#include "rl_surface.h"
#include "rl_vec.h"

int rl_object_line_hits(const rl_scene *s, int k, rl_ray r, const rl_trace_opts *opts, rl_hit *hits,
                        int max, rl_trace_stats *st);
bool rl_scene_first_hit(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hit,
                        rl_trace_stats *st);
bool rl_scene_first_hit_in(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, const unsigned char *set,
                           rl_hit *hit, rl_trace_stats *st);
int rl_scene_all_hits(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                      rl_trace_stats *st);
/* Spans of t on one ray where no solver could decide whether a root is. */
#define RL_MAX_SPANS 16
typedef struct rl_span { int obj; double t0, t1; } rl_span;
typedef struct rl_spans { rl_span s[RL_MAX_SPANS]; int n; } rl_spans;

bool rl_scene_first_hit_spans(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hit,
                              rl_spans *spans, rl_trace_stats *st);
int rl_scene_all_hits_spans(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                            rl_spans *spans, rl_trace_stats *st);
int rl_scene_line_roots(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, rl_hit *hits, int max,
                        rl_trace_stats *st);
bool rl_scene_any_hit(const rl_scene *s, rl_ray r, const rl_trace_opts *opts, double tmax, rl_trace_stats *st);
rl_ray rl_hit_spawn(const rl_hit *h, rl_vec3 dir);
bool rl_scene_bvh_on(const rl_scene *s, const rl_trace_opts *opts);
bool rl_trace_skip_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi);
void rl_trace_resolve_opts(const rl_scene *s, const rl_object *o, const rl_trace_opts *opts, rl_solve_opts *out);

#endif
