/* test_geom.c: the 3x3 solve, the quadratic, planes, polygons and bounds. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>

#include "rl_geom.h"
#include "rl_linalg.h"
#include "rl_quadric.h"
#include "util.h"

static void test_solve3(void **state)
{
    (void)state;
    double A[9] = {2, 1, 0, 1, 3, 1, 0, 1, 4}, b[3] = {3, 5, 5}, x[3], cond;
    assert_int_equal(rl_solve3(A, b, x, &cond), RL_OK);
    for (int i = 0; i < 3; i++)
        assert_true(fabs(x[i] - 1) < 1e-15);
    assert_true(cond > 1 && cond < 10);
    double S[9] = {1, 2, 3, 2, 4, 6, 1, 0, 1};       /* row 2 = 2 row 1 */
    x[0] = 42;
    assert_int_equal(rl_solve3(S, b, x, NULL), RL_ESINGULAR);
    assert_true(x[0] == 42);                          /* untouched */
    double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1e-20};    /* condition 1e20 */
    assert_int_equal(rl_solve3(I, b, x, &cond), RL_ESINGULAR);
    double Z[9] = {0};
    assert_int_equal(rl_solve3(Z, b, x, NULL), RL_ESINGULAR);
    /* Random well-conditioned systems: the residual is at rounding level. */
    test_seed("solve3");
    for (int k = 0; k < 1000; k++) {
        double M[9], r[3], y[3];
        for (int i = 0; i < 9; i++)
            M[i] = test_range(-1, 1) + (i % 4 == 0 ? 3 : 0);
        for (int i = 0; i < 3; i++)
            r[i] = test_range(-10, 10);
        assert_int_equal(rl_solve3(M, r, y, &cond), RL_OK);
        for (int i = 0; i < 3; i++) {
            double s = M[3 * i] * y[0] + M[3 * i + 1] * y[1] + M[3 * i + 2] * y[2];
            assert_true(fabs(s - r[i]) <= 64 * DBL_EPSILON * cond * (1 + fabs(r[i])));
        }
    }
}

/* Cancellation-free roots: t^2 - 2 * 1e8 t + 1 = 0 has a root 5e-9 that
 * the textbook formula loses entirely. */
static void test_quadratic(void **state)
{
    (void)state;
    double t[2], err[2];
    bool tangent;
    assert_int_equal(rl_quadratic_solve(1, -1e8, 1, 0, 0, 0, t, err, &tangent), 2);
    assert_true(fabs(t[0] - 5e-9) <= 1e-23);
    assert_true(fabs(t[1] - 2e8) <= 1e-7);
    /* Linear: a = 0. */
    assert_int_equal(rl_quadratic_solve(0, 1, -4, 0, 0, 0, t, err, &tangent), 1);
    assert_true(t[0] == 2);
    /* Tangent within error: one double root, flagged. */
    assert_int_equal(rl_quadratic_solve(1, -1, 1 + 1e-17, 1e-16, 1e-16, 1e-16, t, err, &tangent), 1);
    assert_true(tangent && fabs(t[0] - 1) < 1e-7);
    /* Clearly negative discriminant: none. */
    assert_int_equal(rl_quadratic_solve(1, 0, 1, 0, 0, 0, t, err, &tangent), 0);
    /* Non-finite input: none, never NaN roots. */
    assert_int_equal(rl_quadratic_solve(NAN, 0, 1, 0, 0, 0, t, err, &tangent), 0);
    /* Error bounds hold against exact roots of integer quadratics. */
    test_seed("quadratic");
    for (int k = 0; k < 2000; k++) {
        double r1 = round(test_range(-1e6, 1e6)), r2 = round(test_range(-1e6, 1e6));
        if (r1 == r2)
            continue;
        /* (t - r1)(t - r2) = t^2 - (r1 + r2) t + r1 r2, all exact in double. */
        double b = -(r1 + r2) / 2, c = r1 * r2;
        int n = rl_quadratic_solve(1, b, c, 0, 0, 0, t, err, &tangent);
        assert_int_equal(n, 2);
        double lo = fmin(r1, r2), hi = fmax(r1, r2);
        assert_true(fabs(t[0] - lo) <= err[0] && fabs(t[1] - hi) <= err[1]);
    }
}

static void test_planes(void **state)
{
    (void)state;
    rl_vec3 p0, N;
    /* Example 1.12: intercepts 1 3 2 give 6x + 2y + 3z - 6 = 0, p0 = [0 0 2]. */
    assert_true(rl_plane_from_intercepts(rl_v3(1, 3, 2), &p0, &N));
    assert_true(N.x == 6 && N.y == 2 && N.z == 3 && p0.x == 0 && p0.z == 2);
    assert_false(rl_plane_from_intercepts(rl_v3(1, 0, 2), &p0, &N));
    assert_true(rl_plane_from_vectors(p0, rl_v3(1, 0, 0), rl_v3(0, 1, 0), &N) && N.z == 1);
    assert_false(rl_plane_from_vectors(p0, rl_v3(1, 2, 3), rl_v3(2, 4, 6), &N));
    double t, err;
    rl_ray r = {{0, 0, 10}, {0, 0, -2}};
    assert_true(rl_plane_hit(rl_v3(0, 0, 2), rl_v3(0, 0, 1), r, &t, &err));
    assert_true(t == 4 && err < 1e-14);
    rl_ray par = {{0, 0, 10}, {1, 0, 0}};
    assert_false(rl_plane_hit(rl_v3(0, 0, 2), rl_v3(0, 0, 1), par, &t, &err));
}

static void test_polygons(void **state)
{
    (void)state;
    /* An L shape (non-convex) in the plane z = 1, and a star. */
    rl_vec3 L[] = {{0, 0, 1}, {2, 0, 1}, {2, 1, 1}, {1, 1, 1}, {1, 2, 1}, {0, 2, 1}};
    rl_vec3 N = rl_polygon_newell(L, 6);
    assert_true(N.x == 0 && N.y == 0 && N.z == 6); /* twice the area 3 */
    struct { double x, y; bool in; } pts[] = {
        {0.5, 0.5, true}, {1.5, 0.5, true}, {0.5, 1.5, true}, {1.5, 1.5, false}, {2.5, 0.5, false},
        {-0.1, 1, false}, {1, 0.5, true}, {2, 0.5, true} /* on an edge */, {1.5, 1, true} /* on the inner edge */,
    };
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        bool in = rl_polygon_contains(L, 6, N, rl_v3(pts[i].x, pts[i].y, 1));
        if (in != pts[i].in) {
            fprintf(stderr, "L shape: (%g, %g) inside %d, want %d\n", pts[i].x, pts[i].y, in, pts[i].in);
            fail();
        }
    }
    /* A five-pointed star in a tilted plane: the centre is in, the gaps out. */
    rl_vec3 star[10];
    for (int k = 0; k < 10; k++) {
        double a = RL_PI / 2 + k * RL_PI / 5, r = k % 2 ? 0.4 : 1;
        double x = r * cos(a), y = r * sin(a);
        star[k] = rl_v3(x, y * 0.6, y * 0.8); /* rotated about x */
    }
    rl_vec3 Ns = rl_polygon_newell(star, 10);
    assert_true(rl_polygon_contains(star, 10, Ns, rl_v3(0, 0, 0)));
    double a = RL_PI / 2 + RL_PI / 5, r = 0.7; /* between two points */
    assert_false(rl_polygon_contains(star, 10, Ns, rl_v3(r * cos(a), r * sin(a) * 0.6, r * sin(a) * 0.8)));
    a = RL_PI / 2;
    assert_true(rl_polygon_contains(star, 10, Ns, rl_v3(r * cos(a), r * sin(a) * 0.6, r * sin(a) * 0.8)));
}

static void test_bounds(void **state)
{
    (void)state;
    rl_bounds b = {0};
    b.has_box = true;
    b.lo = rl_v3(-1, -1, -1);
    b.hi = rl_v3(1, 1, 1);
    b.nhalf = 1;
    b.half_n[0] = rl_v3(1, 1, 0);
    b.half_d[0] = 1;
    assert_true(rl_bounds_contains(&b, rl_v3(0, 0, 0), 0));
    assert_false(rl_bounds_contains(&b, rl_v3(0.9, 0.9, 0), 0));
    assert_false(rl_bounds_contains(&b, rl_v3(0, 0, 1.5), 0));
    double t0, t1;
    rl_ray r = {{-5, 0, 0}, {1, 0, 0}};
    assert_true(rl_bounds_box_span(b.lo, b.hi, r, &t0, &t1) && t0 == 4 && t1 == 6);
    rl_ray miss = {{-5, 2, 0}, {1, 0, 0}};
    assert_false(rl_bounds_box_span(b.lo, b.hi, miss, &t0, &t1));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solve3),   cmocka_unit_test(test_quadratic), cmocka_unit_test(test_planes),
        cmocka_unit_test(test_polygons), cmocka_unit_test(test_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
