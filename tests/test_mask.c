/* test_mask.c: masks, IoU, outlines, distance transform, silhouette band
 * (compare/rl_mask.h), and a doctored mask failing its verdict. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_mask.h"
#include "rl_verdict.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static uint64_t g_seed;

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Pixel centres (x, y) with (x - cx)^2 + (y - cy)^2 <= r^2. */
static rl_mask *disc(int w, int h, double cx, double cy, double r)
{
    rl_mask *m = rl_mask_create(w, h);
    assert_non_null(m);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double dx = x - cx, dy = y - cy;
            m->data[y * w + x] = dx * dx + dy * dy <= r * r;
        }
    return m;
}

/* Pixels x0 <= x < x1, y0 <= y < y1. */
static rl_mask *rect(int w, int h, int x0, int y0, int x1, int y1)
{
    rl_mask *m = rl_mask_create(w, h);
    assert_non_null(m);
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            m->data[y * w + x] = 1;
    return m;
}

static void test_create_count(void **state)
{
    (void)state;
    assert_null(rl_mask_create(0, 3));
    assert_null(rl_mask_create(3, -2));
    rl_mask *m = rect(10, 8, 2, 3, 7, 5);
    assert_int_equal(rl_mask_count(m), 10);
    rl_mask_free(m);
    rl_mask_free(NULL);
}

static void test_from_image(void **state)
{
    (void)state;
    rl_image *img = rl_image_create(4, 1, 4); /* RGBA */
    assert_non_null(img);
    const float px[4][4] = {{0.1f, 0.2f, 0.3f, 1.0f},
                            {0.6f, 0.0f, 0.0f, 1.0f},
                            {0.0f, 0.0f, 0.5f, 1.0f},  /* on the threshold */
                            {0.0f, 0.0f, 0.0f, 0.9f}}; /* only alpha high */
    memcpy(img->data, px, sizeof px);
    rl_mask *m = NULL;
    assert_int_equal(rl_mask_from_image(img, -1, 0.5f, 0, &m, NULL), RL_OK);
    const unsigned char want_max[4] = {0, 1, 0, 0};
    assert_memory_equal(m->data, want_max, 4);
    rl_mask_free(m);
    assert_int_equal(rl_mask_from_image(img, 2, 0.25f, 1, &m, NULL), RL_OK);
    const unsigned char want_inv[4] = {0, 1, 0, 1}; /* blue <= 0.25 */
    assert_memory_equal(m->data, want_inv, 4);
    rl_mask_free(m);
    rl_diag d = {0};
    m = (rl_mask *)&d;
    assert_int_equal(rl_mask_from_image(img, 4, 0.5f, 0, &m, &d), RL_EINVAL);
    assert_null(m);
    assert_true(d.set);
    rl_image_free(img);
}

/* A = [2,12) x [3,9): 60 px; B = [7,17) x [5,13): 80 px; A and B share
 * [7,12) x [5,9): 20 px, so IoU = 20 / 120 exactly. */
static void test_iou_rectangles_exact(void **state)
{
    (void)state;
    rl_mask *a = rect(20, 16, 2, 3, 12, 9), *b = rect(20, 16, 7, 5, 17, 13);
    rl_mask_overlap ov;
    assert_int_equal(rl_mask_iou(a, b, &ov, NULL), RL_OK);
    assert_int_equal(ov.both, 20);
    assert_int_equal(ov.only_a, 40);
    assert_int_equal(ov.only_b, 60);
    assert_int_equal(ov.neither, 320 - 120);
    assert_true(ov.iou == 20.0 / 120.0);
    assert_int_equal(rl_mask_iou(a, a, &ov, NULL), RL_OK);
    assert_true(ov.iou == 1.0);
    rl_mask *e = rl_mask_create(20, 16), *c = rect(20, 16, 0, 0, 1, 1);
    assert_int_equal(rl_mask_iou(e, e, &ov, NULL), RL_OK);
    assert_true(ov.iou == 1.0); /* two empty masks agree */
    assert_int_equal(rl_mask_iou(e, c, &ov, NULL), RL_OK);
    assert_true(ov.iou == 0.0);
    rl_mask *small = rl_mask_create(19, 16);
    rl_diag d = {0};
    assert_int_equal(rl_mask_iou(a, small, &ov, &d), RL_EINVAL);
    assert_non_null(strstr(d.msg, "size"));
    rl_mask_free(a);
    rl_mask_free(b);
    rl_mask_free(c);
    rl_mask_free(e);
    rl_mask_free(small);
}

/* Two discs of radius R, centres D apart.  Analytic: lens area
 * I = 2 R^2 acos(D / 2R) - (D / 2) sqrt(4 R^2 - D^2), union U = 2 pi R^2 - I.
 * Counting pixel centres instead of area errs only in pixels that cross the
 * region's boundary, each by at most 1, and their centres lie within sqrt(2)/2
 * of it: at most sqrt(2) L + 4 of them for a boundary of length L (the 4 for
 * the corners of the lens).  L_I = 4 R acos(D / 2R), L_U = 4 pi R - L_I.
 * The IoU from counts must lie in [(I - eI)/(U + eU), (I + eI)/(U - eU)]. */
static void test_iou_discs_analytic(void **state)
{
    (void)state;
    const double R = 50.0, D = 37.0, cx = 90.3, cy = 101.7;
    rl_mask *a = disc(256, 200, cx, cy, R), *b = disc(256, 200, cx + D, cy, R);
    rl_mask_overlap ov;
    assert_int_equal(rl_mask_iou(a, b, &ov, NULL), RL_OK);
    double alpha = acos(D / (2 * R));
    double I = 2 * R * R * alpha - D / 2 * sqrt(4 * R * R - D * D);
    double U = 2 * M_PI * R * R - I;
    double LI = 4 * R * alpha, LU = 4 * M_PI * R - LI;
    double eI = sqrt(2.0) * LI + 4, eU = sqrt(2.0) * LU + 4;
    double lo = (I - eI) / (U + eU), hi = (I + eI) / (U - eU);
    print_message("disc IoU %.5f, analytic %.5f, allowed [%.5f, %.5f]\n",
                  ov.iou, I / U, lo, hi);
    assert_true(ov.iou >= lo && ov.iou <= hi);
    /* The counts themselves obey the same bound. */
    assert_true(fabs((double)ov.both - I) <= eI);
    assert_true(fabs((double)(ov.both + ov.only_a + ov.only_b) - U) <= eU);
    rl_mask_free(a);
    rl_mask_free(b);
}

static void test_outline(void **state)
{
    (void)state;
    /* A 5x5 square: its 16 rim pixels, not its 9 inner ones. */
    rl_mask *m = rect(9, 9, 2, 2, 7, 7), *o = NULL;
    assert_int_equal(rl_mask_outline(m, &o, NULL), RL_OK);
    assert_int_equal(rl_mask_count(o), 16);
    for (int y = 0; y < 9; y++)
        for (int x = 0; x < 9; x++) {
            int in = x >= 2 && x < 7 && y >= 2 && y < 7;
            int rim = in && (x == 2 || x == 6 || y == 2 || y == 6);
            assert_int_equal(o->data[y * 9 + x], rim);
        }
    rl_mask_free(o);
    rl_mask_free(m);
    /* The image edge is not an outline: a full mask has none; a mask
     * touching the left edge has none there. */
    m = rect(6, 4, 0, 0, 6, 4);
    assert_int_equal(rl_mask_outline(m, &o, NULL), RL_OK);
    assert_int_equal(rl_mask_count(o), 0);
    rl_mask_free(o);
    rl_mask_free(m);
    m = rect(6, 4, 0, 0, 3, 4); /* columns 0..2, full height */
    assert_int_equal(rl_mask_outline(m, &o, NULL), RL_OK);
    assert_int_equal(rl_mask_count(o), 4); /* column 2 only */
    for (int y = 0; y < 4; y++)
        assert_int_equal(o->data[y * 6 + 2], 1);
    rl_mask_free(o);
    rl_mask_free(m);
}

/* The distance transform equals the brute-force minimum exactly (integer
 * squared distances), on seeded random masks of random size and density,
 * including empty and full masks and single rows and columns. */
static void test_edt_brute_force(void **state)
{
    (void)state;
    uint64_t s = g_seed;
    for (int trial = 0; trial < 300; trial++) {
        int w = 1 + (int)(splitmix(&s) % 41), h = 1 + (int)(splitmix(&s) % 41);
        /* density: 0, 1 in 1000, ..., 1 (full) */
        static const unsigned per_mille[] = {0, 1, 5, 20, 100, 300, 700, 1000};
        unsigned pm = per_mille[trial % 8];
        rl_mask *m = rl_mask_create(w, h);
        assert_non_null(m);
        for (int i = 0; i < w * h; i++)
            m->data[i] = splitmix(&s) % 1000 < pm;
        if (trial % 8 == 1 && rl_mask_count(m) == 0) /* make a lone pixel */
            m->data[(size_t)(splitmix(&s) % (uint64_t)(w * h))] = 1;
        double *dt = malloc(sizeof *dt * (size_t)(w * h));
        assert_non_null(dt);
        assert_int_equal(rl_mask_edt(m, dt, NULL), RL_OK);
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                double best = INFINITY;
                for (int v = 0; v < h; v++)
                    for (int u = 0; u < w; u++)
                        if (m->data[v * w + u]) {
                            double e = (double)((u - x) * (u - x)
                                                + (v - y) * (v - y));
                            best = e < best ? e : best;
                        }
                if (dt[y * w + x] != best)
                    fail_msg("seed %llu trial %d (%dx%d): pixel (%d,%d) edt "
                             "%g, brute force %g",
                             (unsigned long long)g_seed, trial, w, h, x, y,
                             dt[y * w + x], best);
            }
        free(dt);
        rl_mask_free(m);
    }
}

/* Concentric squares, B grown by k on every side.  Every rim pixel of A has
 * B's rim exactly k away straight out and nothing nearer, so A -> B is k,
 * mean and max, exactly; from B back, B's corner is k sqrt(2) from A's. */
static void test_outline_distance_squares_exact(void **state)
{
    (void)state;
    for (int k = 1; k <= 6; k++) {
        rl_mask *a = rect(64, 64, 20, 22, 40, 38);
        rl_mask *b = rect(64, 64, 20 - k, 22 - k, 40 + k, 38 + k);
        rl_outline_dist od;
        assert_int_equal(rl_mask_outline_distance(a, b, &od, NULL), RL_OK);
        assert_int_equal(od.n_a, 2 * 20 + 2 * 16 - 4);
        assert_true(od.mean_ab == k);
        assert_true(od.max_ab == k);
        assert_true(od.max_ba == sqrt(2.0 * k * k));
        assert_true(od.max == od.max_ba);
        assert_true(od.mean_ba > k && od.mean_ba < k * sqrt(2.0));
        rl_mask_free(a);
        rl_mask_free(b);
    }
}

/* A disc of radius r and the same disc shifted by k whole pixels along x.
 *
 * Max: exactly k.  B is A translated by (k, 0), so every rim pixel p of A
 * has p + (k, 0) on B's rim: the distance is <= k.  A's leftmost rim pixel
 * has every pixel of B's rim at x >= its own x + k: the distance is >= k.
 * The same holds from B with the rightmost pixel; sqrt(k^2) is exact.
 *
 * Mean: not k.  For circles the distance from the point at angle t on A to
 * B is |sqrt(r^2 - 2 r k cos t + k^2) - r|, about k |cos t|, whose mean is
 * 2k/pi = 0.64k.  The mean here is over rim pixels, which are spaced one per
 * step of the major axis, so a pixel at angle t stands for arc length
 * 1/max(|cos t|, |sin t|): the expectation m(k) weights the continuous
 * distance by max(|cos t|, |sin t|) (0.631k for r >> k).  The pixel values
 * differ from m(k) by the staircase of both rims; measured for r = 10..60,
 * k = 1..8: |mean - m(k)| <= 0.17 px.  Tolerance: 0.25 px.  (The rigorous
 * bound, 1 px for the rim of A off its circle plus 1 for B's, is too loose
 * to test anything.) */
static void test_outline_distance_shifted_disc(void **state)
{
    (void)state;
    const double r = 40.0, cx = 70.3, cy = 71.7;
    const int ks[] = {1, 2, 3, 5, 8};
    for (size_t i = 0; i < sizeof ks / sizeof ks[0]; i++) {
        int k = ks[i];
        rl_mask *a = disc(160, 150, cx, cy, r);
        rl_mask *b = disc(160, 150, cx + k, cy, r);
        rl_outline_dist od;
        assert_int_equal(rl_mask_outline_distance(a, b, &od, NULL), RL_OK);
        const int N = 200000;
        double sw = 0.0, swd = 0.0;
        for (int j = 0; j < N; j++) {
            double t = 2 * M_PI * (j + 0.5) / N;
            double dist = fabs(sqrt(r * r - 2 * r * k * cos(t) + k * k) - r);
            double wt = fmax(fabs(cos(t)), fabs(sin(t)));
            sw += wt;
            swd += wt * dist;
        }
        double m = swd / sw;
        print_message("disc r=%g shifted %d px: max %.4f, mean %.4f, "
                      "expected %.4f\n", r, k, od.max, od.mean, m);
        assert_true(od.max_ab == k && od.max_ba == k && od.max == k);
        assert_true(fabs(od.mean - m) <= 0.25);
        assert_true(fabs(od.mean_ab - m) <= 0.25);
        assert_true(fabs(od.mean_ba - m) <= 0.25);
        rl_mask_free(a);
        rl_mask_free(b);
    }
}

static void test_outline_distance_degenerate(void **state)
{
    (void)state;
    rl_mask *a = disc(40, 40, 20, 20, 8), *e = rl_mask_create(40, 40);
    rl_outline_dist od;
    assert_int_equal(rl_mask_outline_distance(a, a, &od, NULL), RL_OK);
    assert_true(od.mean == 0.0 && od.max == 0.0);
    assert_true(od.n_a > 0 && od.n_a == od.n_b);
    assert_int_equal(rl_mask_outline_distance(e, e, &od, NULL), RL_OK);
    assert_true(od.mean == 0.0 && od.max == 0.0);
    /* A shape against nothing is infinitely far, not an error. */
    assert_int_equal(rl_mask_outline_distance(a, e, &od, NULL), RL_OK);
    assert_true(isinf(od.mean) && isinf(od.max) && isinf(od.max_ab));
    assert_true(od.max_ba == 0.0 && od.n_b == 0);
    rl_mask_free(a);
    rl_mask_free(e);
}

/* Two objects side by side (id 1 for x < 4, id 2 for x >= 4) and a
 * one-pixel object (id 3) at (1, 1): the band is columns 3 and 4 (12 px) and
 * the 3x3 block around (1, 1) (9 px), 21 in all. */
static void test_silhouette_band(void **state)
{
    (void)state;
    enum { W = 8, H = 6 };
    int ids[W * H];
    rl_image *img = rl_image_create(W, H, 3);
    assert_non_null(img);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            ids[y * W + x] = x < 4 ? 1 : 2;
    ids[1 * W + 1] = 3;
    for (int i = 0; i < W * H; i++) /* the same ids as colours */
        img->data[3 * i + (ids[i] - 1)] = 1.0f;
    rl_mask *band = NULL, *band2 = NULL;
    assert_int_equal(rl_mask_band(ids, W, H, &band, NULL), RL_OK);
    assert_int_equal(rl_mask_band_image(img, &band2, NULL), RL_OK);
    assert_int_equal(rl_mask_count(band), 21);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int want = x == 3 || x == 4 || (x <= 2 && y <= 2);
            assert_int_equal(band->data[y * W + x], want);
        }
    assert_memory_equal(band->data, band2->data, W * H);
    rl_mask_free(band);
    rl_mask_free(band2);
    rl_image_free(img);
    /* One object everywhere: no band. */
    for (int i = 0; i < W * H; i++)
        ids[i] = 7;
    assert_int_equal(rl_mask_band(ids, W, H, &band, NULL), RL_OK);
    assert_int_equal(rl_mask_count(band), 0);
    rl_mask_free(band);
}

static void test_diff_image(void **state)
{
    (void)state;
    rl_mask *a = rect(4, 1, 0, 0, 2, 1), *b = rect(4, 1, 1, 0, 3, 1);
    rl_image *img = NULL;
    assert_int_equal(rl_mask_diff_image(a, b, &img, NULL), RL_OK);
    assert_int_equal(img->channels, 3);
    const float want[12] = {1, 0, 0, 0.5f, 0.5f, 0.5f, 0, 1, 0, 0, 0, 0};
    assert_memory_equal(img->data, want, sizeof want);
    rl_image_free(img);
    rl_mask_free(a);
    rl_mask_free(b);
}

/* The solver's shadow and a copy doctored with a 6x6 blob away from it:
 * the honest copy passes IoU and outline checks, the doctored one fails. */
static void test_doctored_mask_fails(void **state)
{
    (void)state;
    const rl_limit iou_lim = {"IoU", 1, 0.995, 0.99};
    const rl_limit dist_lim = {"max outline distance", 0, 1.0, 2.0};
    rl_mask *solver = disc(96, 96, 40.5, 47.5, 20);
    rl_mask *pov = disc(96, 96, 40.5, 47.5, 20);
    rl_mask_overlap ov;
    rl_outline_dist od;
    assert_int_equal(rl_mask_iou(solver, pov, &ov, NULL), RL_OK);
    assert_int_equal(rl_mask_outline_distance(solver, pov, &od, NULL), RL_OK);
    assert_int_equal(rl_verdict_value(&iou_lim, ov.iou), RL_PASS);
    assert_int_equal(rl_verdict_value(&dist_lim, od.max), RL_PASS);
    for (int y = 10; y < 16; y++)
        for (int x = 80; x < 86; x++)
            pov->data[y * 96 + x] = 1;
    assert_int_equal(rl_mask_iou(solver, pov, &ov, NULL), RL_OK);
    assert_int_equal(rl_mask_outline_distance(solver, pov, &od, NULL), RL_OK);
    assert_int_equal(ov.only_b, 36);
    assert_int_equal(rl_verdict_value(&iou_lim, ov.iou), RL_FAIL);
    assert_int_equal(rl_verdict_value(&dist_lim, od.max), RL_FAIL);
    assert_true(od.max_ab < 1e-12); /* the solver's rim is all in POV's */
    rl_mask_free(solver);
    rl_mask_free(pov);
}

int main(void)
{
    const char *env = getenv("RAYLAB_SEED");
    g_seed = env && *env ? strtoull(env, NULL, 0) : 20240607u;
    printf("test_mask: seed %llu (set RAYLAB_SEED to override)\n",
           (unsigned long long)g_seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_create_count),
        cmocka_unit_test(test_from_image),
        cmocka_unit_test(test_iou_rectangles_exact),
        cmocka_unit_test(test_iou_discs_analytic),
        cmocka_unit_test(test_outline),
        cmocka_unit_test(test_edt_brute_force),
        cmocka_unit_test(test_outline_distance_squares_exact),
        cmocka_unit_test(test_outline_distance_shifted_disc),
        cmocka_unit_test(test_outline_distance_degenerate),
        cmocka_unit_test(test_silhouette_band),
        cmocka_unit_test(test_diff_image),
        cmocka_unit_test(test_doctored_mask_fails),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
