/* test_interval.c: inclusion and tightness of rl_interval.h.
 *
 * Property tests: random intervals across magnitudes 1e-8 .. 1e8 (and
 * straddling 0, and points), random points inside them (ends included); the
 * point function from libm must land inside the interval result.  The seed
 * comes from RAYLAB_SEED when set, is printed, and is printed again with
 * every failure so the case can be replayed.  Named cases pin the contract's
 * special results (clipped domains, empty sets, division by 0, periodic
 * functions over wide inputs) and check that results are not needlessly wide.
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

#include "rl_interval.h"

#define CASES 20000
#define POINTS 8

static uint64_t seed, state;

static uint64_t next_u64(void)
{
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);  /* splitmix64 */
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double uniform(void) { return (double)(next_u64() >> 11) / 9007199254740992.0; }

static rl_interval random_interval(void)
{
    double mag = pow(10, -8 + 16 * uniform());
    double c = (uniform() < 0.5 ? -1 : 1) * mag;
    double u = uniform();
    if (u < 0.1)
        return rl_iv_point(c);
    if (u < 0.25)  /* straddles 0 */
        return rl_iv(-mag * uniform(), mag * uniform());
    double w = mag * pow(10, -12 + 13 * uniform());
    return rl_iv(c - w, c + w);
}

static double random_point(rl_interval a)
{
    double u = uniform();
    if (u < 0.15)
        return a.lo;
    if (u < 0.3)
        return a.hi;
    double x = a.lo + (a.hi - a.lo) * uniform();
    return x < a.lo ? a.lo : x > a.hi ? a.hi : x;
}

static int failures;

static void check(const char *op, double v, rl_interval r, double x, double y, rl_interval a, rl_interval b)
{
    if (isnan(v) || rl_iv_contains(r, v))
        return;
    if (failures++ < 10)
        fprintf(stderr, "FAIL %s seed=%llu: x=%.17g y=%.17g in [%.17g, %.17g] x [%.17g, %.17g] "
                "-> %.17g not in [%.17g, %.17g]\n", op, (unsigned long long)seed, x, y, a.lo, a.hi,
                b.lo, b.hi, v, r.lo, r.hi);
}

typedef struct unary { const char *name; rl_interval (*iv)(rl_interval); double (*f)(double); } unary;
typedef struct binary { const char *name; rl_interval (*iv)(rl_interval, rl_interval); double (*f)(double, double); } binary;

static double add_d(double a, double b) { return a + b; }
static double sub_d(double a, double b) { return a - b; }
static double mul_d(double a, double b) { return a * b; }
static double div_d(double a, double b) { return a / b; }
static double neg_d(double a) { return -a; }
static double sqr_d(double a) { return a * a; }

static const unary unaries[] = {
    {"neg", rl_iv_neg, neg_d}, {"sqr", rl_iv_sqr, sqr_d}, {"sqrt", rl_iv_sqrt, sqrt},
    {"exp", rl_iv_exp, exp}, {"log", rl_iv_log, log}, {"sin", rl_iv_sin, sin},
    {"cos", rl_iv_cos, cos}, {"tan", rl_iv_tan, tan}, {"asin", rl_iv_asin, asin},
    {"acos", rl_iv_acos, acos}, {"atan", rl_iv_atan, atan}, {"abs", rl_iv_abs, fabs},
};
static const binary binaries[] = {
    {"add", rl_iv_add, add_d}, {"sub", rl_iv_sub, sub_d}, {"mul", rl_iv_mul, mul_d},
    {"div", rl_iv_div, div_d}, {"pow", rl_iv_pow, pow}, {"atan2", rl_iv_atan2, atan2},
    {"min", rl_iv_min, fmin}, {"max", rl_iv_max, fmax},
};

/* Small arguments for the functions whose interesting range is near 0. */
static rl_interval scaled(rl_interval a, const char *name)
{
    if (name[0] == 'a' && (name[1] == 's' || name[1] == 'c'))  /* asin, acos: around [-1, 1] */
        return rl_iv(a.lo / (1 + fabs(a.lo)) * 1.2, a.hi / (1 + fabs(a.hi)) * 1.2);
    if (name[0] == 'e')                                        /* exp: stay finite */
        return rl_iv(fmax(a.lo, -700), fmin(a.hi, 700));
    return a;
}

static void test_unary_inclusion(void **state_)
{
    (void)state_;
    failures = 0;
    for (size_t k = 0; k < sizeof unaries / sizeof *unaries; k++)
        for (int c = 0; c < CASES; c++) {
            rl_interval a = scaled(random_interval(), unaries[k].name);
            if (rl_iv_is_empty(a))
                continue;
            rl_interval r = unaries[k].iv(a);
            for (int p = 0; p < POINTS; p++) {
                double x = random_point(a);
                check(unaries[k].name, unaries[k].f(x), r, x, 0, a, rl_iv_point(0));
            }
        }
    assert_int_equal(failures, 0);
}

static void test_binary_inclusion(void **state_)
{
    (void)state_;
    failures = 0;
    for (size_t k = 0; k < sizeof binaries / sizeof *binaries; k++)
        for (int c = 0; c < CASES; c++) {
            rl_interval a = random_interval(), b = random_interval();
            if (binaries[k].f == pow)  /* keep pow finite: a^b with b small */
                b = rl_iv(b.lo / (1 + fabs(b.lo)) * 8, b.hi / (1 + fabs(b.hi)) * 8);
            rl_interval r = binaries[k].iv(a, b);
            for (int p = 0; p < POINTS; p++) {
                double x = random_point(a), y = random_point(b);
                check(binaries[k].name, binaries[k].f(x, y), r, x, y, a, b);
            }
        }
    assert_int_equal(failures, 0);
}

static void test_powi_inclusion(void **state_)
{
    (void)state_;
    failures = 0;
    for (int c = 0; c < CASES; c++) {
        rl_interval a = random_interval();
        a = rl_iv(a.lo / (1 + fabs(a.lo)) * 30, a.hi / (1 + fabs(a.hi)) * 30);
        int n = (int)(next_u64() % 21) - 10;
        rl_interval r = rl_iv_powi(a, n);
        for (int p = 0; p < POINTS; p++) {
            double x = random_point(a);
            check("powi", pow(x, n), r, x, n, a, rl_iv_point(n));
        }
    }
    assert_int_equal(failures, 0);
}

/* Periodic functions over wide and shifted inputs: sampled densely. */
static void test_periodic_any_width(void **state_)
{
    (void)state_;
    failures = 0;
    for (int c = 0; c < CASES; c++) {
        double lo = (uniform() - 0.5) * 200, w = 8 * uniform() * uniform();
        rl_interval a = rl_iv(lo, lo + w);
        rl_interval rs = rl_iv_sin(a), rc = rl_iv_cos(a), rt = rl_iv_tan(a);
        for (int p = 0; p <= 64; p++) {
            double x = a.lo + w * p / 64.0;
            if (x > a.hi)
                x = a.hi;
            check("sin", sin(x), rs, x, 0, a, a);
            check("cos", cos(x), rc, x, 0, a, a);
            check("tan", tan(x), rt, x, 0, a, a);
        }
    }
    assert_int_equal(failures, 0);
}

static void test_special_results(void **state_)
{
    (void)state_;
    rl_interval r = rl_iv_sqrt(rl_iv(-1, 4));
    assert_true(r.lo == 0 && r.hi >= 2 && r.hi <= nextafter(2, 3) * (1 + 1e-15));
    assert_true(rl_iv_is_empty(rl_iv_sqrt(rl_iv(-4, -1))));
    assert_true(rl_iv_is_empty(rl_iv_log(rl_iv(-4, -1))));
    assert_true(rl_iv_is_empty(rl_iv_asin(rl_iv(1.5, 2))));
    assert_true(rl_iv_is_empty(rl_iv_acos(rl_iv(-3, -1.5))));
    assert_true(rl_iv_is_empty(rl_iv_add(rl_iv_empty(), rl_iv(0, 1))));
    r = rl_iv_log(rl_iv(0, 1));
    assert_true(r.lo == -INFINITY && r.hi >= 0);
    /* Division by an interval holding 0. */
    r = rl_iv_div(rl_iv(1, 2), rl_iv(-1, 1));
    assert_true(r.lo == -INFINITY && r.hi == INFINITY);
    r = rl_iv_div(rl_iv(1, 2), rl_iv(0, 4));
    assert_true(r.lo <= 0.25 && r.lo > 0.2499 && r.hi == INFINITY);
    r = rl_iv_div(rl_iv(-2, -1), rl_iv(0, 4));
    assert_true(r.lo == -INFINITY && r.hi >= -0.25 && r.hi < -0.2499);
    /* Periodic: wide -> [-1, 1], and extrema found inside. */
    r = rl_iv_sin(rl_iv(-1e3, 1e3));
    assert_true(r.lo == -1 && r.hi == 1);
    r = rl_iv_cos(rl_iv(-0.1, 0.1));
    assert_true(r.hi == 1 && r.lo <= cos(0.1) && r.lo > cos(0.1) - 1e-15);
    r = rl_iv_sin(rl_iv(1, 2));  /* holds pi/2 */
    assert_true(r.hi == 1 && r.lo <= sin(1) && r.lo > sin(1) - 1e-15);
    r = rl_iv_tan(rl_iv(1.5, 1.6));  /* holds the pole at pi/2 */
    assert_true(r.lo == -INFINITY && r.hi == INFINITY);
    r = rl_iv_atan2(rl_iv(-1, 1), rl_iv(-1, 1));  /* holds the origin */
    assert_true(r.lo <= -3.141592653589793 && r.hi >= 3.141592653589793);
    r = rl_iv_powi(rl_iv(-2, 3), 2);
    assert_true(r.lo == 0 && r.hi >= 9 && r.hi < 9.000001);
    r = rl_iv_powi(rl_iv(-2, -1), -1);
    assert_true(r.lo <= -1 && r.lo > -1.000001 && r.hi >= -0.5 && r.hi < -0.4999);
}

/* Outward rounding must not cost more than a few ulps on easy inputs. */
static void test_tightness(void **state_)
{
    (void)state_;
    rl_interval r = rl_iv_add(rl_iv_point(0.1), rl_iv_point(0.2));
    assert_true(rl_iv_contains(r, 0.1 + 0.2) && r.hi - r.lo <= 4 * 5.6e-17);
    r = rl_iv_exp(rl_iv(1, 2));
    assert_true(r.lo <= exp(1) && exp(1) - r.lo < 4e-15 && r.hi >= exp(2) && r.hi - exp(2) < 8e-15);
    r = rl_iv_mul(rl_iv(2, 3), rl_iv(-5, 4));
    assert_true(r.lo <= -15 && r.lo > -15.0000001 && r.hi >= 12 && r.hi < 12.0000001);
    r = rl_iv_mul(rl_iv_point(0), rl_iv(-INFINITY, INFINITY));
    assert_true(r.lo == 0 && r.hi == 0);
    r = rl_iv_hull(rl_iv(1, 2), rl_iv(5, 6));
    assert_true(r.lo == 1 && r.hi == 6);
    assert_true(rl_iv_is_empty(rl_iv_intersect(rl_iv(1, 2), rl_iv(3, 4))));
}

static bool same_bits(rl_interval a, rl_interval b)
{
    return memcmp(&a, &b, sizeof a) == 0 || (rl_iv_is_empty(a) && rl_iv_is_empty(b));
}

/* rl_iv_mul_point claims rl_iv_mul's bounds with a point factor bit for
 * bit (the ray coordinates of every enclosure of h(t) use it): random and
 * special factors (signed zeros, infinities, NaN), both orders. */
static void test_mul_point_same_bits(void **state_)
{
    (void)state_;
    const double sp[] = {0.0, -0.0, 1, -1, 0.5, -3e-310, 1e308, -INFINITY, INFINITY, NAN};
    const rl_interval si[] = {rl_iv(0, 0), rl_iv(-0.0, 0), rl_iv(-0.0, 2), rl_iv(-1, -0.0), rl_iv(-INFINITY, 0),
                              rl_iv(0, INFINITY), rl_iv(-INFINITY, INFINITY), rl_iv(1e308, 1e308),
                              rl_iv(-2, 3), rl_iv_empty()};
    int n = (int)(sizeof sp / sizeof sp[0]), m = (int)(sizeof si / sizeof si[0]);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < m; j++) {
            assert_true(same_bits(rl_iv_mul_point(sp[i], si[j]), rl_iv_mul(rl_iv_point(sp[i]), si[j])));
            assert_true(same_bits(rl_iv_mul_point(sp[i], si[j]), rl_iv_mul(si[j], rl_iv_point(sp[i]))));
        }
    for (int k = 0; k < CASES; k++) {
        rl_interval a = random_interval(), b = random_interval();
        double v = random_point(b);
        assert_true(same_bits(rl_iv_mul_point(v, a), rl_iv_mul(rl_iv_point(v), a)));
        assert_true(same_bits(rl_iv_mul_point(v, a), rl_iv_mul(a, rl_iv_point(v))));
    }
}

int main(void)
{
    const char *env = getenv("RAYLAB_SEED");
    seed = env ? strtoull(env, NULL, 10) : 20240611ull;
    state = seed;
    printf("test_interval: seed %llu (set RAYLAB_SEED to replay)\n", (unsigned long long)seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unary_inclusion),
        cmocka_unit_test(test_binary_inclusion),
        cmocka_unit_test(test_powi_inclusion),
        cmocka_unit_test(test_periodic_any_width),
        cmocka_unit_test(test_special_results),
        cmocka_unit_test(test_tightness),
        cmocka_unit_test(test_mul_point_same_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
