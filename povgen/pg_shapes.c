/* pg_shapes.c: the POV-Ray form of each surface kind, one writer per
 * kind in pg_kinds[] (indexed like the solver's surface table). */
#include "pg_impl.h"

#include <math.h>
#include <string.h>

#include "rl_quadric.h"

static const char *const implicit_vars[] = {"x", "y", "z"};
static const char *const explicit_vars[] = {"x", "z"};
static const char *const param_vars[] = {"u", "v"};

static void numeric_tail(pg_out *o, const rl_object *obj, const pg_numeric *n)
{
    pg_printf(o, "  contained_by { ");
    pg_box(o, n->lo, n->hi);
    pg_printf(o, " }\n  max_gradient ");
    pg_num(o, n->grad);
    pg_printf(o, "\n  accuracy ");
    pg_num(o, n->acc);
    pg_printf(o, "\n");
    if (obj->kind == RL_SURF_PARAMETRIC)
        pg_printf(o, "  precompute 18, x, y, z\n");
    else
        pg_printf(o, "  max_trace 8\n");
    pg_clip(o, &obj->bounds, true);
    pg_printf(o, "}\n");
}

static void decl_isosurface(pg_out *o, int k, const rl_object *obj)
{
    pg_numeric n;
    if (!pg_numeric_setup(o, k, &n))
        return;
    pg_printf(o, "#declare RL_obj_%d = isosurface {\n  function { ", k);
    if (obj->kind == RL_SURF_EXPLICIT) {
        pg_printf(o, "y - (");
        pg_expr(o, obj, obj->func.f, explicit_vars);
        pg_printf(o, ")");
    } else {
        pg_expr(o, obj, obj->func.f, implicit_vars);
    }
    pg_printf(o, " }\n  threshold 0\n  open\n");
    numeric_tail(o, obj, &n);
}

static void decl_parametric(pg_out *o, int k, const rl_object *obj)
{
    pg_numeric n;
    if (!pg_numeric_setup(o, k, &n))
        return;
    const rl_param_geom *g = &obj->param;
    pg_printf(o, "#declare RL_obj_%d = parametric {\n", k);
    for (int c = 0; c < 3; c++) {
        pg_printf(o, "  function { ");
        pg_expr(o, obj, g->p[c], param_vars);
        pg_printf(o, " }\n");
    }
    /* the domain as POV-Ray's <u1, v1>, <u2, v2> */
    double dom[4] = {g->umin, g->vmin, g->umax, g->vmax};
    for (int i = 0; i < 4; i++) {
        pg_printf(o, "%s", i == 0 ? "  <" : i == 2 ? ">, <" : ", ");
        pg_num(o, dom[i]);
    }
    pg_printf(o, ">\n");
    numeric_tail(o, obj, &n);
}

static void decl_plane(pg_out *o, int k, const rl_object *obj)
{
    double l = rl_v3_len(obj->plane.N);
    if (!(l > 0)) {
        pg_fail(o, RL_EINVAL, obj, "plane with a zero normal");
        return;
    }
    rl_vec3 n = rl_v3_scale(obj->plane.N, 1 / l);
    pg_printf(o, "#declare RL_obj_%d = plane { ", k);
    pg_vec(o, n);
    pg_printf(o, ", ");
    pg_num(o, rl_v3_dot(n, obj->plane.p0));
    pg_printf(o, "\n");
    pg_clip(o, &obj->bounds, false);
    pg_printf(o, "}\n");
}

static void polygon_pts(pg_out *o, const rl_vec3 *verts, const int *idx, int n)
{
    pg_printf(o, "polygon { %d", n + 1);
    for (int i = 0; i <= n; i++) {
        pg_printf(o, ", ");
        pg_vec(o, verts[idx ? idx[i % n] : i % n]);
    }
    pg_printf(o, " }");
}

static void decl_polygon(pg_out *o, int k, const rl_object *obj)
{
    if (obj->plane.nverts < 3) {
        pg_fail(o, RL_EINVAL, obj, "polygon with fewer than 3 vertices");
        return;
    }
    pg_printf(o, "#declare RL_obj_%d = object { ", k);
    polygon_pts(o, obj->plane.verts, NULL, obj->plane.nverts);
    pg_printf(o, "\n");
    pg_clip(o, &obj->bounds, false);
    pg_printf(o, "}\n");
}

static void decl_quadric(pg_out *o, int k, const rl_object *obj)
{
    const rl_quadric_geom *g = &obj->quadric;
    pg_printf(o, "#declare RL_obj_%d = ", k);
    if (g->form == RL_QUAD_SPHERE && g->radius > 0) {
        pg_printf(o, "sphere { ");
        pg_vec(o, g->center);
        pg_printf(o, ", ");
        pg_num(o, g->radius);
    } else {
        double c[10];
        rl_quadric_to_coeffs(&g->Q, c);
        pg_printf(o, "quadric { <");
        for (int i = 0; i < 10; i++) {
            pg_num(o, c[i]);
            pg_printf(o, "%s", i == 2 || i == 5 ? ">, <" : i == 8 ? ">, " : i == 9 ? "" : ", ");
        }
    }
    pg_printf(o, "\n");
    pg_clip(o, &obj->bounds, false);
    pg_printf(o, "}\n");
}

static void mesh2(pg_out *o, const rl_object *obj)
{
    const rl_mesh_geom *m = &obj->mesh;
    int ntri = 0;
    for (int f = 0; f < m->nfaces; f++)
        if (m->face_len[f] >= 3)
            ntri += m->face_len[f] - 2;
    if (ntri == 0 || m->nverts < 3) {
        pg_fail(o, RL_EINVAL, obj, "polyhedron without faces");
        return;
    }
    pg_printf(o, "mesh2 {\n  vertex_vectors { %d", m->nverts);
    for (int i = 0; i < m->nverts; i++) {
        pg_printf(o, ",\n    ");
        pg_vec(o, m->verts[i]);
    }
    pg_printf(o, " }\n  face_indices { %d", ntri);
    for (int f = 0; f < m->nfaces; f++) {
        const int *ix = m->face_idx + m->face_start[f];
        for (int t = 1; t + 1 < m->face_len[f]; t++) {
            if (ix[0] < 0 || ix[0] >= m->nverts || ix[t] < 0 || ix[t] >= m->nverts || ix[t + 1] < 0 ||
                ix[t + 1] >= m->nverts) {
                pg_fail(o, RL_EINVAL, obj, "face index out of range");
                return;
            }
            pg_printf(o, ",\n    <%d, %d, %d>", ix[0], ix[t], ix[t + 1]);
        }
    }
    /* a direction no face of a bundled scene is parallel to: inside tests
     * for glass bodies */
    pg_printf(o, " }\n  inside_vector <0.26726, 0.53452, 0.80178>\n}\n");
}

static void decl_polyhedron(pg_out *o, int k, const rl_object *obj)
{
    pg_printf(o, "#declare RL_obj_%d = object { ", k);
    mesh2(o, obj);
    pg_clip(o, &obj->bounds, false);
    pg_printf(o, "}\n");
}

static void thin(pg_out *o, const rl_object *obj)
{
    const rl_mesh_geom *m = &obj->mesh;
    double r = 0.004 * o->radius;
    int n = m->nverts;
    if (n < 1) {
        pg_fail(o, RL_EINVAL, obj, "no vertices");
        return;
    }
    bool edges = obj->kind == RL_SURF_POLYLINE;
    if (n == 1 && !edges) {
        pg_printf(o, "sphere { ");
        pg_vec(o, m->verts[0]);
        pg_printf(o, ", ");
        pg_num(o, 2 * r);
        pg_printf(o, " }");
        return;
    }
    pg_printf(o, "union {\n");
    for (int i = 0; i < n; i++) {
        pg_printf(o, "  sphere { ");
        pg_vec(o, m->verts[i]);
        pg_printf(o, ", ");
        pg_num(o, edges ? r : 2 * r);
        pg_printf(o, " }\n");
    }
    if (edges) {
        int ne = m->closed ? n : n - 1;
        for (int i = 0; i < ne; i++) {
            rl_vec3 a = m->verts[i], b = m->verts[(i + 1) % n];
            if (!(rl_v3_len(rl_v3_sub(b, a)) > 1e-9 * o->radius))
                continue; /* POV-Ray rejects degenerate cylinders */
            pg_printf(o, "  cylinder { ");
            pg_vec(o, a);
            pg_printf(o, ", ");
            pg_vec(o, b);
            pg_printf(o, ", ");
            pg_num(o, r);
            pg_printf(o, " }\n");
        }
    }
    pg_printf(o, "}");
}

static void decl_thin(pg_out *o, int k, const rl_object *obj)
{
    pg_printf(o, "#declare RL_obj_%d = ", k);
    thin(o, obj);
    pg_printf(o, "\n");
}

const pg_kind pg_kinds[RL_SURF_KIND_COUNT] = {
    [RL_SURF_PLANE] = {decl_plane},
    [RL_SURF_POLYGON] = {decl_polygon},
    [RL_SURF_QUADRIC] = {decl_quadric},
    [RL_SURF_IMPLICIT] = {decl_isosurface},
    [RL_SURF_EXPLICIT] = {decl_isosurface},
    [RL_SURF_PARAMETRIC] = {decl_parametric},
    [RL_SURF_POLYHEDRON] = {decl_polyhedron},
    [RL_SURF_POLYLINE] = {decl_thin},
    [RL_SURF_POINTS] = {decl_thin},
};
