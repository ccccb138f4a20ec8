/* test_verdict.c: threshold checks at their edges (compare/rl_verdict.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "rl_verdict.h"

static void test_names_and_worst(void **state)
{
    (void)state;
    assert_string_equal(rl_verdict_str(RL_PASS), "PASS");
    assert_string_equal(rl_verdict_str(RL_WARN), "WARN");
    assert_string_equal(rl_verdict_str(RL_FAIL), "FAIL");
    assert_int_equal(rl_verdict_worst(RL_PASS, RL_WARN), RL_WARN);
    assert_int_equal(rl_verdict_worst(RL_FAIL, RL_WARN), RL_FAIL);
    assert_int_equal(rl_verdict_worst(RL_PASS, RL_PASS), RL_PASS);
}

/* Higher is better (IoU): on a limit is on the good side. */
static void test_value_higher_better_edges(void **state)
{
    (void)state;
    const rl_limit l = {"IoU", 1, 0.995, 0.99};
    assert_int_equal(rl_verdict_check_limit(&l, NULL), RL_OK);
    assert_int_equal(rl_verdict_value(&l, 1.0), RL_PASS);
    assert_int_equal(rl_verdict_value(&l, 0.995), RL_PASS);
    assert_int_equal(rl_verdict_value(&l, nextafter(0.995, 0)), RL_WARN);
    assert_int_equal(rl_verdict_value(&l, 0.99), RL_WARN);
    assert_int_equal(rl_verdict_value(&l, nextafter(0.99, 0)), RL_FAIL);
    assert_int_equal(rl_verdict_value(&l, NAN), RL_FAIL);
    assert_int_equal(rl_verdict_value(&l, -INFINITY), RL_FAIL);
}

/* Lower is better (a distance in pixels). */
static void test_value_lower_better_edges(void **state)
{
    (void)state;
    const rl_limit l = {"mean outline distance", 0, 0.5, 1.0};
    assert_int_equal(rl_verdict_check_limit(&l, NULL), RL_OK);
    assert_int_equal(rl_verdict_value(&l, 0.0), RL_PASS);
    assert_int_equal(rl_verdict_value(&l, 0.5), RL_PASS);
    assert_int_equal(rl_verdict_value(&l, nextafter(0.5, 1)), RL_WARN);
    assert_int_equal(rl_verdict_value(&l, 1.0), RL_WARN);
    assert_int_equal(rl_verdict_value(&l, nextafter(1.0, 2)), RL_FAIL);
    assert_int_equal(rl_verdict_value(&l, INFINITY), RL_FAIL);
    assert_int_equal(rl_verdict_value(&l, NAN), RL_FAIL);
    /* warn == fail is allowed: no WARN band. */
    const rl_limit same = {"d", 0, 1.0, 1.0};
    assert_int_equal(rl_verdict_check_limit(&same, NULL), RL_OK);
    assert_int_equal(rl_verdict_value(&same, 1.0), RL_PASS);
    assert_int_equal(rl_verdict_value(&same, 1.5), RL_FAIL);
}

static void test_bad_limits_rejected(void **state)
{
    (void)state;
    rl_diag d = {0};
    const rl_limit inverted = {"IoU", 1, 0.98, 0.99};
    assert_int_equal(rl_verdict_check_limit(&inverted, &d), RL_EINVAL);
    assert_non_null(strstr(d.msg, "IoU"));
    const rl_limit inverted2 = {"dist", 0, 2.0, 1.0};
    assert_int_equal(rl_verdict_check_limit(&inverted2, NULL), RL_EINVAL);
    const rl_limit nan = {"dist", 0, NAN, 1.0};
    assert_int_equal(rl_verdict_check_limit(&nan, NULL), RL_EINVAL);
    assert_int_equal(rl_verdict_check_limit(NULL, NULL), RL_EINVAL);
}

static void test_format_value(void **state)
{
    (void)state;
    char buf[128];
    const rl_limit iou = {"IoU", 1, 0.995, 0.99};
    rl_verdict_format_value(buf, sizeof buf, &iou, 0.9983);
    assert_string_equal(buf, "IoU 0.9983 >= 0.99 (warn < 0.995)");
    rl_verdict_format_value(buf, sizeof buf, &iou, 0.95);
    assert_string_equal(buf, "IoU 0.95 < 0.99 (warn < 0.995)");
    const rl_limit dist = {"max outline distance", 0, 1, 2};
    rl_verdict_format_value(buf, sizeof buf, &dist, 1.5);
    assert_string_equal(buf, "max outline distance 1.5 <= 2 (warn > 1)");
    rl_verdict_format_value(buf, sizeof buf, &dist, 3);
    assert_string_equal(buf, "max outline distance 3 > 2 (warn > 1)");
    /* Truncation is snprintf's: the full length is returned. */
    char tiny[8];
    int n = rl_verdict_format_value(tiny, sizeof tiny, &dist, 3);
    assert_int_equal(n, (int)strlen("max outline distance 3 > 2 (warn > 1)"));
    assert_int_equal(strlen(tiny), 7);
}

/* 1000 differences: k of them at 0.02 (> fail 0.016), the rest 0.  With
 * failpercent 1, 10 failing pixels are allowed (not more than 1%), 11 are
 * not. */
static void test_pixels_failpercent_edge(void **state)
{
    (void)state;
    const rl_pixel_limits lim = {.fail = 0.016, .failpercent = 1,
                                 .hardfail = INFINITY, .warn = 0.016,
                                 .warnpercent = 1, .hardwarn = INFINITY};
    double diff[1000];
    rl_pixel_result r;
    for (int k = 9; k <= 11; k++) {
        for (int i = 0; i < 1000; i++)
            diff[i] = i < k ? 0.02 : 0.0;
        assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 1000, &r, NULL),
                         RL_OK);
        assert_int_equal(r.n, 1000);
        assert_int_equal(r.n_fail, (size_t)k);
        assert_int_equal(r.verdict, k <= 10 ? RL_PASS : RL_FAIL);
    }
    /* A difference equal to fail does not count. */
    for (int i = 0; i < 1000; i++)
        diff[i] = 0.016;
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 1000, &r, NULL), RL_OK);
    assert_int_equal(r.n_fail, 0);
    assert_int_equal(r.verdict, RL_PASS);
    assert_true(fabs(r.mean - 0.016) < 1e-15);
}

/* warn below fail: a WARN band between them; and hardfail/hardwarn. */
static void test_pixels_warn_and_hard_limits(void **state)
{
    (void)state;
    const rl_pixel_limits lim = {.fail = 0.1, .failpercent = 10,
                                 .hardfail = 0.5, .warn = 0.01,
                                 .warnpercent = 5, .hardwarn = 0.3};
    double diff[100] = {0};
    unsigned char valid[100];
    memset(valid, 1, sizeof valid);
    rl_pixel_result r;
    for (int i = 0; i < 6; i++)
        diff[i] = 0.05; /* 6% warn, none fail */
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 100, &r, NULL), RL_OK);
    assert_int_equal(r.n_warn, 6);
    assert_int_equal(r.verdict, RL_WARN);
    diff[5] = 0.0; /* 5%: allowed */
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 100, &r, NULL), RL_OK);
    assert_int_equal(r.verdict, RL_PASS);
    diff[50] = 0.3; /* at hardwarn: still fine (1 failing pixel is 1%) */
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 100, &r, NULL), RL_OK);
    assert_int_equal(r.verdict, RL_WARN); /* 6 warn again: 0.3 > warn */
    diff[0] = 0.0;
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 100, &r, NULL), RL_OK);
    assert_int_equal(r.verdict, RL_PASS);
    diff[50] = nextafter(0.3, 1); /* above hardwarn */
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 100, &r, NULL), RL_OK);
    assert_int_equal(r.verdict, RL_WARN);
    diff[50] = 0.5; /* at hardfail */
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 100, &r, NULL), RL_OK);
    assert_int_equal(r.verdict, RL_WARN);
    diff[50] = -0.51; /* magnitude counts; above hardfail */
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 100, &r, NULL), RL_OK);
    assert_int_equal(r.verdict, RL_FAIL);
    assert_int_equal(r.n_hardfail, 1);
    assert_true(r.max == 0.51);
    assert_int_equal(r.max_index, 50);
    /* The same pixel masked out: not compared. */
    valid[50] = 0;
    assert_int_equal(rl_verdict_pixels(&lim, diff, valid, 100, &r, NULL),
                     RL_OK);
    assert_int_equal(r.n, 99);
    assert_int_equal(r.verdict, RL_PASS);
    /* A NaN difference fails whatever the percentages. */
    diff[7] = NAN;
    assert_int_equal(rl_verdict_pixels(&lim, diff, valid, 100, &r, NULL),
                     RL_OK);
    assert_int_equal(r.verdict, RL_FAIL);
    assert_true(isinf(r.max));
    assert_int_equal(r.max_index, 7);
}

static void test_pixels_empty_and_bad_limits(void **state)
{
    (void)state;
    const rl_pixel_limits ok = {0.016, 1, INFINITY, 0.016, 1, INFINITY};
    rl_pixel_result r;
    unsigned char none[3] = {0, 0, 0};
    double diff[3] = {0, 0, 0};
    assert_int_equal(rl_verdict_pixels(&ok, diff, none, 3, &r, NULL), RL_OK);
    assert_int_equal(r.n, 0);
    assert_int_equal(r.verdict, RL_WARN); /* nothing compared is no pass */
    rl_diag d = {0};
    const rl_pixel_limits neg = {-1, 1, INFINITY, 0, 1, INFINITY};
    assert_int_equal(rl_verdict_pixels(&neg, diff, NULL, 3, &r, &d),
                     RL_EINVAL);
    assert_true(d.set);
    const rl_pixel_limits pct = {0.1, 101, INFINITY, 0.1, 1, INFINITY};
    assert_int_equal(rl_verdict_check_pixels(&pct, NULL), RL_EINVAL);
    const rl_pixel_limits order = {0.1, 1, INFINITY, 0.2, 1, INFINITY};
    assert_int_equal(rl_verdict_check_pixels(&order, NULL), RL_EINVAL);
    const rl_pixel_limits hard = {0.1, 1, 0.05, 0.1, 1, 0.05};
    assert_int_equal(rl_verdict_check_pixels(&hard, NULL), RL_EINVAL);
    assert_int_equal(rl_verdict_check_pixels(&ok, NULL), RL_OK);
}

static void test_format_pixels(void **state)
{
    (void)state;
    const rl_pixel_limits lim = {0.016, 1, 0.5, 0.01, 2, 0.5};
    double diff[200] = {0};
    diff[3] = 0.02;
    diff[4] = 0.012;
    rl_pixel_result r;
    assert_int_equal(rl_verdict_pixels(&lim, diff, NULL, 200, &r, NULL), RL_OK);
    char buf[256];
    rl_verdict_format_pixels(buf, sizeof buf, &lim, &r);
    assert_string_equal(buf, "1 of 200 px > 0.016 (0.5%, allowed 1%); "
                             "2 px > warn 0.01 (1%, allowed 2%); "
                             "max 0.02 <= hardfail 0.5");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names_and_worst),
        cmocka_unit_test(test_value_higher_better_edges),
        cmocka_unit_test(test_value_lower_better_edges),
        cmocka_unit_test(test_bad_limits_rejected),
        cmocka_unit_test(test_format_value),
        cmocka_unit_test(test_pixels_failpercent_edge),
        cmocka_unit_test(test_pixels_warn_and_hard_limits),
        cmocka_unit_test(test_pixels_empty_and_bad_limits),
        cmocka_unit_test(test_format_pixels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
