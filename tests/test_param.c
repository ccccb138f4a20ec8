/* test_param.c: ray / parametric-surface solvers (rl_param.h).
 *
 * Book cases (Example 1.8, SPEC section 6, errata 1 and 2) as tables at the
 * book's printed precision: the undamped Newton start -> solution table,
 * the sorted list with the bound check, the rejected J = 3.827 run, and the
 * three hits of the surface as printed, for every method.  Then seeded
 * properties (seed printed; RAYLAB_SEED overrides): on a sphere patch the
 * interval method finds every closed-form solution and nothing else; on the
 * Example 1.8 surface multi-start Newton never returns a non-solution and
 * its first in-domain hit agrees with the interval method's on most rays.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

#include "param_impl.h"
#include "rl_method.h"
#include "rl_param.h"

#define PI 3.14159265358979323846
#define MAXSOL 64

/* ---- surfaces ---------------------------------------------------------- */

/* Example 1.8: p = [r cos th, 1 - cos tau, -rz sin th], r = 1 + tau - sin tau;
 * rz = r (corrected, erratum 1) or tau - sin tau (as printed). */
typedef struct ex18 { double rz_one; } ex18;

static void ex18_eval(void *c, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    double one = ((const ex18 *)c)->rz_one;
    double r = 1 + u - sin(u), rz = one + u - sin(u), dr = 1 - cos(u);
    *p = rl_v3(r * cos(v), 1 - cos(u), -rz * sin(v));
    if (pu)
        *pu = rl_v3(dr * cos(v), sin(u), -dr * sin(v));
    if (pv)
        *pv = rl_v3(-r * sin(v), 0, -rz * cos(v));
}

static void ex18_eval_iv(void *c, rl_interval u, rl_interval v, rl_interval p[3],
                         rl_interval pu[3], rl_interval pv[3])
{
    double one = ((const ex18 *)c)->rz_one;
    rl_interval us = rl_iv_sub(u, rl_iv_sin(u));
    rl_interval r = rl_iv_add(rl_iv_point(1), us), rz = rl_iv_add(rl_iv_point(one), us);
    rl_interval dr = rl_iv_sub(rl_iv_point(1), rl_iv_cos(u));
    rl_interval cv = rl_iv_cos(v), sv = rl_iv_sin(v);
    p[0] = rl_iv_mul(r, cv);
    p[1] = dr;
    p[2] = rl_iv_neg(rl_iv_mul(rz, sv));
    if (pu) {
        pu[0] = rl_iv_mul(dr, cv);
        pu[1] = rl_iv_sin(u);
        pu[2] = rl_iv_neg(rl_iv_mul(dr, sv));
    }
    if (pv) {
        pv[0] = rl_iv_neg(rl_iv_mul(r, sv));
        pv[1] = rl_iv_point(0);
        pv[2] = rl_iv_neg(rl_iv_mul(rz, cv));
    }
}

static ex18 ex18_fixed = {1}, ex18_printed = {0};

static rl_param_fn ex18_fn(ex18 *which)
{
    rl_param_fn fn = {
        .eval = ex18_eval, .eval_iv = ex18_eval_iv, .ctx = which,
        .umin = 0.1 * PI, .umax = 1.4 * PI, .vmin = 0, .vmax = 1.5 * PI,
        .uperiod = 0, .vperiod = 2 * PI, /* the book wraps theta only (1.139) */
    };
    return fn;
}

/* Sphere patch c + R [sin v cos u, cos v, sin v sin u]. */
typedef struct sphere { rl_vec3 c; double R; } sphere;

static void sph_eval(void *ctx, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    const sphere *s = ctx;
    double su = sin(u), cu = cos(u), sv = sin(v), cv = cos(v), R = s->R;
    *p = rl_v3(s->c.x + R * sv * cu, s->c.y + R * cv, s->c.z + R * sv * su);
    if (pu)
        *pu = rl_v3(-R * sv * su, 0, R * sv * cu);
    if (pv)
        *pv = rl_v3(R * cv * cu, -R * sv, R * cv * su);
}

static void sph_eval_iv(void *ctx, rl_interval u, rl_interval v, rl_interval p[3],
                        rl_interval pu[3], rl_interval pv[3])
{
    const sphere *s = ctx;
    rl_interval su = rl_iv_sin(u), cu = rl_iv_cos(u), sv = rl_iv_sin(v), cv = rl_iv_cos(v);
    rl_interval R = rl_iv_point(s->R);
    rl_interval Rsv = rl_iv_mul(R, sv), Rcv = rl_iv_mul(R, cv);
    p[0] = rl_iv_add(rl_iv_point(s->c.x), rl_iv_mul(Rsv, cu));
    p[1] = rl_iv_add(rl_iv_point(s->c.y), Rcv);
    p[2] = rl_iv_add(rl_iv_point(s->c.z), rl_iv_mul(Rsv, su));
    if (pu) {
        pu[0] = rl_iv_neg(rl_iv_mul(Rsv, su));
        pu[1] = rl_iv_point(0);
        pu[2] = rl_iv_mul(Rsv, cu);
    }
    if (pv) {
        pv[0] = rl_iv_mul(Rcv, cu);
        pv[1] = rl_iv_neg(Rsv);
        pv[2] = rl_iv_mul(Rcv, su);
    }
}

/* ---- helpers ----------------------------------------------------------- */

/* |got - printed| within half a unit of the last printed digit. */
#define assert_printed(got, printed, decimals) \
    assert_printed_at(got, printed, decimals, 0, #got, __FILE__, __LINE__)
/* the same, widened by the solver's own error bound err */
#define assert_printed_e(got, printed, decimals, err) \
    assert_printed_at(got, printed, decimals, err, #got, __FILE__, __LINE__)

static void assert_printed_at(double got, double printed, int decimals, double err,
                              const char *what, const char *file, int line)
{
    double tol = 0.5 * pow(10, -decimals) + 1e-12 + err;
    if (!(fabs(got - printed) <= tol)) {
        print_error("%s:%d: %s = %.6f, book prints %.*f\n", file, line, what, got, decimals,
                       printed);
        _fail(file, line);
    }
}

static uint64_t rng_state;

static double rnd(void) /* xorshift64*: uniform in [0, 1) */
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

static double urange(double a, double b) { return a + (b - a) * rnd(); }

static rl_vec3 unit_random(void)
{
    double z = urange(-1, 1), a = urange(0, 2 * PI), s = sqrt(1 - z * z);
    return rl_v3(s * cos(a), z, s * sin(a));
}

static const rl_vec3 book_q = {-8, 0, 8}, book_V = {4, 0.5, -4};

/* ---- Example 1.8, corrected surface: the book's start table ------------ */

typedef struct start_case {
    double tau0, th0;  /* in pi */
    int out;
    double t, tau, th; /* in pi; book precision below */
    int dt;            /* printed decimals of t */
} start_case;

/* Seed text, Example 1.8 (erratum 2: "t0" means tau0, {1.5pi, 1.5pi} means
 * {1.4pi, 1.5pi}).  The J = 3.827 run is a 2-cycle of the undamped iteration
 * between t 5.911 (the iterate the book prints) and t 5.490. */
static const start_case book_starts[] = {
    {0.1, 0.0, RL_PRUN_CONVERGED, 3.061, 1.322, 0.25, 3},
    {0.1, 0.75, RL_PRUN_LOCAL_MIN, 5.911, 7.128, 0.25, 3},
    {0.1, 1.5, RL_PRUN_CONVERGED, 1.917, -0.487, 1.25, 3},
    {0.75, 0.0, RL_PRUN_CONVERGED, 2.307, 0.549, 0.25, 3},
    {0.75, 0.75, RL_PRUN_CONVERGED, 1.744, 0.459, 1.25, 3},
    {0.75, 1.5, RL_PRUN_CONVERGED, 1.744, 0.459, 1.25, 3},
    {1.4, 0.0, RL_PRUN_CONVERGED, 3.061, 1.322, 0.25, 3},
    {1.4, 0.75, RL_PRUN_CONVERGED, 2.07, -0.511, 0.25, 2},
    {1.4, 1.5, RL_PRUN_CONVERGED, 0.732, 1.719, 1.25, 3},
};

static void test_book_start_table(void **state)
{
    (void)state;
    rl_param_fn fn = ex18_fn(&ex18_fixed);
    rl_param_opts o = {.eps = 1e-6};
    for (size_t i = 0; i < sizeof book_starts / sizeof *book_starts; i++) {
        const start_case *c = &book_starts[i];
        double x[3] = {0, c->tau0 * PI, c->th0 * PI}, J;
        int it;
        int out = rl_param_newton.run(&fn, book_q, book_V, &o, x, &J, &it, NULL);
        print_message("start {%.2fpi, %.2fpi}: outcome %d after %d steps, t %.4f tau %.4fpi "
                      "theta %.4fpi J %.3g\n",
                      c->tau0, c->th0, out, it, x[0], x[1] / PI, x[2] / PI, J);
        assert_int_equal(out, c->out);
        if (out == RL_PRUN_LOCAL_MIN) {
            assert_printed(J, 3.827, 3);
            /* either point of the cycle; the book printed the even iterate */
            if (fabs(x[0] - 5.911) > 0.0005) {
                assert_printed(x[0], 5.490, 3);
                continue;
            }
        } else {
            assert_true(J <= 1e-12);
        }
        assert_printed(x[0], c->t, c->dt);
        assert_printed(x[1] / PI, c->tau, 3);
        assert_printed(x[2] / PI, c->th, 3);
    }
}

/* The nine starts through solve(): sorted list, flags, merge, rejection. */
static void test_book_solve_list(void **state)
{
    (void)state;
    static const double t_sorted[] = {0.732, 1.744, 1.917, 2.07, 2.307, 3.061};
    static const int dec[] = {3, 3, 3, 2, 3, 3};
    static const int outside[] = {1, 0, 1, 1, 0, 0};
    rl_param_fn fn = ex18_fn(&ex18_fixed);
    rl_param_opts o = {.eps = 1e-6, .nu = 3, .nv = 3};
    rl_param_sol s[MAXSOL];
    rl_param_stats st = {0};
    int n = rl_param_newton.solve(&fn, book_q, book_V, 0, INFINITY, &o, s, MAXSOL, &st);
    assert_int_equal(n, 6);
    for (int i = 0; i < n; i++) {
        assert_printed(s[i].t, t_sorted[i], dec[i]);
        assert_int_equal(!!(s[i].flags & RL_PSOL_OUTSIDE), outside[i]);
    }
    assert_int_equal(st.starts, 9);
    assert_int_equal(st.converged, 8);
    assert_int_equal(st.rejected_local_min, 1);
    assert_int_equal(st.diverged, 0);
    assert_int_equal(st.merged, 2); /* q'1 and q'3 are each reached twice */
    assert_int_equal(s[5].start, 0); /* q'1 first from {0.1pi, 0} */
    /* SPEC step 3: the first in-domain element is the hit */
    int hit = -1;
    for (int i = 0; i < n && hit < 0; i++)
        if (!(s[i].flags & RL_PSOL_OUTSIDE))
            hit = i;
    assert_int_equal(hit, 1);
    rl_vec3 p = rl_v3_at(book_q, book_V, s[hit].t);
    assert_printed(p.x, -1.026, 3);
    assert_printed(p.y, 0.872, 3);
    assert_printed(p.z, 1.026, 3);
}

/* Every method gives the same bounded hit on the corrected surface. */
static void test_book_hit_all_methods(void **state)
{
    (void)state;
    rl_param_fn fn = ex18_fn(&ex18_fixed);
    for (int m = 0; rl_param_methods[m]; m++) {
        for (int damped = 0; damped < 2; damped++) {
            rl_param_opts o = {.eps = 1e-6, .damped = damped};
            rl_param_sol s[MAXSOL];
            int n = rl_param_methods[m]->solve(&fn, book_q, book_V, 0, INFINITY, &o, s, MAXSOL, NULL);
            int hit = -1;
            for (int i = 0; i < n && hit < 0; i++)
                if (!(s[i].flags & RL_PSOL_OUTSIDE))
                    hit = i;
            print_message("%s%s: %d solutions, hit t = %.6f\n", rl_param_methods[m]->name,
                          damped ? " (damped)" : "", n, hit >= 0 ? s[hit].t : NAN);
            assert_true(hit >= 0);
            assert_printed(s[hit].t, 1.744, 3);
            assert_printed(s[hit].u / PI, 0.459, 3);
            assert_printed(s[hit].v / PI, 1.25, 3);
        }
    }
}

/* ---- Example 1.8 as printed (erratum 1): three hits --------------------- */

static void test_printed_three_hits(void **state)
{
    (void)state;
    static const double t_hits[] = {1.878766, 2.151028, 2.974067};
    rl_param_fn fn = ex18_fn(&ex18_printed);
    for (int m = 0; rl_param_methods[m]; m++) {
        rl_param_opts o = {.eps = 1e-6};
        rl_param_sol s[MAXSOL];
        rl_param_stats st = {0};
        int n = rl_param_methods[m]->solve(&fn, book_q, book_V, 0, INFINITY, &o, s, MAXSOL, &st);
        rl_param_sol in[MAXSOL];
        int k = 0;
        for (int i = 0; i < n; i++)
            if (!(s[i].flags & RL_PSOL_OUTSIDE))
                in[k++] = s[i];
        print_message("%s: %d solutions, %d in the domain, %ld evals, %ld interval evals\n",
                      rl_param_methods[m]->name, n, k, st.evals, st.iv_evals);
        assert_int_equal(k, 3);
        for (int i = 0; i < 3; i++) {
            assert_printed_e(in[i].t, t_hits[i], 6, in[i].err);
            if (rl_param_methods[m]->guaranteed)
                assert_true(in[i].flags & RL_PSOL_CERTIFIED);
        }
        assert_printed(in[0].u / PI, 0.4807, 4);
        assert_printed(in[0].v / PI, 1.3961, 4);
        rl_vec3 p = rl_v3_at(book_q, book_V, in[0].t);
        assert_printed(p.x, -0.4849, 4);
        assert_printed(p.y, 0.9394, 4);
        assert_printed(p.z, 0.4849, 4);
        p = rl_v3_at(book_q, book_V, in[1].t);
        assert_printed(p.x, 0.604, 3);
        assert_printed(p.y, 1.076, 3);
        assert_printed(p.z, -0.604, 3);
    }
}

/* ---- helpers: wrap, merge, grid ---------------------------------------- */

static void test_wrap(void **state)
{
    (void)state;
    rl_param_fn fn = ex18_fn(&ex18_fixed);
    static const double cases[][2] = {
        {-0.5, 1.5}, {2.0, 0.0}, {4.25, 0.25}, {-3.75, 0.25}, {1.25, 1.25}, {-1e-17, 0.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        double u = 7.128 * PI, v = cases[i][0] * PI;
        rl_param_wrap(&fn, &u, &v);
        assert_true(u == 7.128 * PI); /* not periodic: left alone */
        assert_true(v >= 0 && v < 2 * PI);
        assert_true(fabs(v - cases[i][1] * PI) < 1e-12 || fabs(v - cases[i][1] * PI - 2 * PI) < 1e-12);
    }
    /* every multi-start answer comes back wrapped, whatever the grid */
    rl_param_opts o = {.eps = 1e-6, .nu = 9, .nv = 9};
    rl_param_sol s[MAXSOL];
    int n = rl_param_newton.solve(&fn, book_q, book_V, 0, INFINITY, &o, s, MAXSOL, NULL);
    assert_true(n >= 6);
    for (int i = 0; i < n; i++)
        assert_true(s[i].v >= 0 && s[i].v < 2 * PI);
    /* Without the wrap a run that crosses the seam is lost at the bound
     * check (why the book needs 1.139): from {0.2083pi, 0.625pi} Newton
     * reaches the bounded hit t = 1.744 at theta = -0.75pi. */
    rl_param_fn nowrap = fn;
    nowrap.vperiod = 0;
    rl_param_opts o1 = {.eps = 1e-6};
    double x[3] = {0, (0.1 + 1.3 / 12) * PI, 0.625 * PI}, y[3] = {x[0], x[1], x[2]}, J;
    assert_int_equal(rl_param_newton.run(&fn, book_q, book_V, &o1, x, &J, NULL, NULL), RL_PRUN_CONVERGED);
    assert_int_equal(rl_param_newton.run(&nowrap, book_q, book_V, &o1, y, &J, NULL, NULL), RL_PRUN_CONVERGED);
    assert_printed(x[0], 1.744, 3);
    assert_true(fabs(x[0] - y[0]) < 1e-9);
    assert_printed(x[2] / PI, 1.25, 3);
    assert_printed(y[2] / PI, -0.75, 3);
    assert_true(rl_param_inside(&fn, x[1], x[2], 0));
    assert_false(rl_param_inside(&nowrap, y[1], y[2], 0));
}

static void test_merge(void **state)
{
    (void)state;
    rl_param_sol s[4];
    rl_param_stats st = {0};
    rl_param_sol a = {.t = 2.0, .u = -1, .J = 1e-20, .flags = RL_PSOL_OUTSIDE, .start = 3};
    rl_param_sol b = {.t = 2.0 + 1e-9, .u = 1, .J = 1e-18, .flags = 0, .start = 5};
    rl_param_sol c = {.t = 1.0, .start = 7};
    int n = rl_param_insert(s, 0, 4, &a, 1e-6, &st);
    n = rl_param_insert(s, n, 4, &b, 1e-6, &st);
    assert_int_equal(n, 1);
    assert_int_equal(st.merged, 1);
    assert_true(s[0].u == 1);         /* the in-domain representative wins */
    assert_int_equal(s[0].start, 3);  /* but the first start is remembered */
    n = rl_param_insert(s, n, 4, &c, 1e-6, &st);
    assert_int_equal(n, 2);
    assert_true(s[0].t == 1.0 && s[1].t > 1.9); /* sorted */
    /* full list: the smallest t are kept */
    rl_param_sol one[1];
    n = rl_param_insert(one, 0, 1, &a, 1e-6, &st);
    n = rl_param_insert(one, n, 1, &c, 1e-6, &st);
    assert_int_equal(n, 1);
    assert_true(one[0].t == 1.0);
    assert_true(st.truncated);
}

static void test_grid_and_args(void **state)
{
    (void)state;
    rl_param_fn fn = ex18_fn(&ex18_fixed);
    rl_param_opts o = {.eps = 1e-6, .nu = 3, .nv = 3};
    int nu, nv;
    rl_param_grid(&fn, &o, &nu, &nv);
    assert_int_equal(nu * nv, 9);
    double u, v;
    rl_param_grid_point(&fn, 3, 3, 8, &u, &v); /* the book's last start */
    assert_true(fabs(u - 1.4 * PI) < 1e-12 && fabs(v - 1.5 * PI) < 1e-12);
    /* a whole period: the repeated end is left out */
    rl_param_fn full = fn;
    full.vmax = 2 * PI;
    rl_param_grid_point(&full, 3, 4, 3, &u, &v);
    assert_true(v < 2 * PI - 1e-9);
    rl_param_sol s[4];
    rl_param_opts bad = {.eps = 0};
    for (int m = 0; rl_param_methods[m]; m++) {
        assert_true(rl_param_methods[m]->solve(&fn, book_q, book_V, 0, 10, &bad, s, 4, NULL) < 0);
        assert_true(rl_param_methods[m]->solve(&fn, book_q, book_V, 2, 1, NULL, s, 4, NULL) < 0);
        assert_ptr_equal(rl_method_find(rl_param_methods[m]->name)->param, rl_param_methods[m]);
    }
    assert_null(rl_method_find("no such method"));
}

/* The default grid follows the derivative bounds: a nearly flat patch needs the
 * minimum, a surface that bends k times faster along u needs about k times
 * the starts along u, and none more along v. */
static void bend_eval(void *c, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    double k = *(const double *)c;
    *p = rl_v3(cos(k * u), sin(k * u), v);
    if (pu)
        *pu = rl_v3(-k * sin(k * u), k * cos(k * u), 0);
    if (pv)
        *pv = rl_v3(0, 0, 1);
}

static void bend_eval_iv(void *c, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3],
                         rl_interval pv[3])
{
    double k = *(const double *)c;
    rl_interval ku = rl_iv_mul(rl_iv_point(k), u);
    p[0] = rl_iv_cos(ku), p[1] = rl_iv_sin(ku), p[2] = v;
    if (pu) {
        pu[0] = rl_iv_neg(rl_iv_mul(rl_iv_point(k), rl_iv_sin(ku)));
        pu[1] = rl_iv_mul(rl_iv_point(k), rl_iv_cos(ku));
        pu[2] = rl_iv_point(0);
    }
    if (pv)
        pv[0] = rl_iv_point(0), pv[1] = rl_iv_point(0), pv[2] = rl_iv_point(1);
}

static void test_grid_rule_follows_bending(void **state)
{
    (void)state;
    double k1 = 1, k4 = 4;
    rl_param_opts o = {.eps = 1e-6};
    int nu0, nv0, nu1, nv1, nu4, nv4;
    rl_param_fn flat = {bend_eval, bend_eval_iv, &k1, 0, 0.01, 0, 1, 0, 0, NULL, NULL}; /* a sliver: nearly flat */
    rl_param_fn f1 = {bend_eval, bend_eval_iv, &k1, 0, PI, 0, 1, 0, 0, NULL, NULL};
    rl_param_fn f4 = {bend_eval, bend_eval_iv, &k4, 0, PI, 0, 1, 0, 0, NULL, NULL};
    rl_param_grid(&flat, &o, &nu0, &nv0);
    rl_param_grid(&f1, &o, &nu1, &nv1);
    rl_param_grid(&f4, &o, &nu4, &nv4);
    assert_int_equal(nu0, 3);
    assert_int_equal(nv0, 3);
    assert_int_equal(nv1, 3);
    assert_int_equal(nv4, 3);
    assert_true(nu1 > 3);
    printf("grid rule: sliver %dx%d, one half turn %dx%d, two turns %dx%d\n", nu0, nv0, nu1, nv1, nu4, nv4);
    /* four times the turning: about four times the cells */
    assert_true(nu4 - 1 >= 3 * (nu1 - 1) && nu4 - 1 <= 5 * (nu1 - 1));
}

/* ---- seeded properties -------------------------------------------------- */

/* Closed form on the sphere patch: |q + V t - c|^2 = R^2, then (u, v) from
 * the point; keeps the roots with t >= 0 whose (u, v) lie in the patch. */
static int sphere_exact(const sphere *s, const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, double t[2])
{
    rl_vec3 d = rl_v3_sub(q, s->c);
    double a = rl_v3_dot(V, V), b = rl_v3_dot(V, d), c = rl_v3_dot(d, d) - s->R * s->R;
    double disc = b * b - a * c;
    if (disc <= 0)
        return 0;
    double h = -(b + copysign(sqrt(disc), b)); /* cancellation-free */
    double r[2] = {h / a, c / h};
    if (r[0] > r[1]) {
        double x = r[0];
        r[0] = r[1];
        r[1] = x;
    }
    int n = 0;
    for (int i = 0; i < 2; i++) {
        if (r[i] < 0)
            continue;
        rl_vec3 p = rl_v3_sub(rl_v3_at(q, V, r[i]), s->c);
        double v = acos(fmax(-1, fmin(1, p.y / s->R))), u = atan2(p.z, p.x);
        if (u < 0)
            u += 2 * PI;
        if (rl_param_inside(fn, u, v, 0))
            t[n++] = r[i];
    }
    return n;
}

static void test_sphere_interval_finds_all(void **state)
{
    (void)state;
    int rays = 300, found = 0, expected = 0, grazing = 0;
    for (int k = 0; k < rays; k++) {
        sphere sp = {rl_v3(urange(-2, 2), urange(-2, 2), urange(-2, 2)), urange(0.5, 3)};
        rl_param_fn fn = {.eval = sph_eval, .eval_iv = sph_eval_iv, .ctx = &sp,
                          .umin = 0, .umax = 1.5 * PI, .vmin = 0.1 * PI, .vmax = 0.9 * PI,
                          .uperiod = 2 * PI};
        rl_vec3 aim = rl_v3_madd(sp.c, unit_random(), sp.R * urange(0, 1.3));
        rl_vec3 q = rl_v3_madd(aim, unit_random(), urange(2, 10) * sp.R);
        rl_vec3 V = rl_v3_scale(rl_v3_sub(aim, q), urange(0.2, 3));
        double te[2];
        int ne = sphere_exact(&sp, &fn, q, V, te);
        rl_param_opts o = {.eps = 1e-9};
        rl_param_sol s[MAXSOL];
        rl_param_stats st = {0};
        int n = rl_param_interval.solve(&fn, q, V, 0, INFINITY, &o, s, MAXSOL, &st);
        assert_true(n >= 0);
        expected += ne;
        for (int i = 0; i < ne; i++) {
            bool hit = false;
            for (int j = 0; j < n; j++)
                hit = hit || fabs(s[j].t - te[i]) <= fmax(s[j].err, 1e-7) * 10;
            if (!hit)
                print_message("ray %d: missed t = %.9f (%d found)\n", k, te[i], n);
            assert_true(hit);
            found++;
        }
        /* nothing else: each certified answer is a closed-form root */
        for (int j = 0; j < n; j++) {
            bool real = false;
            for (int i = 0; i < ne; i++)
                real = real || fabs(s[j].t - te[i]) <= fmax(s[j].err, 1e-7) * 10;
            if (!(s[j].flags & RL_PSOL_CERTIFIED)) {
                grazing++; /* near a tangent or the patch's edge: allowed, counted */
                continue;
            }
            assert_true(real);
        }
    }
    print_message("sphere patch: %d rays, %d/%d closed-form hits found, %d unresolved\n", rays,
                  found, expected, grazing);
    assert_true(expected > rays / 2); /* the rays do aim at the patch */
}

/* Multi-start vs the interval method on random rays at Example 1.8. */
static void compare_on_ex18(ex18 *which, bool damped, double min_agree)
{
    int rays = 200, agree = 0, miss_rays = 0, hits = 0;
    rl_param_fn fn = ex18_fn(which);
    for (int k = 0; k < rays; k++) {
        double u = urange(0, 1.5 * PI), v = urange(0, 2 * PI);
        rl_vec3 aim;
        ex18_eval(which, u, v, &aim, NULL, NULL);
        rl_vec3 q = rl_v3_madd(aim, unit_random(), urange(3, 12));
        rl_vec3 V = rl_v3_scale(rl_v3_sub(aim, q), urange(0.2, 2));
        rl_param_opts o = {.eps = 1e-6, .damped = damped};
        rl_param_sol sn[MAXSOL], si[MAXSOL];
        int nn = rl_param_newton.solve(&fn, q, V, 0, INFINITY, &o, sn, MAXSOL, NULL);
        int ni = rl_param_interval.solve(&fn, q, V, 0, INFINITY, &o, si, MAXSOL, NULL);
        assert_true(nn >= 0 && ni >= 0);
        int first_n = -1, first_i = ni > 0 ? 0 : -1;
        for (int i = 0; i < nn; i++) {
            assert_true(sn[i].J <= o.eps); /* never a non-solution */
            if (first_n < 0 && !(sn[i].flags & RL_PSOL_OUTSIDE))
                first_n = i;
        }
        bool missed = false;
        for (int j = 0; j < ni; j++) {
            bool got = false;
            for (int i = 0; i < nn; i++)
                got = got || (!(sn[i].flags & RL_PSOL_OUTSIDE) && fabs(sn[i].t - si[j].t) <= 1e-4);
            missed = missed || !got;
        }
        /* an in-domain newton answer the interval method lacks would be a
         * bug of one of them */
        for (int i = 0; i < nn; i++) {
            if (sn[i].flags & RL_PSOL_OUTSIDE)
                continue;
            bool got = false;
            for (int j = 0; j < ni; j++)
                got = got || fabs(sn[i].t - si[j].t) <= 1e-4;
            if (!got)
                print_message("ray %d: newton t %.9f u %.9f v %.9f J %.3g has no interval match "
                              "(%d interval solutions)\n",
                              k, sn[i].t, sn[i].u, sn[i].v, sn[i].J, ni);
            for (int j = 0; !got && j < ni; j++)
                print_message("  interval t %.9f u %.9f v %.9f J %.3g flags %d\n", si[j].t, si[j].u,
                              si[j].v, si[j].J, si[j].flags);
            if (!got)
                print_message("  q %.17g %.17g %.17g V %.17g %.17g %.17g\n", q.x, q.y, q.z, V.x, V.y, V.z);
            assert_true(got);
        }
        miss_rays += missed;
        hits += first_i >= 0;
        if ((first_n < 0 && first_i < 0) ||
            (first_n >= 0 && first_i >= 0 && fabs(sn[first_n].t - si[first_i].t) <= 1e-4))
            agree++;
    }
    print_message("%s surface, newton%s: %d rays (%d hit), multi-start misses a solution on "
                  "%d, first hit agrees on %d\n",
                  which->rz_one ? "corrected" : "printed", damped ? " damped" : "", rays, hits,
                  miss_rays, agree);
    assert_true(agree >= min_agree * rays);
}

static void test_ex18_newton_vs_interval(void **state)
{
    (void)state;
    compare_on_ex18(&ex18_fixed, false, 0.95);
    compare_on_ex18(&ex18_fixed, true, 0.95);
    compare_on_ex18(&ex18_printed, false, 0.95);
}

int main(void)
{
    const char *env = getenv("RAYLAB_SEED");
    unsigned long long seed = env ? strtoull(env, NULL, 0) : 20240611ULL;
    printf("test_param: seed %llu (RAYLAB_SEED overrides)\n", seed);
    rng_state = seed ? seed : 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_book_start_table),
        cmocka_unit_test(test_book_solve_list),
        cmocka_unit_test(test_book_hit_all_methods),
        cmocka_unit_test(test_printed_three_hits),
        cmocka_unit_test(test_wrap),
        cmocka_unit_test(test_merge),
        cmocka_unit_test(test_grid_and_args),
        cmocka_unit_test(test_grid_rule_follows_bending),
        cmocka_unit_test(test_sphere_interval_finds_all),
        cmocka_unit_test(test_ex18_newton_vs_interval),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
