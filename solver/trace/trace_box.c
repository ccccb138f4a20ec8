/* trace_box.c: the bounding-box test before an object's own line_hits
 * (contract in trace_box.h).  A scene of many objects asks each one per
 * ray; most rays miss most objects' boxes, which costs a slab test instead
 * of a root solve.  The margins (1e-9 of the box's size, 1e-9 of |t|) are
 * far above rounding, so the test only skips what cannot hit: the images
 * and hits are the same bytes with it. */
#include "trace_box.h"

#include <math.h>

#include "rl_geom.h"
#include "rl_surface.h"

bool rl_trace_box_skip(const rl_object *o, rl_ray r, double tmin, double tmax)
{
    rl_vec3 lo, hi;
    /* A parametric surface's own box is an interval enclosure over its
     * domain, computed per call: dearer than the solve it would save. */
    if (o->kind == RL_SURF_PARAMETRIC && !o->bounds.has_box)
        return false;
    if (!rl_object_box(o, &lo, &hi))
        return false;
    double m = 1e-9 * (fabs(lo.x) + fabs(lo.y) + fabs(lo.z) + fabs(hi.x) + fabs(hi.y) + fabs(hi.z)) + 1e-300;
    if (!(m < INFINITY))
        return false;
    rl_vec3 w = rl_v3(m, m, m);
    double t0, t1;
    if (!rl_bounds_box_span(rl_v3_sub(lo, w), rl_v3_add(hi, w), r, &t0, &t1))
        return true;
    double mt = 1e-9 * (fabs(t0) + fabs(t1)) + 1e-300;
    return t1 + mt < tmin || t0 - mt > tmax;
}
