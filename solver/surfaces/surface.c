/* The surface type table, indexed by rl_surface_kind, and the pieces its
 * entries share.  Polylines and point sets have no surface: rays pass them
 * (they matter only as casters of effects, and POV-Ray draws them as thin
 * cylinders and spheres for the pictures only). */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rl_geom.h"
#include "surface_impl.h"

extern const rl_surface_type rl_surf_plane, rl_surf_polygon, rl_surf_quadric, rl_surf_polyhedron,
    rl_surf_implicit, rl_surf_explicit, rl_surf_parametric, rl_surf_polyline, rl_surf_points;

static const rl_surface_type *const types[RL_SURF_KIND_COUNT] = {
    [RL_SURF_PLANE] = &rl_surf_plane,
    [RL_SURF_POLYGON] = &rl_surf_polygon,
    [RL_SURF_QUADRIC] = &rl_surf_quadric,
    [RL_SURF_IMPLICIT] = &rl_surf_implicit,
    [RL_SURF_EXPLICIT] = &rl_surf_explicit,
    [RL_SURF_PARAMETRIC] = &rl_surf_parametric,
    [RL_SURF_POLYHEDRON] = &rl_surf_polyhedron,
    [RL_SURF_POLYLINE] = &rl_surf_polyline,
    [RL_SURF_POINTS] = &rl_surf_points,
};

const rl_surface_type *rl_surface_type_of(rl_surface_kind kind)
{
    assert(kind >= 0 && kind < RL_SURF_KIND_COUNT);
    return types[kind];
}

bool rl_object_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    if (o->bounds.has_box) {
        *lo = o->bounds.lo;
        *hi = o->bounds.hi;
        return true;
    }
    return rl_surface_type_of(o->kind)->box(o, lo, hi);
}

void rl_hit_fill(rl_hit *h, rl_ray r, double t, double err_t, rl_vec3 N)
{
    memset(h, 0, sizeof *h);
    h->t = t;
    h->p = rl_v3_at(r.q, r.v, t);
    h->N = N;
    h->n = rl_v3_norm_safe(N);
    h->err_t = err_t;
    double pm = fabs(h->p.x) + fabs(h->p.y) + fabs(h->p.z);
    h->err = err_t * rl_v3_len(r.v) + 4 * DBL_EPSILON * pm;
}

static int cmp_hit(const void *a, const void *b)
{
    double ta = ((const rl_hit *)a)->t, tb = ((const rl_hit *)b)->t;
    return ta < tb ? -1 : ta > tb ? 1 : 0;
}

void rl_hits_sort(rl_hit *h, int n)
{
    qsort(h, (size_t)n, sizeof *h, cmp_hit);
}

void rl_hits_flag(const rl_object *o, rl_hit *hits, int n, double tmin)
{
    for (int i = 0; i < n; i++) {
        if (hits[i].t < tmin)
            hits[i].flags |= RL_HIT_BEHIND;
        /* The bound check is exact at the computed point: psi is the user's
         * statement of where the surface ends, and a root within its error
         * of the bound is genuinely ambiguous; we do not widen it. */
        if (!rl_bounds_contains(&o->bounds, hits[i].p, 0))
            hits[i].flags |= RL_HIT_OUTSIDE;
    }
}

bool rl_hit_valid(const rl_hit *h)
{
    return !(h->flags & (RL_HIT_BEHIND | RL_HIT_OUTSIDE | RL_HIT_UNRESOLVED));
}

bool rl_surface_any_hit(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, double tmin, double tmax,
                        rl_trace_stats *st)
{
    rl_hit buf[RL_MAX_HITS];
    rl_trace_opts q = {*cfg, tmin, true};
    int n = rl_surface_type_of(o->kind)->line_hits(o, r, cfg, &q, buf, RL_MAX_HITS, st);
    rl_hits_flag(o, buf, n, tmin);
    for (int i = 0; i < n; i++)
        if (rl_hit_valid(&buf[i]))
            return buf[i].t < tmax;
    return false;
}

bool rl_surface_no_residual(const rl_object *o, rl_vec3 p, double *f, double *dist)
{
    (void)o, (void)p, (void)f, (void)dist;
    return false;
}

bool rl_surface_no_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    (void)o, (void)lo, (void)hi;
    return false;
}

bool rl_surface_no_edges(const rl_object *o, rl_vec3 p, double *dist)
{
    (void)o, (void)p, (void)dist;
    return false;
}

bool rl_surface_no_grad_bound(const rl_object *o, rl_vec3 lo, rl_vec3 hi, double *g)
{
    (void)o, (void)lo, (void)hi, (void)g;
    return false;
}

bool rl_surface_no_params(const rl_object *o, rl_param_fn *fn)
{
    (void)o, (void)fn;
    return false;
}

bool rl_surface_no_behind(const rl_object *o, rl_ray r, double tmin)
{
    (void)o, (void)r, (void)tmin;
    return false;
}

bool rl_surface_hull(const rl_vec3 *pts, int n, rl_vec3 *lo, rl_vec3 *hi)
{
    if (n < 1)
        return false;
    rl_vec3 l = pts[0], h = pts[0];
    for (int i = 1; i < n; i++) {
        l = rl_v3(fmin(l.x, pts[i].x), fmin(l.y, pts[i].y), fmin(l.z, pts[i].z));
        h = rl_v3(fmax(h.x, pts[i].x), fmax(h.y, pts[i].y), fmax(h.z, pts[i].z));
    }
    *lo = l;
    *hi = h;
    return true;
}

bool rl_surface_dist(double f, rl_vec3 g, double *out_f, double *dist)
{
    double gl = rl_v3_len(g);
    *out_f = f;
    *dist = gl > 0 ? fabs(f) / gl : INFINITY;
    return isfinite(f);
}
