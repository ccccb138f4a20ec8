/* trace_box.h: skipping an object whose box a ray cannot use (trace_box.c).
 *
 *   rl_trace_box_skip(o, r, tmin, tmax)  true when the line misses the
 *       object's box (rl_object_box: an enclosure of the whole surface,
 *       widened here by more than rounding) or meets it only before tmin
 *       or after tmax: then the object has no valid hit in [tmin, tmax],
 *       so a scene query may pass it by.  False when the object has no box.
 *       The widened box is computed at the object's first query and kept in
 *       o->trace_box (safe from several threads at once); rl_object_changed
 *       drops it.  Inline: scene queries ask it per ray and object.
 *   rl_trace_box_state(o)    o->trace_box.state, computing the box first if
 *       it is not yet (rl_trace_box_state_, the slow path)
 */
#ifndef TRACE_BOX_H
#define TRACE_BOX_H

#include <math.h>
#include <stdbool.h>

#include "rl_geom.h"
#include "rl_scene.h"
#include "rl_vec.h"

enum { RL_TRACE_BOX_UNKNOWN, RL_TRACE_BOX_NONE, RL_TRACE_BOX_SOME };

int rl_trace_box_state_(const rl_object *o);

/* o->trace_box.state, read atomically; computed first when still unknown. */
static inline int rl_trace_box_state(const rl_object *o)
{
    int st;
#pragma omp atomic read seq_cst
    st = ((rl_object *)o)->trace_box.state;
    return st == RL_TRACE_BOX_UNKNOWN ? rl_trace_box_state_(o) : st;
}

static inline bool rl_trace_box_skip(const rl_object *o, rl_ray r, double tmin, double tmax)
{
    if (rl_trace_box_state(o) != RL_TRACE_BOX_SOME)
        return false;
    double t0, t1;
    if (!rl_bounds_box_span(o->trace_box.lo, o->trace_box.hi, r, &t0, &t1))
        return true;
    double mt = 1e-9 * (fabs(t0) + fabs(t1)) + 1e-300;
    return t1 + mt < tmin || t0 - mt > tmax;
}

#endif
