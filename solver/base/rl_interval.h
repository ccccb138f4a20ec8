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
 * Implementation: solver/base/interval.c; + - *, negation and the product
 * with a point factor (rl_iv_mul_point) inline below.
 */
#ifndef RL_INTERVAL_H
#define RL_INTERVAL_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

typedef struct rl_interval { double lo, hi; } rl_interval;

static inline rl_interval rl_iv(double lo, double hi) { rl_interval r = {lo, hi}; return r; }
static inline rl_interval rl_iv_point(double x) { return rl_iv(x, x); }
static inline bool rl_iv_is_empty(rl_interval a) { return !(a.lo <= a.hi); }
static inline bool rl_iv_contains(rl_interval a, double x) { return a.lo <= x && x <= a.hi; }
static inline double rl_iv_mid(rl_interval a) { return 0.5 * a.lo + 0.5 * a.hi; }
static inline double rl_iv_width(rl_interval a) { return a.hi - a.lo; }
/* fmax and fmin inline (libm's are calls, 1 % of a parametric render):
 * a NaN argument gives the other, as theirs do. */
static inline double rl_fmax(double x, double y) { return x > y || y != y ? x : y; }
static inline double rl_fmin(double x, double y) { return x < y || y != y ? x : y; }

/* the largest |x| over a (for bounds); the sign every point of a has (1, -1; 0 when a holds 0; not for an empty a) */
static inline double rl_iv_mag(rl_interval a) { return rl_fmax(fabs(a.lo), fabs(a.hi)); }
static inline int rl_iv_sign(rl_interval a) { return a.lo > 0 ? 1 : a.hi < 0 ? -1 : 0; }

/* Euclidean length of the widths of a 3-vector enclosure: how far apart two
 * points of the box can be (start-grid rules of param.c, curved_starts.c). */
double rl_iv_width3(const rl_interval c[3]);

rl_interval rl_iv_empty(void);
rl_interval rl_iv_div(rl_interval a, rl_interval b);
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

/* + - * and negation are defined here, inline: they are most of every
 * interval evaluation (a third of Example 1.7's render was the calls to
 * them in interval.c), and inline the compiler keeps the bounds in
 * registers.  The arithmetic is interval.c's as it was, operation for
 * operation and in the same order, so every bound is the same double. */

/* The next double towards +inf (x not NaN, not -inf): nextafter's result
 * bit for bit, by stepping the IEEE 754 pattern. */
static inline double rl_iv_step_up_(double x)
{
    if (x == 0)
        return 4.9406564584124654e-324;  /* the least subnormal, as nextafter(+-0, inf) */
    if (x == INFINITY)
        return x;
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    b += x > 0 ? 1 : (uint64_t)-1;  /* the magnitude grows above 0 and shrinks below */
    memcpy(&x, &b, sizeof b);
    return x;
}

static inline double rl_iv_dn_(double x) { return x == INFINITY || isnan(x) ? x : -rl_iv_step_up_(-x); }
static inline double rl_iv_up_(double x) { return x == -INFINITY || isnan(x) ? x : rl_iv_step_up_(x); }

static inline rl_interval rl_iv_empty_(void) { return rl_iv(INFINITY, -INFINITY); }

/* Inline: the Krawczyk steps of the parametric method intersect a dozen
 * intervals a box, and the call was 6 % of Example 1.8's render. */
static inline rl_interval rl_iv_intersect(rl_interval a, rl_interval b)
{
    if (rl_iv_is_empty(a) || rl_iv_is_empty(b))
        return rl_iv_empty_();
    rl_interval r = rl_iv(a.lo > b.lo ? a.lo : b.lo, a.hi < b.hi ? a.hi : b.hi);
    return rl_iv_is_empty(r) ? rl_iv_empty_() : r;
}

static inline rl_interval rl_iv_add(rl_interval a, rl_interval b)
{
    if (rl_iv_is_empty(a) || rl_iv_is_empty(b))
        return rl_iv_empty_();
    if (b.lo == 0 && b.hi == 0)  /* exact: keeps forward-mode zero partials tight */
        return a;
    if (a.lo == 0 && a.hi == 0)
        return b;
    double lo = a.lo + b.lo, hi = a.hi + b.hi;
    return rl_iv(isnan(lo) ? -INFINITY : rl_iv_dn_(lo), isnan(hi) ? INFINITY : rl_iv_up_(hi));
}

static inline rl_interval rl_iv_neg(rl_interval a)
{
    if (rl_iv_is_empty(a))
        return rl_iv_empty_();
    return rl_iv(-a.hi, -a.lo);
}

static inline rl_interval rl_iv_sub(rl_interval a, rl_interval b) { return rl_iv_add(a, rl_iv_neg(b)); }

/* [v - e, v + e] rounded outward: a value v within e of the exact one
 * (rl_expr_eval_err) as an enclosure; the same bounds as
 * rl_iv_sub(point v, point e) and rl_iv_add(point v, point e). */
static inline rl_interval rl_iv_around(double v, double e)
{
    rl_interval p = rl_iv_point(v), d = rl_iv_point(e);
    return rl_iv(rl_iv_sub(p, d).lo, rl_iv_add(p, d).hi);
}

static inline double rl_iv_mul0_(double a, double b)
{
    double p = a * b;
    return isnan(p) ? 0.0 : p; /* 0 * inf: the bound of the set is 0 */
}

static inline rl_interval rl_iv_mul(rl_interval a, rl_interval b)
{
    if (rl_iv_is_empty(a) || rl_iv_is_empty(b))
        return rl_iv_empty_();
    if ((a.lo == 0 && a.hi == 0) || (b.lo == 0 && b.hi == 0))
        return rl_iv_point(0);  /* exact, even times an unbounded interval */
    double p1 = rl_iv_mul0_(a.lo, b.hi), p2 = rl_iv_mul0_(a.hi, b.lo), p3 = rl_iv_mul0_(a.hi, b.hi);
    double lo = rl_iv_mul0_(a.lo, b.lo), hi = lo;
    /* the order of interval.c's loop, which decides the sign of a zero bound */
    lo = lo < p1 ? lo : p1, hi = hi > p1 ? hi : p1;
    lo = lo < p2 ? lo : p2, hi = hi > p2 ? hi : p2;
    lo = lo < p3 ? lo : p3, hi = hi > p3 ? hi : p3;
    return rl_iv(rl_iv_dn_(lo), rl_iv_up_(hi));
}

/* rl_iv_mul(rl_iv_point(v), a), bound for bound (either order of the
 * factors): of its four products two are repeats, and the zero sign its
 * ordered min and max may pick is lost in the outward step.  Why: a ray's
 * coordinates q + v t are this product, three per enclosure of h(t);
 * forced inline: left to itself the compiler called it from the Krawczyk
 * step (param_interval.c), 9 % of a parametric render in calls. */
__attribute__((always_inline)) static inline rl_interval rl_iv_mul_point(double v, rl_interval a)
{
    if (isnan(v) || rl_iv_is_empty(a))
        return rl_iv_empty_();
    if (v == 0 || (a.lo == 0 && a.hi == 0))
        return rl_iv_point(0);
    double p = rl_iv_mul0_(v, a.lo), q = rl_iv_mul0_(v, a.hi);
    return p < q ? rl_iv(rl_iv_dn_(p), rl_iv_up_(q)) : rl_iv(rl_iv_dn_(q), rl_iv_up_(p));
}

#endif
