/* Polyhedra: every face is a polygon; the line's crossings of all faces,
 * sorted.  Faces are few in the book's scenes (pyramids), so no
 * acceleration structure: a later performance issue can add one here. */
#include "rl_geom.h"
#include "rl_trace.h"

#define MAX_FACE_VERTS 64

static int polyhedron_hits(const rl_object *o, rl_ray r, const rl_solve_cfg *cfg, const rl_trace_opts *opts,
                           rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)cfg, (void)opts, (void)st;
    int n = 0;
    rl_vec3 pts[MAX_FACE_VERTS];
    for (int f = 0; f < o->nfaces && n < max; f++) {
        int len = o->face_len[f];
        if (len > MAX_FACE_VERTS)
            len = MAX_FACE_VERTS;
        for (int i = 0; i < len; i++)
            pts[i] = o->verts[o->face_idx[o->face_start[f] + i]];
        rl_vec3 N = rl_polygon_newell(pts, len);
        double t, err;
        if (!rl_plane_hit(pts[0], N, r, &t, &err))
            continue;
        rl_hit h;
        rl_hit_fill(&h, o, r, t, err, N);
        if (!rl_polygon_contains(pts, len, N, h.p))
            continue;
        hits[n++] = h;
    }
    rl_hits_sort(hits, n);
    return n;
}

const rl_surface_type rl_surf_polyhedron = {"polyhedron", polyhedron_hits};
