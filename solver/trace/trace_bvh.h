/* trace_bvh.h: a bounding volume hierarchy over a scene's object boxes,
 * for the first-hit, any-hit and every-hit queries of scenes with many objects
 * (trace_bvh.c).  Private to the tracer.
 *
 *   rl_trace_bvh_of(s, opts)   the scene's hierarchy, or NULL when the
 *       query takes the plain loop over the objects: RL_TRACE_BVH_MIN or
 *       fewer objects with a tracer box (trace_box.h), `accel off` (the
 *       command line's over the scene's `solver { }`), or no memory.  Built
 *       at the scene's first query from the objects' widened boxes, kept in
 *       s->trace_bvh (safe from several threads at once); rl_scene_changed
 *       drops it.
 *   rl_trace_bvh_first(s, b, r, opts, set, &hit, &unresolved, st)   the
 *       first hit the plain loop of trace_query.c finds, the same hit bit
 *       for bit: the least t over the objects (in set, when set is not
 *       NULL) of each one's first valid root, the lowest object index on a
 *       tie of t (the loop keeps the first of equal t).  *hit is written
 *       only when there is one.  *unresolved: some object asked had an
 *       RL_HIT_UNRESOLVED root before its first valid one (the loop would
 *       have a span to report).
 *   rl_trace_bvh_any(s, b, r, q, tmax, st)   rl_scene_any_hit's answer:
 *       some object's first valid root (q->first_only set) has t < tmax.
 *   rl_trace_bvh_meets(s, b, r, tmin, mark)   for the every-hit query:
 *       mark[k] = 1 for each object the plain loop would ask (every object
 *       without a box, and each boxed one rl_trace_box_skip over
 *       [tmin, inf) does not pass by), 0 for the others; mark holds
 *       s->nobjects bytes.  The loop then asks the marked ones in index
 *       order, so its output is the plain loop's, byte for byte.
 *
 * Objects without a box (planes, unbounded kinds) are asked on every ray,
 * first.  An object is asked only when the plain loop's own box test
 * (rl_trace_box_skip with the best t so far) passes it, and a node of the
 * tree is passed by only where that test would skip every object under it;
 * the answer is then the one the loop gives, whatever the order of asking.
 * Counts in st are of the work done, which is less than the loop's.
 */
#ifndef TRACE_BVH_H
#define TRACE_BVH_H

#include <stdbool.h>

#include "rl_trace.h"

/* Up to this many boxed objects the plain loop is as fast as the tree. */
#define RL_TRACE_BVH_MIN 8

typedef struct rl_trace_bvh rl_trace_bvh;

const rl_trace_bvh *rl_trace_bvh_of(const rl_scene *s, const rl_trace_opts *opts);
bool rl_trace_bvh_first(const rl_scene *s, const rl_trace_bvh *b, rl_ray r, const rl_trace_opts *opts,
                        const unsigned char *set, rl_hit *hit, bool *unresolved, rl_trace_stats *st);
bool rl_trace_bvh_any(const rl_scene *s, const rl_trace_bvh *b, rl_ray r, const rl_trace_opts *q, double tmax,
                      rl_trace_stats *st);
void rl_trace_bvh_meets(const rl_scene *s, const rl_trace_bvh *b, rl_ray r, double tmin, unsigned char *mark);

#endif
