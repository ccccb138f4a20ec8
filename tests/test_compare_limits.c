/* Doctored inputs at the tolerance (docs/validate.md, "The checks"): for
 * each metric compare checks, an input doctored to about 10x the metric's
 * limit FAILs and one at 0.5x PASSes.  The limits are read from the code
 * (rl_cmp_pov_error, the checks' own thresholds and texts), never copied,
 * so a compare whose tolerance is 1000x too loose fails here; and each
 * tolerance read is held under a ceiling derived here from the geometry
 * (a tolerance that is itself 1000x too loose fails too).  The image passes
 * are in test_compare_masks.c.  No POV-Ray: the inputs are made here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_compare.h"
#include "rl_trace.h"
#include "util.h"

static const rl_cmp_check *try_check(const rl_cmp_result *r, const char *metric)
{
    for (int i = 0; i < r->nchecks; i++)
        if (!strcmp(r->checks[i].metric, metric))
            return &r->checks[i];
    return NULL;
}

static const rl_cmp_check *find_check(const rl_cmp_result *r, const char *metric)
{
    const rl_cmp_check *c = try_check(r, metric);
    if (!c)
        fail_msg("no check %s", metric);
    return c;
}

/* The solver's hit on ray i as compare asks for it (beyond POV-Ray's
 * minimum depth) and compare's own tolerance for it. */
static rl_hit solver_hit(const rl_scene *s, int i, double *tol)
{
    rl_ray r = {s->rays[i].q, s->rays[i].v};
    rl_trace_opts o = {0};
    o.tmin = RL_POV_MIN_ISECT_DEPTH / rl_v3_len(r.v);
    o.first_only = true;
    rl_hit h;
    assert_true(rl_scene_first_hit(s, r, &o, &h, NULL));
    *tol = rl_cmp_pov_error(s, h.obj, r, &h) + h.err;
    return h;
}

static rl_verdict probe_once(const rl_scene *s, const rl_pov_hit *ph, rl_cmp_result *r)
{
    rl_cmp_result_init(r, "t");
    assert_int_equal(rl_cmp_probes(s, ph, s->nrays, r), RL_OK);
    return rl_cmp_finish(r);
}

/* Move ray i's POV-Ray point by `times` its tolerance along the ray and
 * return the verdict; the distance ratio when it agrees. */
static rl_verdict probe_moved(const rl_scene *s, int i, double times, double *ratio)
{
    double tol;
    rl_hit h = solver_hit(s, i, &tol);
    rl_pov_hit ph = {true, rl_v3_madd(h.p, rl_v3_norm(s->rays[i].v), times * tol), h.n};
    rl_cmp_result r;
    rl_verdict v = probe_once(s, &ph, &r);
    const rl_cmp_check *c = try_check(&r, "hit distance / tolerance");
    *ratio = c ? c->value : NAN;
    rl_cmp_result_free(&r);
    return v;
}

/* Closed form: the ellipsoid of Example 1.9.  Its tolerance is POV-Ray's
 * rounding of (-b +- sqrt(d)) / a, far from tangency some hundred units
 * of the last place of |q| + |V t| (docs/povgen.md measured 2.7e-13 at
 * worst over random rays): the ceiling is 1000 ulps of that. */
static void test_probe_distance_quadric(void **state)
{
    (void)state;
    rl_scene *s = test_scene("object e { ellipsoid center 0 -1 -1 radii 1 2 3 }\nray book 6 0 0  -4 0 1\n");
    double tol, ratio;
    rl_hit h = solver_hit(s, 0, &tol);
    double scale = rl_v3_len(s->rays[0].q) + h.t * rl_v3_len(s->rays[0].v);
    assert_true(tol > 0 && tol < 1000 * DBL_EPSILON * scale);
    assert_int_equal(probe_moved(s, 0, 0.5, &ratio), RL_PASS);
    assert_true(fabs(ratio - 0.5) < 0.05);
    assert_int_equal(probe_moved(s, 0, 10, &ratio), RL_FAIL);
    assert_int_equal(probe_moved(s, 0, -10, &ratio), RL_FAIL);
    rl_scene_free(s);
}

/* Isosurface (Example 1.7 book ray): the tolerance is POV-Ray's accuracy
 * (the one povgen writes) plus the print and the solver's bound. */
static void test_probe_distance_isosurface(void **state)
{
    (void)state;
    rl_scene *s = test_scene("object surface {\n  explicit y = exp(-0.02*(x^2 + z^2)) * cos(x) * cos(0.5*z)\n"
                             "  box -12 -1.5 -12  12 1.5 12\n  accuracy 1e-6\n}\nray book 10 1 0  -2 -0.1 -0.2\n");
    double tol, ratio;
    solver_hit(s, 0, &tol);
    assert_true(tol >= 1e-6 && tol < 1e-6 * (1 + 1e-6) + 1e-12);
    assert_int_equal(probe_moved(s, 0, 0.5, &ratio), RL_PASS);
    assert_true(fabs(ratio - 0.5) < 0.05);
    assert_int_equal(probe_moved(s, 0, 10, &ratio), RL_FAIL);
    rl_scene_free(s);
}

/* A POV-Ray miss in place of a clear (not tangent) hit on a closed form:
 * FAIL (an isosurface's miss stays its known failure, holes: WARN). */
static void test_probe_miss(void **state)
{
    (void)state;
    rl_scene *s = test_scene("object ball { sphere center 0 0 0 radius 1 }\nray r 0.3 0.2 -5  0 0 1\n");
    rl_pov_hit ph = {false, {0, 0, 0}, {0, 0, 0}};
    rl_cmp_result r;
    assert_int_equal(probe_once(s, &ph, &r), RL_FAIL);
    rl_cmp_result_free(&r);
    rl_scene_free(s);
}

/* Rotate n about an axis normal to it by angle a. */
static rl_vec3 rotate(rl_vec3 n, double a)
{
    rl_vec3 e = rl_v3_norm(rl_v3_cross(n, fabs(n.x) < 0.9 ? rl_v3(1, 0, 0) : rl_v3(0, 1, 0)));
    return rl_v3_add(rl_v3_scale(n, cos(a)), rl_v3_scale(e, sin(a)));
}

/* Normal angle: the limit is the check's own (its text gives the per-ray
 * tolerance); on a sphere of radius R it must stay under
 * 2 (1/R) x POV-Ray's position error + the documented 1e-9 floor. */
static void test_normal_angle(void **state)
{
    (void)state;
    rl_scene *s = test_scene("object ball { sphere center 0 0 0 radius 2 }\nray r 0.5 0.7 -6  0 0 1\n");
    double tol;
    rl_hit h = solver_hit(s, 0, &tol);
    rl_pov_hit ph = {true, h.p, h.n};
    rl_cmp_result r;
    assert_int_equal(probe_once(s, &ph, &r), RL_PASS);
    const char *up = strstr(find_check(&r, "normal angle / tolerance")->text, "up to ");
    assert_non_null(up);
    double atol = strtod(up + 6, NULL);
    rl_cmp_result_free(&r);
    assert_true(atol > 0 && atol <= 1.01 * (2 * 0.5 * (tol - h.err) + 1e-9));
    ph.n = rotate(h.n, 0.5 * atol);
    assert_int_equal(probe_once(s, &ph, &r), RL_PASS);
    assert_true(fabs(find_check(&r, "normal angle / tolerance")->value - 0.5) < 0.05);
    rl_cmp_result_free(&r);
    ph.n = rotate(h.n, 10 * atol);
    assert_int_equal(probe_once(s, &ph, &r), RL_FAIL);
    assert_true(find_check(&r, "normal angle / tolerance")->verdict == RL_FAIL);
    rl_cmp_result_free(&r);
    rl_scene_free(s);
}

/* A drop in the count of proven POV-Ray defects against the baseline is
 * reported (a solver that starts to share POV-Ray's defect is news); a
 * rise is a WARN already, not a regression of this kind. */
static void test_fewer_defects_reported(void **state)
{
    (void)state;
    char dir[] = "/tmp/rl-test-limits-XXXXXX";
    assert_non_null(mkdtemp(dir));
    rl_cmp_result base, now;
    rl_cmp_result_init(&base, "s");
    rl_cmp_add_check(&base, "probes", "POV-Ray defects", 2, 0, INFINITY, 0, 0, "2 rays");
    rl_cmp_finish(&base);
    rl_cmp_result_init(&now, "s");
    rl_cmp_add_check(&now, "probes", "POV-Ray defects", 1, 0, INFINITY, 0, 0, "1 ray");
    rl_cmp_finish(&now);
    assert_int_equal(rl_cmp_report_write(dir, &now, 1, &base, 1, NULL), RL_OK);
    assert_true(now.checks[0].regression);
    now.checks[0].value = 2;
    assert_int_equal(rl_cmp_report_write(dir, &now, 1, &base, 1, NULL), RL_OK);
    assert_false(now.checks[0].regression);
    rl_cmp_result_free(&base);
    rl_cmp_result_free(&now);
    assert_int_equal(test_rmtree(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_probe_distance_quadric),
        cmocka_unit_test(test_probe_distance_isosurface),
        cmocka_unit_test(test_probe_miss),
        cmocka_unit_test(test_normal_angle),
        cmocka_unit_test(test_fewer_defects_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
