/* rl_verdict.h: PASS / WARN / FAIL against stated thresholds, and ERROR
 * when a check could not be made at all (POV-Ray failed, timed out or wrote
 * a truncated or malformed output): worse than FAIL, never a pass, and not
 * turned into one by an expected failure (xfail).
 *
 * Contract: two kinds of check.
 *  - A metric value against a warn and a fail limit (rl_limit).  For a
 *    metric where lower is better (a distance): FAIL when value > fail,
 *    else WARN when value > warn, else PASS.  Where higher is better (IoU):
 *    FAIL when value < fail, else WARN when value < warn, else PASS.  A value
 *    on a limit is on the good side of it.  A NaN value FAILs.
 *  - Per-pixel differences, as OpenImageIO's idiff does (rl_pixel_limits): a
 *    pixel "fails" when its difference is > fail and "warns" when > warn;
 *    FAIL when more than failpercent % of the compared pixels fail, or any
 *    difference is > hardfail; else WARN when more than warnpercent % warn,
 *    or any difference is > hardwarn; else PASS.  A non-finite difference
 *    counts as above every threshold.  Comparing no pixels at all gives WARN:
 *    an empty comparison is not evidence of agreement.
 *
 *   rl_verdict_str(v)                       "PASS", "WARN", "FAIL", "ERROR"
 *   rl_verdict_worst(a, b)                  the more severe of two verdicts
 *   rl_verdict_check_limit(lim, d)          RL_EINVAL if limits are NaN or
 *                                           warn is beyond fail
 *   rl_verdict_value(lim, value)            verdict of one metric value
 *   rl_verdict_format_value(buf, n, lim, value)
 *                                           e.g. "IoU 0.9983 >= 0.99 (warn <
 *                                           0.995)"; snprintf-style return
 *   rl_verdict_check_pixels(lim, d)         RL_EINVAL for bad pixel limits
 *   rl_verdict_pixels(lim, diff, valid, n, &res, d)
 *                                           count and judge n differences;
 *                                           valid (may be NULL) selects pixels
 *   rl_verdict_format_pixels(buf, n, lim, res)
 *                                           e.g. "3 of 4096 px > 0.016 (0.073%,
 *                                           allowed 1%); max 0.02 <= 0.1"
 */
#ifndef RL_VERDICT_H
#define RL_VERDICT_H

#include <stddef.h>

#include "rl_status.h"

typedef enum rl_verdict {
    RL_PASS = 0,
    RL_WARN = 1,
    RL_FAIL = 2,
    RL_ERROR = 3    /* no evidence either way: the input to the check is missing */
} rl_verdict;

typedef struct rl_limit {
    const char *name;     /* printed before the value, e.g. "IoU" */
    int higher_is_better; /* 1 for IoU-like metrics, 0 for errors/distances */
    double warn, fail;    /* warn must be on the good side of (or at) fail */
} rl_limit;

typedef struct rl_pixel_limits {
    double fail;        /* a pixel fails when its difference exceeds this */
    double failpercent; /* allowed percentage of failing pixels, 0..100 */
    double hardfail;    /* any difference above this fails; INFINITY = none */
    double warn;        /* a pixel warns when its difference exceeds this */
    double warnpercent; /* allowed percentage of warning pixels, 0..100 */
    double hardwarn;    /* any difference above this warns; INFINITY = none */
} rl_pixel_limits;

typedef struct rl_pixel_result {
    size_t n;          /* pixels compared */
    size_t n_warn;     /* difference > warn */
    size_t n_fail;     /* difference > fail */
    size_t n_hardfail; /* difference > hardfail */
    double max;        /* largest difference (INFINITY if any non-finite) */
    size_t max_index;  /* index of the largest difference */
    double mean;       /* mean of the finite differences; 0 if none */
    rl_verdict verdict;
} rl_pixel_result;

const char *rl_verdict_str(rl_verdict v);
rl_verdict rl_verdict_worst(rl_verdict a, rl_verdict b);

rl_status rl_verdict_check_limit(const rl_limit *lim, rl_diag *d);
rl_verdict rl_verdict_value(const rl_limit *lim, double value);
int rl_verdict_format_value(char *buf, size_t n, const rl_limit *lim,
                            double value);

rl_status rl_verdict_check_pixels(const rl_pixel_limits *lim, rl_diag *d);
rl_status rl_verdict_pixels(const rl_pixel_limits *lim, const double *diff,
                            const unsigned char *valid, size_t n,
                            rl_pixel_result *res, rl_diag *d);
int rl_verdict_format_pixels(char *buf, size_t n, const rl_pixel_limits *lim,
                             const rl_pixel_result *res);

#endif
