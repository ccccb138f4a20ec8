/* Tests of compare's independent arbiter (compare/cmp_arbiter.h,
 * docs/validate.md "The arbiter"): a solver that returns a later root than
 * the first is blamed (FAIL) with POV-Ray's proven root as evidence, on a
 * doctored solver hit and on the real comparison with a wrong method; a
 * POV-Ray that skips the first root is still not made the solver's fault;
 * the certificates refuse what they cannot prove. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmp_arbiter.h"
#include "rl_compare.h"
#include "rl_trace.h"
#include "util.h"

#define parse test_scene /* tests/util.h */

/* Example 1.7 with the object's method set by the caller. */
static rl_scene *example_17(const char *method)
{
    char text[1024];
    snprintf(text, sizeof text,
             "const a = 0.02\n"
             "object surface {\n"
             "  explicit y = exp(-a*(x^2 + z^2)) * cos(x) * cos(0.5*z)\n"
             "  box -12 -1.5 -12  12 1.5 12\n"
             "  %s\n"
             "}\n"
             "ray book 10 1 0  -2 -0.1 -0.2\n",
             method);
    return parse(text);
}

static rl_ray book_ray(const rl_scene *s)
{
    rl_ray r = {s->rays[0].q, s->rays[0].v};
    return r;
}

/* A hit the way the solver would return it, at parameter t. */
static rl_hit fake_hit(rl_ray r, double t)
{
    rl_hit h = {0};
    h.t = t;
    h.p = rl_v3_at(r.q, r.v, t);
    h.n = rl_v3(0, 1, 0);
    h.err_t = 1e-12;
    h.err = 1e-12;
    return h;
}

/* POV-Ray's isosurface answer for the first root: the far end of its
 * bracket, up to accuracy beyond the root (t1 = 4.553155 from the book). */
static rl_pov_hit pov_at(rl_ray r, double t)
{
    rl_pov_hit p = {true, rl_v3_at(r.q, r.v, t), rl_v3(0, 1, 0)};
    return p;
}

/* The fault: the solver returns the second root t = 5.493 of the
 * book ray; POV-Ray's point near t = 4.553 is a proven root before it. */
static void test_doctored_second_root(void **state)
{
    (void)state;
    rl_scene *s = example_17("");
    rl_ray r = book_ray(s);
    rl_hit sol = fake_hit(r, 5.4930);
    rl_pov_hit pov = pov_at(r, 4.5531553 + 3e-7);
    char ev[RL_CMP_TEXT];
    assert_true(rl_arb_judge(s, r, 0, &sol, &pov, ev, sizeof ev));
    assert_non_null(strstr(ev, "POV-Ray's point is a proven root"));
    assert_non_null(strstr(ev, "t=4.55315"));
    assert_non_null(strstr(ev, "sign change"));
    /* with POV-Ray missing, the scan finds the earlier root on its own */
    pov.hit = false;
    assert_true(rl_arb_judge(s, r, 0, &sol, &pov, ev, sizeof ev));
    assert_non_null(strstr(ev, "scan"));
    assert_non_null(strstr(ev, "t=4.55315"));
    /* the right first hit with POV-Ray's later root: not the solver's fault */
    sol = fake_hit(r, 4.553155231);
    pov = pov_at(r, 5.49300);
    assert_false(rl_arb_judge(s, r, 0, &sol, &pov, ev, sizeof ev));
    rl_scene_free(s);
}

/* The real comparison with a deliberately wrong method: marching with
 * dt = 1.1 steps over the first two roots (SPEC errata 3) and returns
 * t3 = 7.678; POV-Ray's answer is the first root.  FAIL, blamed on the
 * solver by the arbiter, with POV-Ray's proven root as evidence. */
static void test_wrong_method_fails(void **state)
{
    (void)state;
    rl_scene *s = example_17("method march dt 1.1 eps 1e-9");
    rl_ray r = book_ray(s);
    rl_pov_hit pov = pov_at(r, 4.5531553 + 5e-7);
    rl_cmp_result res;
    rl_cmp_result_init(&res, "t");
    assert_int_equal(rl_cmp_probes(s, &pov, 1, &res), RL_OK);
    assert_int_equal(rl_cmp_finish(&res), RL_FAIL);
    assert_int_equal(res.nfindings, 1);
    assert_int_equal(res.findings[0].blame, RL_BLAME_SOLVER);
    assert_string_equal(res.findings[0].what, "a proven root before the solver's hit");
    assert_non_null(strstr(res.findings[0].evidence, "t=4.55315"));
    assert_non_null(strstr(res.findings[0].evidence, "7.678"));
    rl_cmp_result_free(&res);
    rl_scene_free(s);
}

/* Quadric: the closed form in __float128 proves the first root. */
static void test_quadric(void **state)
{
    (void)state;
    rl_scene *s = parse("object e { ellipsoid center 0 -1 -1 radii 1 2 3 }\nray book 6 0 0  -4 0 1\n");
    rl_ray r = book_ray(s);
    rl_arb_root root;
    assert_true(rl_arb_prove(s, 0, r, 1.40, 1.45, &root));
    assert_true(fabs(root.t - 1.4215) < 1e-3 && root.t_hi - root.t_lo < 1e-12);
    assert_false(rl_arb_prove(s, 0, r, 1.43, 1.50, &root)); /* no root there */
    rl_hit sol = fake_hit(r, root.t + 0.1225);                /* t2: the later root */
    rl_pov_hit pov = pov_at(r, root.t);
    char ev[RL_CMP_TEXT];
    assert_true(rl_arb_judge(s, r, 0, &sol, &pov, ev, sizeof ev));
    assert_non_null(strstr(ev, "closed form"));
    sol = fake_hit(r, root.t);
    pov = pov_at(r, root.t + 0.1225);
    assert_false(rl_arb_judge(s, r, 0, &sol, &pov, ev, sizeof ev));
    /* bounded away: a box that excludes the first root */
    rl_scene_free(s);
    s = parse("object e { ellipsoid center 0 -1 -1 radii 1 2 3 box -2 -4 1.43 2 2 3 }\nray book 6 0 0  -4 0 1\n");
    assert_false(rl_arb_prove(s, 0, book_ray(s), 1.40, 1.45, &root));
    rl_scene_free(s);
}

/* Example 1.8, corrected (SPEC errata 1), with the book ray. */
static const char example_18[] = "object surface { parametric\n"
                                 "  x = (1 + u - sin(u)) * cos(v)\n  y = 1 - cos(u)\n  z = -(1 + u - sin(u)) * sin(v)\n"
                                 "  u 0.1*pi 1.4*pi\n  v 0 1.5*pi period 2*pi }\n"
                                 "ray book -8 0 8  4 0.5 -4\n";

/* Example 1.8 (corrected): the degree argument proves t = 1.744, in the
 * domain; t = 0.732 has tau above the domain and is refused. */
static void test_parametric(void **state)
{
    (void)state;
    rl_scene *s = parse(example_18);
    rl_ray r = book_ray(s);
    rl_arb_root root;
    assert_true(rl_arb_prove(s, 0, r, 1.743, 1.746, &root));
    assert_true(fabs(root.t - 1.744) < 5e-4);
    assert_non_null(strstr(root.how, "degree"));
    assert_false(rl_arb_prove(s, 0, r, 0.72, 0.74, &root));
    rl_hit sol = fake_hit(r, 2.307);
    rl_pov_hit pov = pov_at(r, root.t + 1e-5);
    char ev[RL_CMP_TEXT];
    assert_true(rl_arb_judge(s, r, 0, &sol, &pov, ev, sizeof ev));
    rl_scene_free(s);
}

/* The solver's own hit must be proven before POV-Ray is blamed against it:
 * the Example 1.8 book ray's root at t = 0.732 has tau above the domain (a
 * solver with a domain bound off would claim it): not proven; t = 1.744
 * is.  On a torus whose (u, v) domain is a whole period both ways, the
 * point where both seams meet is proven (no domain edge there). */
static void test_prove_solver_hit(void **state)
{
    (void)state;
    rl_scene *s = parse(example_18);
    rl_ray r = book_ray(s);
    rl_arb_root root;
    rl_hit h = fake_hit(r, 0.7320);
    assert_false(rl_arb_prove_hit(s, r, &h, &root));
    h = fake_hit(r, 1.74358740678067);
    assert_true(rl_arb_prove_hit(s, r, &h, &root));
    rl_scene_free(s);
    s = parse("object ring { parametric\n"
              "  x = (1.5 + 0.5*cos(u)) * cos(v)\n  y = 0.5*sin(u)\n  z = -(1.5 + 0.5*cos(u)) * sin(v)\n"
              "  u 0 2*pi period 2*pi\n  v 0 2*pi period 2*pi }\n"
              "ray seam 4 0 0  -1 0 0\n");
    r = book_ray(s);
    h = fake_hit(r, 2);
    assert_true(rl_arb_prove_hit(s, r, &h, &root));
    rl_scene_free(s);
}

/* The evaluator's bound: exact cancellation keeps a positive bound, a
 * domain edge inside the error makes it infinite, and a sign is never
 * claimed where the bound covers zero (a tangent root is not provable). */
static void test_eval_bounds(void **state)
{
    (void)state;
    rl_scene *s = parse("object c {\n implicit x^2 + y^2 - 1\n box -3 -3 -3 3 3 3 }\nobject p {\n implicit sqrt(x) - 1\n box 0 -3 -3 3 3 3 }\n");
    long double x[3] = {1, 0, 0}, xe[3] = {1e-20L, 0, 0}, err;
    long double v = rl_arb_eval(s->objects[0].func.f, x, xe, &err);
    assert_true(fabsl(v) <= err && err > 0 && err < 1e-18L);
    x[0] = 0;
    rl_arb_eval(s->objects[1].func.f, x, xe, &err);
    assert_true(isinf(err));
    rl_ray tangent = {rl_v3(-2, 1, 0), rl_v3(1, 0, 0)};
    rl_arb_root root;
    assert_false(rl_arb_prove(s, 0, tangent, 1.9, 2.1, &root));
    rl_ray through = {rl_v3(-2, 0.5, 0), rl_v3(1, 0, 0)};
    assert_true(rl_arb_prove(s, 0, through, 1.0, 1.5, &root));
    assert_true(fabs(root.t - (2 - sqrt(0.75))) < 1e-15);
    rl_scene_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_doctored_second_root),
        cmocka_unit_test(test_wrong_method_fails),
        cmocka_unit_test(test_quadric),
        cmocka_unit_test(test_parametric),
        cmocka_unit_test(test_prove_solver_hit),
        cmocka_unit_test(test_eval_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
