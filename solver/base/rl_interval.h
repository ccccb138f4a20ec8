/* rl_interval.h: closed real intervals [lo, hi] with outward rounding.
 *
 * Contract: every operation returns an interval that contains f(x) for every
 * x in the inputs (inclusion property), widened outward by one ulp per
 * correctly rounded operation (+ - * / sqrt) and two ulps per libm function
 * (nextafter), so it holds in floating point, not only in real arithmetic.
 * Domains are clipped: sqrt([-1, 4]) = [0, 2+]; a result with nothing in the
 * domain (sqrt, log of a negative interval; asin, acos outside [-1, 1]) is
 * empty, lo > hi (rl_iv_empty), and an empty input gives an empty output.
 * Division by an interval holding 0 gives the whole line [-inf, +inf] (or a
 * half-line where the signs are known).  Periodic functions are correct over
 * any width (sin of a wide interval is [-1, 1]).
 * Implementation: solver/base/interval.c.
 */
#ifndef RL_INTERVAL_H
#define RL_INTERVAL_H

#include <stdbool.h>

typedef struct rl_interval { double lo, hi; } rl_interval;

static inline rl_interval rl_iv(double lo, double hi) { rl_interval r = {lo, hi}; return r; }
static inline rl_interval rl_iv_point(double x) { return rl_iv(x, x); }
static inline bool rl_iv_is_empty(rl_interval a) { return !(a.lo <= a.hi); }
static inline bool rl_iv_contains(rl_interval a, double x) { return a.lo <= x && x <= a.hi; }
static inline double rl_iv_mid(rl_interval a) { return 0.5 * a.lo + 0.5 * a.hi; }
static inline double rl_iv_width(rl_interval a) { return a.hi - a.lo; }

/* Euclidean length of the widths of a 3-vector enclosure: how far apart two
 * points of the box can be (start-grid rules of param.c, curved_starts.c). */
double rl_iv_width3(const rl_interval c[3]);

rl_interval rl_iv_empty(void);
rl_interval rl_iv_add(rl_interval a, rl_interval b);
rl_interval rl_iv_sub(rl_interval a, rl_interval b);
rl_interval rl_iv_mul(rl_interval a, rl_interval b);
rl_interval rl_iv_div(rl_interval a, rl_interval b);
rl_interval rl_iv_neg(rl_interval a);
rl_interval rl_iv_sqr(rl_interval a);
rl_interval rl_iv_powi(rl_interval a, int n);      /* integer power, n may be < 0 */
rl_interval rl_iv_pow(rl_interval a, rl_interval b); /* real power, a > 0 part only */
rl_interval rl_iv_sqrt(rl_interval a);
rl_interval rl_iv_exp(rl_interval a);
rl_interval rl_iv_log(rl_interval a);
rl_interval rl_iv_sin(rl_interval a);
rl_interval rl_iv_cos(rl_interval a);
rl_interval rl_iv_tan(rl_interval a);
rl_interval rl_iv_asin(rl_interval a);
rl_interval rl_iv_acos(rl_interval a);
rl_interval rl_iv_atan(rl_interval a);
rl_interval rl_iv_atan2(rl_interval y, rl_interval x);
rl_interval rl_iv_abs(rl_interval a);
rl_interval rl_iv_min(rl_interval a, rl_interval b);
rl_interval rl_iv_max(rl_interval a, rl_interval b);
rl_interval rl_iv_hull(rl_interval a, rl_interval b);
rl_interval rl_iv_intersect(rl_interval a, rl_interval b);

#endif
