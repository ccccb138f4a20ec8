/* Top-level scene statements (docs/scene-format.md): const, solver,
 * material, light, camera, object, ray, probes, expect, effect.  Every error
 * stops the parse with file:line:col; the half-built scene is freed, so the
 * caller gets either a whole scene or nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_impl.h"

#define GROW(p, arr, n) ((arr) = xgrow((p), (arr), (size_t)(n), sizeof *(arr)), memset(&(arr)[n], 0, sizeof *(arr)), &(arr)[(n)++])

/* |v| overflows even when every component is finite (1e308 1e308 0). */
static bool length_overflows(rl_vec3 v)
{
    double m = fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
    return m > 0 && !isfinite(m * sqrt(rl_v3_len2(rl_v3_scale(v, 1 / m))));
}

static void dup_check(parser *p, token t, const char *name, int found, const char *what)
{
    if (found >= 0)
        parse_fail(p, t.line, t.col, "%s '%s' is defined twice", what, name);
}

bool parse_solve_option(parser *p, token t, rl_solve_opts *o, rl_media *media)
{
    set_key(p, NULL, t);
    if (tok_is(t, "method")) {
        o->method = parse_method(p);
    } else if (tok_is(t, "dt") || tok_is(t, "eps") || (media && (tok_is(t, "n1") || tok_is(t, "n2")))) {
        token at = lex_peek(p);
        double v = parse_number(p);
        if (!(v > 0))
            parse_fail_status(p, RL_EINVAL, at.line, at.col, "%.*s must be positive", (int)t.len, t.s);
        if (t.s[0] == 'd')
            o->dt = v;
        else if (t.s[0] == 'e')
            o->eps = v;
        else if (t.s[1] == '1')
            media->n1 = v;
        else
            media->n2 = v;
    } else if (tok_is(t, "stop")) {
        token w = expect_word(p, "delta, residual or both");
        int k = rl_stop_find(w.s, w.len);
        if (k < 0)
            parse_fail(p, w.line, w.col, "stop is delta, residual or both");
        o->stop = (rl_stop)k;
    } else if (tok_is(t, "accel")) {
        token w = expect_word(p, "on or off");
        if (!tok_is(w, "on") && !tok_is(w, "off"))
            parse_fail(p, w.line, w.col, "accel is on or off");
        o->accel = tok_is(w, "on") ? 1 : -1;
    } else if (tok_is(t, "starts")) {
        o->nu = parse_int(p);
        o->nv = parse_int(p);
        if (o->nu < 1 || o->nv < 1)
            parse_fail_status(p, RL_EINVAL, t.line, t.col, "starts must be positive");
        /* Every start is a Newton run on every ray: cap the work per query. */
        if (o->nu > RL_MAX_STARTS_1D || o->nv > RL_MAX_STARTS_1D || (long)o->nu * o->nv > RL_MAX_STARTS)
            parse_fail_status(p, RL_ELIMIT, t.line, t.col, "starts %d %d: at most %d each and %d in all (work per ray)",
                              o->nu, o->nv, RL_MAX_STARTS_1D, RL_MAX_STARTS);
    } else {
        return false;
    }
    return true;
}

static void parse_const(parser *p)
{
    token t = lex_next(p);
    char name[RL_NAME_MAX];
    tok_name(p, t, name);
    if (!strcmp(name, "pi") || !strcmp(name, "x") || !strcmp(name, "y") || !strcmp(name, "z") ||
        !strcmp(name, "u") || !strcmp(name, "v"))
        parse_fail(p, t.line, t.col, "'%s' is reserved", name);
    for (int i = 0; i < p->scene->nconsts; i++)
        if (!strcmp(p->scene->consts[i].name, name))
            parse_fail(p, t.line, t.col, "constant '%s' is defined twice", name);
    expect_kind(p, TK_EQUALS, "'='");
    memcpy(p->defining, name, sizeof name);
    rl_expr *e = parse_expr_rest(p, NULL, 0);
    p->defining[0] = 0;
    double v;
    bool ok = rl_expr_is_const(e, &v);
    rl_expr_free(e);
    if (!ok)
        parse_fail(p, t.line, t.col, "constant '%s' is not constant", name);
    rl_scene *s = p->scene;
    s->consts = xgrow(p, s->consts, (size_t)s->nconsts, sizeof *s->consts);
    memcpy(s->consts[s->nconsts].name, name, sizeof name);
    s->consts[s->nconsts++].value = v;
}

static void parse_solver(parser *p)
{
    expect_kind(p, TK_LBRACE, "'{'");
    token t;
    while (block_key(p, &t, 0, 0, "solver", NULL))
        if (!parse_solve_option(p, t, &p->scene->defaults, &p->scene->media))
            parse_fail(p, t.line, t.col, "unknown solver key (method, dt, eps, starts, accel, n1, n2)");
}

static void parse_render(parser *p)
{
    expect_kind(p, TK_LBRACE, "'{'");
    token t;
    while (block_key(p, &t, 0, 0, "render", NULL)) {
        token at = lex_peek(p);
        if (tok_is(t, "depth")) {
            p->scene->render.depth = parse_int(p);
            if (p->scene->render.depth < 1 || p->scene->render.depth > 1000)
                parse_fail_status(p, RL_EINVAL, at.line, at.col, "depth is 1 to 1000 rays along a path");
            continue;
        }
        if (!tok_is(t, "threshold") && !tok_is(t, "absorb"))
            parse_fail(p, t.line, t.col, "unknown render key (depth, threshold, absorb)");
        double v = parse_number(p);
        if (!(v >= 0) || !isfinite(v))
            parse_fail_status(p, RL_EINVAL, at.line, at.col, "must be a finite number, 0 or more");
        *(tok_is(t, "threshold") ? &p->scene->render.threshold : &p->scene->render.absorb) = v;
    }
}

static double unit_number(parser *p, const char *what)
{
    token at = lex_peek(p);
    double v = parse_number(p);
    if (!(v >= 0 && v <= 1))
        parse_fail_status(p, RL_EINVAL, at.line, at.col, "%s", what);
    return v;
}

/* NAME of a named block, an identifier not defined before as a `what`. */
static void block_name(parser *p, char name[RL_NAME_MAX], int (*find)(const rl_scene *, const char *),
                       const char *what, token *at)
{
    token nt = lex_next(p);
    tok_name(p, nt, name);
    dup_check(p, nt, name, find(p->scene, name), what);
    if (at)
        *at = nt;
}

static void parse_material(parser *p)
{
    char name[RL_NAME_MAX];
    block_name(p, name, rl_scene_find_material, "material", NULL);
    rl_material *m = GROW(p, p->scene->materials, p->scene->nmaterials);
    memcpy(m->name, name, sizeof name);
    m->color = rl_v3(0.8, 0.8, 0.8);
    m->diffuse = 0.8;
    expect_kind(p, TK_LBRACE, "'{'");
    token t;
    while (block_key(p, &t, 0, 0, "material", name)) {
        set_key(p, NULL, t);
        if (tok_is(t, "color"))
            m->color = parse_vec(p);
        else if (tok_is(t, "diffuse"))
            m->diffuse = unit_number(p, "diffuse is between 0 and 1");
        else if (tok_is(t, "reflect"))
            m->reflect = unit_number(p, "reflect is between 0 and 1");
        else if (tok_is(t, "mirror"))
            m->reflect = 1, m->diffuse = 0;
        else if (tok_is(t, "transmit"))
            m->transmit = unit_number(p, "transmit is between 0 and 1");
        else if (tok_is(t, "emission"))
            m->emission = parse_vec(p);
        else if (tok_is(t, "ior")) {
            token at = lex_peek(p);
            m->ior = parse_number(p);
            if (!(m->ior >= 1e-3 && m->ior <= 1e3))
                parse_fail_status(p, RL_EINVAL, at.line, at.col, "ior must be positive (and sane)");
            if (m->transmit == 0)
                m->transmit = 1;
        } else
            parse_fail(p, t.line, t.col, "unknown material key '%.*s'", (int)t.len, t.s);
    }
}

static void parse_light(parser *p)
{
    char name[RL_NAME_MAX];
    token nt;
    block_name(p, name, rl_scene_find_light, "light", &nt);
    rl_light *l = GROW(p, p->scene->lights, p->scene->nlights);
    memcpy(l->name, name, sizeof name);
    l->color = rl_v3(1, 1, 1);
    bool placed = false;
    expect_kind(p, TK_LBRACE, "'{'");
    token t;
    while (block_key(p, &t, 0, 0, "light", name)) {
        set_key(p, NULL, t);
        if (tok_is(t, "point")) {
            l->pos = parse_vec(p), l->far = false, placed = true;
        } else if (tok_is(t, "far")) {
            /* The book's far light L: rays travel along -L. */
            rl_vec3 L = parse_vec(p);
            if (rl_v3_len2(L) == 0 || length_overflows(L))
                parse_fail_status(p, RL_EINVAL, t.line, t.col, "a far light needs a nonzero direction whose "
                                  "length does not overflow");
            l->pos = rl_v3_scale(L, -1), l->far = true, placed = true;
        } else if (tok_is(t, "color")) {
            l->color = parse_vec(p);
        } else {
            parse_fail(p, t.line, t.col, "unknown light key '%.*s' (point, far, color)", (int)t.len, t.s);
        }
    }
    if (!placed)
        parse_fail(p, nt.line, nt.col, "light '%s' needs 'point X Y Z' or 'far X Y Z'", name);
}

static void parse_camera(parser *p, token at)
{
    rl_camera *c = &p->scene->camera;
    if (c->present)
        parse_fail(p, at.line, at.col, "a scene has one camera");
    if (lex_peek(p).kind == TK_WORD)
        lex_next(p); /* an optional name, for readability */
    c->present = true;
    c->up = rl_v3(0, 1, 0);
    c->fov_deg = 60;
    c->image_w = 320;
    c->image_h = 240;
    bool placed = false, far = false;
    rl_vec3 S = {0, 0, 0};
    expect_kind(p, TK_LBRACE, "'{'");
    token t;
    while (block_key(p, &t, 0, 0, "camera", NULL)) {
        set_key(p, NULL, t);
        if (tok_is(t, "position")) {
            c->pos = parse_vec(p), placed = true, far = false;
        } else if (tok_is(t, "far")) {
            /* The book's far observer S: the direction towards the observer. */
            S = parse_vec(p), placed = true, far = true;
            if (rl_v3_len2(S) == 0)
                parse_fail_status(p, RL_EINVAL, t.line, t.col, "a far observer needs a nonzero direction");
        } else if (tok_is(t, "look_at")) {
            c->look_at = parse_vec(p);
        } else if (tok_is(t, "up")) {
            c->up = parse_vec(p);
        } else if (tok_is(t, "fov")) {
            token a = lex_peek(p);
            c->fov_deg = parse_number(p);
            if (!(c->fov_deg > 0 && c->fov_deg < 180))
                parse_fail_status(p, RL_EINVAL, a.line, a.col, "fov is between 0 and 180 degrees");
        } else if (tok_is(t, "width")) {
            token a = lex_peek(p);
            c->width = parse_number(p);
            if (!(c->width > 0))
                parse_fail_status(p, RL_EINVAL, a.line, a.col, "width must be positive");
        } else if (tok_is(t, "size")) {
            token a = lex_peek(p);
            c->image_w = parse_int(p);
            c->image_h = parse_int(p);
            if (c->image_w < 1 || c->image_h < 1 || c->image_w > 16384 || c->image_h > 16384)
                parse_fail_status(p, RL_EINVAL, a.line, a.col, "image size is 1 to 16384 pixels");
        } else {
            parse_fail(p, t.line, t.col, "unknown camera key '%.*s'", (int)t.len, t.s);
        }
    }
    if (!placed)
        parse_fail(p, at.line, at.col, "the camera needs 'position X Y Z' or 'far X Y Z'");
    c->far = far;
    if (far) {
        c->pos = rl_v3_add(c->look_at, S);
        if (c->width == 0)
            c->width = 10;
    }
    /* Refused here, not later by each command that needs the view. */
    rl_view v;
    if (rl_camera_view(c, 0, 0, 0, &v) != RL_OK || !isfinite(rl_v3_len2(v.direction)) ||
        !isfinite(rl_v3_len2(v.right)) || !isfinite(rl_v3_len2(v.up)) || !isfinite(rl_v3_len2(v.location)))
        parse_fail_status(p, RL_EINVAL, at.line, at.col, "the camera is degenerate: look_at at its position, up "
                          "along the view, or a length that overflows");
}

static void add_ray(parser *p, const char *name, int line)
{
    if (p->scene->nrays == RL_MAX_RAYS)
        parse_fail_status(p, RL_ELIMIT, line, 1, "more than %d rays (named and probes) in one scene", RL_MAX_RAYS);
    rl_ray_def *r = GROW(p, p->scene->rays, p->scene->nrays);
    if (name)
        snprintf(r->name, sizeof r->name, "%s", name);
    r->line = line;
    set_key(p, "a ray's origin", (token){0});
    r->q = parse_vec(p);
    token at = lex_peek(p);
    set_key(p, "a ray's direction", (token){0});
    r->v = parse_vec(p);
    if (r->v.x == 0 && r->v.y == 0 && r->v.z == 0)
        parse_fail_status(p, RL_EINVAL, at.line, at.col, "a ray's direction must not be zero");
    if (rl_v3_len2(r->v) == 0)
        parse_fail_status(p, RL_EINVAL, at.line, at.col, "a ray's direction is too short: its length squared "
                          "underflows (scale it up)");
    if (length_overflows(r->v))
        parse_fail_status(p, RL_EINVAL, at.line, at.col, "a ray's direction is too long: its length overflows");
}

static void parse_ray(parser *p)
{
    token nt = lex_next(p);
    char name[RL_NAME_MAX];
    tok_name(p, nt, name);
    dup_check(p, nt, name, rl_scene_find_ray(p->scene, name), "ray");
    add_ray(p, name, nt.line);
}

static void parse_probes(parser *p)
{
    expect_kind(p, TK_LBRACE, "'{'");
    for (;;) {
        token t = lex_peek(p);
        if (t.kind == TK_RBRACE) {
            lex_next(p);
            return;
        }
        if (t.kind == TK_EOF)
            parse_fail(p, t.line, t.col, "probes: block not closed");
        add_ray(p, NULL, t.line);
    }
}

static void parse_expect(parser *p, token at)
{
    rl_expect *e = GROW(p, p->scene->expects, p->scene->nexpects);
    e->line = at.line;
    e->col = at.col;
    token w = expect_word(p, "RAY.QUANTITY");
    const char *dot = memchr(w.s, '.', w.len);
    if (!dot)
        parse_fail(p, w.line, w.col, "expected RAY.QUANTITY, e.g. book.t1");
    token rt = w;
    rt.len = (size_t)(dot - w.s);
    tok_name(p, rt, e->ray);
    if (rl_scene_find_ray(p->scene, e->ray) < 0)
        parse_fail(p, w.line, w.col, "no ray named '%s' (define it before use)", e->ray);
    const char *qs = dot + 1, *end = w.s + w.len, *br = memchr(qs, '[', (size_t)(end - qs));
    size_t qlen = (size_t)((br ? br : end) - qs);
    int q = rl_quantity_find(qs, qlen);
    if (q < 0)
        parse_fail(p, w.line, w.col + (int)(qs - w.s), "unknown quantity '%.*s' (docs/scene-format.md lists them)",
                   (int)(qlen > 40 ? 40 : qlen), qs);
    e->quantity = (rl_quantity)q;
    if (br) {
        char *stop;
        long k = strtol(br + 1, &stop, 10);
        if (stop == br + 1 || *stop != ']' || stop + 1 != end || k < 1 || k > 1000)
            parse_fail(p, w.line, w.col + (int)(br - w.s), "an index is [1..1000]");
        e->index = (int)k;
    }
    for (;;) {
        token t = lex_next(p);
        if (t.kind == TK_EQUALS)
            break;
        if (tok_is(t, "on")) {
            token ot = lex_next(p);
            tok_name(p, ot, e->object);
            if (rl_scene_find_object(p->scene, e->object) < 0)
                parse_fail(p, ot.line, ot.col, "no object named '%s'", e->object);
        } else if (!parse_solve_option(p, t, &e->opts, &e->media)) {
            parse_fail(p, t.line, t.col, "expected '=' or an option (on, method, dt, eps, stop, starts, n1, n2)");
        }
    }
    while (e->nvalues < 3 && !tok_is(lex_peek(p), "tol"))
        e->values[e->nvalues++] = parse_number(p);
    if (e->nvalues == 0)
        parse_fail(p, at.line, at.col, "expect needs a value after '='");
    token tt = lex_next(p);
    if (!tok_is(tt, "tol"))
        parse_fail(p, tt.line, tt.col, "expected 'tol' (at most 3 values)");
    token vt = lex_peek(p);
    e->tol = parse_number(p);
    if (!(e->tol >= 0))
        parse_fail_status(p, RL_EINVAL, vt.line, vt.col, "a tolerance is not negative");
    if (tok_is(lex_peek(p), "rel"))
        lex_next(p), e->rel = true;
    if (tok_is(lex_peek(p), "xfail")) {
        lex_next(p);
        token r = lex_next(p);
        if (r.kind != TK_STRING || r.len == 0)
            parse_fail(p, r.line, r.col, "xfail needs a reason in quotes");
        e->xfail = xrealloc(p, NULL, r.len + 1, 1);
        memcpy(e->xfail, r.s, r.len);
        e->xfail[r.len] = 0;
    }
}

static int ref(parser *p, int (*find)(const rl_scene *, const char *), const char *what)
{
    token t = lex_next(p);
    char name[RL_NAME_MAX];
    tok_name(p, t, name);
    int k = find(p->scene, name);
    if (k < 0)
        parse_fail(p, t.line, t.col, "no %s named '%s'", what, name);
    return k;
}

static const char *const effect_kinds[] = {"shadow", "mirror", "refraction"};

const char *rl_effect_kind_name(rl_effect_kind k)
{
    return (unsigned)k < sizeof effect_kinds / sizeof effect_kinds[0] ? effect_kinds[k] : "?";
}

static const char *const effect_keys[] = {"kind", "object", "on", "light", "observer", "gamma", "picture",
                                          "per_edge", "starts_u", "starts_v", NULL};

static bool effect_key_next(parser *p)
{
    token t = lex_peek(p);
    if (t.kind != TK_WORD)
        return true;
    for (int i = 0; effect_keys[i]; i++)
        if (tok_is(t, effect_keys[i]))
            return true;
    return false;
}

/* A list of numbers up to the next key or the closing brace: at least
 * one, at most max, each positive when `positive`. */
static int effect_list(parser *p, token at, double *out, int max, bool positive, const char *what)
{
    int n = 0;
    while (!effect_key_next(p)) {
        token g = lex_peek(p);
        if (n == max)
            parse_fail_status(p, RL_ELIMIT, g.line, g.col, "at most %d %s values", max, what);
        double v = parse_number(p);
        if (positive && !(v > 0))
            parse_fail_status(p, RL_EINVAL, g.line, g.col, "a %s must be positive", what);
        out[n++] = v;
    }
    if (n == 0)
        parse_fail(p, at.line, at.col, "%s needs at least one value", what);
    return n;
}

/* gamma G1 G2 ...: the series of SPEC Examples 1.10 and 1.12. */
static void effect_gamma(parser *p, rl_effect *e, token at)
{
    e->ngamma = effect_list(p, at, e->gamma, RL_EFFECT_MAX_GAMMA, true, "gamma");
}

/* observer point X Y Z | observer far X Y Z (as a light and the camera). */
static void effect_observer(parser *p, rl_effect *e)
{
    token w = expect_word(p, "point or far");
    if (!tok_is(w, "point") && !tok_is(w, "far"))
        parse_fail(p, w.line, w.col, "observer is 'point X Y Z' or 'far X Y Z'");
    e->has_observer = true;
    e->observer_far = tok_is(w, "far");
    token at = lex_peek(p);
    e->observer = parse_vec(p);
    if (e->observer_far && rl_v3_len2(e->observer) == 0)
        parse_fail_status(p, RL_EINVAL, at.line, at.col, "a far observer needs a nonzero direction");
}

static void effect_picture(parser *p, rl_effect *e)
{
    static const char *const names[] = {"view", "xy", "yz", "zx"};
    token w = expect_word(p, "view, xy, yz or zx");
    for (int i = 0; i < 4; i++)
        if (tok_is(w, names[i])) {
            e->picture = (rl_picture_kind)i;
            return;
        }
    parse_fail(p, w.line, w.col, "picture is view, xy, yz or zx");
}

static void effect_key(parser *p, rl_effect *e, token t, bool *has_kind)
{
    set_key(p, NULL, t);
    if (tok_is(t, "kind")) {
        token k = expect_word(p, "shadow, mirror or refraction");
        int i = 0;
        while (i < 3 && !tok_is(k, effect_kinds[i]))
            i++;
        if (i == 3)
            parse_fail(p, k.line, k.col, "an effect is shadow, mirror or refraction");
        e->kind = (rl_effect_kind)i, *has_kind = true;
    } else if (tok_is(t, "object")) {
        e->object = ref(p, rl_scene_find_object, "object");
    } else if (tok_is(t, "on")) {
        e->surface = ref(p, rl_scene_find_object, "object");
    } else if (tok_is(t, "light")) {
        e->light = ref(p, rl_scene_find_light, "light");
    } else if (tok_is(t, "observer")) {
        effect_observer(p, e);
    } else if (tok_is(t, "gamma")) {
        effect_gamma(p, e, t);
    } else if (tok_is(t, "picture")) {
        effect_picture(p, e);
    } else if (tok_is(t, "starts_u")) {
        e->nstarts_u = effect_list(p, t, e->starts_u, RL_EFFECT_MAX_STARTS, false, "starts_u");
    } else if (tok_is(t, "starts_v")) {
        e->nstarts_v = effect_list(p, t, e->starts_v, RL_EFFECT_MAX_STARTS, false, "starts_v");
    } else if (tok_is(t, "per_edge")) {
        token at = lex_peek(p);
        e->per_edge = parse_int(p);
        if (e->per_edge < 2 || e->per_edge > 100000)
            parse_fail_status(p, RL_EINVAL, at.line, at.col, "per_edge is 2 to 100000 points");
    } else {
        parse_fail(p, t.line, t.col, "unknown effect key (kind, object, on, light, observer, gamma, picture, "
                   "per_edge, starts_u, starts_v)");
    }
}

static void parse_effect(parser *p)
{
    token nt = lex_next(p);
    rl_effect *e = GROW(p, p->scene->effects, p->scene->neffects);
    tok_name(p, nt, e->name);
    e->line = nt.line, e->col = nt.col;
    e->object = e->surface = e->light = -1;
    bool has_kind = false;
    expect_kind(p, TK_LBRACE, "'{'");
    token t;
    while (block_key(p, &t, 0, 0, "effect", NULL))
        effect_key(p, e, t, &has_kind);
    if (!has_kind || e->object < 0 || e->surface < 0)
        parse_fail(p, nt.line, nt.col, "effect '%s' needs kind, object and on", e->name);
    if (e->kind == RL_EFFECT_SHADOW && e->light < 0)
        parse_fail(p, nt.line, nt.col, "shadow effect '%s' needs a light", e->name);
    if ((e->nstarts_u > 0) != (e->nstarts_v > 0))
        parse_fail(p, nt.line, nt.col, "effect '%s': starts_u and starts_v go together", e->name);
}

static void parse_statement(parser *p, token t)
{
    set_key(p, "", t);
    if (tok_is(t, "const"))
        parse_const(p);
    else if (tok_is(t, "solver"))
        parse_solver(p);
    else if (tok_is(t, "render"))
        parse_render(p);
    else if (tok_is(t, "material"))
        parse_material(p);
    else if (tok_is(t, "light"))
        parse_light(p);
    else if (tok_is(t, "camera"))
        parse_camera(p, t);
    else if (tok_is(t, "object")) {
        token nt;
        char name[RL_NAME_MAX];
        block_name(p, name, rl_scene_find_object, "object", &nt);
        rl_object *o = GROW(p, p->scene->objects, p->scene->nobjects);
        memcpy(o->name, name, sizeof name);
        o->line = nt.line, o->col = nt.col;
        parse_object(p, o);
    } else if (tok_is(t, "ray"))
        parse_ray(p);
    else if (tok_is(t, "probes"))
        parse_probes(p);
    else if (tok_is(t, "expect"))
        parse_expect(p, t);
    else if (tok_is(t, "effect"))
        parse_effect(p);
    else
        parse_fail(p, t.line, t.col, "unknown statement '%.*s' (const, solver, render, material, light, camera, object, "
                   "ray, probes, expect, effect)", (int)(t.len > 40 ? 40 : t.len), t.s);
}

rl_status rl_scene_parse(const char *text, const char *name, rl_scene **out, rl_diag *diag)
{
    *out = NULL;
    rl_scene *s = calloc(1, sizeof *s);
    if (!s)
        return RL_ENOMEM;
    s->render.threshold = s->render.absorb = -1;
    parser p = {0};
    p.text = p.pos = p.line_start = text;
    p.line = 1;
    p.scene = s;
    p.diag = diag;
    s->file = strdup(name ? name : "<string>");
    if (diag && !diag->file)
        diag->file = s->file;
    if (!s->file) {
        free(s);
        return RL_ENOMEM;
    }
    if (setjmp(p.fail)) {
        free(p.pending);
        obj_spec_free(p.spec);
        if (diag)
            diag->file = name;
        rl_scene_free(s);
        return p.status ? p.status : RL_ESYNTAX;
    }
    lex_check_utf8(&p);
    for (bool any = false;; any = true) {
        token t = lex_next(&p);
        if (t.kind == TK_EOF && !any)
            parse_fail(&p, t.line, t.col, "the scene is empty: no statement (docs/scene-format.md)");
        if (t.kind == TK_EOF)
            break;
        if (t.kind != TK_WORD)
            parse_fail(&p, t.line, t.col, "expected a statement");
        parse_statement(&p, t);
    }
    if (diag && diag->file == s->file)
        diag->file = name;
    *out = s;
    return RL_OK;
}
