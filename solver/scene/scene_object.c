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

static void add_vertex(parser *p, rl_object *o, rl_vec3 v)
{
    o->verts = xrealloc(p, o->verts, (size_t)o->nverts + 1, sizeof *o->verts);
    o->verts[o->nverts++] = v;
}

static void add_face(parser *p, rl_object *o, token at)
{
    int start = o->nfaces ? o->face_start[o->nfaces - 1] + o->face_len[o->nfaces - 1] : 0, len = 0;
    while (!lex_at_eol(p)) {
        token t = lex_peek(p);
        if (t.kind != TK_WORD)
            break;
        int k = parse_int(p);
        if (k < 1)
            parse_fail(p, t.line, t.col, "vertex numbers start at 1");
        o->face_idx = xrealloc(p, o->face_idx, (size_t)start + len + 1, sizeof *o->face_idx);
        o->face_idx[start + len++] = k - 1;
    }
    if (len < 3)
        parse_fail(p, at.line, at.col, "a face needs at least 3 vertices");
    o->face_start = xrealloc(p, o->face_start, (size_t)o->nfaces + 1, sizeof *o->face_start);
    o->face_len = xrealloc(p, o->face_len, (size_t)o->nfaces + 1, sizeof *o->face_len);
    o->face_start[o->nfaces] = start;
    o->face_len[o->nfaces++] = len;
}

static void parse_domain(parser *p, double *lo, double *hi, double *period)
{
    *lo = parse_number(p);
    *hi = parse_number(p);
    if (!lex_at_eol(p) && tok_is(lex_peek(p), "period")) {
        lex_next(p);
        token t = lex_peek(p);
        *period = parse_number(p);
        if (!(*period > 0))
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

static void need(parser *p, bool have, const rl_object *o, const char *key)
{
    if (!have)
        parse_fail(p, o->line, o->col, "object '%s' needs '%s'", o->name, key);
}

static void positive(parser *p, double v, token at, const char *what)
{
    if (!(v > 0) || !isfinite(v))
        parse_fail_status(p, RL_EINVAL, at.line, at.col, what);
}

static void build_quadric(parser *p, rl_object *o, quad_spec *q)
{
    const char *n = q->named;
    rl_vec3 axis = q->has_axis ? q->axis : rl_v3(0, 1, 0);
    if (q->has_axis && rl_v3_len2(axis) == 0)
        parse_fail_status(p, RL_EINVAL, o->line, o->col, "the axis must not be zero");
    o->quad_name = n;
    if (!strcmp(n, "sphere")) {
        need(p, q->has_center && q->has_radius, o, "center and radius");
        o->quad = rl_quadric_sphere(q->center, q->radius);
        o->sphere_c = q->center;
        o->sphere_r = q->radius;
    } else if (!strcmp(n, "ellipsoid")) {
        need(p, q->has_center && q->has_radii, o, "center and radii");
        o->quad = rl_quadric_ellipsoid(q->center, q->radii);
    } else if (!strcmp(n, "cylinder")) {
        need(p, q->has_radius, o, "radius");
        o->quad = rl_quadric_cylinder(q->has_center ? q->center : rl_v3(0, 0, 0), axis, q->radius);
    } else if (!strcmp(n, "cone")) {
        need(p, q->has_angle, o, "angle");
        if (!(q->angle_deg > 0 && q->angle_deg < 90))
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "a cone's half angle is between 0 and 90 degrees");
        o->quad = rl_quadric_cone(q->has_apex ? q->apex : rl_v3(0, 0, 0), axis, q->angle_deg * RL_PI / 180);
    } else if (!strcmp(n, "paraboloid")) {
        need(p, q->has_coef, o, "coef");
        o->quad = rl_quadric_paraboloid(q->has_apex ? q->apex : rl_v3(0, 0, 0), axis, q->coef);
    } else if (!strcmp(n, "hyperboloid")) {
        need(p, q->has_radius, o, "radius");
        o->quad = rl_quadric_hyperboloid(q->has_center ? q->center : rl_v3(0, 0, 0), axis, q->radius,
                                         q->slope ? q->slope : 1, q->sheets ? q->sheets : 1);
    } else {
        need(p, q->has_coeffs, o, "coeffs");
        o->quad = rl_quadric_from_coeffs(q->coeffs);
        o->quad_name = NULL;
    }
    for (int i = 0; i < q->nx; i++) {
        rl_vec3 v = q->xval[i];
        if (q->xkind[i] == 't')
            o->quad = rl_quadric_translate(&o->quad, v);
        else if (q->xkind[i] == 'r')
            o->quad = rl_quadric_rotate(&o->quad, v);
        else {
            if (v.x == 0 || v.y == 0 || v.z == 0)
                parse_fail_status(p, RL_EINVAL, q->xline[i], q->xcol[i], "scale factors must not be zero");
            o->quad = rl_quadric_scale(&o->quad, v);
        }
    }
    /* A transformed sphere is no longer the sphere povgen may write. */
    if (q->nx && o->quad_name && !strcmp(o->quad_name, "sphere")) {
        bool only_translate = true;
        for (int i = 0; i < q->nx; i++)
            if (q->xkind[i] != 't')
                only_translate = false;
        if (only_translate)
            for (int i = 0; i < q->nx; i++)
                o->sphere_c = rl_v3_add(o->sphere_c, q->xval[i]);
        else
            o->quad_name = "quadric";
    }
}

static void build_plane(parser *p, rl_object *o, plane_spec *s)
{
    if (s->has_intercepts) {
        if (!rl_plane_from_intercepts(s->h, &o->p0, &o->N))
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "plane intercepts must be nonzero");
        o->plane_form = RL_PLANE_INTERCEPT;
    } else if (s->has_vectors) {
        need(p, s->has_point, o, "point");
        o->p0 = s->point;
        o->pv = s->v;
        o->pw = s->w;
        if (!rl_plane_from_vectors(s->point, s->v, s->w, &o->N))
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "plane vectors are parallel");
        o->plane_form = RL_PLANE_PARAMETRIC;
    } else {
        need(p, s->has_point && s->has_normal, o, "point and normal (or vectors, or intercepts)");
        if (rl_v3_len2(s->normal) == 0)
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "a plane's normal must not be zero");
        o->p0 = s->point;
        o->N = s->normal;
        o->plane_form = RL_PLANE_NORMAL;
    }
}

static void finish(parser *p, rl_object *o, const char *kw, quad_spec *q, plane_spec *ps)
{
    if (!kw)
        parse_fail(p, o->line, o->col, "object '%s' has no surface kind (plane, sphere, implicit, ...)", o->name);
    o->kind = surface_kind(kw);
    switch (o->kind) {
    case RL_SURF_PLANE: build_plane(p, o, ps); break;
    case RL_SURF_QUADRIC: build_quadric(p, o, q); break;
    case RL_SURF_POLYGON:
        if (o->nverts < 3)
            parse_fail(p, o->line, o->col, "polygon '%s' needs at least 3 vertices", o->name);
        o->N = rl_polygon_newell(o->verts, o->nverts);
        o->p0 = o->verts[0];
        if (rl_v3_len2(o->N) == 0)
            parse_fail_status(p, RL_EINVAL, o->line, o->col, "polygon '%s' is degenerate", o->name);
        break;
    case RL_SURF_IMPLICIT:
    case RL_SURF_EXPLICIT:
        need(p, o->f != NULL, o, kw);
        need(p, o->bounds.has_box, o, "box (numeric surfaces are searched inside it)");
        break;
    case RL_SURF_PARAMETRIC:
        need(p, o->p[0] && o->p[1] && o->p[2], o, "x =, y = and z =");
        need(p, o->umax > o->umin && o->vmax > o->vmin, o, "u MIN MAX and v MIN MAX");
        break;
    case RL_SURF_POLYHEDRON:
        need(p, o->nfaces > 0, o, "face");
        for (int i = 0; i < o->face_start[o->nfaces - 1] + o->face_len[o->nfaces - 1]; i++)
            if (o->face_idx[i] >= o->nverts)
                parse_fail_status(p, RL_EINVAL, o->line, o->col, "a face names vertex %d of %d", o->face_idx[i] + 1,
                                  o->nverts);
        break;
    case RL_SURF_POLYLINE:
        if (o->nverts < 2)
            parse_fail(p, o->line, o->col, "polyline '%s' needs at least 2 vertices", o->name);
        break;
    case RL_SURF_POINTS:
        need(p, o->nverts > 0, o, "vertex");
        break;
    default: break;
    }
    if (o->method) {
        bool implicit = o->kind == RL_SURF_IMPLICIT || o->kind == RL_SURF_EXPLICIT;
        bool param = o->kind == RL_SURF_PARAMETRIC;
        bool for_implicit = !strcmp(o->method, "march") || !strcmp(o->method, "bisect") ||
                            !strcmp(o->method, "interval");
        bool for_param = !strcmp(o->method, "newton") || !strcmp(o->method, "gradient") ||
                         !strcmp(o->method, "interval");
        if (!implicit && !param)
            parse_fail(p, o->line, o->col, "object '%s': a %s is solved in closed form; 'method' is for implicit, "
                       "explicit and parametric surfaces", o->name, kw);
        if ((implicit && !for_implicit) || (param && !for_param))
            parse_fail(p, o->line, o->col, "object '%s': method %s does not solve a %s surface (%s)", o->name,
                       o->method, kw, implicit ? "march, bisect or interval" : "newton, gradient or interval");
    }
    if (q->nx && o->kind != RL_SURF_QUADRIC)
        parse_fail(p, q->xline[0], q->xcol[0], "translate, scale and rotate apply to quadrics only");
    if (o->bounds.has_box && !(o->bounds.lo.x <= o->bounds.hi.x && o->bounds.lo.y <= o->bounds.hi.y &&
                               o->bounds.lo.z <= o->bounds.hi.z))
        parse_fail_status(p, RL_EINVAL, o->line, o->col, "box corners must be given low then high");
}

static const char *const xyz[] = {"x", "y", "z"};
static const char *const xz[] = {"x", "z"};
static const char *const uv[] = {"u", "v"};

void parse_object(parser *p, rl_object *o)
{
    quad_spec q = {0};
    plane_spec ps = {0};
    const char *kw = NULL;
    o->material = -1;
    expect_kind(p, TK_LBRACE, "'{'");
    for (;;) {
        token t = lex_next(p);
        if (t.kind == TK_RBRACE)
            break;
        if (t.kind == TK_EOF)
            parse_fail(p, o->line, o->col, "object '%s': block not closed", o->name);
        if (t.kind != TK_WORD)
            parse_fail(p, t.line, t.col, "expected a key");
        const char *k = kind_of(t);
        if (k) {
            if (kw)
                parse_fail(p, t.line, t.col, "object '%s' already is a %s", o->name, kw);
            kw = k;
            q.named = k;
            if (!strcmp(k, "implicit")) {
                o->f = parse_expr_rest(p, xyz, 3, &o->f_text);
            } else if (!strcmp(k, "explicit")) {
                token y = lex_next(p);
                if (!tok_is(y, "y"))
                    parse_fail(p, y.line, y.col, "explicit surfaces are written 'explicit y = f(x, z)'");
                expect_kind(p, TK_EQUALS, "'='");
                o->f = parse_expr_rest(p, xz, 2, &o->f_text);
            }
            continue;
        }
        if (tok_is(t, "x") || tok_is(t, "y") || tok_is(t, "z")) {
            if (!kw || strcmp(kw, "parametric"))
                parse_fail(p, t.line, t.col, "'%.*s =' is a component of a parametric surface", (int)t.len, t.s);
            int c = t.s[0] - 'x';
            if (o->p[c])
                parse_fail(p, t.line, t.col, "component %c given twice", t.s[0]);
            expect_kind(p, TK_EQUALS, "'='");
            o->p[c] = parse_expr_rest(p, uv, 2, NULL);
        } else if (tok_is(t, "u")) {
            parse_domain(p, &o->umin, &o->umax, &o->uperiod);
        } else if (tok_is(t, "v")) {
            parse_domain(p, &o->vmin, &o->vmax, &o->vperiod);
        } else if (tok_is(t, "vertex")) {
            add_vertex(p, o, parse_vec(p));
        } else if (tok_is(t, "face")) {
            add_face(p, o, t);
        } else if (tok_is(t, "closed")) {
            o->closed = true;
        } else if (tok_is(t, "point")) {
            ps.point = parse_vec(p), ps.has_point = true;
        } else if (tok_is(t, "normal")) {
            ps.normal = parse_vec(p), ps.has_normal = true;
        } else if (tok_is(t, "vectors")) {
            ps.v = parse_vec(p), ps.w = parse_vec(p), ps.has_vectors = true;
        } else if (tok_is(t, "intercepts")) {
            ps.h = parse_vec(p), ps.has_intercepts = true;
        } else if (tok_is(t, "center")) {
            q.center = parse_vec(p), q.has_center = true;
        } else if (tok_is(t, "radius")) {
            token at = lex_peek(p);
            q.radius = parse_number(p), q.has_radius = true;
            positive(p, q.radius, at, "a radius must be positive");
        } else if (tok_is(t, "radii")) {
            token at = lex_peek(p);
            q.radii = parse_vec(p), q.has_radii = true;
            positive(p, q.radii.x * q.radii.y * q.radii.z * (q.radii.x > 0 && q.radii.y > 0), at,
                     "radii must be positive");
        } else if (tok_is(t, "axis")) {
            q.axis = parse_vec(p), q.has_axis = true;
        } else if (tok_is(t, "apex")) {
            q.apex = parse_vec(p), q.has_apex = true;
        } else if (tok_is(t, "angle")) {
            q.angle_deg = parse_number(p), q.has_angle = true;
        } else if (tok_is(t, "coef")) {
            q.coef = parse_number(p), q.has_coef = true;
        } else if (tok_is(t, "slope")) {
            q.slope = parse_number(p);
        } else if (tok_is(t, "sheets")) {
            token at = lex_peek(p);
            q.sheets = parse_int(p);
            if (q.sheets != 1 && q.sheets != 2)
                parse_fail_status(p, RL_EINVAL, at.line, at.col, "a hyperboloid has 1 or 2 sheets");
        } else if (tok_is(t, "coeffs")) {
            for (int i = 0; i < 10; i++)
                q.coeffs[i] = parse_number(p);
            q.has_coeffs = true;
        } else if (tok_is(t, "translate") || tok_is(t, "scale") || tok_is(t, "rotate")) {
            if (q.nx == MAX_XFORMS)
                parse_fail_status(p, RL_ELIMIT, t.line, t.col, "more than %d transforms", MAX_XFORMS);
            q.xkind[q.nx] = t.s[0] == 't' ? 't' : t.s[1] == 'c' ? 's' : 'r';
            q.xline[q.nx] = t.line, q.xcol[q.nx] = t.col;
            rl_vec3 v = rl_v3(0, 0, 0);
            v.x = parse_number(p);
            if (q.xkind[q.nx] == 's' && lex_at_eol(p))
                v.y = v.z = v.x;
            else
                v.y = parse_number(p), v.z = parse_number(p);
            q.xval[q.nx++] = v;
        } else if (tok_is(t, "box")) {
            o->bounds.lo = parse_vec(p);
            o->bounds.hi = parse_vec(p);
            o->bounds.has_box = true;
        } else if (tok_is(t, "halfspace")) {
            if (o->bounds.nhalf == RL_MAX_HALFSPACES)
                parse_fail_status(p, RL_ELIMIT, t.line, t.col, "more than %d half-spaces", RL_MAX_HALFSPACES);
            o->bounds.half_n[o->bounds.nhalf] = parse_vec(p);
            o->bounds.half_d[o->bounds.nhalf++] = parse_number(p);
        } else if (tok_is(t, "material")) {
            char name[RL_NAME_MAX];
            token nt = lex_next(p);
            tok_name(p, nt, name);
            o->material = rl_scene_find_material(p->scene, name);
            if (o->material < 0)
                parse_fail(p, nt.line, nt.col, "no material named '%s' (define it before use)", name);
        } else if (tok_is(t, "method")) {
            o->method = parse_method(p);
        } else if (tok_is(t, "dt") || tok_is(t, "eps") || tok_is(t, "accuracy")) {
            token at = lex_peek(p);
            double v = parse_number(p);
            positive(p, v, at, "must be positive");
            if (t.s[0] == 'd')
                o->dt = v;
            else if (t.s[0] == 'e')
                o->eps = v;
            else
                o->accuracy = v;
        } else if (tok_is(t, "starts")) {
            o->nu = parse_int(p);
            o->nv = parse_int(p);
            if (o->nu < 1 || o->nv < 1)
                parse_fail_status(p, RL_EINVAL, t.line, t.col, "starts must be positive");
        } else {
            parse_fail(p, t.line, t.col, "unknown object key '%.*s'", (int)t.len, t.s);
        }
    }
    finish(p, o, kw, &q, &ps);
}

void object_free(rl_object *o)
{
    free(o->verts);
    free(o->face_start);
    free(o->face_len);
    free(o->face_idx);
    rl_expr_free(o->f);
    free(o->f_text);
    for (int i = 0; i < 3; i++)
        rl_expr_free(o->p[i]);
}
