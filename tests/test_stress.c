/* test_stress.c: seeded families of hostile rays and surfaces (make stress).
 *
 * Each family draws a multiple of STRESS_SIZE cases (default 20, inside
 * make test; make stress and make bench run 1000) from the shared seeded
 * generator and
 * checks every answer against an independent __float128 reference
 * (tests/util_ref.c): no NaN or Inf in any output, every reference root
 * found within the hit's own error bound or inside a reported undecided
 * span, no hit that is not a root, no secondary ray that finds its own
 * surface again (rl_hit_spawn), refraction decided as the exact
 * discriminant says.  A failure prints the family, the case and the seed.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ref.h"
#include "rl_optics.h"
#include "rl_trace.h"
#include "stress.h"
#include "util.h"

static int size_of(int dflt)
{
    const char *e = getenv("STRESS_SIZE");
    int n = e ? atoi(e) : dflt;
    return n > 0 ? n : dflt;
}

/* Quadric (ellipsoid) roots against the reference, any scale. */
static void test_quadric_family(void **st)
{
    (void)st;
    stress_run run = {"quadric", test_seed("stress quadric"), 0, {0}};
    int n = size_of(20) * 10;
    for (int i = 0; i < n; i++)
        stress_ellipsoid_case(&run, i, false, false);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

/* The same ellipsoids as implicit surfaces (interval method). */
static void test_implicit_family(void **st)
{
    (void)st;
    stress_run run = {"implicit", test_seed("stress implicit"), 0, {0}};
    int n = size_of(20);
    for (int i = 0; i < n; i++)
        stress_ellipsoid_case(&run, i, true, false);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

/* g^2 = 0: double roots everywhere, normals from the next derivative. */
static void test_multiple_root_family(void **st)
{
    (void)st;
    stress_run run = {"multiple", test_seed("stress multiple"), 0, {0}};
    /* A fourth: tangent rays on g^2 run into the work cap (about 2 s each,
     * reported undecided). */
    int n = size_of(20) / 4;
    for (int i = 0; i < n; i++)
        stress_ellipsoid_case(&run, i, true, true);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

static void test_plane_family(void **st)
{
    (void)st;
    stress_run run = {"plane", test_seed("stress plane"), 0, {0}};
    int n = size_of(20) * 10;
    for (int i = 0; i < n; i++)
        stress_plane_case(&run, i);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

static void test_tir_family(void **st)
{
    (void)st;
    stress_run run = {"tir", test_seed("stress tir"), 0, {0}};
    int n = size_of(20) * 25;
    for (int i = 0; i < n; i++)
        stress_tir_case(&run, i);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

static void test_spawn_family(void **st)
{
    (void)st;
    stress_run run = {"spawn", test_seed("stress spawn"), 0, {0}};
    int n = size_of(20) * 5;
    for (int i = 0; i < n; i++)
        stress_spawn_case(&run, i, i % 5 == 4);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

static void test_pole_family(void **st)
{
    (void)st;
    stress_run run = {"pole", test_seed("stress pole"), 0, {0}};
    int n = size_of(20);
    for (int i = 0; i < n; i++)
        stress_pole_case(&run, i);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

static void test_thin_family(void **st)
{
    (void)st;
    stress_run run = {"thin", test_seed("stress thin"), 0, {0}};
    int n = size_of(20);
    for (int i = 0; i < n; i++)
        stress_thin_case(&run, i);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

static void test_many_roots(void **st)
{
    (void)st;
    stress_run run = {"many", test_seed("stress many"), 0, {0}};
    int n = size_of(20) / 10 + 2;
    for (int i = 0; i < n; i++)
        stress_many_roots_case(&run, i);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quadric_family), cmocka_unit_test(test_implicit_family),
        cmocka_unit_test(test_multiple_root_family), cmocka_unit_test(test_plane_family),
        cmocka_unit_test(test_tir_family), cmocka_unit_test(test_spawn_family),
        cmocka_unit_test(test_pole_family), cmocka_unit_test(test_thin_family),
        cmocka_unit_test(test_many_roots),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
