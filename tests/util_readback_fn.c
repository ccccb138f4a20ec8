/* util_readback_fn.c: read back of povgen's numeric objects (isosurface,
 * parametric) for test_povgen_readback (readback.h): the function text is
 * parsed again as an expression and evaluated against the scene's own at
 * seeded random points; the container, the domain, accuracy (the rule of
 * docs/povgen.md, written again) and max_gradient (at least the largest
 * gradient a dense sample finds, at most twice it) are checked. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "readback.h"
#include "util.h"

/* The text inside `function { ... }` starting at token i. */
static rl_expr *function_at(const rb_toks *t, int i, const char *const *vars, int nvars)
{
    const char *p = strchr(t->text + t->v[i].off, '{'), *q = p + 1;
    for (int depth = 1; *q && depth > 0; q++)
        depth += (*q == '{') - (*q == '}');
    char *body = strndup(p + 1, (size_t)(q - p - 2));
    rl_expr_env env = {vars, nvars, NULL, NULL};
    rl_expr *e = NULL;
    rl_diag d = {0};
    if (rl_expr_parse(body, &env, &e, &d) != RL_OK)
        fprintf(stderr, "SDL function `%s`: %s\n", body, d.msg);
    free(body);
    assert_non_null(e);
    return e;
}

static void expect_close(const rb_ctx *c, int k, const char *what, double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fmax(1, fabs(want)))) {
        fprintf(stderr, "%s pass %s: object %d: %s: SDL gives %.17g, the scene %.17g\n", c->scene, c->pass, k, what, got,
                want);
        fail();
    }
}

/* docs/povgen.md: the object's accuracy, else its (or the scene's) eps,
 * else 1e-6; at most 1e-3; a parametric's default at least 1e-6; the
 * beauty pass at least 1e-3. */
static double want_accuracy(const rl_scene *s, const rl_object *o, bool picture)
{
    double e = o->pov.accuracy > 0 ? o->pov.accuracy : o->solve.eps > 0 ? o->solve.eps : s->defaults.eps > 0 ? s->defaults.eps : 1e-6;
    if (picture)
        return e > 1e-3 ? e : 1e-3;
    if (o->pov.accuracy > 0)
        return o->pov.accuracy;
    if (o->kind == RL_SURF_PARAMETRIC && e < 1e-6)
        e = 1e-6;
    return e < 1e-3 ? e : 1e-3;
}

/* Largest |grad f| (isosurface) or |dp_i/du|, |dp_i/dv| (parametric) by
 * central differences at n seeded random points. */
static double sampled_gradient(const rl_object *o, const double *lo, const double *hi, int n)
{
    double g = 0, h = 1e-6;
    for (int i = 0; i < n; i++) {
        double x[3];
        for (int j = 0; j < 3; j++)
            x[j] = test_range(lo[j], hi[j]);
        if (o->kind == RL_SURF_PARAMETRIC) {
            double a[2] = {x[0] - h, x[1]}, b[2] = {x[0] + h, x[1]}, cc[2] = {x[0], x[1] - h}, d[2] = {x[0], x[1] + h};
            for (int c = 0; c < 3; c++)
                g = fmax(g, fmax(fabs(rl_expr_eval(o->param.p[c], b) - rl_expr_eval(o->param.p[c], a)),
                                 fabs(rl_expr_eval(o->param.p[c], d) - rl_expr_eval(o->param.p[c], cc))) / (2 * h));
            continue;
        }
        double s2 = 0;
        for (int j = 0; j < 3; j++) {
            double a[3] = {x[0], x[1], x[2]}, b[3] = {x[0], x[1], x[2]};
            a[j] -= h, b[j] += h;
            double fa, fb;
            if (o->kind == RL_SURF_EXPLICIT) {
                double az[2] = {a[0], a[2]}, bz[2] = {b[0], b[2]};
                fa = a[1] - rl_expr_eval(o->func.f, az), fb = b[1] - rl_expr_eval(o->func.f, bz);
            } else {
                fa = rl_expr_eval(o->func.f, a), fb = rl_expr_eval(o->func.f, b);
            }
            s2 += (fb - fa) * (fb - fa) / (4 * h * h);
        }
        g = fmax(g, sqrt(s2));
    }
    return g;
}

static double scene_f(const rl_object *o, const double *x)
{
    if (o->kind == RL_SURF_EXPLICIT) {
        double xz[2] = {x[0], x[2]};
        return x[1] - rl_expr_eval(o->func.f, xz);
    }
    return rl_expr_eval(o->func.f, x);
}

static void check_iso(const rb_toks *t, int at, const rl_object *o, int k, const double *lo, const double *hi,
                      const rb_ctx *c)
{
    static const char *const xyz[] = {"x", "y", "z"};
    rl_expr *e = function_at(t, rb_find(t, at, "function"), xyz, 3);
    for (int i = 0; i < 50; i++) {
        double x[3] = {test_range(lo[0], hi[0]), test_range(lo[1], hi[1]), test_range(lo[2], hi[2])};
        expect_close(c, k, "isosurface function", rl_expr_eval(e, x), scene_f(o, x), 1e-12);
    }
    rl_expr_free(e);
}

static void check_param(const rb_toks *t, int at, const rl_object *o, int k, const double *lo, const double *hi,
                        const rb_ctx *c)
{
    static const char *const uv[] = {"u", "v"};
    int f = at;
    double dom[4];
    for (int comp = 0; comp < 3; comp++) {
        f = rb_find(t, f + 1, "function");
        rl_expr *e = function_at(t, f, uv, 2);
        for (int i = 0; i < 50; i++) {
            double p[2] = {test_range(o->param.umin, o->param.umax), test_range(o->param.vmin, o->param.vmax)};
            double want = rl_expr_eval(o->param.p[comp], p);
            expect_close(c, k, "parametric component", rl_expr_eval(e, p), want, 1e-12);
            assert_true(want >= lo[comp] && want <= hi[comp]); /* inside contained_by */
        }
        rl_expr_free(e);
    }
    /* the domain: the first two vectors after the last function's body */
    const char *body_end = strchr(t->text + t->v[f].off, '}');
    int i = f;
    while (i < t->n && t->v[i].off < body_end - t->text)
        i++;
    assert_true(rb_nums(t, i, dom, 4) > 0);
    expect_close(c, k, "u min", dom[0], o->param.umin, 0);
    expect_close(c, k, "v min", dom[1], o->param.vmin, 0);
    expect_close(c, k, "u max", dom[2], o->param.umax, 0);
    expect_close(c, k, "v max", dom[3], o->param.vmax, 0);
}

void rb_check_numeric(const rb_toks *t, int at, int end, const rl_scene *s, int k, const rb_ctx *c);

void rb_check_numeric(const rb_toks *t, int at, int end, const rl_scene *s, int k, const rb_ctx *c)
{
    const rl_object *o = &s->objects[k];
    double box[6], g, acc;
    int cb = rb_find(t, at, "contained_by");
    assert_true(cb >= 0 && cb < end && rb_nums(t, rb_find(t, cb, "box") + 1, box, 6) > 0);
    if (o->kind != RL_SURF_PARAMETRIC && o->bounds.has_box) {
        double want[6] = {o->bounds.lo.x, o->bounds.lo.y, o->bounds.lo.z, o->bounds.hi.x, o->bounds.hi.y, o->bounds.hi.z};
        for (int i = 0; i < 6; i++)
            expect_close(c, k, "contained_by box", box[i], want[i], 0);
    }
    if (o->kind == RL_SURF_PARAMETRIC)
        check_param(t, at, o, k, box, box + 3, c);
    else
        check_iso(t, at, o, k, box, box + 3, c);
    assert_true(rb_nums(t, rb_find(t, at, "max_gradient") + 1, &g, 1) > 0);
    assert_true(rb_nums(t, rb_find(t, at, "accuracy") + 1, &acc, 1) > 0);
    expect_close(c, k, "accuracy", acc, want_accuracy(s, o, c->picture), 0);
    double lo[3] = {box[0], box[1], box[2]}, hi[3] = {box[3], box[4], box[5]};
    if (o->kind == RL_SURF_PARAMETRIC)
        lo[0] = o->param.umin, hi[0] = o->param.umax, lo[1] = o->param.vmin, hi[1] = o->param.vmax;
    double gs = sampled_gradient(o, lo, hi, 4000);
    if (!(g >= gs * (1 - 1e-6) && g <= 2 * gs)) {
        fprintf(stderr, "%s pass %s: object %d: max_gradient %.17g against a sampled %.17g\n", c->scene, c->pass, k, g,
                gs);
        fail();
    }
}
