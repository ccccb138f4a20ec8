/* test_render_fast.c: the render's fast paths against the plain code they
 * replace, which is kept here as the reference.  Each fast path claims the
 * same answers bit for bit (docs/benchmarks.md, issue 11), so each is
 * compared on seeded rays chosen to sit on its margins, not only on
 * pictures.
 *
 *   marks: rl_render_mark_hit (constants per mark and per eye, the far-line
 *       early exit) against the per-ray sphere and capped-cylinder test it
 *       replaced, on rays from the eye and from elsewhere, aimed at 0 .. 10
 *       radii from a mark's axis, along it and across it; and every pixel's
 *       primary ray with only its tile's marks (rl_render_pixel_marks)
 *       against the old test over all of them, at sizes up to 640 x 480,
 *       with marks through and beside the eye; every pixel's first hit with
 *       only its tile's objects (rl_render_pixel_objects) against the full
 *       scene loop (`accel off`), and the object hierarchy's (no tiles
 *       then) against it, objects in front of, around and behind the eye,
 *       near and 10^4 away.
 *   boxes: rl_trace_box_skip (the widened box kept in the object) against
 *       the box computed per call, for every object of every scene in
 *       scenes/, on rays through the boxes' corners and faces; and an
 *       object moved after its first query is found where it went once
 *       rl_object_changed says so.
 *   shadows: in a scene without bodies, the any-hit shadow query against
 *       the nearest-hit walk it replaced, on the scenes of scenes/ without
 *       glass and on one object of every kind, lights at and around the
 *       distances of the hits; rl_scene_any_hit against rl_scene_first_hit
 *       on rays rescaled by 2^+-200 and moved 1e20 along their line (the
 *       tracer's rescaling applies to both); half the shadow rays start on
 *       a surface, some grazing it; a kind's behind entry never hides a
 *       root at or past tmin.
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

#include <assert.h>
#include <dirent.h>
#include <float.h>

#include "render_impl.h"
#include "rl_geom.h"
#include "rl_method.h"
#include "rl_povgen.h"
#include "rl_quadric.h"
#include "trace_box.h"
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
        bool a = ref_mark_hit(rs, r, tmin, &t0), b = rl_render_mark_hit(rs, r, tmin, NULL, 0, &t1);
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
        test_render_prepare(s, 64, 48, &rs);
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

/* Every pixel of w x h: the primary ray against its tile's marks, and the
 * old test against all marks. */
static void pixels_same(const rl_render_scene *rs, long *rays, long *hits, long *kept)
{
    for (int j = 0; j < rs->view.h; j++)
        for (int i = 0; i < rs->view.w; i++, (*rays)++) {
            rl_ray r;
            rl_view_ray(&rs->view, i, j, &r);
            int n = 0;
            const int *idx = rl_render_pixel_marks(rs, i, j, &n);
            assert_non_null(idx);
            double t0, t1;
            bool a = ref_mark_hit(rs, r, RL_RENDER_MIN_DEPTH, &t0);
            bool b = rl_render_mark_hit(rs, r, RL_RENDER_MIN_DEPTH, idx, n, &t1);
            if (a != b || memcmp(&t0, &t1, sizeof t0))
                fail_msg("pixel %d %d (%d x %d, %d of %d marks): reference %d t %.17g, tile's marks %d t %.17g", i, j,
                         rs->view.w, rs->view.h, n, rs->nmarks, a, t0, b, t1);
            *hits += a;
            *kept += n;
        }
}

/* Random probes (long marks crossing the view), some from beside the eye
 * and along the view, the camera anywhere around. */
static void test_pixel_marks_same(void **state)
{
    (void)state;
    test_seed("render pixel marks");
    static const int sizes[][2] = {{64, 48}, {97, 61}, {160, 120}, {640, 480}, {33, 200}};
    long rays = 0, hits = 0, kept = 0, marks = 0;
    for (int sc = 0; sc < 10; sc++) {
        char text[8192];
        rl_vec3 eye = rl_v3(test_range(-8, 8), test_range(-4, 8), test_range(6, 14));
        int n = snprintf(text, sizeof text, "object ball { sphere center 0 0 0 radius 1 }\n"
                                            "camera { position %.17g %.17g %.17g  look_at 0 0 0  fov %g }\nprobes {\n",
                         eye.x, eye.y, eye.z, test_range(20, 70));
        for (int i = 0; i < 30; i++) {
            rl_vec3 q = rand_in(5), v = rand_in(1);
            if (i % 6 == 0) /* starting beside the eye, along the view */
                q = rl_v3_add(eye, rl_v3_scale(rand_in(1), 0.05)), v = rl_v3_add(rl_v3_scale(eye, -1), rand_in(0.5));
            n += snprintf(text + n, sizeof text - (size_t)n, "  %.17g %.17g %.17g  %.17g %.17g %.17g\n", q.x, q.y, q.z,
                          v.x, v.y, v.z);
        }
        snprintf(text + n, sizeof text - (size_t)n, "}\n");
        rl_scene *s = test_scene(text);
        rl_render_scene rs;
        test_render_prepare(s, sizes[sc % 5][0], sizes[sc % 5][1], &rs);
        pixels_same(&rs, &rays, &hits, &kept);
        marks += (long)rs.nmarks * rs.view.w * rs.view.h;
        rl_render_release(&rs);
        rl_scene_free(s);
    }
    printf("  %ld pixels, %ld on a mark, %.1f%% of the marks tested, the same bits\n", rays, hits,
           100.0 * (double)kept / (double)marks);
    assert_true(hits > 1000 && kept < marks / 2);
}

/* Random spheres, boxed quadrics, polygons and planes around a camera,
 * some behind it and some around it: every pixel's first hit over its
 * tile's objects is the full loop's, bit for bit. */
static void test_pixel_objects_same(void **state)
{
    (void)state;
    test_seed("render pixel objects");
    static const int sizes[][2] = {{64, 48}, {97, 61}, {160, 120}, {31, 200}};
    long rays = 0, hits = 0, kept = 0, all = 0;
    for (int sc = 0; sc < 12; sc++) {
        char text[16384];
        double far = sc % 4 == 3 ? 1e4 : 1;
        int n = snprintf(text, sizeof text, "camera { position %.17g %.17g %.17g  look_at 0 0 0  fov %g }\n",
                         test_range(-8, 8) * far, test_range(-4, 8) * far, test_range(6, 14) * far, test_range(20, 70));
        for (int i = 0; i < 24; i++) {
            rl_vec3 c = rand_in(10);
            double r = test_range(0.2, 2);
            if (i % 4 == 0)
                n += snprintf(text + n, sizeof text - (size_t)n, "object s%d { sphere center %.17g %.17g %.17g radius %.17g }\n",
                              i, c.x, c.y, c.z, r);
            else if (i % 4 == 1)
                n += snprintf(text + n, sizeof text - (size_t)n,
                              "object c%d { cylinder center %.17g %.17g %.17g axis 0 1 0 radius %.17g\n box %.17g %.17g "
                              "%.17g %.17g %.17g %.17g }\n",
                              i, c.x, c.y, c.z, r, c.x - r, c.y - 1, c.z - r, c.x + r, c.y + 1, c.z + r);
            else if (i % 4 == 2)
                n += snprintf(text + n, sizeof text - (size_t)n,
                              "object p%d { polygon vertex %.17g %.17g %.17g vertex %.17g %.17g %.17g vertex %.17g %.17g %.17g }\n",
                              i, c.x, c.y, c.z, c.x + r, c.y, c.z, c.x, c.y + r, c.z + r);
            else if (i == 3)
                n += snprintf(text + n, sizeof text - (size_t)n, "object ground { plane point 0 -6 0 normal 0 1 0 }\n");
            else
                n += snprintf(text + n, sizeof text - (size_t)n, "object e%d { ellipsoid center %.17g %.17g %.17g radii %.17g 1 0.5 }\n",
                              i, c.x, c.y, c.z, r);
        }
        /* the tiles serve the plain loop; with the object hierarchy on
         * (more than 8 boxed objects) there are none, and its hits are the
         * loop's */
        rl_scene *tree = test_scene(text);
        snprintf(text + n, sizeof text - (size_t)n, "solver { accel off }\n");
        rl_scene *s = test_scene(text);
        rl_render_scene rs;
        test_render_prepare(tree, sizes[sc % 4][0], sizes[sc % 4][1], &rs);
        assert_true(rl_scene_bvh_on(tree, NULL));
        assert_null(rl_render_pixel_objects(&rs, 0, 0));
        rl_render_release(&rs);
        test_render_prepare(s, sizes[sc % 4][0], sizes[sc % 4][1], &rs);
        for (int j = 0; j < rs.view.h; j++)
            for (int i = 0; i < rs.view.w; i++, rays++) {
                rl_ray r;
                rl_view_ray(&rs.view, i, j, &r);
                const unsigned char *set = rl_render_pixel_objects(&rs, i, j);
                assert_non_null(set);
                rl_hit h0, h1;
                memset(&h0, 0, sizeof h0), memset(&h1, 0, sizeof h1);
                bool a = rl_render_first_hit(s, r, RL_RENDER_MIN_DEPTH, &h0);
                bool b = rl_render_first_hit_in(s, r, RL_RENDER_MIN_DEPTH, set, &h1);
                if (a != b || (a && memcmp(&h0, &h1, sizeof h0)))
                    fail_msg("scene %d pixel %d %d: full loop %d (object %d t %.17g), tile's objects %d (object %d)", sc, i,
                             j, a, h0.obj, h0.t, b, h1.obj);
                rl_hit h2;
                memset(&h2, 0, sizeof h2);
                bool c = rl_render_first_hit(tree, r, RL_RENDER_MIN_DEPTH, &h2);
                if (a != c || (a && memcmp(&h0, &h2, sizeof h0)))
                    fail_msg("scene %d pixel %d %d: full loop %d (object %d t %.17g), hierarchy %d (object %d)", sc, i,
                             j, a, h0.obj, h0.t, c, h2.obj);
                hits += a;
                for (int k = 0; k < s->nobjects; k++)
                    kept += set[k] != 0;
                all += s->nobjects;
            }
        rl_render_release(&rs);
        rl_scene_free(s);
        rl_scene_free(tree);
    }
    printf("  %ld pixels, %ld hits, %.1f%% of the objects asked, the same hits\n", rays, hits,
           100.0 * (double)kept / (double)all);
    assert_true(hits > rays / 4 && kept < all / 2);
}

/* ---- the box test as it was, the box computed per call ---- */

static bool ref_box_skip(const rl_object *o, rl_ray r, double tmin, double tmax)
{
    rl_vec3 lo, hi;
    if (o->kind == RL_SURF_PARAMETRIC && !o->bounds.has_box)
        return false;
    if (!rl_object_box(o, &lo, &hi))
        return false;
    double m = 1e-9 * (fabs(lo.x) + fabs(lo.y) + fabs(lo.z) + fabs(hi.x) + fabs(hi.y) + fabs(hi.z)) + 1e-300;
    if (!(m < INFINITY))
        return false;
    rl_vec3 w = rl_v3(m, m, m);
    double t0, t1;
    if (!rl_bounds_box_span(rl_v3_sub(lo, w), rl_v3_add(hi, w), r, &t0, &t1))
        return true;
    double mt = 1e-9 * (fabs(t0) + fabs(t1)) + 1e-300;
    return t1 + mt < tmin || t0 - mt > tmax;
}

/* A point on the box's surface, at a corner, an edge or a face, moved off
 * it by 0 or a few ulps of its size either way. */
static rl_vec3 box_point(rl_vec3 lo, rl_vec3 hi)
{
    double c[3], l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
    for (int i = 0; i < 3; i++) {
        double pick = test_uniform(), sz = fabs(h[i] - l[i]) + fabs(l[i]) + fabs(h[i]);
        c[i] = pick < 0.3 ? l[i] : pick < 0.6 ? h[i] : l[i] + test_uniform() * (h[i] - l[i]);
        c[i] += (double)((int)(test_uniform() * 7) - 3) * 1e-9 * sz;
    }
    return rl_v3(c[0], c[1], c[2]);
}

static void boxes_of_scene(const rl_scene *s, long *rays, long *skips)
{
    for (int k = 0; k < s->nobjects; k++) {
        const rl_object *o = &s->objects[k];
        rl_vec3 lo = rl_v3(-3, -3, -3), hi = rl_v3(3, 3, 3);
        rl_object_box(o, &lo, &hi);
        if (!(isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z)))
            lo = rl_v3(-3, -3, -3), hi = rl_v3(3, 3, 3);
        rl_vec3 mid = rl_v3_scale(rl_v3_add(lo, hi), 0.5), half = rl_v3_scale(rl_v3_sub(hi, lo), 0.5);
        for (int i = 0; i < 4000; i++, (*rays)++) {
            rl_vec3 q = rl_v3_add(mid, rl_v3(test_range(-3, 3) * (half.x + 1), test_range(-3, 3) * (half.y + 1),
                                             test_range(-3, 3) * (half.z + 1)));
            rl_vec3 v = rl_v3_sub(box_point(lo, hi), q);
            if (test_uniform() < 0.1)
                v.x = 0;  /* parallel to a pair of faces */
            rl_ray r = {q, v};
            double tmin = test_uniform() < 0.5 ? 0 : test_range(-1, 2), tmax = test_uniform() < 0.5 ? INFINITY
                                                                                                   : test_range(0, 2);
            bool a = ref_box_skip(o, r, tmin, tmax), b = rl_trace_box_skip(o, r, tmin, tmax);
            if (a != b)
                fail_msg("%s object %s: reference %d, cached %d", s->file, o->name, a, b);
            *skips += a;
        }
    }
}

static void test_boxes_same(void **state)
{
    (void)state;
    test_seed("render boxes");
    DIR *d = opendir("scenes");
    assert_non_null(d);
    struct dirent *e;
    long rays = 0, skips = 0;
    int nscenes = 0;
    while ((e = readdir(d))) {
        size_t n = strlen(e->d_name);
        if (n < 4 || strcmp(e->d_name + n - 3, ".rl"))
            continue;
        char path[512];
        snprintf(path, sizeof path, "scenes/%s", e->d_name);
        rl_scene *s = NULL;
        rl_diag dg = {0};
        assert_int_equal(rl_scene_load(path, &s, &dg), RL_OK);
        boxes_of_scene(s, &rays, &skips);
        nscenes++;
        rl_scene_free(s);
    }
    closedir(d);
    printf("  %d scenes, %ld rays, %ld skipped, the same answers\n", nscenes, rays, skips);
    assert_true(nscenes >= 10 && skips > rays / 10 && skips < rays);
}

/* The box is kept from the first query; an object edited afterwards is
 * traced where it now is once rl_object_changed drops what was kept. */
static void test_object_changed(void **state)
{
    (void)state;
    rl_scene *s = test_scene("object ball { sphere center 0 0 0 radius 1 }\n");
    rl_trace_opts to = {.tmin = 0, .first_only = true};
    rl_hit h;
    rl_ray r = {rl_v3(0, 0, 10), rl_v3(0, 0, -1)};
    assert_true(rl_scene_first_hit(s, r, &to, &h, NULL));
    assert_true(h.t == 9);
    rl_object *o = &s->objects[0];
    o->quadric.center = rl_v3(5, 0, 0);
    o->quadric.Q = rl_quadric_sphere(o->quadric.center, 1);
    rl_object_changed(o);
    rl_ray moved = {rl_v3(5, 0, 10), rl_v3(0, 0, -1)};
    assert_true(rl_scene_first_hit(s, moved, &to, &h, NULL));
    assert_true(h.t == 9);
    assert_false(rl_scene_first_hit(s, r, &to, &h, NULL));
    rl_scene_free(s);
}

/* ---- the shadow walk as it was, nearest hit first ---- */

static bool ref_shadow(const rl_scene *s, rl_vec3 q, rl_vec3 L, double dist, double absorb, rl_vec3 *filter,
                       int *crossings)
{
    *filter = rl_v3(1, 1, 1);
    *crossings = 0;
    for (int k = 0; k < 64; k++) {
        rl_hit h;
        rl_ray r = {q, L};
        if (!rl_render_first_hit(s, r, RL_RENDER_SHADOW_TOL, &h) || !(h.t < dist - RL_RENDER_SHADOW_TOL))
            return true;
        rl_look lk = rl_render_look(s, h.obj);
        if (!lk.body)
            return false;
        *filter = rl_render_mul(*filter, rl_v3_scale(lk.C, lk.T));
        if (absorb > 0 && rl_v3_dot(L, h.N) > 0)
            *filter = rl_v3_scale(*filter, exp(-absorb * h.t));
        (*crossings)++;
        q = h.p;
        dist -= h.t;
    }
    return false;
}

static const char every_kind[] =
    "object pl { plane point 0 -3 0 normal 0 1 0 }\n"
    "object pg { polygon vertex -1 -1 -4 vertex 1 -1 -4 vertex 0 1 -4 }\n"
    "object sp { sphere center 0 0 0 radius 1 }\n"
    "object im { implicit (x-3)^2 + y^2 + z^2 - 1\n box 1.5 -1.5 -1.5 4.5 1.5 1.5 }\n"
    "object ex { explicit y = 0.1*x\n box -10 -1 -10 10 1 10 }\n"
    "object pa { parametric\n x = 6 + cos(u)\n y = sin(u)\n z = v\n u 0 6.283185307179586\n v -1 1 }\n"
    "object ph { polyhedron vertex -6 0 0 vertex -5 0 0 vertex -6 1 0 vertex -6 0 1\n"
    "  face 1 2 3\n face 1 2 4\n face 1 3 4\n face 2 3 4\n}\n";

static void shadows_of_scene(const rl_scene *s, int nrays, long *rays, long *lit)
{
    rl_vec3 lo, hi;
    rl_povgen_extent(s, &lo, &hi);
    rl_vec3 mid = rl_v3_scale(rl_v3_add(lo, hi), 0.5), half = rl_v3_scale(rl_v3_sub(hi, lo), 0.5);
    assert_false(rl_render_transmits(s));
    for (int i = 0; i < nrays; i++, (*rays)++) {
        rl_vec3 q = rl_v3_add(mid, rl_v3(test_range(-1, 1) * half.x, test_range(-1, 1) * half.y,
                                         test_range(-1, 1) * half.z));
        rl_vec3 L = rl_v3_norm(rl_v3(test_range(-1, 1), test_range(-1, 1), test_range(-1, 1)));
        rl_hit on;
        rl_ray to_surface = {q, rl_v3_norm(rl_v3_sub(mid, q))};
        if (i % 2 && rl_render_first_hit(s, to_surface, RL_RENDER_MIN_DEPTH, &on)) {
            /* from a surface, as a render's shadow rays start: some lights
             * grazing it (the render spawns none below n.L = 1e-10) */
            q = on.p;
            rl_vec3 n = rl_v3_dot(on.n, to_surface.v) > 0 ? rl_v3_scale(on.n, -1) : on.n;
            if (rl_v3_dot(n, L) < 0)
                L = rl_v3_scale(L, -1);
            if (i % 6 == 1) /* grazing */
                L = rl_v3_norm(rl_v3_madd(rl_v3_madd(L, n, -rl_v3_dot(L, n)), n, test_log_range(1e-10, 1e-3)));
        }
        /* the light at, just before and just after the first hit, or far */
        rl_hit h;
        rl_ray r = {q, L};
        double dist = test_range(0, 4) * (half.x + half.y + half.z);
        if (rl_render_first_hit(s, r, RL_RENDER_SHADOW_TOL, &h) && test_uniform() < 0.7) {
            static const double off[] = {0, 1e-12, -1e-12, 1e-3, -1e-3, 1, -1};
            dist = h.t + RL_RENDER_SHADOW_TOL + off[(int)(test_uniform() * 7) % 7];
        }
        rl_vec3 f0, f1;
        int c0, c1;
        bool a = ref_shadow(s, q, L, dist, 0.25, &f0, &c0), b = rl_render_shadow(s, q, L, dist, 0.25, &f1, &c1);
        if (a != b || c0 != c1 || memcmp(&f0, &f1, sizeof f0))
            fail_msg("%s: q %.17g %.17g %.17g L %.17g %.17g %.17g dist %.17g: reference %d, any-hit %d", s->file,
                     q.x, q.y, q.z, L.x, L.y, L.z, dist, a, b);
        *lit += a;
    }
}

static void test_shadows_same(void **state)
{
    (void)state;
    test_seed("render shadows");
    const char *files[] = {"scenes/quadrics.rl", "scenes/far-light.rl", "scenes/example-1.7.rl",
                           "scenes/example-1.10.rl", "scenes/example-1.12.rl"};
    long rays = 0, lit = 0;
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        rl_scene *s = NULL;
        rl_diag d = {0};
        assert_int_equal(rl_scene_load(files[i], &s, &d), RL_OK);
        shadows_of_scene(s, 3000, &rays, &lit);
        rl_scene_free(s);
    }
    rl_scene *s = test_scene(every_kind);
    shadows_of_scene(s, 3000, &rays, &lit);
    rl_scene_free(s);
    printf("  %ld shadow rays, %ld lit, the same answers\n", rays, lit);
    assert_true(lit > rays / 10 && lit < rays - rays / 10);
}

/* A kind's behind entry is true only where line_hits has no root at or
 * past tmin: rays from points on the surfaces (as shadow rays start) and
 * from anywhere, at every scale. */
static void test_behind_means_no_root(void **state)
{
    (void)state;
    test_seed("behind");
    rl_scene *s = test_scene(every_kind);
    long asked = 0, behind = 0;
    for (int k = 0; k < s->nobjects; k++) {
        const rl_object *o = &s->objects[k];
        const rl_surface_type *t = rl_surface_type_of(o->kind);
        for (int i = 0; i < 3000; i++, asked++) {
            rl_ray r = {rand_in(8), rl_v3_scale(rl_v3_norm(rand_in(1)), test_log_range(1e-3, 1e3))};
            rl_hit h[RL_MAX_HITS];
            rl_trace_opts to = {.tmin = 0, .first_only = false};
            if (i % 2 && rl_object_line_hits(s, k, r, &to, h, RL_MAX_HITS, NULL) > 0) /* from the surface */
                r = (rl_ray){h[0].p, rl_v3_norm(rand_in(1))};
            double tmin = i % 3 == 0 ? RL_RENDER_SHADOW_TOL : i % 3 == 1 ? 0 : test_range(-1, 3);
            if (!t->behind(o, r, tmin))
                continue;
            behind++;
            rl_solve_opts cfg;
            rl_trace_opts all = {.tmin = tmin, .first_only = false};
            rl_trace_resolve_opts(s, o, &all, &cfg);
            int n = t->line_hits(o, r, &cfg, &all, h, RL_MAX_HITS, NULL);
            for (int j = 0; j < n; j++)
                if (!(h[j].t < tmin))
                    fail_msg("%s: behind, but a root at t %.17g >= tmin %.17g", t->name, h[j].t, tmin);
        }
    }
    printf("  %ld rays, %ld behind, no root at or past tmin\n", asked, behind);
    assert_true(behind > asked / 20);
    rl_scene_free(s);
}

/* Rays at every scale through one object of every kind: the any-hit query
 * says what the first hit says, for tmax at and around the hit. */
static void test_any_hit_scaled(void **state)
{
    (void)state;
    test_seed("any hit scaled");
    rl_scene *s = test_scene(every_kind);
    static const int scales[] = {-200, -40, 0, 40, 200};
    long rays = 0, hits = 0;
    for (int i = 0; i < 4000; i++) {
        rl_vec3 q = rl_v3(test_range(-8, 8), test_range(-4, 4), test_range(-6, 6));
        rl_vec3 aim = rl_v3(test_range(-7, 7), test_range(-3, 2), test_range(-5, 2));
        rl_vec3 v = rl_v3_norm(rl_v3_sub(aim, q));
        int e = scales[i % 5];
        rl_ray r = {q, rl_v3(ldexp(v.x, e), ldexp(v.y, e), ldexp(v.z, e))};
        if (i % 3 == 0) /* far back along the line */
            r.q = rl_v3_madd(q, v, -1e20);
        rl_trace_opts to = {.tmin = 0, .first_only = true};
        rl_hit h;
        bool hit = rl_scene_first_hit(s, r, &to, &h, NULL);
        double t = hit ? h.t : 1;
        double tmaxes[] = {t, nextafter(t, INFINITY), t * (1 - 1e-12), t * (1 + 1e-12), t * 0.5, INFINITY};
        for (int j = 0; j < 6; j++, rays++) {
            bool want = hit && h.t < tmaxes[j], got = rl_scene_any_hit(s, r, &to, tmaxes[j], NULL);
            if (want != got)
                fail_msg("q %.17g %.17g %.17g v %.17g %.17g %.17g tmax %.17g: first hit %d (t %.17g), any hit %d",
                         r.q.x, r.q.y, r.q.z, r.v.x, r.v.y, r.v.z, tmaxes[j], hit, t, got);
            hits += got;
        }
    }
    printf("  %ld queries, %ld hits, the first hit's answers\n", rays, hits);
    assert_true(hits > rays / 10);
    rl_scene_free(s);
}

/* Every closed-form kind of every_kind: line_hits with the resolved
 * settings, with none, and with odd ones, the same hits. */
static void test_closed_forms_read_no_settings(void **state)
{
    (void)state;
    test_seed("closed forms settings");
    rl_scene *s = test_scene(every_kind);
    rl_solve_opts odd = {rl_method_find("march"), 0.5, 1e-3, 3, 4, RL_STOP_ON_DELTA, -1};
    long compared = 0;
    for (int k = 0; k < s->nobjects; k++) {
        const rl_object *o = &s->objects[k];
        const rl_surface_type *t = rl_surface_type_of(o->kind);
        if (t->family != RL_FAMILY_CLOSED)
            continue;
        for (int i = 0; i < 2000; i++) {
            rl_ray r = {rand_in(8), rl_v3_scale(rand_in(1), test_log_range(1e-3, 1e3))};
            rl_trace_opts to = {.tmin = test_uniform() < 0.5 ? 0 : 0.5, .first_only = test_uniform() < 0.5};
            rl_solve_opts resolved, none = {0};
            rl_trace_resolve_opts(s, o, &to, &resolved);
            rl_hit h0[RL_MAX_HITS], h1[RL_MAX_HITS], h2[RL_MAX_HITS];
            memset(h0, 0, sizeof h0), memset(h1, 0, sizeof h1), memset(h2, 0, sizeof h2);
            int n0 = t->line_hits(o, r, &resolved, &to, h0, RL_MAX_HITS, NULL);
            int n1 = t->line_hits(o, r, &none, &to, h1, RL_MAX_HITS, NULL);
            int n2 = t->line_hits(o, r, &odd, &to, h2, RL_MAX_HITS, NULL);
            assert_int_equal(n0, n1);
            assert_int_equal(n0, n2);
            assert_memory_equal(h0, h1, sizeof h0);
            assert_memory_equal(h0, h2, sizeof h0);
            compared += n0;
        }
    }
    printf("  %ld hits of closed forms, the same with any settings\n", compared);
    assert_true(compared > 1000);
    rl_scene_free(s);
}

/* ---- the quadric's roots as they were: double-double only ---- */

#define U (DBL_EPSILON / 2)

static void ref_sorted(double t[2], double a, double b)
{
    t[0] = a < b ? a : b;
    t[1] = a < b ? b : a;
}

static double ref_vAv(const double A[3][3], rl_vec3 u, rl_vec3 v)
{
    double uu[3] = {u.x, u.y, u.z}, vv[3] = {v.x, v.y, v.z}, s = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            s += uu[i] * A[i][j] * vv[j];
    return s;
}

static void ref_line_mags(const rl_quadric *Q, rl_ray r, double *ma, double *mb, double *mc)
{
    double absA[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            absA[i][j] = fabs(Q->A[i][j]);
    rl_vec3 av = rl_v3(fabs(r.v.x), fabs(r.v.y), fabs(r.v.z));
    rl_vec3 aq = rl_v3(fabs(r.q.x), fabs(r.q.y), fabs(r.q.z));
    rl_vec3 ab = rl_v3(fabs(Q->b.x), fabs(Q->b.y), fabs(Q->b.z));
    *ma = ref_vAv(absA, av, av);
    *mb = ref_vAv(absA, av, aq) + rl_v3_dot(ab, av);
    *mc = ref_vAv(absA, aq, aq) + 2 * rl_v3_dot(ab, aq) + fabs(Q->D);
}

typedef struct dd { double hi, lo; } dd;

static dd ref_dd_two_sum(double a, double b)
{
    double s = a + b, bb = s - a;
    dd r = {s, (a - (s - bb)) + (b - bb)};
    return r;
}

static dd ref_dd_norm(double hi, double lo)
{
    double s = hi + lo;
    dd r = {s, lo - (s - hi)};
    return r;
}

static dd ref_dd_add(dd a, dd b)
{
    dd s = ref_dd_two_sum(a.hi, b.hi);
    return ref_dd_norm(s.hi, s.lo + a.lo + b.lo);
}

static dd ref_dd_prod(double a, double b)
{
    double p = a * b;
    dd r = {p, fma(a, b, -p)};
    return r;
}

static dd ref_dd_mul_d(dd a, double b)
{
    dd p = ref_dd_prod(a.hi, b);
    return ref_dd_norm(p.hi, p.lo + a.lo * b);
}

static dd ref_dd_mul(dd a, dd b)
{
    dd p = ref_dd_prod(a.hi, b.hi);
    return ref_dd_norm(p.hi, p.lo + a.hi * b.lo + a.lo * b.hi);
}

static dd ref_dd_neg(dd a)
{
    dd r = {-a.hi, -a.lo};
    return r;
}

static dd ref_dd_div(dd a, dd b)
{
    double q1 = a.hi / b.hi;
    dd r = ref_dd_add(a, ref_dd_neg(ref_dd_mul_d(b, q1)));
    double q2 = r.hi / b.hi;
    return ref_dd_norm(q1, q2);
}

static dd ref_dd_sqrt(dd a)
{
    if (!(a.hi > 0)) {
        dd z = {0, 0};
        return z;
    }
    double s = sqrt(a.hi);
    dd e = ref_dd_add(a, ref_dd_neg(ref_dd_prod(s, s)));
    return ref_dd_norm(s, e.hi / (2 * s));
}

/* u F11 w in double-double. */
static dd ref_dd_form(const double A[3][3], rl_vec3 u, rl_vec3 w)
{
    double uu[3] = {u.x, u.y, u.z}, ww[3] = {w.x, w.y, w.z};
    dd s = {0, 0};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (A[i][j] != 0)
                s = ref_dd_add(s, ref_dd_mul_d(ref_dd_prod(uu[i], A[i][j]), ww[j]));
    return s;
}

static dd ref_dd_dot(rl_vec3 a, rl_vec3 b)
{
    return ref_dd_add(ref_dd_add(ref_dd_prod(a.x, b.x), ref_dd_prod(a.y, b.y)), ref_dd_prod(a.z, b.z));
}


static int ref_quadric_roots(const rl_quadric *Q, rl_ray r, double t[2], double err[2], bool *tangent)
{
    assert(Q && t && err && tangent);
    if (tangent)
        *tangent = false;
    double ma, mb, mc;
    ref_line_mags(Q, r, &ma, &mb, &mc);
    if (!isfinite(ma) || !isfinite(mb) || !isfinite(mc))
        return 0;
    dd a = ref_dd_form(Q->A, r.v, r.v);
    dd b = ref_dd_add(ref_dd_form(Q->A, r.v, r.q), ref_dd_dot(Q->b, r.v));
    dd minus_D = {-Q->D, 0};
    dd c = ref_dd_add(ref_dd_add(ref_dd_form(Q->A, r.q, r.q), ref_dd_mul_d(ref_dd_dot(Q->b, r.q), 2)), minus_D);
    /* Error of each coefficient: ~16 double-double operations on terms of
     * the magnitudes m*; g2 covers them with a wide margin. */
    const double g2 = 64 * U * U;
    double ea = g2 * ma, eb = g2 * mb, ec = g2 * mc;
    if (fabs(a.hi) <= ea && fabs(b.hi) <= eb && fabs(c.hi) <= ec)
        return 0; /* the line lies in the surface: no isolated crossing */
    if (fabs(a.hi) <= ea) {
        /* Linear: 2 b t + c = 0 (a ray along a cylinder's axis, parallel to
         * a cone's generator, along a paraboloid's axis). */
        if (fabs(b.hi) <= eb)
            return 0;
        dd tt = ref_dd_div(ref_dd_neg(c), ref_dd_mul_d(b, 2));
        t[0] = tt.hi;
        err[0] = (ec + 2 * eb * fabs(t[0])) / fabs(2 * b.hi) + U * fabs(t[0]);
        return isfinite(t[0]) ? 1 : 0;
    }
    dd d = ref_dd_add(ref_dd_mul(b, b), ref_dd_neg(ref_dd_mul(a, c)));
    double ed = 2 * fabs(b.hi) * eb + fabs(a.hi) * ec + fabs(c.hi) * ea + 8 * U * U * (b.hi * b.hi + fabs(a.hi * c.hi));
    if (d.hi < 0 && -d.hi > ed)
        return 0;
    if (d.hi <= ed) {
        /* Tangent within (double-double) rounding: one double root, a hit. */
        dd tt = ref_dd_div(ref_dd_neg(b), a);
        t[0] = tt.hi;
        err[0] = sqrt((d.hi > 0 ? d.hi : 0) + ed) / fabs(a.hi) + U * fabs(t[0]);
        if (tangent)
            *tangent = true;
        return 1;
    }
    dd sd = ref_dd_sqrt(d);
    dd q = ref_dd_neg(b.hi >= 0 ? ref_dd_add(b, sd) : ref_dd_add(b, ref_dd_neg(sd)));
    ref_sorted(t, ref_dd_div(q, a).hi, ref_dd_div(c, q).hi);
    /* First order in the coefficient errors, plus the rounding to double. */
    for (int i = 0; i < 2; i++)
        err[i] = (ec + 2 * eb * fabs(t[i]) + ea * t[i] * t[i]) / (2 * sd.hi) + U * fabs(t[i]);
    return 2;
}

static rl_quadric random_quadric(int kind, double sc)
{
    rl_vec3 c = rl_v3_scale(rand_in(1), sc), ax = rl_v3_norm(rand_in(1));
    double r = sc * test_range(0.3, 2);
    switch (kind) {
    case 0: return rl_quadric_sphere(c, r);
    case 1: return rl_quadric_ellipsoid(c, rl_v3(r, sc * test_range(0.3, 2), sc * test_range(0.3, 2)));
    case 2: return rl_quadric_cylinder(c, ax, r);
    case 3: return rl_quadric_cone(c, ax, test_range(0.2, 1.2));
    case 4: return rl_quadric_paraboloid(c, ax, sc * test_range(0.3, 3));
    case 5: return rl_quadric_hyperboloid(c, ax, r, test_range(0.3, 2), 1 + (test_uniform() < 0.5));
    case 6: { /* axis-aligned, then turned and moved */
        rl_quadric q = rl_quadric_ellipsoid(rl_v3(0, 0, 0), rl_v3(r, 2 * r, 0.5 * r));
        q = rl_quadric_rotate(&q, rl_v3(test_range(0, 90), test_range(0, 90), test_range(0, 90)));
        return rl_quadric_translate(&q, c);
    }
    default: {
        double k[10];
        for (int i = 0; i < 10; i++)
            k[i] = test_range(-1, 1) * (i < 6 ? 1 : i < 9 ? sc : sc * sc);
        return rl_quadric_from_coeffs(k);
    }
    }
}

/* A line off tangency by eps of the size at a point where some ray meets
 * Q (else any line through the region). */
static rl_ray near_tangent(const rl_quadric *Q, double sc, double eps)
{
    rl_ray probe = {rl_v3_scale(rand_in(4), sc), rl_v3_norm(rand_in(1))};
    double t[2], err[2];
    bool tg;
    int tries = 0;
    while (ref_quadric_roots(Q, probe, t, err, &tg) == 0 && ++tries < 40)
        probe = (rl_ray){rl_v3_scale(rand_in(4), sc), rl_v3_norm(rl_v3_sub(rl_v3_scale(rand_in(1), sc), probe.q))};
    if (tries == 40)
        return probe;
    rl_vec3 p = rl_v3_madd(probe.q, probe.v, t[0]), g = rl_v3_norm(rl_quadric_grad(Q, p));
    rl_vec3 d = rand_in(1);
    d = rl_v3_norm(rl_v3_madd(d, g, -rl_v3_dot(d, g)));
    rl_vec3 at = rl_v3_madd(p, g, eps * sc);
    rl_ray r = {rl_v3_madd(at, d, -sc * test_range(1, 5)), rl_v3_scale(d, test_log_range(0.1, 10))};
    return r;
}

static void test_quadric_roots_same(void **state)
{
    (void)state;
    test_seed("quadric roots");
    static const double eps[] = {1e-3, -1e-3, 1e-8, -1e-8, 1e-12, -1e-12, 1e-15, -1e-15, 0};
    long rays = 0, none = 0, tangent = 0;
    for (int i = 0; i < 60000; i++, rays++) {
        double sc = i % 3 == 0 ? 1e-6 : i % 3 == 1 ? 1 : 1e6;
        rl_quadric Q = random_quadric(i % 8, sc);
        rl_ray r = near_tangent(&Q, sc, eps[(i / 8) % 9]);
        double t0[2] = {0, 0}, e0[2] = {0, 0}, t1[2] = {0, 0}, e1[2] = {0, 0};
        bool g0 = false, g1 = false;
        int n0 = ref_quadric_roots(&Q, r, t0, e0, &g0), n1 = rl_quadric_roots(&Q, r, t1, e1, &g1);
        if (n0 != n1 || g0 != g1 || memcmp(t0, t1, sizeof t0) || memcmp(e0, e1, sizeof e0))
            fail_msg("form %d q %.17g %.17g %.17g v %.17g %.17g %.17g: reference %d roots, now %d", i % 8, r.q.x,
                     r.q.y, r.q.z, r.v.x, r.v.y, r.v.z, n0, n1);
        none += n0 == 0;
        tangent += g0;
    }
    printf("  %ld lines, %ld without a root, %ld tangent, the same roots and bounds\n", rays, none, tangent);
    assert_true(none > rays / 10 && none < rays - rays / 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_marks_same),
        cmocka_unit_test(test_pixel_marks_same),
        cmocka_unit_test(test_pixel_objects_same),
        cmocka_unit_test(test_boxes_same),
        cmocka_unit_test(test_object_changed),
        cmocka_unit_test(test_shadows_same),
        cmocka_unit_test(test_behind_means_no_root),
        cmocka_unit_test(test_any_hit_scaled),
        cmocka_unit_test(test_closed_forms_read_no_settings),
        cmocka_unit_test(test_quadric_roots_same),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
