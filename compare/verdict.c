/* verdict.c: threshold checks and their printed form. */
#include "rl_verdict.h"

#include <math.h>
#include <stdio.h>

const char *rl_verdict_str(rl_verdict v)
{
    switch (v) {
    case RL_PASS: return "PASS";
    case RL_WARN: return "WARN";
    case RL_FAIL: return "FAIL";
    case RL_ERROR: return "ERROR";
    }
    return "????";
}

rl_verdict rl_verdict_worst(rl_verdict a, rl_verdict b)
{
    return a > b ? a : b;
}

rl_status rl_verdict_check_limit(const rl_limit *lim, rl_diag *d)
{
    if (!lim) {
        rl_diag_set(d, 0, 0, "NULL limit");
        return RL_EINVAL;
    }
    const char *name = lim->name ? lim->name : "metric";
    if (isnan(lim->warn) || isnan(lim->fail)) {
        rl_diag_set(d, 0, 0, "%s: NaN threshold", name);
        return RL_EINVAL;
    }
    if (lim->higher_is_better ? lim->warn < lim->fail
                              : lim->warn > lim->fail) {
        rl_diag_set(d, 0, 0, "%s: warn limit %g is beyond fail limit %g", name,
                    lim->warn, lim->fail);
        return RL_EINVAL;
    }
    return RL_OK;
}

rl_verdict rl_verdict_value(const rl_limit *lim, double value)
{
    if (isnan(value))
        return RL_FAIL;
    if (lim->higher_is_better) {
        if (value < lim->fail)
            return RL_FAIL;
        return value < lim->warn ? RL_WARN : RL_PASS;
    }
    if (value > lim->fail)
        return RL_FAIL;
    return value > lim->warn ? RL_WARN : RL_PASS;
}

int rl_verdict_format_value(char *buf, size_t n, const rl_limit *lim,
                            double value)
{
    const char *name = lim->name ? lim->name : "value";
    int hib = lim->higher_is_better;
    /* The relation printed is the one that holds between value and the fail
     * limit; the warn limit follows in the form "warn <relation>". */
    int failing = rl_verdict_value(lim, value) == RL_FAIL;
    const char *rel;
    if (isnan(value))
        rel = "is not comparable with";
    else if (hib)
        rel = failing ? "<" : ">=";
    else
        rel = failing ? ">" : "<=";
    return snprintf(buf, n, "%s %.6g %s %.6g (warn %s %.6g)", name, value, rel,
                    lim->fail, hib ? "<" : ">", lim->warn);
}

rl_status rl_verdict_check_pixels(const rl_pixel_limits *lim, rl_diag *d)
{
    if (!lim) {
        rl_diag_set(d, 0, 0, "NULL pixel limits");
        return RL_EINVAL;
    }
    const double v[6] = {lim->fail, lim->failpercent, lim->hardfail,
                         lim->warn, lim->warnpercent, lim->hardwarn};
    for (int i = 0; i < 6; i++) {
        if (isnan(v[i]) || v[i] < 0.0) {
            rl_diag_set(d, 0, 0, "pixel limits: threshold %d is %g (want a "
                        "number >= 0)", i, v[i]);
            return RL_EINVAL;
        }
    }
    if (lim->failpercent > 100.0 || lim->warnpercent > 100.0) {
        rl_diag_set(d, 0, 0, "pixel limits: percentage above 100");
        return RL_EINVAL;
    }
    if (lim->warn > lim->fail || lim->hardwarn > lim->hardfail
        || lim->fail > lim->hardfail) {
        rl_diag_set(d, 0, 0, "pixel limits: want warn <= fail <= hardfail and "
                    "hardwarn <= hardfail");
        return RL_EINVAL;
    }
    return RL_OK;
}

rl_status rl_verdict_pixels(const rl_pixel_limits *lim, const double *diff,
                            const unsigned char *valid, size_t n,
                            rl_pixel_result *res, rl_diag *d)
{
    rl_status st = rl_verdict_check_pixels(lim, d);
    if (st != RL_OK)
        return st;
    if (!res || (!diff && n > 0)) {
        rl_diag_set(d, 0, 0, "rl_verdict_pixels: NULL argument");
        return RL_EINVAL;
    }
    rl_pixel_result r = {0};
    double sum = 0.0;
    size_t nfinite = 0, nhardwarn = 0;
    for (size_t i = 0; i < n; i++) {
        if (valid && !valid[i])
            continue;
        double e = fabs(diff[i]);
        r.n++;
        if (!isfinite(e)) {
            /* Above every threshold, as OpenImageIO counts NaN. */
            r.n_warn++;
            r.n_fail++;
            r.n_hardfail++;
            nhardwarn++;
            if (r.max != INFINITY) {
                r.max = INFINITY;
                r.max_index = i;
            }
            continue;
        }
        sum += e;
        nfinite++;
        if (e > r.max || r.n == 1) {
            r.max = e;
            r.max_index = i;
        }
        r.n_warn += e > lim->warn;
        r.n_fail += e > lim->fail;
        r.n_hardfail += e > lim->hardfail;
        nhardwarn += e > lim->hardwarn;
    }
    r.mean = nfinite ? sum / (double)nfinite : 0.0;
    double npx = (double)r.n;
    if (r.n == 0)
        r.verdict = RL_WARN;
    else if ((double)r.n_fail > lim->failpercent / 100.0 * npx
             || r.n_hardfail > 0)
        r.verdict = RL_FAIL;
    else if ((double)r.n_warn > lim->warnpercent / 100.0 * npx
             || nhardwarn > 0)
        r.verdict = RL_WARN;
    else
        r.verdict = RL_PASS;
    *res = r;
    return RL_OK;
}

int rl_verdict_format_pixels(char *buf, size_t n, const rl_pixel_limits *lim,
                             const rl_pixel_result *res)
{
    double pct = res->n ? 100.0 * (double)res->n_fail / (double)res->n : 0.0;
    double wpct = res->n ? 100.0 * (double)res->n_warn / (double)res->n : 0.0;
    return snprintf(buf, n,
                    "%zu of %zu px > %.6g (%.3g%%, allowed %.3g%%); "
                    "%zu px > warn %.6g (%.3g%%, allowed %.3g%%); "
                    "max %.6g %s hardfail %.6g",
                    res->n_fail, res->n, lim->fail, pct, lim->failpercent,
                    res->n_warn, lim->warn, wpct, lim->warnpercent, res->max,
                    res->n_hardfail ? ">" : "<=", lim->hardfail);
}
