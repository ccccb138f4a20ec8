/* Planes and polygons: one closed-form root, t = ((p0 - q) o N) / (V o N).
 * A line parallel to the plane (V o N = 0, the line possibly inside it) has
 * no isolated root and reports none. */
#include <math.h>

#include "rl_geom.h"
#include "rl_trace.h"

static int plane_hits(const rl_object *o, rl_ray r, const rl_solve_cfg *cfg, const rl_trace_opts *opts,
                      rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)cfg, (void)opts, (void)st;
    double t, err;
    if (max < 1 || !rl_plane_hit(o->p0, o->N, r, &t, &err))
        return 0;
    rl_hit_fill(&hits[0], o, r, t, err, o->N);
    return 1;
}

static int polygon_hits(const rl_object *o, rl_ray r, const rl_solve_cfg *cfg, const rl_trace_opts *opts,
                        rl_hit *hits, int max, rl_trace_stats *st)
{
    int n = plane_hits(o, r, cfg, opts, hits, max, st);
    if (n == 1 && !rl_polygon_contains(o->verts, o->nverts, o->N, hits[0].p))
        hits[0].flags |= RL_HIT_OUTSIDE;
    return n;
}

const rl_surface_type rl_surf_plane = {"plane", plane_hits};
const rl_surface_type rl_surf_polygon = {"polygon", polygon_hits};
