/* test_effect_plane.c: closed-form effects on planes (solver/effects).
 * The book's numbers of Examples 1.10 and 1.12 at their printed precision,
 * every case of Table 1.5 checked against a dense sampling of the segment,
 * the two mirror constructions against each other (seeded), and clipping of
 * rays and segments by convex and non-convex polygons. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_effect_eval.h"
#include "rl_effect_plane.h"
#include "rl_geom.h"
#include "util.h"

/* ---- helpers ---- */

static int decimals(const char *s)
{
    const char *dot = strchr(s, '.');
    return dot ? (int)strspn(dot + 1, "0123456789") : 0;
}

/* A book vector "x y z" against v, at the row's printed precision: half a
 * unit of the last digit of its most precise component.  A row printed as
 * integers is exact (the book's integer data give integer dot products). */
static void book_vec(rl_vec3 v, const char *book, const char *what)
{
    double b[3];
    char copy[128];
    snprintf(copy, sizeof copy, "%s", book);
    int dec = 0, n = 0;
    for (char *tok = strtok(copy, " "); tok && n < 3; tok = strtok(NULL, " ")) {
        b[n++] = strtod(tok, NULL);
        dec = decimals(tok) > dec ? decimals(tok) : dec;
    }
    assert_int_equal(n, 3);
    double tol = dec ? 0.5 * pow(10, -dec) * (1 + 1e-9) : 1e-12;
    for (int i = 0; i < 3; i++)
        if (!(fabs(rl_v3_get(v, i) - b[i]) <= tol))
            fail_msg("%s[%d]: %.12g, book %s (tol %g)", what, i, rl_v3_get(v, i), book, tol);
}

static void book_num(double x, const char *book, const char *what)
{
    int dec = decimals(book);
    double tol = dec ? 0.5 * pow(10, -dec) * (1 + 1e-9) : 1e-12;
    if (!(fabs(x - strtod(book, NULL)) <= tol))
        fail_msg("%s: %.12g, book %s (tol %g)", what, x, book, tol);
}

static double dist(rl_vec3 a, rl_vec3 b) { return rl_v3_len(rl_v3_sub(a, b)); }

/* a and b parallel and pointing the same way, to rel (relative). */
static bool same_dir(rl_vec3 a, rl_vec3 b, double rel)
{
    return rl_v3_len(rl_v3_cross(a, b)) <= rel * rl_v3_len(a) * rl_v3_len(b) && rl_v3_dot(a, b) > 0;
}

/* ---- Example 1.10 (SPEC 5.1) ---- */

static const rl_vec3 e110_p[4] = {{3, 4, -1}, {2, 4, 2}, {5, 3, 2}, {2, 2, 0}};
static const rl_fx_plane e110_plane = {{0, 0, 3}, {6, 3, 2}};
static const rl_fx_source e110_light = {false, {4, 2, 1}};

static const struct {
    const char *V, *v, *t, *p;
    rl_tq_class cls;
} e110_book[4] = {
    {"-1 2 -2", "-4", "5.5", "-2.5 15 -12", RL_TQ_REAL},
    {"-2 2 1", "-4", "5.5", "-9 15 7.5", RL_TQ_REAL},
    {"1 1 1", "11", "-3.364", "1.636 -0.364 -1.364", RL_TQ_BEYOND},   /* imaginary: beyond the light */
    {"-2 0 -1", "-14", "0.857", "0.286 2 -0.857", RL_TQ_REAL},
};

static void test_example_1_10_points(void **state)
{
    (void)state;
    rl_fx_source S = {true, {1, 1, sqrt(7)}};
    for (int i = 0; i < 4; i++) {
        rl_fx_shadow sh;
        char what[32];
        snprintf(what, sizeof what, "p'_%d", i + 1);
        assert_int_equal(rl_shadow_point(&e110_plane, e110_light, e110_p[i], &sh), e110_book[i].cls);
        book_vec(rl_v3_sub(e110_p[i], e110_light.pos), e110_book[i].V, "V_i");
        book_num(sh.v, e110_book[i].v, "v_i");
        book_num(sh.t, e110_book[i].t, "t_i");
        book_vec(sh.p, e110_book[i].p, what);
        assert_true(rl_shadow_point_visible(&e110_plane, e110_light, S, &sh) == (i != 2));
    }
    /* V_p0 = [-4 -2 2], v_p0 = -26, sigma = 14.29: the lit side is seen. */
    book_num(rl_v3_dot(rl_v3_sub(e110_plane.p0, e110_light.pos), e110_plane.N), "-26", "v_p0");
    book_num(rl_v3_dot(S.pos, e110_plane.N), "14.29", "sigma");
    assert_true(rl_shadow_side_visible(&e110_plane, e110_light, S));
    rl_fx_source behind = {true, rl_v3_scale(S.pos, -1)};
    assert_false(rl_shadow_side_visible(&e110_plane, e110_light, behind));
}

/* Edges p1p2, p1p4, p2p4 have segment shadows; edges to p3 cast rays from
 * p'_i along p'_i - p'_3. */
static void test_example_1_10_segments(void **state)
{
    (void)state;
    rl_fx_shadow sh[4];
    for (int i = 0; i < 4; i++)
        rl_shadow_point(&e110_plane, e110_light, e110_p[i], &sh[i]);
    static const int edges[6][2] = {{0, 1}, {0, 3}, {1, 3}, {0, 2}, {1, 2}, {3, 2}};
    for (int k = 0; k < 6; k++) {
        int a = edges[k][0], b = edges[k][1];
        rl_fragment f;
        rl_frag_kind kind = rl_shadow_segment(&e110_plane, e110_light, e110_p[a], e110_p[b], &f);
        if (b != 2) {
            assert_int_equal(kind, RL_FRAG_SEGMENT);
            assert_true(dist(f.a, sh[a].p) < 1e-12 && dist(f.b, sh[b].p) < 1e-12);
        } else {
            assert_int_equal(kind, RL_FRAG_RAY);
            assert_true(dist(f.a, sh[a].p) < 1e-12);
            assert_true(same_dir(f.b, rl_v3_sub(sh[a].p, sh[2].p), 1e-12));
        }
    }
}

/* Moving the light along gamma L (gamma = 1, 1.5, 100) shrinks the shadow
 * towards the object's own size: towards the far light's shadow, whose
 * segments are parallel projections. */
static void test_example_1_10_gamma(void **state)
{
    (void)state;
    const double gammas[3] = {1, 1.5, 100};
    double prev = INFINITY;
    rl_fx_source far = {true, e110_light.pos};
    rl_fragment ff;
    assert_int_equal(rl_shadow_segment(&e110_plane, far, e110_p[0], e110_p[1], &ff), RL_FRAG_SEGMENT);
    double far_len = dist(ff.a, ff.b), len = 0;
    for (int g = 0; g < 3; g++) {
        rl_fx_source L = {false, rl_v3_scale(e110_light.pos, gammas[g])};
        rl_fragment f;
        assert_int_equal(rl_shadow_segment(&e110_plane, L, e110_p[0], e110_p[1], &f), RL_FRAG_SEGMENT);
        len = dist(f.a, f.b);
        assert_true(len < prev);
        prev = len;
    }
    /* The distance to the light grows 100-fold: the divergence is O(1/100). */
    assert_true(fabs(len - far_len) < 0.05 * far_len);
}

/* ---- Example 1.12 (SPEC 5.2) ---- */

static const rl_vec3 e112_p[4] = {{2, 2, -2}, {1, 3, 1}, {4, 2, -1}, {1, 0, -1}};
/* The plane through the intercepts [1 0 0], [0 3 0], [0 0 2]: N = [6 2 3]. */
static const rl_fx_mirror e112_m = {{0, 0, 2}, {1, 0, -2}, {0, 3, -2}};

static const struct {
    const char *v, *p0;
} e112_book[4] = {
    {"4", "1.02 1.673 -2.49"},
    {"9", "-1.204 2.265 -0.102"},
    {"19", "-0.653 0.449 -3.327"},
    {"-3", "1.735 0.245 -0.633"},
};

/* The edges' crossings of the mirror plane: d14, d24, d34. */
static const char *const e112_d[3] = {"1.429 0.857 -1.429", "1 0.75 -0.5", "1.409 0.273 -1"};

static void test_example_1_12_points(void **state)
{
    (void)state;
    rl_fx_source S = {false, {1, 1, sqrt(8)}};
    rl_vec3 N = rl_v3_cross(e112_m.V, e112_m.W);
    book_vec(N, "6 2 3", "N");
    book_num(rl_v3_dot(rl_v3_sub(S.pos, e112_m.p0), N), "10.485", "sigma");
    for (int i = 0; i < 4; i++) {
        rl_fx_image ex, geo;
        assert_int_equal(rl_mirror_exact(&e112_m, S, e112_p[i], &ex), RL_OK);
        assert_int_equal(rl_mirror_geometric(&e112_m, S, e112_p[i], &geo), RL_OK);
        book_num(rl_v3_dot(rl_v3_sub(e112_p[i], e112_m.p0), N), e112_book[i].v, "v_i");
        book_vec(ex.q0, e112_book[i].p0, "p0_i");
        /* p4 (v_4 = -3 < 0 < sigma) has no real image. */
        assert_true(ex.real == (i != 3) && geo.real == ex.real);
        assert_true(dist(ex.p, geo.p) < 1e-12);
    }
}

static void test_example_1_12_segments(void **state)
{
    (void)state;
    rl_fx_source S = {false, {1, 1, sqrt(8)}};
    rl_fx_image im[4];
    for (int i = 0; i < 4; i++)
        rl_mirror_exact(&e112_m, S, e112_p[i], &im[i]);
    /* Both ends real: [p0_i, p0_j]. */
    static const int both[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 3; k++) {
        rl_fragment f;
        int a = both[k][0], b = both[k][1];
        assert_int_equal(rl_mirror_segment(&e112_m, S, e112_p[a], e112_p[b], &f), RL_FRAG_SEGMENT);
        assert_true(dist(f.a, im[a].q0) < 1e-12 && dist(f.b, im[b].q0) < 1e-12);
        assert_int_equal(rl_mirror_segment_imag(&e112_m, S, e112_p[a], e112_p[b], &f), RL_FRAG_NONE);
    }
    /* One end real: [p0_i, d_i4], and the imaginary rest [d_i4, p0_4]. */
    for (int i = 0; i < 3; i++) {
        rl_fragment f, g;
        assert_int_equal(rl_mirror_segment(&e112_m, S, e112_p[i], e112_p[3], &f), RL_FRAG_SEGMENT);
        assert_true(dist(f.a, im[i].q0) < 1e-12);
        book_vec(f.b, e112_d[i], "d_i4");
        assert_int_equal(rl_mirror_segment_imag(&e112_m, S, e112_p[i], e112_p[3], &g), RL_FRAG_SEGMENT);
        assert_true(dist(g.a, f.b) < 1e-12 && dist(g.b, im[3].q0) < 1e-12);
        /* from p4's side the same: [d, p0_i] */
        assert_int_equal(rl_mirror_segment(&e112_m, S, e112_p[3], e112_p[i], &f), RL_FRAG_SEGMENT);
        book_vec(f.a, e112_d[i], "d_4i");
    }
}

/* The gamma series 1, 2, 5 of the observer: "its perspective distortion
 * fades": the central projection from gamma S approaches the parallel one
 * along S. */
static void test_example_1_12_gamma(void **state)
{
    (void)state;
    rl_fx_picture xy = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rl_fx_source along = {true, {1, 1, sqrt(8)}};
    const double gammas[3] = {1, 2, 5};
    double prev = INFINITY;
    for (int g = 0; g < 3; g++) {
        rl_fx_source S = {false, rl_v3_scale(along.pos, gammas[g])};
        double worst = 0;
        for (int i = 0; i < 3; i++) {
            rl_fx_image im;
            rl_vec3 c, p;
            assert_int_equal(rl_mirror_exact(&e112_m, S, e112_p[i], &im), RL_OK);
            assert_true(rl_project_point(&xy, S, im.q0, &c) && rl_project_point(&xy, along, im.q0, &p));
            worst = fmax(worst, dist(c, p));
        }
        assert_true(worst < prev);
        prev = worst;
    }
}

/* Does the line of sight from near observer S through x meet the mirror
 * polygon?  In 3D, without the picture plane. */
static bool seen_in_mirror(rl_vec3 S, rl_vec3 x, const rl_vec3 *poly, int n)
{
    rl_vec3 N = rl_v3_cross(e112_m.V, e112_m.W), D = rl_v3_sub(x, S);
    double t = rl_v3_dot(rl_v3_sub(e112_m.p0, S), N) / rl_v3_dot(D, N);
    return rl_polygon_contains(poly, n, N, rl_v3_madd(S, D, t));
}

/* The image segments clipped by the projected mirror (the scene's
 * parallelogram): inside each piece the line of sight meets the mirror,
 * just outside its ends (within the segment) it does not. */
static void test_example_1_12_clip_by_mirror(void **state)
{
    (void)state;
    const rl_vec3 poly[4] = {{1, 0, 0}, {0, 3, 0}, {-1, 3, 2}, {0, 0, 2}};
    rl_fx_picture xy = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rl_fx_source S = {false, {1, 1, sqrt(8)}};
    static const int edges[6][2] = {{0, 1}, {0, 2}, {1, 2}, {0, 3}, {1, 3}, {2, 3}};
    int total = 0;
    for (int k = 0; k < 6; k++) {
        rl_fragment img;
        rl_piece pc[4];
        assert_int_equal(rl_mirror_segment(&e112_m, S, e112_p[edges[k][0]], e112_p[edges[k][1]], &img),
                         RL_FRAG_SEGMENT);
        int n = rl_mirror_clip(poly, 4, S, &xy, &img, pc, 4);
        assert_true(n >= 0);
        for (int i = 0; i < n; i++) {
            /* picture points lie on their lines of sight, so the 3D test
             * applies to them directly */
            rl_vec3 a = pc[i].a, b = pc[i].b, u = rl_v3_scale(rl_v3_sub(b, a), 1e-6 / rl_v3_len(rl_v3_sub(b, a)));
            assert_true(seen_in_mirror(S.pos, rl_v3_scale(rl_v3_add(a, b), 0.5), poly, 4));
            if (pc[i].s0 > 0)
                assert_false(seen_in_mirror(S.pos, rl_v3_sub(a, u), poly, 4));
            if (pc[i].s1 < 1)
                assert_false(seen_in_mirror(S.pos, rl_v3_add(b, u), poly, 4));
        }
        total += n;
    }
    /* p0_1 d14's image lies outside the mirror's view; the rest is seen */
    assert_true(total >= 4 && total <= 5);
}

/* ---- Table 1.5: all 16 cases ---- */

/* Plane z = 0, light [0 0 10]: t_q = z / (10 - z), so a point's class is
 * set by its height: 20 beyond the light, 10 parallel, 4 real, -3 behind. */
static const rl_fx_plane t15_plane = {{0, 0, 0}, {0, 0, 1}};
static const rl_fx_source t15_light = {false, {0, 0, 10}};
static const double t15_z[4] = {10, 20, -3, 4};   /* columns of Table 1.5 */

/* The book's table (rows a, columns b): N none, S segment, R ray. */
static const char t15_kind[4][5] = {"NNRR", "NNRR", "RRNS", "RRSS"};

/* Where sample shadow q' falls along fragment f: its parameter s, or NAN
 * when q' is off the fragment. */
static double on_fragment(const rl_fragment *f, rl_vec3 p)
{
    rl_vec3 D = f->kind == RL_FRAG_RAY ? f->b : rl_v3_sub(f->b, f->a);
    double len2 = rl_v3_len2(D), s = len2 > 0 ? rl_v3_dot(rl_v3_sub(p, f->a), D) / len2 : 0;
    double smax = f->kind == RL_FRAG_RAY ? INFINITY : 1;
    bool on = dist(rl_v3_madd(f->a, D, s), p) <= 1e-9 * (1 + rl_v3_len(p)) && s >= -1e-9 && s <= smax + 1e-9;
    return on ? s : NAN;
}

/* Every sample of ab whose shadow is real (want_real) or imaginary (behind
 * the plane or beyond the light) lands on one of the nf fragments, and the
 * samples reach each fragment's ends (a segment's both ends, a ray's start
 * and arbitrarily far along it). */
static void check_against_samples(rl_vec3 a, rl_vec3 b, const rl_fragment *f, int nf, bool want_real,
                                  const char *what)
{
    const int n = 200001;
    double far[2] = {0, 0}, near_a[2] = {INFINITY, INFINITY}, near_b[2] = {INFINITY, INFINITY};
    for (int k = 1; k < n - 1; k++) {
        rl_fx_shadow sh;
        rl_vec3 q = rl_v3_madd(a, rl_v3_sub(b, a), (double)k / (n - 1));
        rl_tq_class c = rl_shadow_point(&t15_plane, t15_light, q, &sh);
        if (c == RL_TQ_PARALLEL || rl_tq_real(c) != want_real)
            continue;
        int hit = -1;
        for (int i = 0; i < nf && hit < 0; i++) {
            double s = on_fragment(&f[i], sh.p);
            if (s == s) {
                hit = i;
                far[i] = fmax(far[i], s);
                near_a[i] = fmin(near_a[i], dist(sh.p, f[i].a));
                near_b[i] = fmin(near_b[i], dist(sh.p, f[i].b));
            }
        }
        if (hit < 0)
            fail_msg("%s: sample %d (%s) is on no fragment of %d", what, k, want_real ? "real" : "imaginary", nf);
    }
    for (int i = 0; i < nf; i++) {
        if (!(near_a[i] < 1e-3 && (f[i].kind == RL_FRAG_RAY ? far[i] > 1e3 : near_b[i] < 1e-3)))
            fail_msg("%s: fragment %d (%s) not reached by the samples", what, i, want_real ? "real" : "imaginary");
    }
}

static void test_table_1_5(void **state)
{
    (void)state;
    int counts[3] = {0, 0, 0};
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 4; c++) {
            rl_vec3 a = rl_v3(1, 0.5, t15_z[r]), b = rl_v3(-2, 3, t15_z[c]);
            rl_fx_shadow sa, sb;
            rl_shadow_point(&t15_plane, t15_light, a, &sa);
            rl_shadow_point(&t15_plane, t15_light, b, &sb);
            assert_true(sa.cls == (rl_tq_class)(r == 3 ? RL_TQ_REAL : r));
            assert_true(sb.cls == (rl_tq_class)(c == 3 ? RL_TQ_REAL : c));
            rl_fragment f;
            rl_frag_kind k = rl_shadow_segment(&t15_plane, t15_light, a, b, &f);
            char what[64];
            snprintf(what, sizeof what, "Table 1.5 row %d col %d", r, c);
            rl_frag_kind want = t15_kind[r][c] == 'N' ? RL_FRAG_NONE : t15_kind[r][c] == 'S' ? RL_FRAG_SEGMENT
                                                                                         : RL_FRAG_RAY;
            if (k != want)
                fail_msg("%s: kind %d, table %c", what, (int)k, t15_kind[r][c]);
            assert_true(isfinite(f.a.x) && isfinite(f.b.x));
            counts[k]++;
            check_against_samples(a, b, &f, k != RL_FRAG_NONE, true, what);
            rl_fragment im[2];
            int ni = rl_shadow_segment_imag(&t15_plane, t15_light, a, b, im);
            check_against_samples(a, b, im, ni, false, what);
        }
    /* "Five cases give no shadow, three a segment, eight a half-infinite ray." */
    assert_int_equal(counts[RL_FRAG_NONE], 5);
    assert_int_equal(counts[RL_FRAG_SEGMENT], 3);
    assert_int_equal(counts[RL_FRAG_RAY], 8);
}

/* The imaginary parts and the real part never overlap and the point on the
 * plane (t = 0) and a far light behave as stated. */
static void test_shadow_edge_cases(void **state)
{
    (void)state;
    rl_fx_shadow sh;
    assert_int_equal(rl_shadow_point(&t15_plane, t15_light, rl_v3(1, 1, 0), &sh), RL_TQ_ON_PLANE);
    assert_true(sh.t == 0 && dist(sh.p, rl_v3(1, 1, 0)) == 0);
    assert_int_equal(rl_shadow_point(&t15_plane, t15_light, rl_v3(1, 1, 10), &sh), RL_TQ_PARALLEL);
    assert_true(isfinite(sh.t) && isfinite(sh.p.x));
    /* far light: V_q = -L for every q; nothing is beyond it */
    rl_fx_source far = {true, {1, 0, 2}};
    assert_int_equal(rl_shadow_point(&t15_plane, far, rl_v3(0, 0, 4), &sh), RL_TQ_REAL);
    assert_true(dist(sh.p, rl_v3(-2, 0, 0)) < 1e-15 && sh.t == 2);
    assert_int_equal(rl_shadow_point(&t15_plane, far, rl_v3(0, 0, -400), &sh), RL_TQ_BEHIND);
    rl_fx_source grazing = {true, {1, 0, 0}};
    assert_int_equal(rl_shadow_point(&t15_plane, grazing, rl_v3(0, 0, 4), &sh), RL_TQ_PARALLEL);
    rl_fragment f, im[2];
    assert_int_equal(rl_shadow_segment(&t15_plane, grazing, rl_v3(0, 0, 4), rl_v3(1, 0, 5), &f), RL_FRAG_NONE);
    /* real a, behind b: real [a', d], imaginary [d, b'] */
    rl_vec3 a = rl_v3(1, 0.5, 4), b = rl_v3(-2, 3, -3), sa, sb;
    rl_shadow_point(&t15_plane, t15_light, a, &sh), sa = sh.p;
    rl_shadow_point(&t15_plane, t15_light, b, &sh), sb = sh.p;
    assert_int_equal(rl_shadow_segment(&t15_plane, t15_light, a, b, &f), RL_FRAG_SEGMENT);
    assert_int_equal(rl_shadow_segment_imag(&t15_plane, t15_light, a, b, im), 1);
    assert_true(dist(f.a, sa) < 1e-12 && dist(f.b, im[0].a) < 1e-12 && dist(im[0].b, sb) < 1e-12);
    assert_true(fabs(f.b.z) < 1e-15);
    /* real a, beyond b: imaginary ray from b' away from a' */
    b = rl_v3(-2, 3, 20);
    rl_shadow_point(&t15_plane, t15_light, b, &sh), sb = sh.p;
    assert_int_equal(rl_shadow_segment_imag(&t15_plane, t15_light, a, b, im), 1);
    assert_int_equal(im[0].kind, RL_FRAG_RAY);
    assert_true(dist(im[0].a, sb) < 1e-12 && same_dir(im[0].b, rl_v3_sub(sb, sa), 1e-12));
}

/* ---- mirror: exact and geometric agree (seeded) ---- */

static double rel_err(rl_vec3 a, rl_vec3 b, double scale)
{
    return dist(a, b) / fmax(scale, 1e-300);
}

static rl_vec3 rnd_vec(double lo, double hi)
{
    return rl_v3(test_range(lo, hi), test_range(lo, hi), test_range(lo, hi));
}

static void test_mirror_exact_vs_geometric(void **state)
{
    (void)state;
    test_seed("mirror exact vs geometric");
    int n = 0;
    for (int it = 0; it < 20000; it++) {
        double mag = test_log_range(1e-3, 1e3);
        rl_fx_mirror m = {rl_v3_scale(rnd_vec(-1, 1), mag), rnd_vec(-1, 1), rnd_vec(-1, 1)};
        rl_vec3 N = rl_v3_cross(m.V, m.W);
        rl_fx_source S = {it % 2 == 1, rl_v3_scale(rnd_vec(-1, 1), mag * (it % 2 ? 1 : 3))};
        rl_vec3 q = rl_v3_scale(rnd_vec(-1, 1), mag);
        /* Keep the systems well posed: V, W far from parallel, the observer
         * (and, near, the line from q0 to it) far from the mirror plane. */
        rl_vec3 Sp = S.far ? S.pos : rl_v3_sub(S.pos, m.p0);
        if (rl_v3_len(N) < 0.2 * rl_v3_len(m.V) * rl_v3_len(m.W) ||
            fabs(rl_v3_dot(Sp, N)) < 0.2 * rl_v3_len(Sp) * rl_v3_len(N))
            continue;
        rl_fx_image ex, geo;
        rl_status se = rl_mirror_exact(&m, S, q, &ex), sg = rl_mirror_geometric(&m, S, q, &geo);
        assert_int_equal(se, sg);
        /* near: lambda = -1 puts the line of sight parallel to the mirror */
        if (se != RL_OK || (!S.far && fabs(ex.lambda + 1) < 0.1))
            continue;
        double scale = fmax(fmax(rl_v3_len(q), rl_v3_len(m.p0)), S.far ? 0 : rl_v3_len(S.pos));
        scale = fmax(scale, rl_v3_len(rl_v3_sub(ex.p, m.p0)));
        if (!(rel_err(ex.p, geo.p, scale) <= 1e-12 && rel_err(ex.q0, geo.q0, scale) <= 1e-12 &&
              fabs(ex.lambda - geo.lambda) <= 1e-12 * fmax(1, fabs(ex.lambda)) && ex.real == geo.real))
            fail_msg("case %d: p %g q0 %g lambda %.17g vs %.17g real %d %d", it, rel_err(ex.p, geo.p, scale),
                     rel_err(ex.q0, geo.q0, scale), ex.lambda, geo.lambda, ex.real, geo.real);
        /* 1.146b with 1.147: p - q = M - 2 (M o N^) N^, M = lambda S_p. */
        rl_vec3 n1 = rl_v3_norm(N), Sq = S.far ? S.pos : rl_v3_sub(S.pos, ex.p), M = rl_v3_scale(Sq, ex.lambda);
        rl_vec3 refl = rl_v3_madd(M, n1, -2 * rl_v3_dot(M, n1));
        assert_true(rel_err(rl_v3_sub(ex.p, q), refl, scale) <= 1e-12);
        n++;
    }
    assert_true(n > 5000);
}

static void test_mirror_degenerate(void **state)
{
    (void)state;
    rl_fx_mirror m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rl_fx_image im = {{7, 7, 7}, {7, 7, 7}, 7, 7, 7, true};
    rl_fx_source in_plane = {false, {3, 1, 0}}, along = {true, {1, 2, 0}};
    assert_int_equal(rl_mirror_exact(&m, in_plane, rl_v3(1, 1, 1), &im), RL_ESINGULAR);
    assert_int_equal(rl_mirror_geometric(&m, in_plane, rl_v3(1, 1, 1), &im), RL_ESINGULAR);
    assert_int_equal(rl_mirror_exact(&m, along, rl_v3(1, 1, 1), &im), RL_ESINGULAR);
    assert_int_equal(rl_mirror_geometric(&m, along, rl_v3(1, 1, 1), &im), RL_ESINGULAR);
    assert_true(im.lambda == 7);   /* untouched */
    rl_fragment f;
    assert_int_equal(rl_mirror_segment(&m, in_plane, rl_v3(0, 0, 1), rl_v3(0, 0, -1), &f), RL_FRAG_NONE);
    /* far observer straight above: the image of q is its foot on the mirror */
    rl_fx_source above = {true, {0, 0, 2}};
    assert_int_equal(rl_mirror_exact(&m, above, rl_v3(1, 2, 3), &im), RL_OK);
    assert_true(dist(im.p, rl_v3(1, 2, 0)) < 1e-15 && im.real && fabs(im.lambda - 1.5) < 1e-15);
    assert_int_equal(rl_mirror_exact(&m, above, rl_v3(1, 2, -3), &im), RL_OK);
    assert_false(im.real);
}

/* ---- projection ---- */

static void test_projection(void **state)
{
    (void)state;
    rl_fx_picture xy = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    rl_fx_source S = {false, {0, 0, 10}}, far = {true, {1, 0, 1}};
    rl_vec3 uv;
    assert_true(rl_project_point(&xy, S, rl_v3(1, 2, 5), &uv));
    assert_true(dist(uv, rl_v3(2, 4, 0)) < 1e-15);
    assert_false(rl_project_point(&xy, S, rl_v3(1, 2, 10), &uv));    /* in the observer's plane */
    assert_false(rl_project_point(&xy, S, rl_v3(1, 2, 12), &uv));    /* behind the observer */
    assert_true(rl_project_point(&xy, far, rl_v3(1, 2, 5), &uv));
    assert_true(dist(uv, rl_v3(-4, 2, 0)) < 1e-15);
    /* A ray towards the plane ends at its vanishing point; one that leaves
     * towards the observer's plane goes on as a ray away from it. */
    rl_fragment ray = {RL_FRAG_RAY, {1, 0, 5}, {1, 0, -1}}, out;
    assert_int_equal(rl_project_fragment(&xy, S, &ray, &out), RL_FRAG_SEGMENT);
    assert_true(dist(out.a, rl_v3(2, 0, 0)) < 1e-15 && dist(out.b, rl_v3(10, 0, 0)) < 1e-12);
    ray.b = rl_v3(1, 0, 1);
    assert_int_equal(rl_project_fragment(&xy, S, &ray, &out), RL_FRAG_RAY);
    for (double s = 0.5; s < 5; s += 0.5) {   /* every point of the ray lies on the image ray */
        rl_vec3 p;
        assert_true(rl_project_point(&xy, S, rl_v3_madd(ray.a, ray.b, s), &p));
        double k = rl_v3_dot(rl_v3_sub(p, out.a), out.b) / rl_v3_len2(out.b);
        assert_true(k > 0 && dist(rl_v3_madd(out.a, out.b, k), p) < 1e-12);
    }
    ray.b = rl_v3(0, 1, 0);   /* parallel to the picture */
    assert_int_equal(rl_project_fragment(&xy, S, &ray, &out), RL_FRAG_RAY);
    assert_true(same_dir(out.b, rl_v3(0, 1, 0), 1e-15));
    assert_int_equal(rl_project_fragment(&xy, far, &ray, &out), RL_FRAG_RAY);
    ray.b = far.pos;          /* along the far observer: a point */
    assert_int_equal(rl_project_fragment(&xy, far, &ray, &out), RL_FRAG_SEGMENT);
    assert_true(dist(out.a, out.b) < 1e-15);
}

/* ---- clipping ---- */

static void test_clip_convex_table_1_6(void **state)
{
    (void)state;
    const rl_vec3 sq[4] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    rl_vec3 cw[4];
    for (int i = 0; i < 4; i++)
        cw[i] = sq[3 - i];
    rl_piece p;
    /* a ray starting inside: s from max(s_in, 0) = 0 to s_out */
    rl_fragment ray = {RL_FRAG_RAY, {1, 1, 0}, {2, 0, 0}};
    for (int o = 0; o < 2; o++) {
        assert_int_equal(rl_clip_convex(o ? cw : sq, 4, &ray, &p), 1);
        assert_true(p.s0 == 0 && fabs(p.s1 - 0.5) < 1e-15);
    }
    ray.a = rl_v3(-3, 1, 0);
    assert_int_equal(rl_clip_convex(sq, 4, &ray, &p), 1);
    assert_true(fabs(p.s0 - 1.5) < 1e-15 && fabs(p.s1 - 2.5) < 1e-15);
    ray.b = rl_v3(-1, 0, 0);   /* pointing away */
    assert_int_equal(rl_clip_convex(sq, 4, &ray, &p), 0);
    rl_fragment seg = {RL_FRAG_SEGMENT, {-1, 1, 0}, {1, 1, 0}};
    assert_int_equal(rl_clip_convex(sq, 4, &seg, &p), 1);
    assert_true(fabs(p.s0 - 0.5) < 1e-15 && p.s1 == 1 && dist(p.a, rl_v3(0, 1, 0)) < 1e-15);
    seg.a = rl_v3(-1, 3, 0), seg.b = rl_v3(5, 3, 0);
    assert_int_equal(rl_clip_convex(sq, 4, &seg, &p), 0);
}

static void test_clip_non_convex(void **state)
{
    (void)state;
    /* a U: two arms x in [0,1] and [2,3] above y = 1 */
    const rl_vec3 u[8] = {{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {2, 3, 0}, {2, 1, 0}, {1, 1, 0}, {1, 3, 0}, {0, 3, 0}};
    rl_piece p[4];
    rl_fragment seg = {RL_FRAG_SEGMENT, {-1, 2, 0}, {4, 2, 0}};
    assert_int_equal(rl_clip_polygon(u, 8, &seg, p, 4), 2);
    assert_true(fabs(p[0].s0 - 0.2) < 1e-15 && fabs(p[0].s1 - 0.4) < 1e-15);
    assert_true(fabs(p[1].s0 - 0.6) < 1e-15 && fabs(p[1].s1 - 0.8) < 1e-15);
    assert_int_equal(rl_clip_polygon(u, 8, &seg, p, 1), -1);   /* too many pieces for max */
    rl_fragment ray = {RL_FRAG_RAY, {-1, 2, 0}, {1, 0, 0}};
    assert_int_equal(rl_clip_polygon(u, 8, &ray, p, 4), 2);
    assert_true(fabs(p[0].s0 - 1) < 1e-15 && fabs(p[1].s1 - 4) < 1e-15);
    /* along the bottom of the notch: boundary counts as inside, one piece */
    seg.a = rl_v3(-1, 1, 0), seg.b = rl_v3(4, 1, 0);
    assert_int_equal(rl_clip_polygon(u, 8, &seg, p, 4), 1);
    assert_true(fabs(p[0].s0 - 0.2) < 1e-15 && fabs(p[0].s1 - 0.8) < 1e-15);
    /* through a vertex of the notch, from inside: one piece */
    seg.a = rl_v3(0.5, 0.5, 0), seg.b = rl_v3(2.5, 2.5, 0);
    int k = rl_clip_polygon(u, 8, &seg, p, 4);
    assert_int_equal(k, 2);
    assert_true(p[0].s0 == 0 && fabs(p[0].s1 - 0.25) < 1e-15 && fabs(p[1].s0 - 0.75) < 1e-15 && p[1].s1 == 1);
}

/* Convex clipper, general clipper, ray and very long segment: the same
 * pieces on random convex polygons (seeded). */
static void test_clip_ray_vs_long_segment(void **state)
{
    (void)state;
    test_seed("clip ray vs long segment");
    const double L = 1e6;
    int hits = 0;
    for (int it = 0; it < 5000; it++) {
        int n = 3 + (int)(test_uniform() * 10);
        rl_vec3 poly[13], c = rnd_vec(-5, 5);
        double r = test_range(0.5, 4), ph = test_range(0, 2 * RL_PI);
        for (int i = 0; i < n; i++) {
            double a = ph + 2 * RL_PI * i / n;
            poly[i] = rl_v3(c.x + r * cos(a), c.y + r * sin(a), 0);
        }
        rl_fragment ray = {RL_FRAG_RAY, rnd_vec(-10, 10), rnd_vec(-1, 1)}, seg;
        ray.a.z = ray.b.z = 0;
        seg = (rl_fragment){RL_FRAG_SEGMENT, ray.a, rl_v3_madd(ray.a, ray.b, L)};
        rl_piece pr, ps, pg[4];
        int kr = rl_clip_convex(poly, n, &ray, &pr), ks = rl_clip_convex(poly, n, &seg, &ps);
        int kg = rl_clip_polygon(poly, n, &ray, pg, 4);
        assert_int_equal(kr, ks);
        assert_int_equal(kr, kg);
        if (!kr)
            continue;
        hits++;
        double scale = rl_v3_len(ray.a) + r + rl_v3_len(c);
        assert_true(dist(pr.a, ps.a) < 1e-8 * scale && dist(pr.b, ps.b) < 1e-8 * scale);
        assert_true(dist(pr.a, pg[0].a) < 1e-12 * scale && dist(pr.b, pg[0].b) < 1e-12 * scale);
        assert_true(fabs(ps.s0 * L - pr.s0) < 1e-8 * (1 + pr.s0) && fabs(ps.s1 * L - pr.s1) < 1e-8 * (1 + pr.s1));
    }
    assert_true(hits > 500);
}

/* ---- the scene wiring: the effect blocks of the bundled scenes ---- */

/* Load a bundled scene and evaluate its first effect at gamma index g. */
static rl_scene *load_run(const char *path, int g, rl_fx_run *run)
{
    rl_scene *s = NULL;
    rl_diag d = {0};
    char why[256] = "";
    if (rl_scene_load(path, &s, &d) != RL_OK)
        fail_msg("%s:%d:%d: %s", path, d.line, d.col, d.msg);
    if (rl_fx_run_eval(s, 0, g, 0, run, why, sizeof why) != RL_OK)
        fail_msg("%s: %s", path, why);
    return s;
}

static void test_scene_example_1_10(void **state)
{
    (void)state;
    rl_fx_run run;
    char why[256];
    rl_scene *s = load_run("scenes/example-1.10.rl", 0, &run);
    assert_int_equal(s->neffects, 1);
    assert_int_equal(s->effects[0].kind, RL_EFFECT_SHADOW);
    assert_int_equal(rl_fx_ngamma(&s->effects[0]), 3);
    assert_int_equal(run.npoints, 4);
    for (int i = 0; i < 4; i++) {
        book_vec(run.points[i].img.p, e110_book[i].p, "scene p'_i");
        assert_int_equal(run.points[i].multiplicity, i != 2);
    }
    assert_true(run.side_visible);
    int nseg = 0, nray = 0;
    for (int i = 0; i < run.nedges; i++)
        nseg += run.edges[i].frag.kind == RL_FRAG_SEGMENT, nray += run.edges[i].frag.kind == RL_FRAG_RAY;
    assert_true(run.nedges == 6 && nseg == 3 && nray == 3);
    rl_fx_run_free(&run);
    /* gamma 1.5: the light at [6 3 1.5] */
    assert_int_equal(rl_fx_run_eval(s, 0, 1, 0, &run, why, sizeof why), RL_OK);
    assert_true(run.gamma == 1.5 && dist(run.light.pos, rl_v3(6, 3, 1.5)) == 0);
    rl_fx_run_free(&run);
    rl_fx_run_free(NULL);
    rl_scene_free(s);
}

static void test_scene_example_1_12(void **state)
{
    (void)state;
    rl_fx_run run;
    char why[256];
    rl_scene *s = load_run("scenes/example-1.12.rl", 0, &run);
    assert_int_equal(run.npoints, 4);
    for (int i = 0; i < 4; i++) {
        book_vec(run.points[i].img.q0, e112_book[i].p0, "scene p0_i");
        book_num(run.points[i].img.v, e112_book[i].v, "scene v_i");
    }
    int found = 0, clipped = 0;
    for (int i = 0; i < run.nedges; i++) {
        const rl_fx_edge *e = &run.edges[i];
        int other = e->va == 3 ? e->vb : e->vb == 3 ? e->va : -1;
        if (other >= 0) {
            assert_true(e->has_d);
            book_vec(e->d, e112_d[other], "scene d_i4");
            found++;
        }
        assert_int_equal(e->frag.kind, RL_FRAG_SEGMENT);
        clipped += e->npieces > 0;
        /* every clipped piece lies inside the projected mirror */
        for (int k = 0; k < e->npieces; k++) {
            rl_vec3 mid = rl_v3_scale(rl_v3_add(e->pieces[k].a, e->pieces[k].b), 0.5);
            assert_true(rl_polygon_contains(run.outline_proj, run.noutline, rl_v3(0, 0, 1), mid));
            assert_true(e->pieces[k].s0 >= 0 && e->pieces[k].s1 <= 1 && e->pieces[k].s0 < e->pieces[k].s1);
        }
    }
    assert_int_equal(found, 3);
    assert_true(clipped >= 4 && clipped < 6);   /* the image of p0_1 d14 is not seen in the mirror */
    rl_fx_run_free(&run);
    assert_int_equal(rl_fx_run_eval(s, 0, 2, 0, &run, why, sizeof why), RL_OK);
    assert_true(run.gamma == 5 && dist(run.observer.pos, rl_v3(5, 5, 5 * sqrt(8))) < 1e-12);
    rl_fx_run_free(&run);
    assert_int_equal(rl_fx_run_eval(s, 0, 0, 5, &run, why, sizeof why), RL_OK);
    assert_int_equal(run.npoints, 6 * 5);
    rl_fx_run_free(&run);
    rl_scene_free(s);
}

/* ---- the effect block's grammar ---- */

static const char prelude[] = "object p { polygon vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 }\n"
                              "object c { points vertex 0 0 1 }\nlight l { point 0 0 5 }\n";

static void test_effect_grammar(void **state)
{
    (void)state;
    static const struct {
        const char *block;
        int status, col;
        const char *msg;
    } cases[] = {
        {"effect e { kind shadow object c on p light l gamma 1 2.5 observer far 0 0 1 picture zx per_edge 7 }", 0,
         0, NULL},
        {"effect e { kind glare object c on p }", RL_ESYNTAX, 17, "shadow, mirror or refraction"},
        {"effect e { kind shadow object c on p light l gamma 0 }", RL_EINVAL, 52, "positive"},
        {"effect e { kind shadow object c on p light l gamma }", RL_ESYNTAX, 46, "at least one"},
        {"effect e { kind mirror object c on p observer near 1 2 3 }", RL_ESYNTAX, 47, "observer"},
        {"effect e { kind mirror object c on p observer far 0 0 0 }", RL_EINVAL, 51, "nonzero"},
        {"effect e { kind mirror object c on p picture uv }", RL_ESYNTAX, 46, "picture is"},
        {"effect e { kind mirror object c on p per_edge 1 }", RL_EINVAL, 47, "per_edge"},
        {"effect e { kind shadow object c on p }", RL_ESYNTAX, 8, "needs a light"},
        {"effect e { kind mirror object c }", RL_ESYNTAX, 8, "needs kind, object and on"},
        {"effect e { kind mirror object c on p colour red }", RL_ESYNTAX, 38, "unknown effect key"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[1024];
        snprintf(text, sizeof text, "%s%s\n", prelude, cases[i].block);
        rl_scene *s = NULL;
        rl_diag d = {0};
        rl_status st = rl_scene_parse(text, "t.rl", &s, &d);
        if ((int)st != cases[i].status)
            fail_msg("case %zu: status %d (%s)", i, (int)st, d.msg);
        if (st == RL_OK) {
            const rl_effect *e = &s->effects[0];
            assert_true(e->kind == RL_EFFECT_SHADOW && e->ngamma == 2 && e->gamma[1] == 2.5);
            assert_true(e->has_observer && e->observer_far && e->picture == RL_PICTURE_ZX && e->per_edge == 7);
            assert_string_equal(rl_effect_kind_name(e->kind), "shadow");
            rl_scene_free(s);
            continue;
        }
        if (d.line != 4 || d.col != cases[i].col || !strstr(d.msg, cases[i].msg))
            fail_msg("case %zu: %d:%d: %s", i, d.line, d.col, d.msg);
    }
}

/* What is not done yet says so instead of answering wrongly. */
static void test_not_yet(void **state)
{
    (void)state;
    rl_scene *s = test_scene("object b { cylinder center 0 0 0 axis 0 1 0 radius 1 }\n"
                             "object c { points vertex 0 0 3 }\n"
                             "object p { plane point 0 0 -2 normal 0 0 1 }\nlight l { point 0 0 9 }\n"
                             "effect e { kind mirror object c on b observer far 0 0 1 picture xy }\n"
                             "effect r { kind refraction object c on p observer far 0 0 1 picture xy }\n"
                             "effect v { kind mirror object c on p picture view observer far 0 0 1 }\n"
                             "effect x { kind mirror object p on p picture xy observer far 0 0 1 }\n");
    rl_fx_run run;
    char why[256];
    assert_int_equal(rl_fx_run_eval(s, 0, 0, 0, &run, why, sizeof why), RL_EINVAL);
    assert_non_null(strstr(why, "not yet: mirror effects on a quadric surface without parameters or a finite box"));
    assert_int_equal(rl_fx_run_eval(s, 1, 0, 0, &run, why, sizeof why), RL_EINVAL);
    assert_non_null(strstr(why, "not yet: refraction on a plane"));
    assert_int_equal(rl_fx_run_eval(s, 2, 0, 0, &run, why, sizeof why), RL_EINVAL);
    assert_non_null(strstr(why, "camera"));
    assert_int_equal(rl_fx_run_eval(s, 3, 0, 0, &run, why, sizeof why), RL_EINVAL);
    assert_non_null(strstr(why, "not a polyhedron"));
    assert_int_equal(rl_fx_run_eval(s, 0, 1, 0, &run, why, sizeof why), RL_EINVAL);
    rl_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_example_1_10_points),
        cmocka_unit_test(test_example_1_10_segments),
        cmocka_unit_test(test_example_1_10_gamma),
        cmocka_unit_test(test_example_1_12_points),
        cmocka_unit_test(test_example_1_12_segments),
        cmocka_unit_test(test_example_1_12_gamma),
        cmocka_unit_test(test_example_1_12_clip_by_mirror),
        cmocka_unit_test(test_table_1_5),
        cmocka_unit_test(test_shadow_edge_cases),
        cmocka_unit_test(test_mirror_exact_vs_geometric),
        cmocka_unit_test(test_mirror_degenerate),
        cmocka_unit_test(test_projection),
        cmocka_unit_test(test_clip_convex_table_1_6),
        cmocka_unit_test(test_clip_non_convex),
        cmocka_unit_test(test_clip_ray_vs_long_segment),
        cmocka_unit_test(test_scene_example_1_10),
        cmocka_unit_test(test_scene_example_1_12),
        cmocka_unit_test(test_effect_grammar),
        cmocka_unit_test(test_not_yet),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
