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

#include <stdio.h>
#include <stdlib.h>

#include "stress.h"
#include "util.h"

static int size_of(int dflt)
{
    const char *e = getenv("STRESS_SIZE");
    int n = e ? atoi(e) : dflt;
    return n > 0 ? n : dflt;
}

static void quadric_case(stress_run *r, int i) { stress_ellipsoid_case(r, i, false, false); }
static void implicit_case(stress_run *r, int i) { stress_ellipsoid_case(r, i, true, false); }
static void multiple_case(stress_run *r, int i) { stress_ellipsoid_case(r, i, true, true); }
static void spawn_case(stress_run *r, int i) { stress_spawn_case(r, i, i % 5 == 4); }
static void parametric_case(stress_run *r, int i) { stress_ellipsoid_kind(r, i, STRESS_PARAMETRIC); }

/* One family: its cases per unit of STRESS_SIZE (a negative count divides:
 * tangent rays on g^2 run into the work cap, about 2 s each, reported
 * undecided), and its generator. */
typedef struct family {
    const char *name;
    int per_size;
    void (*run_case)(stress_run *run, int i);
} family;

static const family families[] = {
    {"quadric", 10, quadric_case}, {"implicit", 1, implicit_case}, {"multiple", -4, multiple_case},
    {"plane", 10, stress_plane_case}, {"tir", 25, stress_tir_case}, {"spawn", 5, spawn_case},
    {"pole", 1, stress_pole_case}, {"thin", 1, stress_thin_case}, {"many", -10, stress_many_roots_case},
    {"parametric", 2, parametric_case},
};

static void test_family(void **st)
{
    const family *f = *st;
    char label[64];
    snprintf(label, sizeof label, "stress %s", f->name);
    stress_run run = {f->name, test_seed(label), 0, {0}};
    int size = size_of(20), n = f->per_size > 0 ? size * f->per_size : size / -f->per_size + 1;
    for (int i = 0; i < n; i++)
        f->run_case(&run, i);
    stress_report(&run);
    assert_int_equal(run.fails, 0);
}

int main(void)
{
    enum { N = sizeof families / sizeof families[0] };
    struct CMUnitTest tests[N];
    for (int k = 0; k < N; k++) {
        struct CMUnitTest t = {families[k].name, test_family, NULL, NULL, (void *)&families[k]};
        tests[k] = t;
    }
    return _cmocka_run_group_tests("test_stress", tests, N, NULL, NULL);
}
