/* Polyhedra: every face is a polygon; the line's crossings of all faces,
 * sorted.  Faces are few in the book's scenes (pyramids), so no
 * acceleration structure: a later performance issue can add one here.
 * Polylines and point sets share the vertex list and have no surface. */
#include <math.h>

#include "rl_geom.h"
#include "surface_impl.h"

#define MAX_FACE_VERTS 64

static int polyhedron_hits(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                           rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)cfg, (void)opts, (void)st;
    const rl_mesh_geom *m = &o->mesh;
    int n = 0;
    rl_vec3 pts[MAX_FACE_VERTS];
    for (int f = 0; f < m->nfaces && n < max; f++) {
        int len = m->face_len[f];
        if (len > MAX_FACE_VERTS)
            len = MAX_FACE_VERTS;
        for (int i = 0; i < len; i++)
            pts[i] = m->verts[m->face_idx[m->face_start[f] + i]];
        rl_vec3 N = rl_polygon_newell(pts, len);
        double t, err;
        if (!rl_plane_hit(pts[0], N, r, &t, &err))
            continue;
        rl_hit h;
        rl_hit_fill(&h, r, t, err, N);
        if (!rl_polygon_contains(pts, len, N, h.p))
            continue;
        hits[n++] = h;
    }
    rl_hits_sort(hits, n);
    return n;
}

static int no_hits(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                   rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)o, (void)r, (void)cfg, (void)opts, (void)hits, (void)max, (void)st;
    return 0;
}

static bool mesh_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    return rl_surface_hull(o->mesh.verts, o->mesh.nverts, lo, hi);
}

static bool mesh_edges(const rl_object *o, rl_vec3 p, double *dist)
{
    const rl_mesh_geom *m = &o->mesh;
    double best = INFINITY;
    for (int f = 0; f < m->nfaces; f++)
        best = fmin(best, rl_surface_outline_dist(m->verts, m->face_idx + m->face_start[f], m->face_len[f], p));
    *dist = best;
    return true;
}

const rl_surface_type rl_surf_polyhedron = {
    "polyhedron", RL_FAMILY_CLOSED, true, polyhedron_hits, rl_surface_any_hit, rl_surface_no_residual, mesh_box,
    mesh_edges, rl_surface_no_grad_bound, rl_surface_no_params, rl_surface_no_behind};
const rl_surface_type rl_surf_polyline = {
    "polyline", RL_FAMILY_CLOSED, false, no_hits, rl_surface_any_hit, rl_surface_no_residual, mesh_box,
    rl_surface_no_edges, rl_surface_no_grad_bound, rl_surface_no_params, rl_surface_no_behind};
const rl_surface_type rl_surf_points = {
    "points", RL_FAMILY_CLOSED, false, no_hits, rl_surface_any_hit, rl_surface_no_residual, mesh_box,
    rl_surface_no_edges, rl_surface_no_grad_bound, rl_surface_no_params, rl_surface_no_behind};
