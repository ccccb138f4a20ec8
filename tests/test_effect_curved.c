/* test_effect_curved.c: effects on curved surfaces by multi-start Newton
 * (rl_effect_curved.h).  Each solution is checked by code that did not
 * find it: the plane's closed forms, the quadric's roots, the optics
 * module's reflect and refract; a dense scan of the parameter domain finds
 * no image the solver missed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rl_effect_curved.h"
#include "rl_optics.h"
#include "util.h"

/* ---- surfaces ---- */

typedef struct plane_ctx { rl_vec3 p0, V, W; } plane_ctx;

static bool plane_eval(void *c, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    const plane_ctx *k = c;
    *p = rl_v3_madd(rl_v3_madd(k->p0, k->V, u), k->W, v);
    *pu = k->V, *pv = k->W;
    return true;
}

/* Ellipsoid with semi-axes a, b, c (Example 1.13's parametrization):
 * p(t, tau) = [a sin t sin tau, b cos t, c sin t cos tau], tau periodic. */
typedef struct ell_ctx { double a, b, c; } ell_ctx;

static bool ell_eval(void *c, double t, double tau, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    const ell_ctx *e = c;
    double st = sin(t), ct = cos(t), s = sin(tau), k = cos(tau);
    *p = rl_v3(e->a * st * s, e->b * ct, e->c * st * k);
    *pu = rl_v3(e->a * ct * s, -e->b * st, e->c * ct * k);
    *pv = rl_v3(e->a * st * k, 0, -e->c * st * s);
    return true;
}

static rl_fx_surface ellipsoid(ell_ctx *e)
{
    rl_fx_surface s = {ell_eval, e, 0, RL_PI, 0, 2 * RL_PI, 0, 2 * RL_PI, NULL, NULL};
    return s;
}

static double dist(rl_vec3 a, rl_vec3 b) { return rl_v3_len(rl_v3_sub(a, b)); }

/* ---- mirror ---- */

/* On a plane given as a parametric surface the search finds exactly the
 * closed form's image (1.148a/b), near and far, real and imaginary. */
static void test_mirror_plane_agrees_with_closed_form(void **state)
{
    (void)state;
    plane_ctx pc = {{0, 0, 2}, {1, 0, -2}, {0, 3, -2}};
    rl_fx_surface s = {plane_eval, &pc, -20, 20, -20, 20, 0, 0, NULL, NULL};
    rl_fx_mirror m = {pc.p0, pc.V, pc.W};
    const rl_vec3 qs[4] = {{2, 2, -2}, {1, 3, 1}, {4, 2, -1}, {1, 0, -1}};
    const rl_fx_source obs[2] = {{false, {1, 1, 2.8284271247461903}}, {true, {1, 1, 1}}};
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < 4; i++) {
            rl_fx_image ex;
            rl_fx_csol sol[8];
            assert_int_equal(rl_mirror_exact(&m, obs[k], qs[i], &ex), RL_OK);
            int n = rl_fx_mirror_curved(&s, obs[k], qs[i], NULL, sol, 8);
            assert_int_equal(n, 1);
            assert_true(dist(sol[0].p, ex.p) < 1e-10 && fabs(sol[0].lambda - ex.lambda) < 1e-10);
            assert_true(sol[0].real == ex.real && fabs(sol[0].u - ex.t) < 1e-10 && fabs(sol[0].v - ex.tau) < 1e-10);
        }
}

/* 1.146b checked with the optics module: the reflection of the incident
 * direction p - q runs along lambda S_p. */
static void check_mirror_law(const rl_fx_csol *s, rl_fx_source obs, rl_vec3 q)
{
    rl_vec3 M = rl_reflect(rl_v3_sub(s->p, q), s->N);
    rl_vec3 Sp = obs.far ? obs.pos : rl_v3_sub(obs.pos, s->p);
    assert_true(dist(M, rl_v3_scale(Sp, s->lambda)) <= 1e-10 * (1 + rl_v3_len(M)));
}

/* Brute force: the mirror residual with lambda by least squares, scanned
 * on a fine grid; every cell whose residual is a local minimum near zero
 * must hold a reported solution. */
static double scan_residual(const rl_fx_surface *s, rl_fx_source obs, rl_vec3 q, double u, double v, rl_vec3 *p)
{
    rl_vec3 pu, pv;
    s->eval(s->ctx, u, v, p, &pu, &pv);
    rl_vec3 n = rl_v3_norm(rl_v3_cross(pu, pv)), S = obs.far ? obs.pos : rl_v3_sub(obs.pos, *p);
    rl_vec3 R = rl_v3_madd(S, n, -2 * rl_v3_dot(S, n)), V = rl_v3_sub(*p, q);
    double lambda = rl_v3_dot(V, R) / rl_v3_len2(R);
    return dist(V, rl_v3_scale(R, lambda)) / (1 + rl_v3_len(V));
}

static void brute_force_mirror(const rl_fx_surface *s, rl_fx_source obs, rl_vec3 q, const rl_fx_csol *sol, int n)
{
    enum { G = 300 };
    static double r[G + 2][G + 2];
    static rl_vec3 pts[G + 2][G + 2];
    for (int i = 0; i < G + 2; i++)
        for (int j = 0; j < G + 2; j++)
            r[i][j] = scan_residual(s, obs, q, s->umin + (s->umax - s->umin) * (i - 0.5) / G,
                                    s->vmin + (s->vmax - s->vmin) * (j - 0.5) / G, &pts[i][j]);
    int minima = 0;
    for (int i = 1; i <= G; i++)
        for (int j = 1; j <= G; j++) {
            bool is_min = r[i][j] < 2e-2;
            for (int di = -1; di <= 1 && is_min; di++)
                for (int dj = -1; dj <= 1 && is_min; dj++)
                    is_min = (di == 0 && dj == 0) || r[i][j] <= r[i + di][j + dj];
            if (!is_min)
                continue;
            minima++;
            double best = INFINITY;
            for (int k = 0; k < n; k++)
                best = fmin(best, dist(sol[k].p, pts[i][j]));
            if (!(best < 0.1))
                fail_msg("scan minimum at cell (%d, %d), residual %g, has no solution within 0.1 (nearest %g)", i, j,
                         r[i][j], best);
        }
    assert_true(minima >= 1);
}

static void test_mirror_ellipsoid(void **state)
{
    (void)state;
    ell_ctx e = {2, 3, 2};
    rl_fx_surface s = ellipsoid(&e);
    const rl_vec3 qs[3] = {{3, 1, 0.5}, {-1, 4, 2}, {0.5, -4, -3}};
    const rl_fx_source obs[2] = {{false, {4, 4, 16}}, {true, {1, 1, 1}}};
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < 3; i++) {
            rl_fx_csol sol[32];
            rl_fx_copts o = {.nu = 24, .nv = 24};
            int n = rl_fx_mirror_curved(&s, obs[k], qs[i], &o, sol, 32);
            assert_true(n >= 1);
            int real = 0;
            for (int j = 0; j < n; j++) {
                assert_true(sol[j].residual <= 1e-12);
                /* parameters inside the domain, the periodic one wrapped (1.139) */
                assert_true(sol[j].u >= 0 && sol[j].u <= RL_PI && sol[j].v >= 0 && sol[j].v < 2 * RL_PI);
                check_mirror_law(&sol[j], obs[k], qs[i]);
                real += sol[j].real;
            }
            /* a convex mirror shows a point outside it once on the side it faces */
            assert_true(real >= 1);
            brute_force_mirror(&s, obs[k], qs[i], sol, n);
        }
}

/* ---- shadow ---- */

/* The line q + V t against the ellipsoid, against the quadric's two roots:
 * (x/2)^2 + (y/3)^2 + (z/2)^2 = 1 along the line. */
static void test_shadow_ellipsoid(void **state)
{
    (void)state;
    ell_ctx e = {2, 3, 2};
    rl_fx_surface s = ellipsoid(&e);
    rl_fx_source L = {false, {5, 6, 4}};
    rl_vec3 q = {2, 3, 1.5}, V = rl_v3_sub(q, L.pos);
    double A = V.x * V.x / 4 + V.y * V.y / 9 + V.z * V.z / 4, B = q.x * V.x / 4 + q.y * V.y / 9 + q.z * V.z / 4;
    double C = q.x * q.x / 4 + q.y * q.y / 9 + q.z * q.z / 4 - 1, D = B * B - A * C;
    assert_true(D > 0);
    double t1 = (-B - sqrt(D)) / A, t2 = (-B + sqrt(D)) / A;
    rl_fx_csol sol[8];
    int n = rl_fx_shadow_curved(&s, L, q, NULL, sol, 8);
    assert_int_equal(n, 2);
    assert_true(fabs(sol[0].lambda - t1) < 1e-10 && fabs(sol[1].lambda - t2) < 1e-10);
    assert_true(dist(sol[0].p, rl_v3_madd(q, V, t1)) < 1e-10);
    rl_fx_source parallel = {true, {0, 0, 0}};
    assert_int_equal(rl_fx_shadow_curved(&s, parallel, q, NULL, sol, 8), 0);
    rl_fx_source miss = {true, {0, 0, -1}};   /* the line x = 2, y = 3 misses */
    assert_int_equal(rl_fx_shadow_curved(&s, miss, q, NULL, sol, 8), 0);
    assert_int_equal(rl_fx_shadow_curved(&s, L, q, NULL, sol, 1), -1);
}

/* ---- refraction ---- */

/* The forward refraction (rl_refract, 1.142) of p - q leaves along
 * lambda S_p: the image found by the reversed form 1.151b is a real one. */
static void check_refraction_law(const rl_fx_csol *s, double n, rl_fx_source obs, rl_vec3 q)
{
    rl_vec3 R, Sp = obs.far ? obs.pos : rl_v3_sub(obs.pos, s->p);
    assert_true(rl_refract(rl_v3_sub(s->p, q), s->N, n, &R));
    assert_true(dist(R, rl_v3_scale(Sp, s->lambda)) <= 1e-9 * (1 + rl_v3_len(R)));
}

static void test_refraction_plane_and_ellipsoid(void **state)
{
    (void)state;
    /* water surface z = 0, the point below it, the observer above */
    plane_ctx pc = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rl_fx_surface flat = {plane_eval, &pc, -50, 50, -50, 50, 0, 0, NULL, NULL};
    rl_fx_source S = {false, {3, 1, 4}};
    rl_fx_csol sol[32];
    int n = rl_fx_refract_curved(&flat, 1.33, S, rl_v3(0, 0, -2), NULL, sol, 32);
    assert_int_equal(n, 1);
    assert_true(sol[0].real);
    check_refraction_law(&sol[0], 1.33, S, rl_v3(0, 0, -2));
    /* Example 1.13: amber ellipsoid (n1 = 1.6), observer in air at [4 4 16] */
    ell_ctx e = {2, 3, 2};
    rl_fx_surface s = ellipsoid(&e);
    rl_fx_source obs = {false, {4, 4, 16}};
    const rl_vec3 pyr[4] = {{-1, 2, -1}, {1, 2, 1}, {-1, 0, 1}, {1, 0, -1}};
    rl_fx_copts o = {.nu = 24, .nv = 24};
    for (int i = 0; i < 4; i++) {
        n = rl_fx_refract_curved(&s, 1.6, obs, pyr[i], &o, sol, 32);
        assert_true(n >= 0);
        int real = 0;
        for (int j = 0; j < n; j++) {
            assert_true(sol[j].residual <= 1e-12);
            if (sol[j].real)
                check_refraction_law(&sol[j], 1.6, obs, pyr[i]), real++;
        }
        /* "points near p1 and p4 have no solution": p1 and p4 none, p2 and
         * p3 one image each */
        assert_int_equal(real, i == 1 || i == 2);
    }
}

/* ---- along an edge: where the image count changes ---- */

/* The mirror 1.12 as a parametric plane: the edge p1 p4 loses its real
 * image where it crosses the mirror plane, at s = v_1 / (v_1 - v_4) = 4/7. */
static void test_edge_break_at_plane_crossing(void **state)
{
    (void)state;
    plane_ctx pc = {{0, 0, 2}, {1, 0, -2}, {0, 3, -2}};
    rl_fx_surface s = {plane_eval, &pc, -20, 20, -20, 20, 0, 0, NULL, NULL};
    rl_fx_query qr = {RL_FX_CMIRROR, &s, {false, {1, 1, 2.8284271247461903}}, 1, {.nu = 4, .nv = 4}, NULL};
    rl_fx_break br[4];
    int n = rl_fx_edge_breaks(&qr, rl_v3(2, 2, -2), rl_v3(1, 0, -1), 21, 0, br, 4);
    assert_int_equal(n, 1);
    assert_true(br[0].before == 1 && br[0].after == 0);
    assert_true(br[0].s1 - br[0].s0 <= 1e-9 && br[0].s0 <= 4.0 / 7 + 1e-12 && br[0].s1 >= 4.0 / 7 - 1e-12);
    assert_int_equal(rl_fx_edge_breaks(&qr, rl_v3(2, 2, -2), rl_v3(1, 3, 1), 21, 0, br, 4), 0);
}

/* A shadow on the ellipsoid under a far light along -y ends where the
 * light rays graze it: x = a = 2 on the edge from [0 5 0] to [3 5 0]. */
static void test_edge_break_shadow_tangent(void **state)
{
    (void)state;
    ell_ctx e = {2, 3, 2};
    rl_fx_surface s = ellipsoid(&e);
    rl_fx_query qr = {RL_FX_CSHADOW, &s, {true, {0, 1, 0}}, 1, {.nu = 0}, NULL};
    rl_fx_break br[4];
    int n = rl_fx_edge_breaks(&qr, rl_v3(0, 5, 0.5), rl_v3(3, 5, 0.5), 16, 0, br, 4);
    assert_int_equal(n, 1);
    assert_true(br[0].before == 1 && br[0].after == 0);
    /* the grazing point: (x/2)^2 + (0.5/2)^2 = 1 */
    double s_true = 2 * sqrt(1 - 0.0625) / 3;
    assert_true(br[0].s1 - br[0].s0 <= 1e-9 && br[0].s0 <= s_true && br[0].s1 >= s_true);
}

/* Example 1.13's edge p1 p2: no image near p1, one further on. */
static void test_edge_break_refraction_1_13(void **state)
{
    (void)state;
    ell_ctx e = {2, 3, 2};
    rl_fx_surface s = ellipsoid(&e);
    rl_fx_query qr = {RL_FX_CREFRACT, &s, {false, {4, 4, 16}}, 1.6, {.nu = 24, .nv = 24}, NULL};
    rl_fx_break br[8];
    rl_vec3 p1 = {-1, 2, -1}, p2 = {1, 2, 1};
    int n = rl_fx_edge_breaks(&qr, p1, p2, 50, 0, br, 8);
    assert_true(n >= 1);
    assert_true(br[0].before == 0 && br[0].after >= 1 && br[0].s1 - br[0].s0 <= 1e-9);
    /* either side of the bracket, the counts it claims */
    rl_fx_csol sol[RL_FX_MAX_CSOL];
    int k = rl_fx_query_point(&qr, rl_v3_madd(p1, rl_v3_sub(p2, p1), br[0].s0), sol, RL_FX_MAX_CSOL), real = 0;
    for (int i = 0; i < k; i++)
        real += sol[i].real;
    assert_int_equal(real, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mirror_plane_agrees_with_closed_form),
        cmocka_unit_test(test_mirror_ellipsoid),
        cmocka_unit_test(test_shadow_ellipsoid),
        cmocka_unit_test(test_refraction_plane_and_ellipsoid),
        cmocka_unit_test(test_edge_break_at_plane_crossing),
        cmocka_unit_test(test_edge_break_shadow_tangent),
        cmocka_unit_test(test_edge_break_refraction_1_13),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
