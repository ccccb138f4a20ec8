/* test_render_fast.c: the render's fast paths against the plain code they
 * replace, which is kept here as the reference.  Each fast path claims the
 * same answers bit for bit (docs/benchmarks.md, issue 11), so each is
 * compared on seeded rays chosen to sit on its margins, not only on
 * pictures.
 *
 *   marks: rl_render_mark_hit (constants per mark and per eye, the far-line
 *       early exit) against the per-ray sphere and capped-cylinder test it
 *       replaced, on rays from the eye and from elsewhere, aimed at 0 .. 10
 *       radii from a mark's axis, along it and across it.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_impl.h"
#include "rl_povgen.h"
#include "util.h"

/* ---- the mark test as it was, per ray ---- */

static bool ref_misses_sphere(const rl_render_mark *m, rl_ray r)
{
    rl_vec3 w = rl_v3_sub(rl_v3_scale(rl_v3_add(m->a, m->b), 0.5), r.q);
    double R = (0.5 * rl_v3_len(rl_v3_sub(m->b, m->a)) + m->r) * (1 + 1e-6);
    double wv = rl_v3_dot(w, r.v), vv = rl_v3_dot(r.v, r.v);
    return vv > 0 && rl_v3_dot(w, w) - wv * (wv / vv) > R * R;
}

static bool ref_cyl_hit(const rl_render_mark *m, rl_ray r, double tmin, double *best)
{
    if (ref_misses_sphere(m, r))
        return false;
    rl_vec3 ax = rl_v3_sub(m->b, m->a);
    double len = rl_v3_len(ax);
    rl_vec3 u = rl_v3_scale(ax, 1 / len), oc = rl_v3_sub(r.q, m->a);
    double ov = rl_v3_dot(oc, u), vv = rl_v3_dot(r.v, u);
    rl_vec3 vp = rl_v3_madd(r.v, u, -vv), op = rl_v3_madd(oc, u, -ov);
    double A = rl_v3_dot(vp, vp), B = rl_v3_dot(op, vp), C = rl_v3_dot(op, op) - m->r * m->r;
    bool found = false;
    double d = B * B - A * C;
    if (A > 0 && d >= 0) {
        for (int k = -1; k <= 1; k += 2) {
            double t = (-B + k * sqrt(d)) / A, sa = ov + vv * t;
            if (t > tmin && t < *best && sa >= 0 && sa <= len)
                *best = t, found = true;
        }
    }
    for (int k = 0; k < 2 && vv != 0; k++) {
        double t = ((k ? len : 0) - ov) / vv;
        rl_vec3 p = rl_v3_madd(op, vp, t);
        if (t > tmin && t < *best && rl_v3_dot(p, p) <= m->r * m->r)
            *best = t, found = true;
    }
    return found;
}

static bool ref_mark_hit(const rl_render_scene *rs, rl_ray r, double tmin, double *t)
{
    double best = INFINITY;
    bool found = false;
    for (int i = 0; i < rs->nmarks; i++)
        found |= ref_cyl_hit(&rs->marks[i], r, tmin, &best);
    *t = best;
    return found;
}

/* ---- scenes ---- */

static void prepare(const rl_scene *s, int w, int h, rl_render_scene *rs)
{
    rl_view v;
    rl_vec3 lo, hi;
    assert_int_equal(rl_povgen_view(s, w, h, &v), RL_OK);
    rl_povgen_extent(s, &lo, &hi);
    assert_int_equal(rl_render_prepare(s, &v, lo, hi, rs), RL_OK);
}

static rl_vec3 rand_in(double h)
{
    return rl_v3(test_range(-h, h), test_range(-h, h), test_range(-h, h));
}

/* A unit vector across u. */
static rl_vec3 across(rl_vec3 u)
{
    rl_vec3 a = fabs(u.x) < 0.6 ? rl_v3(1, 0, 0) : rl_v3(0, 1, 0);
    rl_vec3 n = rl_v3_norm(rl_v3_cross(u, a));
    double ang = test_range(0, 2 * RL_PI);
    return rl_v3_add(rl_v3_scale(n, cos(ang)), rl_v3_scale(rl_v3_norm(rl_v3_cross(u, n)), sin(ang)));
}

/* A ray from q aimed at k radii from mark m's axis at a point along it
 * (beyond the ends too), or along the axis, or across it. */
static rl_ray aimed(const rl_render_mark *m, rl_vec3 q)
{
    static const double ks[] = {0, 0.5, 0.999999, 1, 1.000001, 1.5, 1.99, 2, 2.01, 3, 10};
    rl_vec3 u = rl_v3_norm(rl_v3_sub(m->b, m->a));
    double len = rl_v3_len(rl_v3_sub(m->b, m->a));
    double k = ks[(int)(test_uniform() * 11) % 11], s = test_range(-0.1, 1.1) * len;
    rl_vec3 x = rl_v3_add(rl_v3_madd(m->a, u, s), rl_v3_scale(across(u), k * m->r));
    rl_ray r = {q, rl_v3_norm(rl_v3_sub(x, q))};
    double pick = test_uniform();
    if (pick < 0.05)
        r.v = test_uniform() < 0.5 ? u : rl_v3_scale(u, -1);  /* along the axis */
    else if (pick < 0.1)
        r.v = across(u);
    return r;
}

static void compare_marks(const rl_render_scene *rs, rl_ray r, long *hits)
{
    double t0, t1;
    for (int j = 0; j < 2; j++) {
        double tmin = j ? RL_RENDER_MIN_DEPTH : -INFINITY;
        bool a = ref_mark_hit(rs, r, tmin, &t0), b = rl_render_mark_hit(rs, r, tmin, &t1);
        if (a != b || memcmp(&t0, &t1, sizeof t0))
            fail_msg("q %.17g %.17g %.17g v %.17g %.17g %.17g: reference %d t %.17g, fast %d t %.17g", r.q.x, r.q.y,
                     r.q.z, r.v.x, r.v.y, r.v.z, a, t0, b, t1);
        *hits += a;
    }
}

/* Probes in a box (each one a mark), rays from the eye and from anywhere
 * (near the scene and 1e4 away) aimed at the marks' axes. */
static void test_marks_same(void **state)
{
    (void)state;
    test_seed("render marks");
    long hits = 0, rays = 0;
    for (int sc = 0; sc < 6; sc++) {
        char text[8192];
        int n = snprintf(text, sizeof text, "object ball { sphere center 0 0 0 radius 1 }\n"
                                            "camera { position %.17g %.17g 12  look_at 0 0 0  fov 50 }\nprobes {\n",
                         test_range(-6, 6), test_range(-6, 6));
        for (int i = 0; i < 40; i++) {
            rl_vec3 q = rand_in(5), v = rand_in(1);
            n += snprintf(text + n, sizeof text - (size_t)n, "  %.17g %.17g %.17g  %.17g %.17g %.17g\n", q.x, q.y, q.z,
                          v.x, v.y, v.z);
        }
        snprintf(text + n, sizeof text - (size_t)n, "}\n");
        rl_scene *s = test_scene(text);
        rl_render_scene rs;
        prepare(s, 64, 48, &rs);
        assert_true(rs.nmarks > 20);
        for (int i = 0; i < 20000; i++, rays++) {
            const rl_render_mark *m = &rs.marks[i % rs.nmarks];
            double pick = test_uniform();
            rl_vec3 q = pick < 0.5 ? rs.view.location : pick < 0.9 ? rand_in(6) : rl_v3_add(rand_in(1), rl_v3(1e4, 0, 0));
            compare_marks(&rs, aimed(m, q), &hits);
        }
        rl_render_release(&rs);
        rl_scene_free(s);
    }
    printf("  %ld rays, %ld hits, the same bits\n", rays, hits);
    assert_true(hits > rays / 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_marks_same),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
