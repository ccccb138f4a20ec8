/* Planes and polygons: one closed-form root, t = ((p0 - q) o N) / (V o N).
 * A line parallel to the plane (V o N = 0, the line possibly inside it) has
 * no isolated root and reports none. */
#include <math.h>

#include "rl_geom.h"
#include "surface_impl.h"

static int plane_hits(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                      rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)cfg, (void)opts, (void)st;
    double t, err;
    if (max < 1 || !rl_plane_hit(o->plane.p0, o->plane.N, r, &t, &err))
        return 0;
    rl_hit_fill(&hits[0], r, t, err, o->plane.N);
    return 1;
}

static int polygon_hits(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                        rl_hit *hits, int max, rl_trace_stats *st)
{
    int n = plane_hits(o, r, cfg, opts, hits, max, st);
    if (n == 1 && !rl_polygon_contains(o->plane.verts, o->plane.nverts, o->plane.N, hits[0].p))
        hits[0].flags |= RL_HIT_OUTSIDE;
    return n;
}

/* plane_hits' one root (a polygon's, before its outline), without the hit:
 * for a ray leaving the plane it lies at t ~ 0, behind a shadow ray's tmin. */
static bool plane_behind(const rl_object *o, rl_ray r, double tmin)
{
    double t, err;
    return !rl_plane_hit(o->plane.p0, o->plane.N, r, &t, &err) || t < tmin;
}

static bool plane_residual(const rl_object *o, rl_vec3 p, double *f, double *dist)
{
    rl_vec3 n = rl_v3_norm(o->plane.N);
    return rl_surface_dist(rl_v3_dot(rl_v3_sub(p, o->plane.p0), n), n, f, dist);
}

static bool polygon_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    return rl_surface_hull(o->plane.verts, o->plane.nverts, lo, hi);
}

static double seg_dist(rl_vec3 p, rl_vec3 a, rl_vec3 b)
{
    rl_vec3 ab = rl_v3_sub(b, a), ap = rl_v3_sub(p, a);
    double l2 = rl_v3_len2(ab), s = l2 > 0 ? rl_v3_dot(ap, ab) / l2 : 0;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    return rl_v3_len(rl_v3_sub(ap, rl_v3_scale(ab, s)));
}

double rl_surface_outline_dist(const rl_vec3 *verts, const int *idx, int n, rl_vec3 p)
{
    double best = INFINITY;
    for (int i = 0; i < n; i++) {
        rl_vec3 a = verts[idx ? idx[i] : i], b = verts[idx ? idx[(i + 1) % n] : (i + 1) % n];
        best = fmin(best, seg_dist(p, a, b));
    }
    return best;
}

static bool polygon_edges(const rl_object *o, rl_vec3 p, double *dist)
{
    *dist = rl_surface_outline_dist(o->plane.verts, NULL, o->plane.nverts, p);
    return true;
}

const rl_surface_type rl_surf_plane = {
    "plane", RL_FAMILY_CLOSED, true, plane_hits, rl_surface_any_hit, plane_residual, rl_surface_no_box,
    rl_surface_no_edges, rl_surface_no_grad_bound, rl_surface_no_params, plane_behind};
const rl_surface_type rl_surf_polygon = {
    "polygon", RL_FAMILY_CLOSED, true, polygon_hits, rl_surface_any_hit, plane_residual, polygon_box,
    polygon_edges, rl_surface_no_grad_bound, rl_surface_no_params, plane_behind};
