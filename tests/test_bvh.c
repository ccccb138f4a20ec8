/* test_bvh.c: the tracer's object hierarchy (solver/trace/trace_bvh.c)
 * against the plain loop over every object it replaces, bit for bit.
 *
 * The plain loop is the tracer's own, asked through the public switch:
 * a query with `accel off` (opts->solve.accel = -1) never uses the tree.
 * Objects whose own solver reads `accel` (the implicit kind) carry
 * `accel off` themselves, so both queries solve them the same way and only
 * the scene-level path differs.
 *
 * Seeded random scenes of 1 .. 2000 spheres, ellipsoids, planes and mixed
 * kinds (bounded cylinders, bounded planes, polygons, implicit spheres and
 * poles of 1/x, whose undecided spans the spans query must report alike),
 * with exact duplicates (equal t from two objects: the tie rule), nested
 * and touching spheres; rays aimed from outside, grazing a sphere (pushed
 * off by 0 .. 1e-9), from inside, from a point on a surface (tmin 0 and a
 * shadow's small tmin), with direction lengths 1e-3 .. 1e3 and some by
 * 2^+-40 (the tracer's rescaling).  Per ray: rl_scene_first_hit (every
 * field of the hit, by its bytes), rl_scene_first_hit_spans (the hit, the
 * spans, the undecided count), rl_scene_first_hit_in over a random subset,
 * rl_scene_any_hit with tmax around the first hit's t, rl_scene_all_hits_spans
 * (also against the valid roots of rl_scene_line_roots, which asks every
 * object without a box test).  A failure prints
 * the seed, scene and ray.  Poles of 1/x among spheres on a line: the
 * spans query gives the loop's spans whenever one is undecided.  And: the
 * tree is built exactly when there are
 * more than RL_TRACE_BVH_MIN boxed objects and `accel` is not off, and an
 * edited scene is traced where its objects now are after rl_scene_changed.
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

#include "rl_trace.h"
#include "trace_box.h"
#include "trace_bvh.h"
#include "util.h"

enum { K_SPHERES, K_ELLIPSOIDS, K_PLANES, K_MIXED };

typedef struct text {
    char *s;
    size_t n, cap;
} text;

static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int m = vsnprintf(t->s + t->n, t->cap - t->n, fmt, ap);
        va_end(ap);
        if ((size_t)m < t->cap - t->n) {
            t->n += (size_t)m;
            return;
        }
        t->cap = t->cap * 2 + (size_t)m + 64;
        t->s = realloc(t->s, t->cap);
        assert_non_null(t->s);
    }
}

/* One object of the kind family, centres in a cube of side about
 * n^(1/3) * 2 so that the density stays alike at every n. */
static void put_object(text *t, int kind, int k, double side, int *nimplicit)
{
    double x = test_range(-side, side), y = test_range(-side, side), z = test_range(-side, side);
    double r = test_range(0.05, 1.0);
    int pick = kind == K_MIXED ? (int)(test_uniform() * 8) : kind;
    if (pick == 7 && *nimplicit >= 4)
        pick = 0; /* numeric: a few only, they are slow */
    put(t, "object o%d {\n", k);
    switch (pick) {
    case 0: case 4:
        put(t, "  sphere center %.17g %.17g %.17g radius %.17g\n", x, y, z, r);
        break;
    case 1:
        put(t, "  ellipsoid center %.17g %.17g %.17g radii %.17g %.17g %.17g\n", x, y, z, r,
            test_range(0.05, 1.5), test_range(0.05, 1.5));
        break;
    case 2:
        put(t, "  plane point %.17g %.17g %.17g normal %.17g %.17g %.17g\n", x, y, z, test_range(-1, 1),
            test_range(-1, 1), test_range(0.1, 1));
        break;
    case 3:
        put(t, "  plane point %g %g %g normal 0 1 0\n  box %.17g %.17g %.17g %.17g %.17g %.17g\n", x, y, z,
            x - r, y - 1, z - r, x + r, y + 1, z + r);
        break;
    case 5:
        put(t, "  cylinder center %.17g %.17g %.17g axis 0 1 0 radius %.17g\n  box %.17g %.17g %.17g %.17g %.17g %.17g\n",
            x, y, z, r, x - r, y - 2 * r, z - r, x + r, y + 2 * r, z + r);
        break;
    case 6:
        put(t, "  polygon\n  vertex %.17g %.17g %.17g\n  vertex %.17g %.17g %.17g\n  vertex %.17g %.17g %.17g\n", x, y,
            z, x + r, y, z, x, y + r, z + 0.3 * r);
        break;
    default:
        if (++*nimplicit % 2 == 0) { /* a pole: undecided spans, the loop's fallback */
            put(t, "  implicit 1/(x - %.17g)\n  box %.17g %.17g %.17g %.17g %.17g %.17g\n  accel off\n", x, x - r,
                y - r, z - r, x + r, y + r, z + r);
            break;
        }
        put(t, "  implicit (x - %.17g)^2 + (y - %.17g)^2 + (z - %.17g)^2 - %.17g\n  box %.17g %.17g %.17g %.17g %.17g %.17g\n  accel off\n",
            x, y, z, r * r, x - 1.1 * r, y - 1.1 * r, z - 1.1 * r, x + 1.1 * r, y + 1.1 * r, z + 1.1 * r);
        break;
    }
    put(t, "}\n");
}

/* n objects; about one in ten a copy of the one before (a tie in t), one
 * in ten a sphere inside or touching the one before (rays from inside). */
static rl_scene *make_scene(int kind, int n)
{
    text t = {0};
    put(&t, "# test_bvh\n");
    double side = 2 * cbrt((double)n);
    int nimplicit = 0;
    size_t prev = 0;
    for (int k = 0; k < n; k++) {
        size_t here = t.n;
        double u = test_uniform();
        if (k > 0 && u < 0.1) {
            /* the previous object again, under its own name */
            const char *body = strchr(t.s + prev, '\n');
            put(&t, "object o%d {%.*s", k, (int)(here - (size_t)(body - t.s)), body);
        } else {
            put_object(&t, kind, k, side, &nimplicit);
        }
        prev = here;
    }
    rl_scene *s = test_scene(t.s);
    free(t.s);
    return s;
}

/* A point on object k's surface, or near it: its box's centre pushed out
 * along a random unit direction by half the box (a sphere: on it). */
static rl_vec3 unit_random(void)
{
    for (;;) {
        rl_vec3 d = rl_v3(test_range(-1, 1), test_range(-1, 1), test_range(-1, 1));
        double l = rl_v3_len(d);
        if (l > 0.1 && l <= 1)
            return rl_v3_scale(d, 1 / l);
    }
}

typedef struct ray_case {
    rl_ray r;
    double tmin;
} ray_case;

static ray_case make_ray(const rl_scene *s, double side)
{
    ray_case c = {{rl_v3(0, 0, 0), rl_v3(0, 0, 1)}, 0};
    const rl_object *o = &s->objects[(int)(test_uniform() * s->nobjects)];
    rl_vec3 lo, hi, ctr = rl_v3(0, 0, 0);
    double rad = 1;
    if (rl_trace_skip_box(o, &lo, &hi)) {
        ctr = rl_v3_scale(rl_v3_add(lo, hi), 0.5);
        rad = 0.5 * rl_v3_len(rl_v3_sub(hi, lo)) / sqrt(3);
    }
    if (o->kind == RL_SURF_QUADRIC && o->quadric.form == RL_QUAD_SPHERE)
        ctr = o->quadric.center, rad = o->quadric.radius;
    rl_vec3 d = unit_random();
    int how = (int)(test_uniform() * 5);
    if (how == 0) { /* aimed from outside at the object */
        rl_vec3 aim = rl_v3_madd(ctr, unit_random(), rad * test_range(0, 1.2));
        c.r.q = rl_v3_madd(aim, d, -test_range(1, 3 * side));
        c.r.v = rl_v3_sub(aim, c.r.q);
    } else if (how == 1) { /* grazing: tangent to the sphere, pushed off by 0 .. 1e-9 */
        rl_vec3 u = rl_v3_norm(rl_v3_cross(d, unit_random()));
        rl_vec3 p = rl_v3_madd(ctr, u, rad * (1 + (test_uniform() < 0.3 ? 0 : test_range(-1e-9, 1e-9))));
        c.r.q = rl_v3_madd(p, d, -test_range(0.5, 2 * side));
        c.r.v = d;
    } else if (how == 2) { /* from inside */
        c.r.q = rl_v3_madd(ctr, unit_random(), rad * test_range(0, 0.9));
        c.r.v = d;
    } else if (how == 3) { /* from the surface, as a shadow or reflected ray */
        c.r.q = rl_v3_madd(ctr, unit_random(), rad);
        c.r.v = d;
        c.tmin = test_uniform() < 0.5 ? 0 : 1e-9;
    } else { /* any line through the scene */
        c.r.q = rl_v3(test_range(-2 * side, 2 * side), test_range(-2 * side, 2 * side), test_range(-2 * side, 2 * side));
        c.r.v = d;
    }
    double scale = test_uniform() < 0.1 ? (test_uniform() < 0.5 ? 0x1p40 : 0x1p-40) : test_log_range(1e-3, 1e3);
    c.r.v = rl_v3_scale(c.r.v, scale / fmax(rl_v3_len(c.r.v), 1e-300));
    return c;
}

static bool same_bytes(const void *a, const void *b, size_t n)
{
    return memcmp(a, b, n) == 0;
}

static uint64_t seed0;
static long spans_seen; /* rays with an undecided span, in a scene with a tree */

static void fail_at(const char *what, int kind, int n, int scene, int ray, const ray_case *c)
{
    fail_msg("%s differs: seed %llu, scene %d (kind %d, %d objects), ray %d: q %a %a %a v %a %a %a tmin %a", what,
             (unsigned long long)seed0, scene, kind, n, ray, c->r.q.x, c->r.q.y, c->r.q.z, c->r.v.x, c->r.v.y,
             c->r.v.z, c->tmin);
}

#define ALL_MAX 4096
static rl_hit all_a[ALL_MAX], all_b[ALL_MAX], roots[ALL_MAX];

/* The every-hit query: the tree's answer is the loop's, byte for byte, and
 * the loop's (which passes by objects whose box the line meets only before
 * tmin) holds exactly the valid roots of every object, asked without any
 * box test (rl_scene_line_roots). */
static void compare_all(const rl_scene *s, const ray_case *c, int kind, int scene, int ray)
{
    rl_trace_opts tree = {.tmin = c->tmin}, loop = tree;
    loop.solve.accel = -1;
    rl_spans sa, sb;
    memset(all_a, 0x5a, sizeof all_a), memset(all_b, 0x5a, sizeof all_b);
    memset(&sa, 0x5a, sizeof sa), memset(&sb, 0x5a, sizeof sb);
    int na = rl_scene_all_hits_spans(s, c->r, &tree, all_a, ALL_MAX, &sa, NULL);
    int nb = rl_scene_all_hits_spans(s, c->r, &loop, all_b, ALL_MAX, &sb, NULL);
    if (na != nb || !same_bytes(all_a, all_b, (size_t)na * sizeof all_a[0]) || sa.n != sb.n ||
        !same_bytes(sa.s, sb.s, (size_t)sa.n * sizeof sa.s[0]))
        fail_at("all hits", kind, s->nobjects, scene, ray, c);
    int nr = rl_scene_line_roots(s, c->r, &tree, roots, ALL_MAX, NULL), valid = 0;
    for (int i = 0; i < nr; i++) {
        if (!rl_hit_valid(&roots[i]))
            continue;
        valid++;
        bool in = false;
        for (int j = 0; j < nb && !in; j++)
            in = same_bytes(&roots[i], &all_b[j], sizeof roots[i]);
        if (!in)
            fail_at("all hits against every root", kind, s->nobjects, scene, ray, c);
    }
    if (nr < ALL_MAX && valid != nb)
        fail_at("all hits against every root (count)", kind, s->nobjects, scene, ray, c);
}

/* Every query on one ray, the tree's answer against the loop's. */
static void compare_ray(const rl_scene *s, const ray_case *c, unsigned char *set, int kind, int scene, int ray)
{
    rl_trace_opts tree = {.tmin = c->tmin, .first_only = true}, loop = tree;
    loop.solve.accel = -1;
    rl_hit a, b;
    memset(&a, 0x5a, sizeof a), memset(&b, 0x5a, sizeof b);
    bool fa = rl_scene_first_hit(s, c->r, &tree, &a, NULL), fb = rl_scene_first_hit(s, c->r, &loop, &b, NULL);
    if (fa != fb || !same_bytes(&a, &b, sizeof a))
        fail_at("first hit", kind, s->nobjects, scene, ray, c);
    rl_spans sa, sb;
    rl_trace_stats ta = {0}, tb = {0};
    memset(&sa, 0x5a, sizeof sa), memset(&sb, 0x5a, sizeof sb);
    fa = rl_scene_first_hit_spans(s, c->r, &tree, &a, &sa, &ta);
    fb = rl_scene_first_hit_spans(s, c->r, &loop, &b, &sb, &tb);
    if (fa != fb || !same_bytes(&a, &b, sizeof a) || sa.n != sb.n ||
        !same_bytes(sa.s, sb.s, (size_t)sa.n * sizeof sa.s[0]) || ta.undecided != tb.undecided)
        fail_at("first hit with spans", kind, s->nobjects, scene, ray, c);
    spans_seen += sa.n > 0 && rl_scene_bvh_on(s, NULL);
    for (int k = 0; k < s->nobjects; k++)
        set[k] = test_uniform() < 0.7;
    memset(&a, 0x5a, sizeof a), memset(&b, 0x5a, sizeof b);
    fa = rl_scene_first_hit_in(s, c->r, &tree, set, &a, NULL);
    fb = rl_scene_first_hit_in(s, c->r, &loop, set, &b, NULL);
    if (fa != fb || !same_bytes(&a, &b, sizeof a))
        fail_at("first hit in a set", kind, s->nobjects, scene, ray, c);
    double tmaxes[5] = {INFINITY, 1, 0, 0, 0};
    if (fa) {
        tmaxes[2] = a.t, tmaxes[3] = nextafter(a.t, INFINITY), tmaxes[4] = a.t * test_range(0.5, 2);
    }
    for (int i = 0; i < 5; i++)
        if (rl_scene_any_hit(s, c->r, &tree, tmaxes[i], NULL) != rl_scene_any_hit(s, c->r, &loop, tmaxes[i], NULL))
            fail_at("any hit", kind, s->nobjects, scene, ray, c);
    compare_all(s, c, kind, scene, ray);
}

static int boxed(const rl_scene *s)
{
    int m = 0;
    rl_vec3 lo, hi;
    for (int k = 0; k < s->nobjects; k++)
        m += rl_trace_skip_box(&s->objects[k], &lo, &hi);
    return m;
}

static void test_bvh_same(void **state)
{
    (void)state;
    seed0 = test_seed("bvh against the loop");
    static const int sizes[] = {1, 2, 8, 9, 10, 17, 64, 200, 700, 2000};
    int scene = 0;
    long rays = 0, hits = 0, trees = 0;
    for (int kind = K_SPHERES; kind <= K_MIXED; kind++)
        for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++, scene++) {
            int n = sizes[si];
            rl_scene *s = make_scene(kind, n);
            unsigned char *set = malloc((size_t)n);
            assert_non_null(set);
            int nray = n >= 700 ? 150 : 300;
            for (int i = 0; i < nray; i++, rays++) {
                ray_case c = make_ray(s, 2 * cbrt((double)n));
                compare_ray(s, &c, set, kind, scene, i);
                rl_hit h;
                rl_trace_opts o = {.tmin = c.tmin, .first_only = true};
                hits += rl_scene_first_hit(s, c.r, &o, &h, NULL);
            }
            rl_trace_opts on = {0};
            bool tree = rl_trace_bvh_of(s, &on) != NULL;
            trees += tree;
            assert_true(tree == (boxed(s) > RL_TRACE_BVH_MIN));
            rl_trace_opts off = {0};
            off.solve.accel = -1;
            assert_null(rl_trace_bvh_of(s, &off));
            free(set);
            rl_scene_free(s);
        }
    printf("  %d scenes (%ld with a tree), %ld rays, %ld first hits, %ld with undecided spans: the same bits\n", scene,
           trees, rays, hits, spans_seen);
    assert_true(trees >= 15 && hits > rays / 4 && hits < rays);
}

/* Poles of 1/x among spheres along a line: the spans query with the tree
 * hands such rays back to the loop, so the spans (their order too) and
 * the undecided count are the loop's; rays across the line as well. */
static void test_bvh_undecided(void **state)
{
    (void)state;
    text t = {0};
    for (int k = 0; k < 24; k++) {
        if (k % 3 == 1)
            put(&t, "object p%d {\n implicit 1/(x - %d)\n box %g -1 -1 %g 1 1\n accel off\n}\n", k, 2 * k, 2 * k - 0.5,
                2 * k + 0.5);
        else
            put(&t, "object s%d { sphere center %d 0 0 radius 0.4 }\n", k, 2 * k);
    }
    rl_scene *s = test_scene(t.s);
    free(t.s);
    assert_true(rl_scene_bvh_on(s, NULL));
    int with_spans = 0;
    for (int i = 0; i < 400; i++) {
        ray_case c = {{rl_v3(-3 + 0.13 * i, 0.01 * (i % 7), 0.003 * (i % 5)), rl_v3(1, 0, 0)}, 0};
        if (i % 4 == 1)
            c.r.v = rl_v3(-1, 0.001 * (i % 3), 0);
        if (i % 4 == 2) /* across the line, through a pole or a sphere */
            c.r.q = rl_v3(0.5 * i / 4.0, 3, 0.1), c.r.v = rl_v3(0, -1, 0);
        unsigned char set[24];
        compare_ray(s, &c, set, -1, -1, i);
        rl_spans sp;
        rl_hit h;
        rl_trace_opts o = {.first_only = true};
        rl_scene_first_hit_spans(s, c.r, &o, &h, &sp, NULL);
        with_spans += sp.n > 0;
    }
    printf("  400 rays, %d with undecided spans: the same spans\n", with_spans);
    assert_true(with_spans > 20);
    rl_scene_free(s);
}

/* `solver { accel off }` turns the tree off for the whole scene. */
static void test_bvh_scene_switch(void **state)
{
    (void)state;
    text t = {0};
    for (int k = 0; k < 20; k++)
        put(&t, "object s%d { sphere center %d 0 0 radius 0.4 }\n", k, k);
    rl_scene *on = test_scene(t.s);
    put(&t, "solver { accel off }\n");
    rl_scene *off = test_scene(t.s);
    free(t.s);
    rl_trace_opts o = {0};
    assert_non_null(rl_trace_bvh_of(on, &o));
    assert_null(rl_trace_bvh_of(off, &o));
    o.solve.accel = 1; /* the command line over the scene */
    assert_non_null(rl_trace_bvh_of(off, &o));
    rl_scene_free(on);
    rl_scene_free(off);
}

/* The tree is kept from the first query; objects edited afterwards are
 * traced where they now are once rl_scene_changed drops it. */
static void test_bvh_scene_changed(void **state)
{
    (void)state;
    text t = {0};
    for (int k = 0; k < 20; k++)
        put(&t, "object s%d { sphere center %d 0 0 radius 0.4 }\n", k, 3 * k);
    rl_scene *s = test_scene(t.s);
    free(t.s);
    rl_trace_opts to = {.tmin = 0, .first_only = true};
    rl_hit h;
    rl_ray r = {rl_v3(30, 0, 10), rl_v3(0, 0, -1)};
    assert_true(rl_scene_first_hit(s, r, &to, &h, NULL));
    assert_true(h.obj == 10 && fabs(h.t - 9.6) < 1e-12);
    for (int k = 0; k < s->nobjects; k++) {
        rl_object *o = &s->objects[k];
        o->quadric.center = rl_v3(3 * k, 5, 0);
        o->quadric.Q = rl_quadric_sphere(o->quadric.center, 0.4);
    }
    rl_scene_changed(s);
    assert_false(rl_scene_first_hit(s, r, &to, &h, NULL));
    assert_false(rl_scene_any_hit(s, r, &to, INFINITY, NULL));
    rl_ray moved = {rl_v3(30, 5, 10), rl_v3(0, 0, -1)};
    assert_true(rl_scene_first_hit(s, moved, &to, &h, NULL));
    assert_true(h.obj == 10 && fabs(h.t - 9.6) < 1e-12);
    rl_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bvh_same),
        cmocka_unit_test(test_bvh_undecided),
        cmocka_unit_test(test_bvh_scene_switch),
        cmocka_unit_test(test_bvh_scene_changed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
