/* test_root.c: the root finders (rl_root.h) on the book's Example 1.7 and on
 * a sphere written as an implicit expression.
 *
 * Book numbers (SPEC section 6) and errata 3 are table cases; the same ray
 * table runs through every method in rl_root_methods[] against the closed
 * form of the sphere; seeded random rays at the Example 1.7 surface check
 * that interval finds every root that a fine march finds, and certifies it.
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

#include "rl_expr.h"
#include "rl_method.h"
#include "rl_root.h"
#include "rl_vec.h"
#include "util.h"

static uint64_t seed;

/* h(t) along a ray (rl_root.h's rl_expr_ray, the adapter the surfaces use):
 * explicit y = f(x, z) gives h = y - f; implicit f(x,y,z). */
typedef rl_expr_ray ray_fn;
static rl_expr *ex17_f;

static double ray_h(const ray_fn *r, double t) { return rl_expr_ray_h(r, t); }
static rl_root_fn fn_of(const ray_fn *r) { return rl_expr_ray_fn(r); }

/* The span of t >= 0 inside an axis box (slabs); false when the ray misses it. */
static bool box_span(rl_vec3 q, rl_vec3 V, rl_vec3 lo, rl_vec3 hi, double *t0, double *t1)
{
    double a = 0, b = INFINITY;
    const double qs[3] = {q.x, q.y, q.z}, vs[3] = {V.x, V.y, V.z};
    const double los[3] = {lo.x, lo.y, lo.z}, his[3] = {hi.x, hi.y, hi.z};
    for (int i = 0; i < 3; i++) {
        if (vs[i] == 0) {
            if (qs[i] < los[i] || qs[i] > his[i])
                return false;
            continue;
        }
        double u = (los[i] - qs[i]) / vs[i], w = (his[i] - qs[i]) / vs[i];
        a = fmax(a, fmin(u, w));
        b = fmin(b, fmax(u, w));
    }
    *t0 = a;
    *t1 = b;
    return a <= b;
}

static const char *const XZ[] = {"x", "z"};
static const char *const XYZ[] = {"x", "y", "z"};

static rl_expr *parse(const char *text, const char *const *vars, int n,
                      bool (*lookup)(void *, const char *, size_t, double *), void *ctx)
{
    rl_expr_env env = {vars, n, lookup, ctx};
    rl_expr *e = NULL;
    rl_diag d = {0};
    assert_int_equal(rl_expr_parse(text, &env, &e, &d), RL_OK);
    return e;
}

/* ---- Example 1.7 ---- */
static ray_fn ex17;
static double ex17_t0, ex17_t1;
static const double BOOK_ROOTS[5] = {4.5531, 5.4930, 7.6782, 8.5783, 10.250};  /* printed, truncated */

static int setup_ex17(void **st)
{
    (void)st;
    ex17.f = ex17_f = parse("exp(-0.02*(x^2 + z^2)) * cos(1*x) * cos(0.5*z)", XZ, 2, NULL, NULL);
    ex17.is_explicit = true;
    ex17.r.q = rl_v3(10, 1, 0);
    ex17.r.v = rl_v3(-2, -0.1, -0.2);
    return box_span(ex17.r.q, ex17.r.v, rl_v3(-12, -2, -12), rl_v3(12, 2, 12), &ex17_t0, &ex17_t1) ? 0 : -1;
}

static int teardown_ex17(void **st)
{
    (void)st;
    rl_expr_free(ex17_f);
    return 0;
}

static void test_ex17_span(void **st)
{
    (void)st;
    /* x = 10 - 2t leaves |x| <= 12 at t = 11 first; y and z leave later. */
    assert_true(ex17_t0 == 0 && fabs(ex17_t1 - 11) < 1e-12);
}

/* All five roots by interval: the reference every other check uses. */
static int ex17_all(double eps, rl_root *r, rl_root_stats *stats)
{
    rl_root_fn fn = fn_of(&ex17);
    rl_root_opts o = {0, eps, 0, 0, false, 0};
    return rl_root_interval.solve(&fn, ex17_t0, ex17_t1, &o, r, 16, stats);
}

static void test_ex17_book_march(void **st)
{
    (void)st;
    rl_root_fn fn = fn_of(&ex17);
    assert_true(fabs(ray_h(&ex17, 4.5) - 0.0808) < 5e-5);
    assert_true(fabs(ray_h(&ex17, 4.6) - -0.066) < 5e-5);
    rl_root_opts o = {0.1, 1e-6, RL_STOP_DELTA, 0, true, 0};
    rl_root r[4];
    rl_root_stats s;
    assert_int_equal(rl_root_march.solve(&fn, ex17_t0, ex17_t1, &o, r, 4, &s), 1);
    assert_int_equal(s.steps, 45);
    assert_int_equal(s.divisions, 4);
    assert_true(fabs(r[0].t - 4.553155) < 5e-7);
    double h = fabs(ray_h(&ex17, r[0].t));
    assert_true(h >= 5.15e-9 && h < 5.25e-9);  /* the book's |h| = 5.2e-9 */
    rl_vec3 p = rl_v3_at(ex17.r.q, ex17.r.v, r[0].t);
    /* The book prints 4 digits, some truncated (x = 0.89369 as 0.8936). */
    assert_true(fabs(p.x - 0.8936) < 1e-4 && fabs(p.y - 0.5447) < 1e-4 && fabs(p.z - -0.9106) < 1e-4);
    /* The bracket really holds the root. */
    assert_true(ray_h(&ex17, r[0].t - r[0].err) * ray_h(&ex17, r[0].t + r[0].err) <= 0);
}

static void test_ex17_book_bisect(void **st)
{
    (void)st;
    rl_root_fn fn = fn_of(&ex17);
    rl_root_opts o = {0.1, 1e-6, 0, 0, true, 0};
    rl_root r[4];
    rl_root_stats s;
    assert_int_equal(rl_root_bisect.solve(&fn, ex17_t0, ex17_t1, &o, r, 4, &s), 1);
    assert_int_equal(s.steps, 45);
    assert_int_equal(s.divisions, 14);  /* "halving ... takes 14 iterations" */
    assert_true(fabs(ray_h(&ex17, r[0].t)) <= 1e-6);
    o.stop = RL_STOP_DELTA;             /* width alone: 0.1 / 2^17 < 1e-6 */
    rl_root_bisect.solve(&fn, ex17_t0, ex17_t1, &o, r, 4, &s);
    assert_int_equal(s.divisions, 17);
    assert_true(r[0].err <= 1e-6);
}

static void test_ex17_five_roots(void **st)
{
    (void)st;
    rl_root r[16];
    rl_root_stats s;
    for (int k = 0; k < 2; k++) {
        double eps = k ? 1e-12 : 1e-6;
        assert_int_equal(ex17_all(eps, r, &s), 5);
        for (int i = 0; i < 5; i++) {
            assert_true(fabs(r[i].t - BOOK_ROOTS[i]) < 1e-4);
            assert_true(r[i].flags == RL_ROOT_CERTIFIED);
            assert_true(r[i].err <= eps);
            assert_true(ray_h(&ex17, r[i].t - r[i].err) * ray_h(&ex17, r[i].t + r[i].err) <= 0);
        }
        assert_true(s.iv_evals > 0 && s.iv_evals < 1000);
    }
    /* march over the whole span finds the same five. */
    rl_root_fn fn = fn_of(&ex17);
    rl_root m[16];
    rl_root_opts o = {0.1, 1e-9, 0, 0, false, 0};
    assert_int_equal(rl_root_march.solve(&fn, ex17_t0, ex17_t1, &o, m, 16, NULL), 5);
    for (int i = 0; i < 5; i++)
        assert_true(fabs(m[i].t - r[i].t) < 1e-8);
    /* Truncation. */
    rl_root_stats t;
    assert_int_equal(rl_root_interval.solve(&fn, ex17_t0, ex17_t1, &o, m, 2, &t), 2);
    assert_true(t.truncated);
    assert_true(fabs(m[1].t - r[1].t) < 1e-8);
}

/* Errata 3: which root a coarse march returns. */
static void test_ex17_errata3(void **st)
{
    (void)st;
    static const struct { double dt; int root; } cases[] = {
        {0.1, 1},  {1.0, 1},  {1.10, 3}, {1.12, 3}, {1.13, 3}, {1.14, 1},
        {1.38, 3}, {1.43, 5}, {1.52, 1}, {1.84, 5}, {1.92, 3},
    };
    rl_root ref[16];
    assert_int_equal(ex17_all(1e-12, ref, NULL), 5);
    rl_root_fn fn = fn_of(&ex17);
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        rl_root_opts o = {cases[i].dt, 1e-6, 0, 0, true, 0};
        rl_root r[2];
        assert_int_equal(rl_root_march.solve(&fn, ex17_t0, ex17_t1, &o, r, 2, NULL), 1);
        /* The residual test stops within eps of h = 0; |h'| is about 0.22 at
         * the fifth root, so t is within 1e-5 of it; the roots are > 0.9 apart. */
        double want = ref[cases[i].root - 1].t;
        if (fabs(r[0].t - want) > 1e-5)
            fprintf(stderr, "dt %.2f: %.7f, want root %d = %.7f\n", cases[i].dt, r[0].t, cases[i].root, want);
        assert_true(fabs(r[0].t - want) <= 1e-5);
    }
    /* The book's "t3 = 7.678274" at dt = 1.1. */
    rl_root_opts o = {1.1, 1e-6, 0, 0, true, 0};
    rl_root r[2];
    rl_root_march.solve(&fn, ex17_t0, ex17_t1, &o, r, 2, NULL);
    assert_true(fabs(r[0].t - 7.678274) < 1.5e-6);
}

/* ---- the sphere, every method against the closed form ---- */
typedef struct sphere { double c[3], R; } sphere;

static bool sphere_lookup(void *ctx, const char *name, size_t len, double *v)
{
    const sphere *s = ctx;
    static const char *const names[] = {"cx", "cy", "cz", "R"};
    for (int i = 0; i < 4; i++)
        if (strlen(names[i]) == len && memcmp(names[i], name, len) == 0) {
            *v = i < 3 ? s->c[i] : s->R;
            return true;
        }
    return false;
}

/* Closed form, written out here so the test does not share code with the solver. */
static int sphere_roots(const sphere *s, rl_vec3 q, rl_vec3 V, double t0, double t1, double out[2])
{
    rl_vec3 d = rl_v3_sub(q, rl_v3(s->c[0], s->c[1], s->c[2]));
    double a = rl_v3_dot(V, V), b = rl_v3_dot(V, d), c = rl_v3_dot(d, d) - s->R * s->R;
    double disc = b * b - a * c;
    if (disc <= 0)
        return 0;
    double ts[2] = {(-b - sqrt(disc)) / a, (-b + sqrt(disc)) / a};
    int n = 0;
    for (int i = 0; i < 2; i++)
        if (ts[i] >= t0 && ts[i] <= t1)
            out[n++] = ts[i];
    return n;
}

typedef struct ray_case { const char *name; rl_vec3 q, V; } ray_case;

static const ray_case SPHERE_RAYS[] = {
    {"through centre", {-5, 0.5, -1}, {1, 0, 0}},
    {"oblique", {4, 3, -6}, {-0.5, -0.2, 1}},
    {"from inside", {0.2, 0.1, -0.9}, {0.3, 1, 0.2}},
    {"miss", {-5, 3, -1}, {1, 0, 0}},
    {"behind", {5, 0.5, -1}, {1, 0, 0}},
    {"near graze", {-5, 1.9, -1}, {1, 0, 0}},
    {"fast ray", {-50, 5, -10}, {10, -1, 2}},
};

static void test_sphere_all_methods(void **st)
{
    (void)st;
    sphere s = {{0, 0.5, -1}, 1.5};
    rl_expr *f = parse("(x - cx)^2 + (y - cy)^2 + (z - cz)^2 - R^2", XYZ, 3, sphere_lookup, &s);
    for (int mi = 0; rl_root_methods[mi]; mi++) {
        const rl_root_method *m = rl_root_methods[mi];
        assert_ptr_equal(rl_method_find(m->name)->root, m);
        for (size_t i = 0; i < sizeof SPHERE_RAYS / sizeof *SPHERE_RAYS; i++) {
            const ray_case *rc = &SPHERE_RAYS[i];
            ray_fn r = {f, false, {rc->q, rc->V}, NULL};
            rl_root_fn fn = fn_of(&r);
            double t0 = 0, t1 = 20 / rl_v3_len(rc->V), want[2];
            int nw = sphere_roots(&s, rc->q, rc->V, t0, t1, want);
            for (int k = 0; k < 2; k++) {
                double eps = k ? 1e-12 : 1e-6;
                /* dt well below the shortest chord in the table */
                rl_root_opts o = {0.01 / rl_v3_len(rc->V), eps, RL_STOP_DELTA, 0, false, 0};
                rl_root got[8];
                rl_root_stats stats;
                int n = m->solve(&fn, t0, t1, &o, got, 8, &stats);
                if (n != nw)
                    fprintf(stderr, "%s / %s: %d roots, want %d\n", m->name, rc->name, n, nw);
                assert_int_equal(n, nw);
                for (int j = 0; j < n; j++) {
                    double tol = fmax(eps, 1e-15 * fabs(want[j])) * 4 + 1e-14;
                    if (fabs(got[j].t - want[j]) > tol)
                        fprintf(stderr, "%s / %s eps %g: t = %.17g, want %.17g\n", m->name, rc->name, eps,
                                got[j].t, want[j]);
                    assert_true(fabs(got[j].t - want[j]) <= tol);
                    assert_true(got[j].t >= t0 && got[j].t <= t1);
                    assert_true(j == 0 || got[j].t > got[j - 1].t);
                    assert_true(fabs(want[j] - got[j].t) <= got[j].err * (1 + 1e-9) + 1e-15);
                    if (m == &rl_root_interval)
                        assert_true(got[j].flags == RL_ROOT_CERTIFIED);
                }
                assert_true(m->needs_interval ? stats.iv_evals > 0 : stats.evals > 0);
            }
        }
    }
    assert_null(rl_method_find("newton-raphson"));
    rl_expr_free(f);
}

/* A tangent ray: a double root that no sign change shows.  interval must
 * still report it (unresolved), never drop it. */
static void test_tangent_not_missed(void **st)
{
    (void)st;
    sphere s = {{0, 0, 0}, 1};
    rl_expr *f = parse("x^2 + y^2 + z^2 - R^2", XYZ, 3, sphere_lookup, &s);
    ray_fn r = {f, false, {rl_v3(-3, 1, 0), rl_v3(1, 0, 0)}, NULL};
    rl_root_fn fn = fn_of(&r);
    rl_root_opts o = {0, 1e-9, 0, 0, false, 0};
    rl_root got[8];
    int n = rl_root_interval.solve(&fn, 0, 10, &o, got, 8, NULL);
    assert_true(n >= 1);
    bool near = false;
    for (int i = 0; i < n; i++)
        near |= fabs(got[i].t - 3) <= got[i].err + 1e-6 && (got[i].flags & RL_ROOT_UNRESOLVED);
    assert_true(near);
    rl_expr_free(f);
}

/* Random rays through the Example 1.7 box: every root a fine march finds,
 * interval finds too (within its error bound), certified. */
static void test_random_rays_interval_superset(void **st)
{
    (void)st;
    int fails = 0;
    for (int k = 0; k < 300; k++) {
        rl_vec3 q = rl_v3(-12 + 24 * test_uniform(), 1.5 + test_uniform(), -12 + 24 * test_uniform());
        rl_vec3 aim = rl_v3(-12 + 24 * test_uniform(), -1 + 1.5 * test_uniform(), -12 + 24 * test_uniform());
        ray_fn r = {ex17.f, true, {q, rl_v3_norm(rl_v3_sub(aim, q))}, NULL};
        double t0, t1;
        if (!box_span(r.r.q, r.r.v, rl_v3(-12, -2, -12), rl_v3(12, 2, 12), &t0, &t1))
            continue;
        rl_root_fn fn = fn_of(&r);
        rl_root_opts om = {0.002, 1e-10, 0, 0, false, 0}, oi = {0, 1e-10, 0, 0, false, 0};
        rl_root a[64], b[64];
        int na = rl_root_march.solve(&fn, t0, t1, &om, a, 64, NULL);
        int nb = rl_root_interval.solve(&fn, t0, t1, &oi, b, 64, NULL);
        for (int i = 0; i < na; i++) {
            bool found = false;
            for (int j = 0; j < nb; j++)
                found |= fabs(a[i].t - b[j].t) <= b[j].err + 1e-8;
            if (!found && fails++ < 5)
                fprintf(stderr, "seed=%llu ray %d: march root %.12f not found by interval\n",
                        (unsigned long long)seed, k, a[i].t);
        }
        for (int j = 0; j < nb; j++)
            if (b[j].flags & RL_ROOT_CERTIFIED)
                assert_true(ray_h(&r, b[j].t - b[j].err) * ray_h(&r, b[j].t + b[j].err) <= 0);
    }
    assert_int_equal(fails, 0);
}

/* The adapter's h'(t) against a central difference of h, and inside the
 * interval derivative over a small interval around t, along random rays:
 * a derivative that drops a term would only slow Newton down, unseen by
 * the roots it certifies. */
static void test_ray_derivative(void **st)
{
    (void)st;
    rl_root_fn fn = fn_of(&ex17);
    for (int i = 0; i < 200; i++) {
        ray_fn r = ex17;
        r.r.q = rl_v3(test_range(-10, 10), test_range(-1, 2), test_range(-10, 10));
        r.r.v = rl_v3(test_range(-1, 1), test_range(-1, 1), test_range(-1, 1));
        fn = fn_of(&r);
        double t = test_range(0, 10), dh, e = 1e-5;
        fn.hd(fn.ctx, t, &dh);
        double fd = (fn.h(fn.ctx, t + e) - fn.h(fn.ctx, t - e)) / (2 * e);
        rl_interval D;
        fn.hiv(fn.ctx, rl_iv(t - 1e-9, t + 1e-9), &D);
        if (!(fabs(dh - fd) <= 1e-6 * (1 + fabs(fd))) || !(dh >= D.lo && dh <= D.hi))
            fail_msg("seed %llu ray %d t %g: h' = %.17g, difference %.17g, enclosure [%g, %g]",
                     (unsigned long long)seed, i, t, dh, fd, D.lo, D.hi);
    }
}

/* A step too small for the span: march stops at its work cap and reports
 * the rest of the span undecided, never runs for ever, never calls it a
 * root or a miss. */
static void test_march_work_cap(void **st)
{
    (void)st;
    rl_root_fn fn = fn_of(&ex17);
    double span = 4.0;
    rl_root_opts o = {span / (4.0 * RL_ROOT_MAX_STEPS), 1e-9, 0, 0, true, 0};
    rl_root r[4];
    rl_root_stats s;
    int n = rl_root_march.solve(&fn, 0.5, 0.5 + span, &o, r, 4, &s);
    assert_int_equal(n, 1);
    assert_true(r[0].flags & RL_ROOT_UNRESOLVED);
    assert_true(r[0].t - r[0].err <= 0.5 + span / 4 + 1e-9 && r[0].t + r[0].err >= 0.5 + span - 1e-9);
}

int main(void)
{
    seed = test_seed_or("test_root", 20240611ull);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ex17_span),
        cmocka_unit_test(test_ex17_book_march),
        cmocka_unit_test(test_ex17_book_bisect),
        cmocka_unit_test(test_ex17_five_roots),
        cmocka_unit_test(test_ex17_errata3),
        cmocka_unit_test(test_sphere_all_methods),
        cmocka_unit_test(test_tangent_not_missed),
        cmocka_unit_test(test_random_rays_interval_superset),
        cmocka_unit_test(test_ray_derivative),
        cmocka_unit_test(test_march_work_cap),
    };
    return cmocka_run_group_tests(tests, setup_ex17, teardown_ex17);
}
