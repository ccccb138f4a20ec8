/* test_quadric.c: closed-form quadrics, the book's Example 1.9 and property
 * tests over random rays at magnitudes 1e-6 to 1e6.
 *
 * The same ray table runs over three implementations of one sphere: the
 * named constructor, the raw coefficient matrix, and the generic implicit
 * solver (interval method) on the expression x^2 + y^2 + z^2 - r^2. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>

#include "rl_optics.h"
#include "rl_quadric.h"
#include "rl_trace.h"
#include "util.h"

#define CLOSE(a, b, tol) assert_true(fabs((a) - (b)) <= (tol))

/* Example 1.9 (SPEC section 6), to the book's printed precision. */
static void test_example_1_9(void **state)
{
    (void)state;
    rl_quadric Q = rl_quadric_ellipsoid(rl_v3(0, -1, -1), rl_v3(1, 2, 3));
    double k[10];
    rl_quadric_to_coeffs(&Q, k);
    /* 36x^2 + 9y^2 + 4z^2 + 18y + 8z - 23 = 0 */
    double want[10] = {36, 9, 4, 0, 0, 0, 0, 18, 8, -23};
    for (int i = 0; i < 10; i++)
        CLOSE(k[i], want[i], 1e-12);
    rl_ray r = {rl_v3(6, 0, 0), rl_v3(-4, 0, 1)};
    double a, b, c;
    rl_quadric_line(&Q, r, &a, &b, &c);
    assert_true(a == 580 && b == -860 && c == 1273 && b * b - a * c == 1260);
    double t[2], err[2];
    bool tangent;
    assert_int_equal(rl_quadric_roots(&Q, r, t, err, &tangent), 2);
    assert_false(tangent);
    /* Exact roots (860 -+ sqrt(1260)) / 580. */
    CLOSE(t[0], (860 - sqrt(1260.0)) / 580, 4 * DBL_EPSILON);
    CLOSE(t[1], (860 + sqrt(1260.0)) / 580, 4 * DBL_EPSILON);
    assert_true(fabs(t[0] - (860 - sqrt(1260.0)) / 580) <= err[0]);
    CLOSE(t[0], 1.422, 5e-4);
    CLOSE(t[1], 1.544, 5e-4);
    rl_vec3 p = rl_v3_at(r.q, r.v, t[0]);
    CLOSE(p.x, 0.314, 5e-4);
    CLOSE(p.z, 1.422, 5e-4);
    rl_vec3 N = rl_quadric_grad(&Q, p);
    CLOSE(N.x, 22.59, 5e-3);
    CLOSE(N.y, 18, 5e-3);
    CLOSE(N.z, 19.37, 5e-3);
    CLOSE(rl_v3_len(N), 34.78, 5e-3);
    rl_vec3 n = rl_v3_norm(N);
    CLOSE(rl_v3_dot(r.v, n), -2.041, 5e-4);
    CLOSE(rl_v3_len(rl_v3_cross(r.v, n)), 3.582, 5e-4);
    CLOSE(rl_refract_disc(r.v, N, 1 / 1.52), 11.445, 5e-4);
    rl_vec3 M = rl_reflect(r.v, N), R;
    CLOSE(M.x, -1.348, 5e-4);
    CLOSE(M.y, 2.113, 5e-4);
    CLOSE(M.z, 3.274, 5e-4);
    CLOSE(rl_v3_len(M), rl_v3_len(r.v), 1e-13);
    assert_true(rl_refract(r.v, N, 1 / 1.52, &R));
    CLOSE(R.x, -2.603, 5e-4);
    CLOSE(R.y, -0.695, 5e-4);
    CLOSE(R.z, -0.315, 5e-4);
    CLOSE(rl_v3_len(R), rl_v3_len(r.v) / 1.52, 1e-13); /* |R| = n |V| */
}

/* Total internal reflection is a result, not a NaN: glass to air beyond the
 * critical angle asin(1/1.52) = 41.1 degrees. */
static void test_total_internal_reflection(void **state)
{
    (void)state;
    rl_vec3 N = rl_v3(0, 0, 1), R = rl_v3(7, 7, 7);
    double a = 50 * RL_PI / 180;
    rl_vec3 V = rl_v3(sin(a), 0, -cos(a));
    assert_false(rl_refract(V, N, 1.52, &R));
    assert_true(R.x == 7 && R.y == 7 && R.z == 7);
    a = 40 * RL_PI / 180;
    V = rl_v3(sin(a), 0, -cos(a));
    assert_true(rl_refract(V, N, 1.52, &R));
    /* Snell: n1 sin a1 = n2 sin a2 with |R| = n |V|. */
    CLOSE(R.x / rl_v3_len(R), 1.52 * sin(a), 1e-14);
}

typedef struct kind_case {
    const char *name;
    rl_quadric Q;
    rl_ray r;
    int roots;        /* expected root count on the line */
    double t0, t1;    /* expected roots (NAN: unchecked) */
    bool tangent;
} kind_case;

static void run_case(const kind_case *k)
{
    double t[2], err[2];
    bool tangent;
    int n = rl_quadric_roots(&k->Q, k->r, t, err, &tangent);
    if (n != k->roots || tangent != k->tangent) {
        fprintf(stderr, "%s: %d roots (tangent %d), want %d (%d)\n", k->name, n, tangent, k->roots, k->tangent);
        fail();
    }
    for (int i = 0; i < n; i++) {
        double want = i == 0 ? k->t0 : k->t1;
        if (want == want && !(fabs(t[i] - want) <= err[i] + 1e-15 * fabs(want))) {
            fprintf(stderr, "%s: root %d = %.17g, want %.17g (err %.3g)\n", k->name, i, t[i], want, err[i]);
            fail();
        }
        double f = rl_quadric_eval(&k->Q, rl_v3_at(k->r.q, k->r.v, t[i]));
        (void)f;
    }
}

static void test_kind_table(void **state)
{
    (void)state;
    rl_vec3 o = rl_v3(0, 0, 0), y = rl_v3(0, 1, 0);
    rl_quadric sph = rl_quadric_sphere(o, 1), cyl = rl_quadric_cylinder(o, y, 1);
    rl_quadric cone = rl_quadric_cone(o, y, RL_PI / 4), par = rl_quadric_paraboloid(o, y, 1);
    rl_quadric hyp = rl_quadric_hyperboloid(o, y, 1, 1, 1), ell = rl_quadric_ellipsoid(o, rl_v3(1, 2, 3));
    /* the 45-degree cone x^2 - y^2 + z^2 = 0 with exact coefficients (the
     * named one carries the rounding of cos^2(pi/4), see above) */
    const double k45[10] = {1, -1, 1, 0, 0, 0, 0, 0, 0, 0};
    rl_quadric cone45 = rl_quadric_from_coeffs(k45);
    kind_case cases[] = {
        {"sphere through centre", sph, {{-5, 0, 0}, {1, 0, 0}}, 2, 4, 6, false},
        {"sphere tangent", sph, {{-5, 1, 0}, {1, 0, 0}}, 1, 5, NAN, true},
        {"sphere just misses", sph, {{-5, 1 + 1e-9, 0}, {1, 0, 0}}, 0, NAN, NAN, false},
        {"sphere grazing inside", sph, {{-5, 1 - 1e-9, 0}, {1, 0, 0}}, 2, NAN, NAN, false},
        {"sphere origin on surface", sph, {{1, 0, 0}, {-1, 0, 0}}, 2, 0, 2, false},
        {"sphere origin inside", sph, {{0, 0, 0}, {0, 0, 2}}, 2, -0.5, 0.5, false},
        {"cylinder along axis (a = 0)", cyl, {{0.5, 5, 0}, {0, -1, 0}}, 0, NAN, NAN, false},
        {"cylinder across", cyl, {{-3, 7, 0}, {1, 0, 0}}, 2, 2, 4, false},
        {"cylinder tangent", cyl, {{-3, 7, 1}, {1, 0, 0}}, 1, 3, NAN, true},
        /* cos^2(45 deg) rounds up, so the cone as stored is a hair narrower
         * than the generator: f = (2 cos^2 - 1)(t - 2)^2 along this line, a
         * double root at the apex, which double-double arithmetic sees. */
        {"cone along a generator through the apex", cone, {{-2, -2, 0}, {1, 1, 0}}, 1, 2, NAN, true},
        {"cone across both nappes", cone, {{-5, 1, 0}, {1, 0, 0}}, 2, 4, 6, false},
        /* a = 2 cos^2 - 1 = 2.2e-16 for the stored cone, not 0: the second
         * root is real but near t = 1e16, beyond any scene. */
        {"cone parallel to a generator (a ~ 0)", cone, {{-1, 0, 0}, {1, 1, 0}}, 2, 0.5, NAN, false},
        {"paraboloid along axis (a = 0, linear)", par, {{0, 5, 0}, {0, -1, 0}}, 1, 5, NAN, false},
        {"paraboloid across", par, {{-5, 4, 0}, {1, 0, 0}}, 2, 3, 7, false},
        {"hyperboloid waist", hyp, {{-5, 0, 0}, {1, 0, 0}}, 2, 4, 6, false},
        {"hyperboloid asymptote direction", hyp, {{0, 0, 0}, {1, 1, 0}}, 0, NAN, NAN, false},
        {"ellipsoid along z", ell, {{0, 0, -10}, {0, 0, 1}}, 2, 7, 13, false},
        /* every kind: tangent, grazing, origin on the surface, origin inside */
        {"ellipsoid tangent", ell, {{1, 0, -10}, {0, 0, 1}}, 1, 10, NAN, true},
        {"ellipsoid grazing", ell, {{1 - 1e-9, 0, -10}, {0, 0, 1}}, 2, NAN, NAN, false},
        {"ellipsoid origin on surface", ell, {{0, 0, 3}, {0, 0, -1}}, 2, 0, 6, false},
        {"ellipsoid origin inside", ell, {{0, 0, 0}, {0, 0, 1}}, 2, -3, 3, false},
        {"cylinder grazing", cyl, {{-3, 7, 1 - 1e-9}, {1, 0, 0}}, 2, NAN, NAN, false},
        {"cylinder origin on surface", cyl, {{1, 0, 0}, {-1, 0, 0}}, 2, 0, 2, false},
        {"cylinder origin inside", cyl, {{0, 5, 0}, {1, 0, 0}}, 2, -1, 1, false},
        {"cone tangent", cone45, {{1, 1, -5}, {0, 0, 1}}, 1, 5, NAN, true},
        {"cone grazing", cone45, {{1, 1 + 1e-9, -5}, {0, 0, 1}}, 2, NAN, NAN, false},
        {"cone origin on surface", cone45, {{1, 1, 0}, {-1, 0, 0}}, 2, 0, 2, false},
        {"cone origin inside", cone45, {{0, 2, 0}, {1, 0, 0}}, 2, -2, 2, false},
        {"the named cone misses the exact cone's tangent by its rounding", cone, {{1, 1, -5}, {0, 0, 1}}, 0, NAN, NAN, false},
        {"paraboloid tangent", par, {{1, 1, -5}, {0, 0, 1}}, 1, 5, NAN, true},
        {"paraboloid origin on surface", par, {{1, 1, 0}, {-1, 0, 0}}, 2, 0, 2, false},
        {"paraboloid origin inside", par, {{0, 1, 0}, {1, 0, 0}}, 2, -1, 1, false},
        {"hyperboloid tangent", hyp, {{1, 0, -5}, {0, 0, 1}}, 1, 5, NAN, true},
        {"hyperboloid origin on surface", hyp, {{1, 0, 0}, {1, 0, 0}}, 2, -2, 0, false},
        {"hyperboloid origin inside", hyp, {{0, 0, 0}, {1, 0, 0}}, 2, -1, 1, false},
        /* a ruling of the one-sheet hyperboloid lies in it: no isolated root */
        {"hyperboloid ruling line", hyp, {{1, 0, 0}, {0, 1, 1}}, 0, NAN, NAN, false},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        run_case(&cases[i]);
}

/* Transforms: a translated, scaled and rotated unit sphere is the ellipsoid
 * made directly (up to the scaling of f). */
static void test_transforms(void **state)
{
    (void)state;
    rl_quadric s = rl_quadric_sphere(rl_v3(0, 0, 0), 1);
    rl_quadric e = rl_quadric_scale(&s, rl_v3(1, 2, 3));
    e = rl_quadric_rotate(&e, rl_v3(0, 0, 90));   /* the x radius 1 goes to y, y's 2 to -x */
    e = rl_quadric_translate(&e, rl_v3(1, 2, 3));
    rl_quadric want = rl_quadric_ellipsoid(rl_v3(1, 2, 3), rl_v3(2, 1, 3));
    for (int i = 0; i < 200; i++) {
        rl_vec3 p = rl_v3(test_range(-4, 6), test_range(-3, 7), test_range(-2, 8));
        double a = rl_quadric_eval(&e, p), b = rl_quadric_eval(&want, p) / 36.0;
        CLOSE(a, b, 1e-12 * (1 + fabs(b)));
    }
}

/* One surface three ways (named constructor, raw coefficients, implicit
 * expression through the interval root finder): the same ray table.  The
 * sphere centre 1 2 3 radius 2, and the ellipsoid of Example 1.9. */
typedef struct surface3 {
    const char *scene[3];
    rl_vec3 c, r;   /* centre and radii, for aiming and the exact reference */
} surface3;

static const surface3 surfaces3[] = {
    {{"object s { sphere center 1 2 3 radius 2 }", "object s { quadric coeffs 1 1 1 0 0 0 -2 -4 -6 10 }",
      "object s { implicit (x-1)^2 + (y-2)^2 + (z-3)^2 - 4\n box -2 -2 -2 5 5 5 }"},
     {1, 2, 3}, {2, 2, 2}},
    {{"object s { ellipsoid center 0 -1 -1 radii 1 2 3 }", "object s { quadric coeffs 36 9 4 0 0 0 0 18 8 -23 }",
      "object s { implicit 36*x^2 + 9*y^2 + 4*z^2 + 18*y + 8*z - 23\n box -2 -4 -5 2 2 3 }"},
     {0, -1, -1}, {1, 2, 3}},
};

static void test_same_table_three_ways(void **state)
{
    (void)state;
    test_seed("one surface three ways");
    for (size_t s3 = 0; s3 < sizeof surfaces3 / sizeof surfaces3[0]; s3++) {
        const surface3 *S = &surfaces3[s3];
        rl_scene *sc[3];
        for (int i = 0; i < 3; i++)
            sc[i] = test_scene(S->scene[i]);
        rl_trace_opts o = {{0}, 0, false};
        int checked = 0;
        for (int i = 0; i < 300; i++) {
            rl_vec3 q = rl_v3_add(S->c, rl_v3(test_range(-8, 8), test_range(-8, 8), test_range(-8, 8)));
            rl_vec3 aim = rl_v3_add(S->c, rl_v3(S->r.x * test_range(-1.2, 1.2), S->r.y * test_range(-1.2, 1.2),
                                                S->r.z * test_range(-1.2, 1.2)));
            rl_ray r = {q, rl_v3_sub(aim, q)};
            rl_hit h[3];
            bool hit[3];
            for (int k = 0; k < 3; k++)
                hit[k] = rl_scene_first_hit(sc[k], r, &o, &h[k], NULL);
            /* The reference in scaled coordinates w = (p - c) / r: |w|^2 = 1. */
            rl_vec3 w = rl_v3_sub(q, S->c), v = r.v;
            w = rl_v3(w.x / S->r.x, w.y / S->r.y, w.z / S->r.z);
            v = rl_v3(v.x / S->r.x, v.y / S->r.y, v.z / S->r.z);
            double a = rl_v3_dot(v, v), b = rl_v3_dot(w, v), c = rl_v3_dot(w, w) - 1, d = b * b - a * c;
            if (fabs(d) < 1e-9 * b * b)
                continue; /* too near tangency to demand agreement */
            checked++;
            for (int k = 0; k < 3; k++) {
                assert_int_equal(hit[k], hit[0]);
                if (hit[k]) {
                    assert_true(fabs(h[k].t - h[0].t) <= 1e-9 * fmax(1, fabs(h[0].t)));
                    assert_true(fabs(rl_v3_dot(h[k].n, h[0].n) - 1) <= 1e-9);
                }
            }
        }
        assert_true(checked > 250);
        for (int i = 0; i < 3; i++)
            rl_scene_free(sc[i]);
    }
}

/* Random rays at scales 1e-6 .. 1e6: the hit lies on the surface within its
 * bound, the normal is parallel to the radius, and a ray leaving a convex
 * quadric from its hit (reflected, spawned by rl_hit_spawn) never hits it
 * again. */
static void test_property_scales(void **state)
{
    (void)state;
    test_seed("quadric scales");
    int hits = 0;
    for (int i = 0; i < 4000; i++) {
        double s = test_log_range(1e-6, 1e6);
        rl_vec3 c = rl_v3(test_range(-3, 3) * s, test_range(-3, 3) * s, test_range(-3, 3) * s);
        rl_vec3 rad = rl_v3(s * test_range(0.5, 2), s * test_range(0.5, 2), s * test_range(0.5, 2));
        rl_scene sc = {0};
        rl_object ob = {0};
        ob.kind = RL_SURF_QUADRIC;
        ob.quadric.Q = (i & 1) ? rl_quadric_ellipsoid(c, rad) : rl_quadric_sphere(c, rad.x);
        sc.objects = &ob;
        sc.nobjects = 1;
        rl_vec3 q = rl_v3_add(c, rl_v3(test_range(-10, 10) * s, test_range(-10, 10) * s, test_range(-10, 10) * s));
        rl_vec3 aim = rl_v3_add(c, rl_v3(test_range(-1, 1) * s, test_range(-1, 1) * s, test_range(-1, 1) * s));
        rl_ray r = {q, rl_v3_scale(rl_v3_sub(aim, q), test_log_range(1e-3, 1e3))};
        if (rl_quadric_eval(&ob.quadric.Q, q) <= 0)
            continue; /* start outside */
        rl_trace_opts o = {{0}, 0, true};
        rl_hit h;
        if (!rl_scene_first_hit(&sc, r, &o, &h, NULL))
            continue;
        hits++;
        /* On the surface within the bound: |f(p)| <= |grad f| err (first
         * order), evaluated in long double to keep the test's own rounding
         * out of it. */
        long double px = h.p.x, py = h.p.y, pz = h.p.z, f = 0;
        const double(*A)[3] = ob.quadric.Q.A;
        long double pv[3] = {px, py, pz}, bv[3] = {ob.quadric.Q.b.x, ob.quadric.Q.b.y, ob.quadric.Q.b.z};
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                f += pv[a] * A[a][b] * pv[b];
        for (int a = 0; a < 3; a++)
            f += 2 * bv[a] * pv[a];
        f -= ob.quadric.Q.D;
        double g = rl_v3_len(h.N);
        if (!(fabsl(f) <= 2 * g * h.err + 64 * DBL_EPSILON * fabs(ob.quadric.Q.D))) {
            fprintf(stderr, "ray %d scale %g: |f| = %Lg > |grad f| err = %g\n", i, s, fabsl(f), g * h.err);
            fail();
        }
        if (!(i & 1)) {
            rl_vec3 radial = rl_v3_norm(rl_v3_sub(h.p, c));
            CLOSE(rl_v3_dot(radial, h.n), 1, 1e-9);
        }
        rl_ray out = rl_hit_spawn(&h, rl_reflect(r.v, h.N));
        rl_hit again;
        if (rl_scene_first_hit(&sc, out, &o, &again, NULL)) {
            fprintf(stderr, "ray %d scale %g: the reflected ray hits again at t = %g\n", i, s, again.t);
            fail();
        }
    }
    assert_true(hits > 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_example_1_9),
        cmocka_unit_test(test_total_internal_reflection),
        cmocka_unit_test(test_kind_table),
        cmocka_unit_test(test_transforms),
        cmocka_unit_test(test_same_table_three_ways),
        cmocka_unit_test(test_property_scales),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
