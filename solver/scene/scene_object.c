/* `object NAME { ... }`: one surface kind, its geometry, bounds, material
 * and solver settings (docs/scene-format.md).  Keys may come in any order;
 * the object is built and checked when its block closes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rl_geom.h"
#include "rl_quadric.h"
#include "scene_impl.h"

#define MAX_XFORMS 32

static const char *const kind_words[] = {
    "plane", "polygon", "quadric", "implicit", "explicit", "parametric", "polyhedron", "polyline", "points",
    "sphere", "ellipsoid", "cylinder", "cone", "paraboloid", "hyperboloid", NULL};

typedef struct quad_spec {
    const char *named;      /* sphere, ellipsoid, ... or "quadric" */
    bool has_center, has_radius, has_radii, has_axis, has_apex, has_angle, has_coef, has_coeffs;
    rl_vec3 center, radii, axis, apex;
    double radius, angle_deg, coef, slope;
    int sheets;
    double coeffs[10];
    int nx;
    char xkind[MAX_XFORMS];
    rl_vec3 xval[MAX_XFORMS];
    int xline[MAX_XFORMS], xcol[MAX_XFORMS];
} quad_spec;

typedef struct plane_spec {
    bool has_point, has_normal, has_vectors, has_intercepts;
    rl_vec3 point, normal, v, w, h;
} plane_spec;

/* Everything an object block may say, gathered before the kind is known
 * (keys come in any order); finish() moves it into the object's geometry.
 * The parser owns it while the block is read, so a failure frees it. */
struct obj_spec {
    rl_object *o;
    const char *kw;
    quad_spec q;
    plane_spec ps;
    rl_mesh_geom mesh;          /* vertex, face, closed */
    rl_expr *f;                 /* implicit, explicit */
    rl_param_geom param;        /* x =, y =, z =, u, v */
};

static void add_vertex(parser *p, obj_spec *sp, rl_vec3 v)
{
    rl_mesh_geom *m = &sp->mesh;
    m->verts = xgrow(p, m->verts, (size_t)m->nverts, sizeof *m->verts);
    m->verts[m->nverts++] = v;
}

static void add_face(parser *p, obj_spec *sp, token at)
{
    rl_mesh_geom *m = &sp->mesh;
    int start = m->nfaces ? m->face_start[m->nfaces - 1] + m->face_len[m->nfaces - 1] : 0, len = 0;
    while (!lex_at_eol(p)) {
        token t = lex_peek(p);
        if (t.kind != TK_WORD)
            break;
        int k = parse_int(p);
        if (k < 1)
            parse_fail(p, t.line, t.col, "vertex numbers start at 1");
        m->face_idx = xgrow(p, m->face_idx, (size_t)start + len, sizeof *m->face_idx);
        m->face_idx[start + len++] = k - 1;
    }
    if (len < 3)
        parse_fail(p, at.line, at.col, "a face needs at least 3 vertices");
    m->face_start = xgrow(p, m->face_start, (size_t)m->nfaces, sizeof *m->face_start);
    m->face_len = xgrow(p, m->face_len, (size_t)m->nfaces, sizeof *m->face_len);
    m->face_start[m->nfaces] = start;
    m->face_len[m->nfaces++] = len;
}

static void parse_domain(parser *p, double *lo, double *hi, double *period)
{
    *lo = parse_number(p);
    *hi = parse_number(p);
    if (!lex_at_eol(p) && tok_is(lex_peek(p), "period")) {
        lex_next(p);
        token t = lex_peek(p);
        *period = parse_number(p);
        if (!(*period > 0) || !isfinite(*period))
            parse_fail_status(p, RL_EINVAL, t.line, t.col, "a period must be positive");
    }
}

static const char *kind_of(token t)
{
    for (int i = 0; kind_words[i]; i++)
        if (tok_is(t, kind_words[i]))
            return kind_words[i];
    return NULL;
}

static rl_surface_kind surface_kind(const char *w)
{
    static const struct { const char *w; rl_surface_kind k; } map[] = {
        {"plane", RL_SURF_PLANE},           {"polygon", RL_SURF_POLYGON},   {"implicit", RL_SURF_IMPLICIT},
        {"explicit", RL_SURF_EXPLICIT},     {"parametric", RL_SURF_PARAMETRIC},
        {"polyhedron", RL_SURF_POLYHEDRON}, {"polyline", RL_SURF_POLYLINE}, {"points", RL_SURF_POINTS}};
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (!strcmp(map[i].w, w))
            return map[i].k;
    return RL_SURF_QUADRIC;
}

static rl_quadric_form quadric_form(const char *w)
{
    static const struct { const char *w; rl_quadric_form f; } map[] = {
        {"sphere", RL_QUAD_SPHERE},         {"ellipsoid", RL_QUAD_ELLIPSOID},   {"cylinder", RL_QUAD_CYLINDER},
        {"cone", RL_QUAD_CONE},             {"paraboloid", RL_QUAD_PARABOLOID}, {"hyperboloid", RL_QUAD_HYPERBOLOID}};
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (!strcmp(map[i].w, w))
            return map[i].f;
    return RL_QUAD_RAW;
}

static void need(parser *p, bool have, const rl_object *o, const char *key)
{
    if (!have)
        parse_fail(p, o->line, o->col, "object '%s' needs '%s'", o->name, key);
}

static void positive(parser *p, double v, token at, const char *what)
{
    if (!(v > 0) || !isfinite(v))
        parse_fail_status(p, RL_EINVAL, at.line, at.col, "%s", what);
}

/* Only translations keep a sphere a sphere povgen may write as one. */
static void quadric_transforms(parser *p, rl_quadric_geom *g, const quad_spec *q)
{
    bool only_translate = true;
    for (int i = 0; i < q->nx; i++) {
        rl_vec3 v = q->xval[i];
        if (q->xkind[i] == 't') {
            g->Q = rl_quadric_translate(&g->Q, v);
            g->center = rl_v3_add(g->center, v);
            continue;
        }
        only_translate = false;
        if (q->xkind[i] == 'r') {
            g->Q = rl_quadric_rotate(&g->Q, v);
        } else {
            if (v.x == 0 || v.y == 0 || v.z == 0)
                parse_fail_status(p, RL_EINVAL, q->xline[i], q->xcol[i], "scale factors must not be zero");
            g->Q = rl_quadric_scale(&g->Q, v);
        }
    }
    if (!only_translate && g->form == RL_QUAD_SPHERE)
        g->form = RL_QUAD_RAW;
}

/* Refused: coefficients that overflowed (huge sizes or scale factors make
 * them infinite, and every solver step would then be NaN), and a quadric
 * without an x, y or z term: `J = 0` is empty or all of space, no surface. */
static void check_quadric(parser *p, const rl_object *o)
{
    const rl_quadric *Q = &o->quadric.Q;
    double k[13] = {Q->b.x, Q->b.y, Q->b.z, Q->D};
    bool any = false, finite = isfinite(Q->D);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            k[4 + 3 * i + j] = Q->A[i][j];
    for (int i = 0; i < 13; i++) {
        finite = finite && isfinite(k[i]);
        any = any || (i != 3 && k[i] != 0);
    }
    if (!finite)
        parse_fail_status(p, RL_EINVAL, o->line, o->col, "quadric '%s': its coefficients overflow (a size or "
                          "scale factor is too large)", o->name);
    if (!any)
        parse_fail_status(p, RL_EINVAL, o->line, o->col, "quadric '%s': every coefficient of x, y and z is zero "
                          "(no surface; or scale factors so large that they underflow)", o->name);
}

static void build_quadric(parser *p, rl_object *o, const quad_spec *q)
{
    rl_quadric_geom *g = &o->quadric;
    rl_vec3 axis = q->has_axis ? q->axis : rl_v3(0, 1, 0), origin = rl_v3(0, 0, 0);
    if (q->has_axis && rl_v3_len2(axis) == 0)
        parse_fail_status(p, RL_EINVAL, o->line, o->col, "the axis must not be zero");
    g->form = quadric_form(q->named);
    switch (g->form) {
    case RL_QUAD_SPHERE:
        need(p, q->has_center && q->has_radius, o, "center and radius");
        g->Q = rl_quadric_sphere(q->center, q->radius);
        g->center = q->center;
        g->radius = q->radius;
        break;
    case RL_QUAD_ELLIPSOID:
        need(p, q->has_center && q->has_radii, o, "center and radii");
        g->Q = rl_quadric_ellipsoid(q->center, q->radii);
        break;
    case RL_QUAD_CYLINDER:
        need(p, q->has_radius, o, "radius");
        g->Q = rl_quadric_cylinder(q->has_center ? q->center : origin, axis, q->radius);
        break;
    case RL_QUAD_CONE:
        need(p, q->has_angle, o, "angle");
        if (!(q->angle_deg > 0 && q->angle_deg < 90))
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "a cone's half angle is between 0 and 90 degrees");
        g->Q = rl_quadric_cone(q->has_apex ? q->apex : origin, axis, q->angle_deg * RL_PI / 180);
        break;
    case RL_QUAD_PARABOLOID:
        need(p, q->has_coef, o, "coef");
        g->Q = rl_quadric_paraboloid(q->has_apex ? q->apex : origin, axis, q->coef);
        break;
    case RL_QUAD_HYPERBOLOID:
        need(p, q->has_radius, o, "radius");
        g->Q = rl_quadric_hyperboloid(q->has_center ? q->center : origin, axis, q->radius, q->slope ? q->slope : 1,
                                      q->sheets ? q->sheets : 1);
        break;
    case RL_QUAD_RAW:
        need(p, q->has_coeffs, o, "coeffs");
        g->Q = rl_quadric_from_coeffs(q->coeffs);
        break;
    }
    quadric_transforms(p, g, q);
    check_quadric(p, o);
}

static void build_plane(parser *p, rl_object *o, const plane_spec *s)
{
    rl_plane_geom *g = &o->plane;
    if (s->has_intercepts) {
        if (!rl_plane_from_intercepts(s->h, &g->p0, &g->N))
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "plane intercepts must be nonzero");
        g->form = RL_PLANE_INTERCEPT;
    } else if (s->has_vectors) {
        need(p, s->has_point, o, "point");
        g->p0 = s->point;
        g->V = s->v;
        g->W = s->w;
        if (!rl_plane_from_vectors(s->point, s->v, s->w, &g->N))
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "plane vectors are parallel");
        g->form = RL_PLANE_PARAMETRIC;
    } else {
        need(p, s->has_point && s->has_normal, o, "point and normal (or vectors, or intercepts)");
        if (rl_v3_len2(s->normal) == 0)
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "a plane's normal must not be zero");
        g->p0 = s->point;
        g->N = s->normal;
        g->form = RL_PLANE_NORMAL;
    }
    /* V x W of huge vectors, or intercepts whose products overflow. */
    if (!isfinite(g->N.x) || !isfinite(g->N.y) || !isfinite(g->N.z) || !isfinite(rl_v3_dot(g->N, g->p0)))
        parse_fail_status(p, RL_EINVAL, o->line, o->col, "plane '%s': its normal or offset overflows (scale the "
                          "vectors down)", o->name);
}

static void build_polygon(parser *p, rl_object *o, obj_spec *sp)
{
    rl_plane_geom *g = &o->plane;
    if (sp->mesh.nverts < 3)
        parse_fail(p, o->line, o->col, "polygon '%s' needs at least 3 vertices", o->name);
    g->nverts = sp->mesh.nverts;
    g->verts = sp->mesh.verts;
    sp->mesh.verts = NULL, sp->mesh.nverts = 0;
    g->N = rl_polygon_newell(g->verts, g->nverts);
    g->p0 = g->verts[0];
    g->form = RL_PLANE_NORMAL;
    if (rl_v3_len2(g->N) == 0)
        parse_fail_status(p, RL_EINVAL, o->line, o->col, "polygon '%s' is degenerate", o->name);
}

static void build_mesh(parser *p, rl_object *o, obj_spec *sp)
{
    const rl_mesh_geom *m = &sp->mesh;
    if (o->kind == RL_SURF_POLYHEDRON) {
        need(p, m->nfaces > 0, o, "face");
        for (int i = 0; i < m->face_start[m->nfaces - 1] + m->face_len[m->nfaces - 1]; i++)
            if (m->face_idx[i] >= m->nverts)
                parse_fail_status(p, RL_EINVAL, o->line, o->col, "a face names vertex %d of %d", m->face_idx[i] + 1,
                                  m->nverts);
    } else if (o->kind == RL_SURF_POLYLINE && m->nverts < 2) {
        parse_fail(p, o->line, o->col, "polyline '%s' needs at least 2 vertices", o->name);
    } else {
        need(p, m->nverts > 0, o, "vertex");
    }
    o->mesh = sp->mesh;
    memset(&sp->mesh, 0, sizeof sp->mesh);
}

static void build_numeric(parser *p, rl_object *o, obj_spec *sp)
{
    if (o->kind == RL_SURF_PARAMETRIC) {
        const rl_param_geom *g = &sp->param;
        need(p, g->p[0] && g->p[1] && g->p[2], o, "x =, y = and z =");
        need(p, g->umax > g->umin && g->vmax > g->vmin, o, "u MIN MAX and v MIN MAX");
        o->param = sp->param;
        memset(&sp->param, 0, sizeof sp->param);
        return;
    }
    need(p, sp->f != NULL, o, sp->kw);
    need(p, o->bounds.has_box, o, "box (numeric surfaces are searched inside it)");
    o->func.f = sp->f;
    sp->f = NULL;
}

/* Geometry keys that belong to other kinds are errors, not silently lost. */
static void check_unused(parser *p, const rl_object *o, const obj_spec *sp)
{
    bool verts = o->kind == RL_SURF_POLYGON || o->kind == RL_SURF_POLYHEDRON || o->kind == RL_SURF_POLYLINE ||
                 o->kind == RL_SURF_POINTS;
    if ((sp->mesh.nverts && !verts) || (sp->mesh.nfaces && o->kind != RL_SURF_POLYHEDRON))
        parse_fail(p, o->line, o->col, "object '%s': vertex and face are for polygons, polyhedra, polylines, points",
                   o->name);
    if (sp->q.nx && o->kind != RL_SURF_QUADRIC)
        parse_fail(p, sp->q.xline[0], sp->q.xcol[0], "translate, scale and rotate apply to quadrics only");
    if ((sp->param.umax > sp->param.umin || sp->param.vmax > sp->param.vmin) && o->kind != RL_SURF_PARAMETRIC)
        parse_fail(p, o->line, o->col, "object '%s': u and v are the domain of a parametric surface", o->name);
}

static void check_method(parser *p, const rl_object *o, const char *kw)
{
    const rl_method *m = o->solve.method;
    if (!m)
        return;
    rl_family fam = rl_surface_type_of(o->kind)->family;
    char names[96];
    if (fam == RL_FAMILY_CLOSED)
        parse_fail(p, o->line, o->col, "object '%s': a %s is solved in closed form; 'method' is for implicit, "
                   "explicit and parametric surfaces", o->name, kw);
    if (!rl_method_solves(m, fam))
        parse_fail(p, o->line, o->col, "object '%s': method %s does not solve a %s surface (%s)", o->name, m->name,
                   kw, rl_method_names_for(fam, names, sizeof names));
}

static void finish(parser *p, obj_spec *sp)
{
    rl_object *o = sp->o;
    if (!sp->kw)
        parse_fail(p, o->line, o->col, "object '%s' has no surface kind (plane, sphere, implicit, ...)", o->name);
    o->kind = surface_kind(sp->kw);
    check_unused(p, o, sp);
    switch (o->kind) {
    case RL_SURF_PLANE: build_plane(p, o, &sp->ps); break;
    case RL_SURF_POLYGON: build_polygon(p, o, sp); break;
    case RL_SURF_QUADRIC: build_quadric(p, o, &sp->q); break;
    case RL_SURF_IMPLICIT:
    case RL_SURF_EXPLICIT:
    case RL_SURF_PARAMETRIC: build_numeric(p, o, sp); break;
    case RL_SURF_POLYHEDRON:
    case RL_SURF_POLYLINE:
    case RL_SURF_POINTS: build_mesh(p, o, sp); break;
    case RL_SURF_KIND_COUNT: break;
    }
    check_method(p, o, sp->kw);
    if (o->bounds.has_box && !(o->bounds.lo.x <= o->bounds.hi.x && o->bounds.lo.y <= o->bounds.hi.y &&
                               o->bounds.lo.z <= o->bounds.hi.z))
        parse_fail_status(p, RL_EINVAL, o->line, o->col, "box corners must be given low then high");
}

/* ---- keys ---- */

static const char *const xyz[] = {"x", "y", "z"};
static const char *const xz[] = {"x", "z"};
static const char *const uv[] = {"u", "v"};

typedef void key_fn(parser *p, obj_spec *sp, token t);

static void key_kind(parser *p, obj_spec *sp, token t, const char *k)
{
    if (sp->kw)
        parse_fail(p, t.line, t.col, "object '%s' already is a %s", sp->o->name, sp->kw);
    sp->kw = sp->q.named = k;
    if (!strcmp(k, "implicit")) {
        sp->f = parse_expr_rest(p, xyz, 3);
    } else if (!strcmp(k, "explicit")) {
        token y = lex_next(p);
        if (!tok_is(y, "y"))
            parse_fail(p, y.line, y.col, "explicit surfaces are written 'explicit y = f(x, z)'");
        expect_kind(p, TK_EQUALS, "'='");
        sp->f = parse_expr_rest(p, xz, 2);
    }
}

static void key_component(parser *p, obj_spec *sp, token t)
{
    if (!sp->kw || strcmp(sp->kw, "parametric"))
        parse_fail(p, t.line, t.col, "'%.*s =' is a component of a parametric surface", (int)t.len, t.s);
    int c = t.s[0] - 'x';
    if (sp->param.p[c])
        parse_fail(p, t.line, t.col, "component %c given twice", t.s[0]);
    expect_kind(p, TK_EQUALS, "'='");
    sp->param.p[c] = parse_expr_rest(p, uv, 2);
}

static void key_u(parser *p, obj_spec *sp, token t)
{
    (void)t;
    parse_domain(p, &sp->param.umin, &sp->param.umax, &sp->param.uperiod);
}

static void key_v(parser *p, obj_spec *sp, token t)
{
    (void)t;
    parse_domain(p, &sp->param.vmin, &sp->param.vmax, &sp->param.vperiod);
}

static void key_vertex(parser *p, obj_spec *sp, token t)
{
    (void)t;
    add_vertex(p, sp, parse_vec(p));
}

static void key_closed(parser *p, obj_spec *sp, token t)
{
    (void)p, (void)t;
    sp->mesh.closed = true;
}

static void key_plane(parser *p, obj_spec *sp, token t)
{
    plane_spec *s = &sp->ps;
    if (tok_is(t, "point"))
        s->point = parse_vec(p), s->has_point = true;
    else if (tok_is(t, "normal"))
        s->normal = parse_vec(p), s->has_normal = true;
    else if (tok_is(t, "vectors"))
        s->v = parse_vec(p), s->w = parse_vec(p), s->has_vectors = true;
    else
        s->h = parse_vec(p), s->has_intercepts = true;
}

static void key_quadric_vec(parser *p, obj_spec *sp, token t)
{
    quad_spec *q = &sp->q;
    token at = lex_peek(p);
    rl_vec3 v = parse_vec(p);
    if (tok_is(t, "center")) {
        q->center = v, q->has_center = true;
    } else if (tok_is(t, "radii")) {
        q->radii = v, q->has_radii = true;
        positive(p, v.x * v.y * v.z * (v.x > 0 && v.y > 0), at, "radii must be positive");
    } else if (tok_is(t, "axis")) {
        q->axis = v, q->has_axis = true;
    } else {
        q->apex = v, q->has_apex = true;
    }
}

static void key_quadric_num(parser *p, obj_spec *sp, token t)
{
    quad_spec *q = &sp->q;
    token at = lex_peek(p);
    if (tok_is(t, "sheets")) {
        q->sheets = parse_int(p);
        if (q->sheets != 1 && q->sheets != 2)
            parse_fail_status(p, RL_EINVAL, at.line, at.col, "a hyperboloid has 1 or 2 sheets");
        return;
    }
    double v = parse_number(p);
    if (tok_is(t, "radius")) {
        q->radius = v, q->has_radius = true;
        positive(p, v, at, "a radius must be positive");
    } else if (tok_is(t, "angle")) {
        q->angle_deg = v, q->has_angle = true;
    } else if (tok_is(t, "coef")) {
        q->coef = v, q->has_coef = true;
    } else {
        q->slope = v;
    }
}

static void key_coeffs(parser *p, obj_spec *sp, token t)
{
    (void)t;
    for (int i = 0; i < 10; i++)
        sp->q.coeffs[i] = parse_number(p);
    sp->q.has_coeffs = true;
}

static void key_transform(parser *p, obj_spec *sp, token t)
{
    quad_spec *q = &sp->q;
    if (q->nx == MAX_XFORMS)
        parse_fail_status(p, RL_ELIMIT, t.line, t.col, "more than %d transforms", MAX_XFORMS);
    q->xkind[q->nx] = t.s[0] == 't' ? 't' : t.s[1] == 'c' ? 's' : 'r';
    q->xline[q->nx] = t.line, q->xcol[q->nx] = t.col;
    rl_vec3 v = rl_v3(0, 0, 0);
    v.x = parse_number(p);
    if (q->xkind[q->nx] == 's' && (lex_at_eol(p) || lex_peek(p).kind == TK_RBRACE))
        v.y = v.z = v.x;
    else
        v.y = parse_number(p), v.z = parse_number(p);
    q->xval[q->nx++] = v;
}

static void key_box(parser *p, obj_spec *sp, token t)
{
    (void)t;
    rl_bounds *b = &sp->o->bounds;
    b->lo = parse_vec(p);
    b->hi = parse_vec(p);
    b->has_box = true;
}

static void key_halfspace(parser *p, obj_spec *sp, token t)
{
    rl_bounds *b = &sp->o->bounds;
    if (b->nhalf == RL_MAX_HALFSPACES)
        parse_fail_status(p, RL_ELIMIT, t.line, t.col, "more than %d half-spaces", RL_MAX_HALFSPACES);
    b->half_n[b->nhalf] = parse_vec(p);
    b->half_d[b->nhalf++] = parse_number(p);
}

static void key_material(parser *p, obj_spec *sp, token t)
{
    (void)t;
    char name[RL_NAME_MAX];
    token nt = lex_next(p);
    tok_name(p, nt, name);
    sp->o->material = rl_scene_find_material(p->scene, name);
    if (sp->o->material < 0)
        parse_fail(p, nt.line, nt.col, "no material named '%s' (define it before use)", name);
}

static void key_solver(parser *p, obj_spec *sp, token t)
{
    rl_object *o = sp->o;
    if (tok_is(t, "accuracy")) {
        token at = lex_peek(p);
        o->pov.accuracy = parse_number(p);
        positive(p, o->pov.accuracy, at, "accuracy must be positive");
    } else if (tok_is(t, "dt") || tok_is(t, "eps")) {
        token at = lex_peek(p);
        double v = parse_number(p);
        positive(p, v, at, t.s[0] == 'd' ? "dt must be positive" : "eps must be positive");
        *(t.s[0] == 'd' ? &o->solve.dt : &o->solve.eps) = v;
    } else {
        parse_solve_option(p, t, &o->solve, NULL);
    }
}

static const struct { const char *key; key_fn *fn; } keys[] = {
    {"x", key_component},         {"y", key_component},        {"z", key_component},
    {"u", key_u},                 {"v", key_v},                {"vertex", key_vertex},
    {"face", add_face},           {"closed", key_closed},      {"point", key_plane},
    {"normal", key_plane},        {"vectors", key_plane},      {"intercepts", key_plane},
    {"center", key_quadric_vec},  {"radii", key_quadric_vec},  {"axis", key_quadric_vec},
    {"apex", key_quadric_vec},    {"radius", key_quadric_num}, {"angle", key_quadric_num},
    {"coef", key_quadric_num},    {"slope", key_quadric_num},  {"sheets", key_quadric_num},
    {"coeffs", key_coeffs},       {"translate", key_transform}, {"scale", key_transform},
    {"rotate", key_transform},    {"box", key_box},            {"halfspace", key_halfspace},
    {"material", key_material},   {"method", key_solver},      {"dt", key_solver},
    {"eps", key_solver},          {"accuracy", key_solver},    {"starts", key_solver},
    {"accel", key_solver},
};

static void parse_key(parser *p, obj_spec *sp, token t)
{
    set_key(p, NULL, t);
    const char *k = kind_of(t);
    if (k) {
        key_kind(p, sp, t, k);
        return;
    }
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (tok_is(t, keys[i].key)) {
            keys[i].fn(p, sp, t);
            return;
        }
    parse_fail(p, t.line, t.col, "unknown object key '%.*s'", (int)t.len, t.s);
}

void obj_spec_free(obj_spec *sp)
{
    if (!sp)
        return;
    free(sp->mesh.verts);
    free(sp->mesh.face_start);
    free(sp->mesh.face_len);
    free(sp->mesh.face_idx);
    rl_expr_free(sp->f);
    for (int i = 0; i < 3; i++)
        rl_expr_free(sp->param.p[i]);
    free(sp);
}

/* The spec lives on the heap, owned by the parser: a failure longjmps out
 * of this frame, and the top level frees what the spec holds. */
void parse_object(parser *p, rl_object *o)
{
    obj_spec *sp = xrealloc(p, NULL, 1, sizeof *sp);
    memset(sp, 0, sizeof *sp);
    sp->o = o;
    o->material = -1;
    p->spec = sp;
    expect_kind(p, TK_LBRACE, "'{'");
    token t;
    while (block_key(p, &t, o->line, o->col, "object", o->name)) {
        if (t.kind != TK_WORD)
            parse_fail(p, t.line, t.col, "expected a key");
        parse_key(p, sp, t);
    }
    finish(p, sp);
    p->spec = NULL;
    obj_spec_free(sp);
}

void object_free(rl_object *o)
{
    free(o->accel);
    switch (o->kind) {
    case RL_SURF_POLYGON: free(o->plane.verts); break;
    case RL_SURF_IMPLICIT:
    case RL_SURF_EXPLICIT: rl_expr_free(o->func.f); break;
    case RL_SURF_PARAMETRIC:
        for (int i = 0; i < 3; i++)
            rl_expr_free(o->param.p[i]);
        break;
    case RL_SURF_POLYHEDRON:
    case RL_SURF_POLYLINE:
    case RL_SURF_POINTS:
        free(o->mesh.verts);
        free(o->mesh.face_start);
        free(o->mesh.face_len);
        free(o->mesh.face_idx);
        break;
    default: break;
    }
}
