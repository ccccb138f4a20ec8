/* test_surface.c: every table keyed by surface kind, expect quantity or
 * method is full, so adding a kind (or quantity) without filling every
 * entry fails here, loudly, instead of crashing a user's scene.  And the
 * kind entries do what their contracts say on one object of each kind. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "cmp_impl.h"
#include "pg_impl.h"
#include "rl_check.h"
#include "rl_method.h"
#include "rl_quadric.h"
#include "rl_surface.h"
#include "rl_trace.h"

static void test_surface_table_full(void **state)
{
    (void)state;
    for (int k = 0; k < RL_SURF_KIND_COUNT; k++) {
        const rl_surface_type *t = rl_surface_type_of((rl_surface_kind)k);
        if (!t || !t->name || !t->line_hits || !t->any_hit || !t->residual || !t->box || !t->edge_dist ||
            !t->grad_bound || !t->params || !t->behind)
            fail_msg("surface kind %d (%s) has an empty entry in the solver's table", k, t && t->name ? t->name : "?");
        if (!pg_kinds[k].declare)
            fail_msg("surface kind %d (%s) has no POV-Ray writer (povgen/pg_shapes.c)", k, t->name);
        if (!rl_cmp_kind_of((rl_surface_kind)k)->pov_error)
            fail_msg("surface kind %d (%s) has no POV-Ray error model (compare/cmp_surface.c)", k, t->name);
    }
}

static void test_quantity_table_full(void **state)
{
    (void)state;
    for (int q = 0; q < RL_Q_COUNT; q++) {
        const char *name = rl_quantity_name((rl_quantity)q);
        if (!name)
            fail_msg("quantity %d has no name", q);
        if (!rl_check_has_evaluator((rl_quantity)q))
            fail_msg("quantity %s has no evaluator (solver/check/check.c)", name);
        assert_int_equal(rl_quantity_find(name, strlen(name)), q);
    }
    assert_int_equal(rl_quantity_find("tt", 2), -1);
}

static void test_method_table(void **state)
{
    (void)state;
    int n = 0;
    for (int i = 0; rl_methods[i]; i++, n++) {
        const rl_method *m = rl_methods[i];
        assert_true(m->root || m->param);
        assert_ptr_equal(rl_method_find(m->name), m);
        if (m->root)
            assert_string_equal(m->root->name, m->name);
        if (m->param)
            assert_string_equal(m->param->name, m->name);
    }
    assert_int_equal(n, 5);
    assert_true(rl_method_solves(rl_method_default(), RL_FAMILY_ROOT));
    assert_true(rl_method_solves(rl_method_default(), RL_FAMILY_PARAM));
    char buf[64];
    assert_string_equal(rl_method_names_for(RL_FAMILY_ROOT, buf, sizeof buf), "march, bisect or interval");
    assert_string_equal(rl_method_names_for(RL_FAMILY_PARAM, buf, sizeof buf), "interval, newton or gradient");
}

static rl_scene *load(const char *text)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    assert_int_equal(rl_scene_parse(text, "t.rl", &s, &d), RL_OK);
    return s;
}

/* One object of every kind: residual vanishes at a hit, the box holds it,
 * any_hit agrees with the first hit. */
static void test_entries_agree(void **state)
{
    (void)state;
    rl_scene *s = load("object pl { plane point 0 -3 0 normal 0 1 0 }\n"
                       "object pg { polygon vertex -1 -1 -4 vertex 1 -1 -4 vertex 0 1 -4 }\n"
                       "object sp { sphere center 0 0 0 radius 1 }\n"
                       "object im { implicit (x-3)^2 + y^2 + z^2 - 1\n box 1.5 -1.5 -1.5 4.5 1.5 1.5 }\n"
                       "object ex { explicit y = 0.1*x\n box -10 -1 -10 10 1 10 }\n"
                       "object pa { parametric\n x = 6 + cos(u)\n y = sin(u)\n z = v\n u 0 6.283185307179586\n"
                       " v -1 1 }\n"
                       "object ph { polyhedron vertex -6 0 0 vertex -5 0 0 vertex -6 1 0 vertex -6 0 1\n"
                       "  face 1 2 3\n face 1 2 4\n face 1 3 4\n face 2 3 4\n}\n"
                       "object pl2 { polyline vertex 0 0 0 vertex 1 1 1 }\n"
                       "object pts { points vertex 2 2 2 }\n");
    assert_int_equal(s->nobjects, RL_SURF_KIND_COUNT);
    rl_ray rays[] = {{{0, 5, -0.2}, {0.01, -1, 0}}, {{0, -0.2, 5}, {0, 0, -1}}, {{-0.3, 0.2, 5}, {0, 0, -1}},
                     {{3, 0.2, 5}, {0, 0, -1}},     {{0, 9, 0.5}, {0, -1, 0}},  {{-2, 0.1, 0.3}, {1, 0, 0}},
                     {{-5.8, 0.1, 5}, {0, 0, -1}},  {{0, 0, 5}, {0, 0, -1}},    {{2, 2, 5}, {0, 0, -1}}};
    for (int k = 0; k < s->nobjects; k++) {
        const rl_object *o = &s->objects[k];
        const rl_surface_type *t = rl_surface_type_of(o->kind);
        rl_hit hits[RL_MAX_HITS];
        rl_trace_opts opts = {{0}, 0, true};
        int n = rl_object_line_hits(s, k, rays[k], &opts, hits, RL_MAX_HITS, NULL);
        int first = -1;
        for (int i = 0; i < n && first < 0; i++)
            if (!(hits[i].flags & (RL_HIT_BEHIND | RL_HIT_OUTSIDE)))
                first = i;
        if (!t->surface) {
            assert_int_equal(n, 0);
            continue;
        }
        if (first < 0)
            fail_msg("%s: the test ray misses", t->name);
        rl_solve_opts cfg;
        rl_trace_resolve_opts(s, o, &opts, &cfg);
        assert_true(t->any_hit(o, rays[k], &cfg, 0, hits[first].t + 1, NULL));
        assert_false(t->any_hit(o, rays[k], &cfg, 0, hits[first].t * 0.5, NULL));
        double f, dist;
        if (t->residual(o, hits[first].p, &f, &dist))
            assert_true(dist <= 1e-9);
        rl_vec3 lo, hi;
        if (rl_object_box(o, &lo, &hi)) {
            rl_vec3 p = hits[first].p;
            assert_true(p.x >= lo.x - 1e-9 && p.y >= lo.y - 1e-9 && p.z >= lo.z - 1e-9);
            assert_true(p.x <= hi.x + 1e-9 && p.y <= hi.y + 1e-9 && p.z <= hi.z + 1e-9);
        }
        rl_param_fn fn;
        if (t->params(o, &fn)) {
            rl_vec3 p;
            fn.eval(fn.ctx, 0.5 * (fn.umin + fn.umax), 0.5 * (fn.vmin + fn.vmax), &p, NULL, NULL);
            if (t->residual(o, p, &f, &dist))
                assert_true(dist <= 1e-12);
        }
    }
    rl_scene_free(s);
}

/* The quadric's params entry: an ellipsoid, rotated and moved, as p(t, tau)
 * lies on the surface, its p_t x p_tau is the outward normal (parallel to
 * grad f, same direction), and t = 0, pi are its poles; a cylinder has no
 * parameters. */
static void test_quadric_params(void **state)
{
    (void)state;
    rl_scene *s = load("object e { ellipsoid center 0.5 -1 2 radii 1 2 3 rotate 20 35 -50 }\n"
                       "object c { cylinder center 0 0 0 axis 0 1 0 radius 1 }\n");
    const rl_object *e = &s->objects[0];
    const rl_surface_type *t = rl_surface_type_of(e->kind);
    rl_param_fn fn;
    assert_true(t->params(e, &fn));
    assert_true(fn.umin == 0 && fn.umax == RL_PI && fn.vperiod == 2 * RL_PI);
    for (int i = 1; i < 8; i++)
        for (int j = 0; j < 8; j++) {
            rl_vec3 p, pu, pv;
            fn.eval(fn.ctx, RL_PI * i / 8, 2 * RL_PI * j / 8, &p, &pu, &pv);
            double f, dist;
            assert_true(t->residual(e, p, &f, &dist) && dist <= 1e-12);
            rl_vec3 N = rl_v3_cross(pu, pv), g = rl_quadric_grad(&e->quadric.Q, p);
            double c = rl_v3_dot(N, g) / (rl_v3_len(N) * rl_v3_len(g));
            assert_true(c > 1 - 1e-12);
        }
    rl_vec3 n0, n1;
    fn.eval(fn.ctx, 0, 1, &n0, NULL, NULL);
    fn.eval(fn.ctx, 0, 4, &n1, NULL, NULL);
    assert_true(rl_v3_len(rl_v3_sub(n0, n1)) <= 1e-12);
    assert_false(rl_surface_type_of(s->objects[1].kind)->params(&s->objects[1], &fn));
    rl_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_surface_table_full),
        cmocka_unit_test(test_quantity_table_full),
        cmocka_unit_test(test_method_table),
        cmocka_unit_test(test_entries_agree),
        cmocka_unit_test(test_quadric_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
