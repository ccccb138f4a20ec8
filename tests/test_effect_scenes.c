/* Curved effects through the scene (raylab effect's path: the kinds'
 * params entries, the start rule, breaks, fragments), checked by code of
 * this file only:
 *   - every reported image satisfies its system to 1e-10 (relative to
 *     1 + |p| + |q|) and lies on the surface, with the surface and its
 *     normal computed here from the formulas, not from the solver;
 *   - a dense brute-force scan of the parameter domain (a grid of the
 *     direction mismatch, local minima refined by Gauss-Newton on two
 *     unknowns) finds no image the solver missed, on an explicit surface
 *     and on an ellipsoid with cross terms (neither is a bundled scene);
 *   - Example 1.11: the start rule finds every image the book's 24 starts
 *     find, and more;
 *   - Example 1.13: p1 and p4 have no refracted image (SPEC 5.3). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "curved_impl.h"
#include "rl_surface.h"
#include "rl_effect_eval.h"
#include "util.h"

#define REL_TOL 1e-10

/* ---- surfaces, written out here ---- */

typedef struct surf {
    int kind;                   /* 0: explicit wave, 1: ellipsoid (p - c) A (p - c) = 1, 2: Example 1.7,
                                   3: torus (R 2, r 1, about y), 4: cylinder x^2 + z^2 = 1, |y| <= 2,
                                   5: cone x^2 + z^2 = t^2 (2 - y)^2, t = tan 30 deg, -1 <= y <= 2 */
    double A[3][3], c[3];
} surf;

static double wave(double x, double z, double *fx, double *fz)
{
    *fx = 0.4 * 1.3 * cos(1.3 * x) * cos(0.7 * z) + 0.05;
    *fz = -0.4 * 0.7 * sin(1.3 * x) * sin(0.7 * z);
    return 0.4 * sin(1.3 * x) * cos(0.7 * z) + 0.05 * x;
}

static double ex17(double x, double z, double *fx, double *fz)
{
    double e = exp(-0.02 * (x * x + z * z)), cx = cos(x), cz = cos(0.5 * z);
    *fx = e * (-0.04 * x * cx - sin(x)) * cz;
    *fz = e * cx * (-0.04 * z * cz - 0.5 * sin(0.5 * z));
    return e * cx * cz;
}

#define CONE_T 0.57735026918962573

/* The implicit kinds (3, 4, 5): f and grad f at p. */
static double implicit_f(const surf *s, rl_vec3 p, rl_vec3 *N)
{
    if (s->kind == 3) {
        double k = rl_v3_len2(p) + 3;
        *N = rl_v3(4 * k * p.x - 32 * p.x, 4 * k * p.y, 4 * k * p.z - 32 * p.z);
        return k * k - 16 * (p.x * p.x + p.z * p.z);
    }
    double h = s->kind == 5 ? 2 - p.y : 0, t2 = CONE_T * CONE_T;
    *N = rl_v3(2 * p.x, 2 * t2 * h, 2 * p.z);
    return p.x * p.x + p.z * p.z - (s->kind == 5 ? t2 * h * h : 1);
}

/* Signed distance-like value on the surface and the normal at p. */
static double surf_f(const surf *s, rl_vec3 p, rl_vec3 *N)
{
    if (s->kind >= 3)
        return implicit_f(s, p, N);
    if (s->kind != 1) {
        double fx, fz, y = s->kind == 0 ? wave(p.x, p.z, &fx, &fz) : ex17(p.x, p.z, &fx, &fz);
        *N = rl_v3(-fx, 1, -fz);
        return p.y - y;
    }
    double d[3] = {p.x - s->c[0], p.y - s->c[1], p.z - s->c[2]}, g[3] = {0, 0, 0}, f = -1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            f += d[i] * s->A[i][j] * d[j];
            g[i] += 2 * s->A[i][j] * d[j];
        }
    *N = rl_v3(g[0], g[1], g[2]);
    return f;
}

/* Whether grid parameter a (which 0) or b (1) goes round (wraps). */
static bool wraps(const surf *s, int which)
{
    return s->kind == 3 || (which == 1 && (s->kind == 1 || s->kind == 5)) || (which == 0 && s->kind == 4);
}

/* The surface point of grid parameters (a, b) in [0, 1]^2. */
static rl_vec3 surf_at(const surf *s, double a, double b)
{
    double A = 2 * RL_PI * a, B = 2 * RL_PI * b;
    if (s->kind == 3)
        return rl_v3((2 + cos(B)) * cos(A), sin(B), (2 + cos(B)) * sin(A));
    if (s->kind == 4)
        return rl_v3(cos(A), -2 + 4 * b, sin(A));
    if (s->kind == 5)
        return rl_v3(CONE_T * 3 * a * cos(B), 2 - 3 * a, CONE_T * 3 * a * sin(B));
    if (s->kind == 0) {
        double fx, fz, x = -4 + 8 * a, z = -4 + 8 * b;
        return rl_v3(x, wave(x, z, &fx, &fz), z);
    }
    double th = RL_PI * a, ph = 2 * RL_PI * b;
    double d[3] = {sin(th) * cos(ph), cos(th), sin(th) * sin(ph)}, k = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            k += d[i] * s->A[i][j] * d[j];
    k = 1 / sqrt(k);
    return rl_v3(s->c[0] + k * d[0], s->c[1] + k * d[1], s->c[2] + k * d[2]);
}

/* ---- the optics, written out here ---- */

static rl_vec3 toward(rl_fx_source S, rl_vec3 p)
{
    return S.far ? S.pos : rl_v3_sub(S.pos, p);
}

/* The system's residual at a reported image, relative to 1 + |p| + |q|:
 * mirror 1.146b with 1.147, refraction 1.151b with 1.152. */
static double system_residual(const surf *s, int kind, double n, rl_fx_source S, rl_vec3 q, const rl_fx_img *im)
{
    rl_vec3 N, u;
    surf_f(s, im->p, &N);
    u = rl_v3_norm(N);
    rl_vec3 M = rl_v3_scale(toward(S, im->p), im->lambda), r;
    if (kind == RL_EFFECT_MIRROR) {
        r = rl_v3_sub(rl_v3_sub(im->p, q), rl_v3_madd(M, u, -2 * rl_v3_dot(M, u)));
    } else {
        double rn = rl_v3_dot(M, u), disc = n * n * rl_v3_len2(M) - rl_v3_len2(rl_v3_cross(M, u));
        if (disc < 0)
            return INFINITY;
        double k = (rn >= 0 ? 1 : -1) * sqrt(disc) - rn;
        r = rl_v3_sub(rl_v3_scale(rl_v3_sub(im->p, q), n * n), rl_v3_madd(M, u, k));
    }
    return rl_v3_len(r) / (1 + rl_v3_len(im->p) + rl_v3_len(q));
}

/* Forward: the direction leaving p towards the observer's side, from the
 * ray q -> p (reflected, or refracted by 1.142 with n); false on total
 * internal reflection. */
static bool forward_dir(int kind, double n, rl_vec3 V, rl_vec3 N, rl_vec3 *out)
{
    rl_vec3 u = rl_v3_norm(N);
    double vn = rl_v3_dot(V, u);
    if (kind == RL_EFFECT_MIRROR) {
        *out = rl_v3_madd(V, u, -2 * vn);
        return true;
    }
    double disc = rl_v3_len2(V) - n * n * rl_v3_len2(rl_v3_cross(V, u));
    if (disc <= 0)
        return false;
    *out = rl_v3_madd(rl_v3_scale(V, n * n), u, n * ((vn >= 0 ? 1 : -1) * sqrt(disc) - n * vn));
    return true;
}

/* Mismatch of the forward direction from p with the line of sight, as unit
 * vectors; sign +1 real images, -1 imaginary. */
static bool mismatch(const surf *s, int kind, double n, rl_fx_source S, rl_vec3 q, rl_vec3 p, double sign,
                     double r[3])
{
    rl_vec3 N, D;
    surf_f(s, p, &N);
    if (!forward_dir(kind, n, rl_v3_sub(p, q), N, &D))
        return false;
    rl_vec3 e = rl_v3_sub(rl_v3_norm(D), rl_v3_scale(rl_v3_norm(toward(S, p)), sign));
    r[0] = e.x, r[1] = e.y, r[2] = e.z;
    return true;
}

static double mis2(const surf *s, int kind, double n, rl_fx_source S, rl_vec3 q, double a, double b, double sign)
{
    double r[3];
    if (!mismatch(s, kind, n, S, q, surf_at(s, a, b), sign, r))
        return INFINITY;
    return r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

/* Gauss-Newton on (a, b) with difference quotients; true when the mismatch
 * reaches 1e-24 (an image, not a near miss). */
static bool refine(const surf *s, int kind, double n, rl_fx_source S, rl_vec3 q, double sign, double *a, double *b)
{
    for (int it = 0; it < 60; it++) {
        double r[3], ra[3], rb[3], h = 1e-8;
        if (!mismatch(s, kind, n, S, q, surf_at(s, *a, *b), sign, r) ||
            !mismatch(s, kind, n, S, q, surf_at(s, *a + h, *b), sign, ra) ||
            !mismatch(s, kind, n, S, q, surf_at(s, *a, *b + h), sign, rb))
            return false;
        double J[3][2], g[2] = {0, 0}, H[2][2] = {{0, 0}, {0, 0}};
        for (int i = 0; i < 3; i++) {
            J[i][0] = (ra[i] - r[i]) / h, J[i][1] = (rb[i] - r[i]) / h;
            for (int k = 0; k < 2; k++) {
                g[k] += J[i][k] * r[i];
                for (int l = 0; l < 2; l++)
                    H[k][l] += J[i][k] * J[i][l];
            }
        }
        double det = H[0][0] * H[1][1] - H[0][1] * H[1][0];
        if (!(fabs(det) > 0))
            return false;
        *a -= (H[1][1] * g[0] - H[0][1] * g[1]) / det;
        *b -= (H[0][0] * g[1] - H[1][0] * g[0]) / det;
        if (mis2(s, kind, n, S, q, *a, *b, sign) < 1e-24)
            return (wraps(s, 0) || (*a >= 0 && *a <= 1)) && (wraps(s, 1) || (*b >= 0 && *b <= 1));
    }
    return false;
}

#define SCAN 240

/* The images of q the scan finds (*found) and how many of them the solver
 * did not report (returned; each printed). */
static int brute_force(const surf *s, int kind, double n, rl_fx_source S, const rl_fx_point *pt, int *found_n)
{
    int missed = 0, nseen = 0;
    rl_vec3 seen[256];
    static double g[SCAN + 1][SCAN + 1];
    for (int sg = -1; sg <= 1; sg += 2) {
        for (int i = 0; i <= SCAN; i++)
            for (int j = 0; j <= SCAN; j++)
                g[i][j] = mis2(s, kind, n, S, pt->q, (double)i / SCAN, (double)j / SCAN, sg);
        for (int i = 1; i < SCAN; i++)
            for (int j = 1; j < SCAN; j++) {
                bool minimum = g[i][j] < 0.05;
                for (int di = -1; di <= 1 && minimum; di++)
                    for (int dj = -1; dj <= 1 && minimum; dj++)
                        minimum = (di == 0 && dj == 0) || g[i][j] <= g[i + di][j + dj];
                double a = (double)i / SCAN, b = (double)j / SCAN;
                if (!minimum || !refine(s, kind, n, S, pt->q, sg, &a, &b))
                    continue;
                rl_vec3 p = surf_at(s, a, b);
                bool again = false;
                for (int k = 0; k < nseen && !again; k++)
                    again = rl_v3_len(rl_v3_sub(seen[k], p)) <= 1e-8;
                if (again || nseen == 256)
                    continue;
                seen[nseen++] = p;
                bool found = false;
                for (int k = 0; k < pt->nimgs && !found; k++)
                    found = rl_v3_len(rl_v3_sub(pt->imgs[k].p, p)) <= 1e-6 && pt->imgs[k].real == (sg > 0);
                (*found_n)++;
                if (!found)
                    printf("q [%g %g %g]: the scan finds an image at [%.12g %.12g %.12g] (%s) the solver missed\n",
                           pt->q.x, pt->q.y, pt->q.z, p.x, p.y, p.z, sg > 0 ? "real" : "imaginary");
                missed += !found;
            }
    }
    return missed;
}

/* Scan every point of a run: the number missed; *found the scan's total. */
static int scan_run(const surf *s, const rl_fx_run *run, int *found)
{
    int missed = 0;
    for (int i = 0; i < run->npoints; i++)
        missed += brute_force(s, run->effect->kind, run->n, run->observer, &run->points[i], found);
    return missed;
}

/* Every image of every point: on the surface and solving its system. */
static int check_images(const surf *s, const rl_fx_run *run)
{
    int total = 0;
    for (int i = 0; i < run->npoints; i++) {
        const rl_fx_point *pt = &run->points[i];
        int real = 0;
        for (int k = 0; k < pt->nimgs; k++) {
            const rl_fx_img *im = &pt->imgs[k];
            rl_vec3 N;
            double f = surf_f(s, im->p, &N);
            assert_true(fabs(f) / rl_v3_len(N) <= REL_TOL * (1 + rl_v3_len(im->p)));
            double r = system_residual(s, run->effect->kind, run->n, run->observer, pt->q, im);
            if (!(r <= REL_TOL))
                fail_msg("point %d image %d: residual %g", i + 1, k + 1, r);
            assert_true(im->real == (im->lambda >= 0));
            assert_false(im->visible && !im->real);
            real += im->real;
        }
        assert_int_equal(real, pt->multiplicity);
        total += pt->nimgs;
    }
    return total;
}

static rl_fx_run eval_run(const rl_scene *sc, int k, int per_edge)
{
    rl_fx_run run;
    char why[256] = "";
    rl_status st = rl_fx_run_eval(sc, k, 0, per_edge, &run, why, sizeof why);
    if (st != RL_OK)
        fail_msg("effect %d: %s", k + 1, why);
    assert_true(run.curved);
    return run;
}

/* ---- the cases ---- */

static const char wave_scene[] =
    "object w {\n explicit y = 0.4*sin(1.3*x)*cos(0.7*z) + 0.05*x\n box -4 -1 -4  4 1 4\n}\n"
    "object c { points\n vertex 0.5 2 0.3\n vertex -1 1.5 1\n vertex 2 2.5 -1\n vertex 0 0.9 0 }\n"
    "effect far { kind mirror object c on w observer far 0.3 1 0.5 picture xy }\n"
    "effect near { kind mirror object c on w observer point 1 6 2 picture xy }\n"
    "effect one { kind mirror object c on w observer far 0.3 1 0.5 picture xy starts_u 3.5 starts_v -3.5 }\n";

static void test_brute_force_explicit(void **state)
{
    (void)state;
    rl_scene *sc = test_scene(wave_scene);
    surf s = {.kind = 0};
    for (int k = 0; k < 2; k++) {
        rl_fx_run run = eval_run(sc, k, 0);
        int found = 0, n = check_images(&s, &run);
        assert_int_equal(scan_run(&s, &run, &found), 0);
        printf("effect %s: the scan finds %d images, the solver reports %d\n", run.effect->name, found, n);
        assert_true(found >= run.npoints && found <= n);
        rl_fx_run_free(&run);
    }
    /* the scan is not blind: from one start the solver misses images, and
     * the scan says so */
    rl_fx_run one = eval_run(sc, 2, 0);
    int found = 0;
    printf("control, one start (the misses below must be reported):\n");
    assert_true(scan_run(&s, &one, &found) > 0);
    rl_fx_run_free(&one);
    rl_scene_free(sc);
}

/* The wave as p(x, z) with enclosures, written here (rl_fx_surface). */
static bool wave_eval(void *ctx, double x, double z, rl_vec3 *p, rl_vec3 *px, rl_vec3 *pz)
{
    (void)ctx;
    double fx, fz, y = wave(x, z, &fx, &fz);
    *p = rl_v3(x, y, z), *px = rl_v3(1, fx, 0), *pz = rl_v3(0, fz, 1);
    return true;
}

static void wave_iv(void *ctx, rl_interval x, rl_interval z, rl_interval p[3], rl_interval px[3], rl_interval pz[3])
{
    (void)ctx;
    rl_interval sx = rl_iv_sin(rl_iv_mul(rl_iv_point(1.3), x)), cx = rl_iv_cos(rl_iv_mul(rl_iv_point(1.3), x));
    rl_interval sz = rl_iv_sin(rl_iv_mul(rl_iv_point(0.7), z)), cz = rl_iv_cos(rl_iv_mul(rl_iv_point(0.7), z));
    p[0] = x, p[2] = z;
    p[1] = rl_iv_add(rl_iv_mul(rl_iv_point(0.4), rl_iv_mul(sx, cz)), rl_iv_mul(rl_iv_point(0.05), x));
    px[0] = rl_iv_point(1), px[2] = rl_iv_point(0), pz[0] = rl_iv_point(0), pz[2] = rl_iv_point(1);
    px[1] = rl_iv_add(rl_iv_mul(rl_iv_point(0.52), rl_iv_mul(cx, cz)), rl_iv_point(0.05));
    pz[1] = rl_iv_mul(rl_iv_point(-0.28), rl_iv_mul(sx, sz));
}

/* The cell exclusion never drops a cell that holds an image, and drops
 * most of them (else it would be no use). */
static void test_cell_exclusion(void **state)
{
    (void)state;
    rl_scene *sc = test_scene(wave_scene);
    rl_fx_surface fs = {wave_eval, NULL, -4, 4, -4, 4, 0, 0, wave_iv, NULL};
    rl_fx_cells *cells = rl_fx_cells_make(&fs, 64, 64);
    assert_non_null(cells);
    long excluded = 0, total = 0;
    for (int k = 0; k < 2; k++) {
        rl_fx_run run = eval_run(sc, k, 0);
        for (int i = 0; i < run.npoints; i++) {
            for (int c = 0; c < 64 * 64; c++, total++)
                excluded += fx_cell_excluded(cells, c, RL_FX_CMIRROR, run.observer, 1, run.points[i].q);
            for (int m = 0; m < run.points[i].nimgs; m++) {
                const rl_fx_img *im = &run.points[i].imgs[m];
                int cu = (int)fmin(63, floor((im->u + 4) / 8 * 64)), cv = (int)fmin(63, floor((im->w + 4) / 8 * 64));
                assert_false(fx_cell_excluded(cells, cu * 64 + cv, RL_FX_CMIRROR, run.observer, 1, run.points[i].q));
            }
        }
        rl_fx_run_free(&run);
    }
    printf("cell exclusion: %ld of %ld cells excluded\n", excluded, total);
    assert_true(excluded > total / 2);
    rl_fx_cells_free(cells);
    rl_scene_free(sc);
}

/* (p - c) A (p - c) = 1 with cross terms, written as POV-Ray's ten
 * coefficients (so the scene's quadric is not the test's formula). */
static void ellipsoid_scene(const surf *s, char *buf, size_t n)
{
    const double (*A)[3] = s->A;
    double Ac[3];
    for (int i = 0; i < 3; i++)
        Ac[i] = A[i][0] * s->c[0] + A[i][1] * s->c[1] + A[i][2] * s->c[2];
    double J = s->c[0] * Ac[0] + s->c[1] * Ac[1] + s->c[2] * Ac[2] - 1;
    snprintf(buf, n,
             "material glass { ior 1.5 }\n"
             "object e { quadric coeffs %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n material glass }\n"
             "object out { points\n vertex 2.2 0.6 0.4\n vertex -0.5 1.9 1.2\n vertex 0.3 0.1 -2 }\n"
             "object in { points\n vertex 0.2 0 0.3\n vertex 0.5 0.2 0.1\n vertex -0.1 -0.3 0.4 }\n"
             "effect m { kind mirror object out on e observer point 4 3 5 picture xy }\n"
             "effect r { kind refraction object in on e observer point 4 3 5 picture xy }\n"
             "effect f { kind refraction object in on e observer far 0.2 1 0.4 picture xy }\n",
             A[0][0], A[1][1], A[2][2], 2 * A[0][1], 2 * A[0][2], 2 * A[1][2], -2 * Ac[0], -2 * Ac[1], -2 * Ac[2], J);
}

static void test_brute_force_ellipsoid(void **state)
{
    (void)state;
    surf s = {1, {{0.6, 0.1, -0.05}, {0.1, 0.9, 0.12}, {-0.05, 0.12, 1.4}}, {0.2, 0.1, 0.3}};
    char text[2048];
    ellipsoid_scene(&s, text, sizeof text);
    rl_scene *sc = test_scene(text);
    for (int k = 0; k < 3; k++) {
        rl_fx_run run = eval_run(sc, k, 0);
        int kind = run.effect->kind;
        assert_true(kind == RL_EFFECT_MIRROR || run.n == 1.5);
        int found = 0, n = check_images(&s, &run);
        assert_int_equal(scan_run(&s, &run, &found), 0);
        assert_true(found >= run.npoints && found <= n);
        rl_fx_run_free(&run);
    }
    rl_scene_free(sc);
}

/* Implicit receivers (solved on f(p) = 0, no parameters): a torus, which
 * no bundled scene has, and the quadrics without parameters, a cylinder
 * and a cone, bounded by their boxes; mirror near and far, refraction
 * from points inside.  The scan runs over the parametrizations written
 * here, which the solver never sees. */
static const char *const implicit_scenes[3] = {
    "material glass { ior 1.5 }\n"
    "object t { implicit (x^2 + y^2 + z^2 + 3)^2 - 16*(x^2 + z^2)\n box -3.2 -1.2 -3.2  3.2 1.2 3.2\n"
    " material glass }\n",
    "material glass { ior 1.5 }\n"
    "object t { cylinder center 0 0 0 axis 0 1 0 radius 1\n box -1.1 -2 -1.1  1.1 2 1.1\n material glass }\n",
    "material glass { ior 1.5 }\n"
    "object t { cone apex 0 2 0 axis 0 -1 0 angle 30\n box -1.8 -1 -1.8  1.8 2 1.8\n material glass }\n",
};

static const char *const implicit_points[3][2] = {
    {"vertex 0.3 2.5 0.4\n vertex 3.5 1.5 -1\n vertex 0.2 0.3 1.1", "vertex 2.1 0.2 0.3\n vertex -0.4 -0.3 -1.9"},
    {"vertex 2 0.5 0.3\n vertex -1.5 -1 1.5", "vertex 0.2 0.1 0.3\n vertex -0.5 -1 0.4"},
    {"vertex 2 0.5 0.3\n vertex 0.2 2.5 -0.4", "vertex 0.1 0 0.2\n vertex 0.3 1 -0.2"},
};

static rl_scene *implicit_scene(int k)
{
    char text[2048];
    snprintf(text, sizeof text,
             "%s"
             "object out { points\n %s }\n"
             "object in { points\n %s }\n"
             "effect m { kind mirror object out on t observer point 4 3 5 picture xy }\n"
             "effect f { kind mirror object out on t observer far 0.3 1 0.6 picture xy }\n"
             "effect r { kind refraction object in on t observer point 4 3 5 picture xy }\n",
             implicit_scenes[k], implicit_points[k][0], implicit_points[k][1]);
    return test_scene(text);
}

static void test_brute_force_implicit(void **state)
{
    (void)state;
    for (int k = 0; k < 3; k++) {
        surf s = {.kind = 3 + k};
        rl_scene *sc = implicit_scene(k);
        for (int e = 0; e < 3; e++) {
            rl_fx_run run = eval_run(sc, e, 0);
            int found = 0, n = check_images(&s, &run);
            for (int i = 0; i < run.npoints; i++)
                for (int m = 0; m < run.points[i].nimgs; m++)
                    assert_false(run.points[i].imgs[m].has_uv);
            /* no proof is attempted without parameters: never "certified" */
            assert_int_equal(run.ncertified, 0);
            assert_false(run.certified);
            assert_int_equal(scan_run(&s, &run, &found), 0);
            printf("%s, effect %s: %d start cells, the scan finds %d images, the solver reports %d\n",
                   k == 0 ? "torus" : k == 1 ? "cylinder" : "cone", run.effect->name, run.nu, found, n);
            assert_true(found >= 1 && found <= n);
            if (k == 0 && e == 0) {
                /* the scan is not blind: one image dropped is reported missed */
                run.points[0].nimgs--;
                assert_int_equal(scan_run(&s, &run, &found), 1);
                run.points[0].nimgs++;
            }
            rl_fx_run_free(&run);
        }
        rl_scene_free(sc);
    }
}

/* Does b hold (to 1e-9) every image a holds at the same sample point? */
static int missing_in(const rl_fx_run *a, const rl_fx_run *b)
{
    int missing = 0;
    for (int i = 0; i < a->npoints; i++) {
        const rl_fx_point *p = &a->points[i];
        const rl_fx_point *q = NULL;
        for (int j = 0; j < b->npoints && !q; j++)
            if (!b->points[j].refined && !p->refined && b->points[j].edge == p->edge && b->points[j].s == p->s)
                q = &b->points[j];
        for (int k = 0; q && k < p->nimgs; k++) {
            bool found = false;
            for (int l = 0; l < q->nimgs && !found; l++)
                found = rl_v3_len(rl_v3_sub(p->imgs[k].p, q->imgs[l].p)) <= 1e-9;
            missing += !found;
        }
    }
    return missing;
}

static int sample_images(const rl_fx_run *r)
{
    int n = 0;
    for (int i = 0; i < r->npoints; i++)
        n += r->points[i].refined ? 0 : r->points[i].nimgs;
    return n;
}

static void test_example_1_11(void **state)
{
    (void)state;
    rl_scene *sc;
    rl_diag d;
    assert_int_equal(rl_scene_load("scenes/example-1.11.rl", &sc, &d), RL_OK);
    surf s = {.kind = 2};
    rl_fx_run rule = eval_run(sc, 0, 0), book = eval_run(sc, 1, 0);
    assert_true(book.explicit_starts && book.nu == 6 && book.nv == 4);
    assert_false(rule.explicit_starts);
    assert_true(rule.nu * rule.nv > 24);
    check_images(&s, &book);
    check_images(&s, &rule);
    assert_int_equal(missing_in(&book, &rule), 0);
    assert_true(sample_images(&rule) > sample_images(&book));
    printf("example 1.11: book's starts %d images, rule %d x %d: %d\n", sample_images(&book), rule.nu, rule.nv,
           sample_images(&rule));
    rl_fx_run_free(&book);
    rl_fx_run_free(&rule);
    rl_scene_free(sc);
}

/* ---- certification ---- */

/* The scene's receiver as an rl_fx_surface, through its kind's params
 * entry (what raylab effect uses), for calling the solver and the
 * certification directly. */
static bool fn_eval(void *ctx, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    const rl_param_fn *fn = ctx;
    fn->eval(fn->ctx, u, v, p, pu, pv);
    return isfinite(p->x) && isfinite(p->y) && isfinite(p->z);
}

static void fn_iv(void *ctx, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3], rl_interval pv[3])
{
    const rl_param_fn *fn = ctx;
    fn->eval_iv(fn->ctx, u, v, p, pu, pv);
}

static void fn_normal(void *ctx, rl_interval u, rl_interval v, rl_interval G[3], rl_interval Gu[3], rl_interval Gv[3])
{
    const rl_param_fn *fn = ctx;
    fn->normal_iv(fn->ctx, u, v, G, Gu, Gv);
}

/* Points along every edge of the run's caster: each whose images certify
 * must stop certifying when the solver's answer is doctored, one image
 * dropped (any one).  Returns how many certified. */
static int certify_doctored(const rl_scene *sc, const rl_fx_run *run, int per_edge, int *total)
{
    const rl_object *o = &sc->objects[run->effect->surface];
    rl_param_fn fn;
    assert_true(rl_surface_type_of(o->kind)->params(o, &fn) && fn.normal_iv);
    rl_fx_surface s = {fn_eval, &fn, fn.umin, fn.umax, fn.vmin, fn.vmax, fn.uperiod, fn.vperiod, fn_iv, fn_normal};
    rl_fx_query qr = {run->effect->kind == RL_EFFECT_MIRROR ? RL_FX_CMIRROR : RL_FX_CREFRACT, &s, run->observer,
                      run->n, {0}, NULL};
    qr.opts.nu = run->nu, qr.opts.nv = run->nv;
    assert_true(rl_fx_can_certify(&qr));
    int ok = 0;
    *total = 0;
    for (int e = 0; e < run->nedges; e++)
        for (int j = 0; j < per_edge; j++, (*total)++) {
            const rl_fx_point *a = NULL, *b = NULL;
            for (int i = 0; i < run->npoints; i++) {
                const rl_fx_point *pt = &run->points[i];
                a = !a && pt->va == run->edges[e].va && pt->s == 0 ? pt : a;
                b = !b && pt->vb == run->edges[e].vb && pt->s == 1 ? pt : b;
            }
            assert_non_null(a);
            assert_non_null(b);
            rl_vec3 q = rl_v3_madd(a->q, rl_v3_sub(b->q, a->q), (j + 0.5) / per_edge);
            rl_fx_csol sol[RL_FX_MAX_CSOL];
            double x[RL_FX_MAX_CSOL][3];
            int n = rl_fx_query_point(&qr, q, sol, RL_FX_MAX_CSOL);
            assert_true(n >= 0);
            for (int k = 0; k < n; k++)
                x[k][0] = sol[k].u, x[k][1] = sol[k].v, x[k][2] = sol[k].lambda;
            if (!rl_fx_certify(&qr, q, (const double (*)[3])x, n, NULL))
                continue;
            ok++;
            for (int drop = 0; drop < n; drop++) {
                double y[RL_FX_MAX_CSOL][3];
                for (int k = 0, m = 0; k < n; k++)
                    if (k != drop)
                        memcpy(y[m++], x[k], sizeof y[0]);
                rl_fx_cert_stats st;
                assert_false(rl_fx_certify(&qr, q, (const double (*)[3])y, n - 1, &st));
                assert_non_null(strstr(st.why, "not reported"));
            }
        }
    return ok;
}

static void test_certification(void **state)
{
    (void)state;
    const char *files[2] = {"scenes/example-1.11.rl", "scenes/example-1.13.rl"};
    for (int f = 0; f < 2; f++) {
        rl_scene *sc;
        rl_diag d;
        assert_int_equal(rl_scene_load(files[f], &sc, &d), RL_OK);
        rl_fx_run run = eval_run(sc, 0, 0);
        /* most of the run's points certify, and the count is the points' */
        int k = 0;
        for (int i = 0; i < run.npoints; i++)
            k += run.points[i].certified;
        assert_int_equal(k, run.ncertified);
        assert_true(run.ncertified >= 0.9 * run.npoints);
        assert_true(run.certified == (run.ncertified == run.npoints));
        int total, ok = certify_doctored(sc, &run, 4, &total);
        printf("%s: %d of %d points certified; %d of %d fresh points, none once an image is dropped\n", files[f],
               run.ncertified, run.npoints, ok, total);
        assert_true(ok >= total / 2);
        rl_fx_run_free(&run);
        rl_scene_free(sc);
    }
}

/* The real image count at a pyramid vertex (edge points with s = 0 or 1). */
static void vertex_counts(const rl_fx_run *r, int v, int *min, int *max)
{
    *min = 1000, *max = -1;
    for (int i = 0; i < r->npoints; i++) {
        const rl_fx_point *p = &r->points[i];
        if ((p->s == 0 && p->va == v) || (p->s == 1 && p->vb == v)) {
            *min = p->multiplicity < *min ? p->multiplicity : *min;
            *max = p->multiplicity > *max ? p->multiplicity : *max;
        }
    }
}

static void test_example_1_13(void **state)
{
    (void)state;
    rl_scene *sc;
    rl_diag d;
    assert_int_equal(rl_scene_load("scenes/example-1.13.rl", &sc, &d), RL_OK);
    surf s = {1, {{0.25, 0, 0}, {0, 1.0 / 9, 0}, {0, 0, 0.25}}, {0, 0, 0}};
    rl_fx_run run = eval_run(sc, 0, 0);
    assert_true(run.n == 1.6 && run.effect->per_edge == 50);
    check_images(&s, &run);
    int lo, hi;
    for (int v = 0; v < 4; v++) {
        vertex_counts(&run, v, &lo, &hi);
        assert_true(lo == hi && hi >= 0);
        /* p1 (v = 0) and p4 (v = 3) have no image, p2 and p3 have one */
        assert_int_equal(hi, v == 0 || v == 3 ? 0 : 1);
    }
    int breaks = 0;
    for (int e = 0; e < run.nedges; e++)
        for (int b = 0; b < run.edges[e].nbreaks; b++, breaks++)
            assert_true(run.edges[e].breaks[b].s1 - run.edges[e].breaks[b].s0 <= 1e-9);
    assert_true(breaks > 0);
    rl_fx_run_free(&run);
    rl_scene_free(sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_brute_force_explicit),
        cmocka_unit_test(test_brute_force_ellipsoid),
        cmocka_unit_test(test_brute_force_implicit),
        cmocka_unit_test(test_cell_exclusion),
        cmocka_unit_test(test_example_1_11),
        cmocka_unit_test(test_example_1_13),
        cmocka_unit_test(test_certification),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
