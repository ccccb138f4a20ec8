/* trace_box.c: the bounding-box test before an object's own line_hits
 * (contract in trace_box.h).  A scene of many objects asks each one per
 * ray; most rays miss most objects' boxes, which costs a slab test instead
 * of a root solve.  The margins (1e-9 of the box's size, 1e-9 of |t|) are
 * far above rounding, so the test only skips what cannot hit: the images
 * and hits are the same bytes with it.
 *
 * The widened box depends on the object alone, and computing it per ray
 * (an ellipsoid's is a 3x3 inverse, a polygon's the hull of its vertices)
 * cost more than the slab test it feeds: it is computed once, at the
 * object's first query, by the same expressions (the same doubles). */
#include "trace_box.h"

#include "rl_trace.h"

#include <math.h>

#include "rl_geom.h"
#include "rl_surface.h"

/* The box the test uses, widened; RL_TRACE_BOX_NONE when there is none to use. */
static int widened_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    rl_vec3 l, h;
    /* A parametric surface's own box is an interval enclosure over its
     * domain: left out, so that its solver sees every ray as before. */
    if (o->kind == RL_SURF_PARAMETRIC && !o->bounds.has_box)
        return RL_TRACE_BOX_NONE;
    if (!rl_object_box(o, &l, &h))
        return RL_TRACE_BOX_NONE;
    double m = 1e-9 * (fabs(l.x) + fabs(l.y) + fabs(l.z) + fabs(h.x) + fabs(h.y) + fabs(h.z)) + 1e-300;
    if (!(m < INFINITY))
        return RL_TRACE_BOX_NONE;
    rl_vec3 w = rl_v3(m, m, m);
    *lo = rl_v3_sub(l, w);
    *hi = rl_v3_add(h, w);
    return RL_TRACE_BOX_SOME;
}

/* o->trace_box, filled at the first call: a cache of the model, not part
 * of it (hence the cast).  Readers see the state last, after the box. */
int rl_trace_box_state_(const rl_object *o)
{
    rl_object *w = (rl_object *)o;
    int st;
#pragma omp critical(rl_trace_box)
    {
        if (w->trace_box.state == RL_TRACE_BOX_UNKNOWN) {
            int now = widened_box(o, &w->trace_box.lo, &w->trace_box.hi);
#pragma omp atomic write seq_cst
            w->trace_box.state = now;
            (void)now;  /* gcc counts the atomic store as no use */
        }
        st = w->trace_box.state;
    }
    return st;
}

bool rl_trace_skip_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    if (rl_trace_box_state(o) != RL_TRACE_BOX_SOME)
        return false;
    *lo = o->trace_box.lo;
    *hi = o->trace_box.hi;
    return true;
}
