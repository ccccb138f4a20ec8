/* Reading casters and receivers out of rl_object (see effect_scene.h for
 * why this is the only file that does). */
#include <math.h>
#include <stdlib.h>

#include "effect_scene.h"
#include "rl_geom.h"
#include "rl_surface.h"

static bool has_edge(const fx_caster *c, int a, int b)
{
    for (int i = 0; i < c->nedges; i++)
        if ((c->edges[i][0] == a && c->edges[i][1] == b) || (c->edges[i][0] == b && c->edges[i][1] == a))
            return true;
    return false;
}

static void add_edge(fx_caster *c, int a, int b)
{
    if (a != b && !has_edge(c, a, b)) {
        c->edges[c->nedges][0] = a;
        c->edges[c->nedges++][1] = b;
    }
}

rl_status fx_caster_get(const rl_scene *s, int obj, fx_caster *c)
{
    const rl_object *o = &s->objects[obj];
    c->nverts = o->mesh.nverts, c->verts = o->mesh.verts, c->nedges = 0, c->edges = NULL;
    if (o->kind != RL_SURF_POLYHEDRON && o->kind != RL_SURF_POLYLINE && o->kind != RL_SURF_POINTS)
        return RL_EINVAL;
    size_t cap = o->kind == RL_SURF_POLYHEDRON && o->mesh.nfaces > 0
                     ? (size_t)(o->mesh.face_start[o->mesh.nfaces - 1] + o->mesh.face_len[o->mesh.nfaces - 1])
                     : (size_t)o->mesh.nverts;
    c->edges = malloc(sizeof *c->edges * (cap > 0 ? cap : 1));
    if (!c->edges)
        return RL_ENOMEM;
    if (o->kind == RL_SURF_POLYHEDRON) {
        for (int f = 0; f < o->mesh.nfaces; f++)
            for (int k = 0; k < o->mesh.face_len[f]; k++) {
                const int *idx = o->mesh.face_idx + o->mesh.face_start[f];
                add_edge(c, idx[k], idx[(k + 1) % o->mesh.face_len[f]]);
            }
    } else if (o->kind == RL_SURF_POLYLINE) {
        for (int k = 0; k + 1 < o->mesh.nverts; k++)
            add_edge(c, k, k + 1);
        if (o->mesh.closed && o->mesh.nverts > 2)
            add_edge(c, o->mesh.nverts - 1, 0);
    }
    return RL_OK;
}

void fx_caster_free(fx_caster *c)
{
    free(c->edges);
    c->edges = NULL;
}

/* V, W spanning the plane with V x W = N: a polygon's first edge and its
 * completion, else the parametric form's own vectors, else any basis. */
static void plane_basis(const rl_object *o, rl_fx_mirror *m)
{
    rl_vec3 N = o->plane.N;
    m->p0 = o->plane.p0;
    if (o->kind == RL_SURF_PLANE && o->plane.form == RL_PLANE_PARAMETRIC) {
        m->V = o->plane.V, m->W = o->plane.W;
        return;
    }
    rl_vec3 V = o->kind == RL_SURF_POLYGON ? rl_v3_sub(o->plane.verts[1], o->plane.verts[0]) : rl_v3(0, 0, 0);
    rl_vec3 W = o->kind == RL_SURF_POLYGON ? rl_v3_sub(o->plane.verts[o->plane.nverts - 1], o->plane.verts[0]) : rl_v3(0, 0, 0);
    if (rl_v3_dot(rl_v3_cross(V, W), N) > 0) {
        m->V = V, m->W = W;
        return;
    }
    if (rl_v3_len2(rl_v3_cross(V, N)) == 0) {
        /* the axis least aligned with N, made perpendicular to it */
        rl_vec3 ax = fabs(N.x) <= fabs(N.y) && fabs(N.x) <= fabs(N.z) ? rl_v3(1, 0, 0)
                     : fabs(N.y) <= fabs(N.z)                       ? rl_v3(0, 1, 0)
                                                                    : rl_v3(0, 0, 1);
        V = rl_v3_cross(N, ax);
    }
    m->V = V;
    m->W = rl_v3_scale(rl_v3_cross(N, V), 1.0 / rl_v3_len2(V));
}

bool fx_receiver_get(const rl_scene *s, int obj, fx_receiver *r)
{
    const rl_object *o = &s->objects[obj];
    if (o->kind != RL_SURF_PLANE && o->kind != RL_SURF_POLYGON)
        return false;
    r->plane.p0 = o->plane.p0, r->plane.N = o->plane.N;
    plane_basis(o, &r->mirror);
    r->noutline = o->kind == RL_SURF_POLYGON ? o->plane.nverts : 0;
    r->outline = o->kind == RL_SURF_POLYGON ? o->plane.verts : NULL;
    return true;
}

const char *fx_object_name(const rl_scene *s, int obj)
{
    return s->objects[obj].name;
}

bool fx_receiver_params(const rl_scene *s, int obj, rl_param_fn *fn)
{
    const rl_object *o = &s->objects[obj];
    return rl_surface_type_of(o->kind)->params(o, fn);
}

const char *fx_object_kind(const rl_scene *s, int obj)
{
    return rl_surface_type_of(s->objects[obj].kind)->name;
}

/* f and grad f of an implicit or quadric receiver (the object is ctx). */
static bool recv_f(void *ctx, rl_vec3 p, double *f, rl_vec3 *g)
{
    const rl_object *o = ctx;
    if (o->kind == RL_SURF_QUADRIC) {
        *f = rl_quadric_eval(&o->quadric.Q, p), *g = rl_quadric_grad(&o->quadric.Q, p);
    } else {
        double v[3] = {p.x, p.y, p.z}, d[3];
        *f = rl_expr_eval_grad(o->func.f, v, d);
        *g = rl_v3(d[0], d[1], d[2]);
    }
    return isfinite(*f) && isfinite(g->x) && isfinite(g->y) && isfinite(g->z);
}

/* The quadric's f = p A p^T + 2 b o p - D and grad f = 2 (A p + b) over a
 * box, term by term (squares as squares, so the diagonal is not widened). */
static void quadric_iv(const rl_quadric *Q, const rl_interval b[3], rl_interval *f, rl_interval g[3])
{
    double bb[3] = {Q->b.x, Q->b.y, Q->b.z};
    *f = rl_iv_point(-Q->D);
    for (int i = 0; i < 3; i++) {
        *f = rl_iv_add(*f, rl_iv_mul(rl_iv_point(Q->A[i][i]), rl_iv_sqr(b[i])));
        *f = rl_iv_add(*f, rl_iv_mul(rl_iv_point(2 * bb[i]), b[i]));
        for (int j = i + 1; j < 3; j++)
            *f = rl_iv_add(*f, rl_iv_mul(rl_iv_point(2 * Q->A[i][j]), rl_iv_mul(b[i], b[j])));
        g[i] = rl_iv_point(2 * bb[i]);
        for (int j = 0; j < 3; j++)
            g[i] = rl_iv_add(g[i], rl_iv_mul(rl_iv_point(2 * Q->A[i][j]), b[j]));
    }
}

static void recv_f_iv(void *ctx, const rl_interval b[3], rl_interval *f, rl_interval g[3])
{
    const rl_object *o = ctx;
    if (o->kind == RL_SURF_QUADRIC)
        quadric_iv(&o->quadric.Q, b, f, g);
    else
        *f = rl_expr_eval_iv(o->func.f, b, g);
}

static bool recv_inside(void *ctx, rl_vec3 p)
{
    const rl_object *o = ctx;
    return rl_bounds_contains(&o->bounds, p, 0);
}

bool fx_receiver_implicit(const rl_scene *s, int obj, rl_fx_isurf *is)
{
    const rl_object *o = &s->objects[obj];
    if (o->kind != RL_SURF_IMPLICIT && o->kind != RL_SURF_QUADRIC)
        return false;
    *is = (rl_fx_isurf){recv_f, recv_f_iv, recv_inside, (void *)o, {0, 0, 0}, {0, 0, 0}};
    return rl_object_box(o, &is->lo, &is->hi) && isfinite(is->lo.x) && isfinite(is->lo.y) && isfinite(is->lo.z) &&
           isfinite(is->hi.x) && isfinite(is->hi.y) && isfinite(is->hi.z);
}
