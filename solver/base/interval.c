/* interval.c: outward-rounded interval arithmetic (contract in rl_interval.h).
 *
 * Rounding: the basic operations (+ - * / sqrt) are correctly rounded by IEEE
 * 754, so one nextafter outward per bound encloses the exact result.  libm's
 * transcendental functions are not correctly rounded (glibc documents errors
 * of about one ulp), so their bounds move out by two ulps.  Infinite bounds
 * stay put: an exact +-inf needs no widening and must not become finite.
 *
 * Conventions: the empty interval is [+inf, -inf], so hull and min/max treat
 * it as the neutral element; every function returns empty for an empty
 * input.  A 0 * inf bound product is taken as 0 (the limit of the set).
 * Periodic functions find their extrema by counting the multiples of pi/2
 * that fall inside the input with a small relative margin, so a rounding
 * error in x/pi can only add an extremum (widen), never drop one.
 */
#include "rl_interval.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

static const double PI_D = 3.141592653589793;        /* the double below pi */
#define BIG_ARG 1e15 /* beyond this x/pi has no fractional digits to trust */

/* Outward by one ulp, as rl_interval.h's + - * round (nextafter bit for
 * bit: the libm call was a fifth of an interval evaluation's time). */
static double dn(double x) { return rl_iv_dn_(x); }
static double up(double x) { return rl_iv_up_(x); }
static double dn2(double x) { return dn(dn(x)); }
static double up2(double x) { return up(up(x)); }
static double fmin_d(double a, double b) { return a < b ? a : b; }
static double fmax_d(double a, double b) { return a > b ? a : b; }
static double clampd(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

static rl_interval entire(void) { return rl_iv(-INFINITY, INFINITY); }

rl_interval rl_iv_empty(void) { return rl_iv(INFINITY, -INFINITY); }

/* Quotient of bounds where 0/0 and inf/inf cannot occur by construction. */
static rl_interval div_nozero(rl_interval a, rl_interval b)
{
    double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < 4; i++) {
        if (isnan(q[i])) { /* inf / inf: the set is unbounded that way */
            lo = -INFINITY;
            hi = INFINITY;
            continue;
        }
        lo = fmin_d(lo, q[i]);
        hi = fmax_d(hi, q[i]);
    }
    return rl_iv(dn(lo), up(hi));
}

rl_interval rl_iv_div(rl_interval a, rl_interval b)
{
    if (rl_iv_is_empty(a) || rl_iv_is_empty(b))
        return rl_iv_empty();
    if (b.lo > 0 || b.hi < 0)
        return div_nozero(a, b);
    /* b holds 0: a half-line when the signs of a and of b's nonzero part are known. */
    if (b.lo == 0 && b.hi > 0) {
        if (a.lo > 0)
            return rl_iv(dn(a.lo / b.hi), INFINITY);
        if (a.hi < 0)
            return rl_iv(-INFINITY, up(a.hi / b.hi));
    } else if (b.hi == 0 && b.lo < 0) {
        if (a.lo > 0)
            return rl_iv(-INFINITY, up(a.lo / b.lo));
        if (a.hi < 0)
            return rl_iv(dn(a.hi / b.lo), INFINITY);
    }
    return entire();
}

rl_interval rl_iv_sqr(rl_interval a)
{
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    if (a.lo >= 0)
        return rl_iv(fmax_d(0, dn(a.lo * a.lo)), up(a.hi * a.hi));
    if (a.hi <= 0)
        return rl_iv(fmax_d(0, dn(a.hi * a.hi)), up(a.lo * a.lo));
    return rl_iv(0, up(fmax_d(a.lo * a.lo, a.hi * a.hi)));
}

/* x^n, n >= 1, as an enclosure of the point x (square and multiply). */
static rl_interval powi_point(double x, long n)
{
    if (n == 2)  /* x^2, the common case: the loop's two steps, unrolled */
        return rl_iv_mul(rl_iv_point(1), rl_iv_sqr(rl_iv_point(x)));
    rl_interval r = rl_iv_point(1), b = rl_iv_point(x);
    while (n > 0) {
        if (n & 1)
            r = rl_iv_mul(r, b);
        n >>= 1;
        if (n)
            b = rl_iv_sqr(b);
    }
    return r;
}

rl_interval rl_iv_powi(rl_interval a, int n)
{
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    if (n == 0)
        return rl_iv_point(1);  /* C's pow(x, 0) is 1 for every x, 0 included */
    long m = n < 0 ? -(long)n : n;
    rl_interval r;
    if (m & 1) {                /* odd: increasing */
        r = rl_iv(powi_point(a.lo, m).lo, powi_point(a.hi, m).hi);
    } else {                    /* even: increasing in |x| */
        double mig = a.lo > 0 ? a.lo : a.hi < 0 ? -a.hi : 0;
        double mag = fmax_d(fabs(a.lo), fabs(a.hi));
        r = rl_iv(mig == 0 ? 0 : fmax_d(0, powi_point(mig, m).lo), powi_point(mag, m).hi);
    }
    return n < 0 ? rl_iv_div(rl_iv_point(1), r) : r;
}

rl_interval rl_iv_sqrt(rl_interval a)
{
    if (rl_iv_is_empty(a) || a.hi < 0)
        return rl_iv_empty();
    double lo = a.lo > 0 ? fmax_d(0, dn(sqrt(a.lo))) : 0;
    return rl_iv(lo, up(sqrt(a.hi)));
}

rl_interval rl_iv_exp(rl_interval a)
{
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    return rl_iv(fmax_d(0, dn2(exp(a.lo))), up2(exp(a.hi)));
}

rl_interval rl_iv_log(rl_interval a)
{
    if (rl_iv_is_empty(a) || a.hi < 0)
        return rl_iv_empty();
    double lo = a.lo > 0 ? dn2(log(a.lo)) : -INFINITY;
    return rl_iv(lo, up2(log(a.hi)));
}

rl_interval rl_iv_pow(rl_interval a, rl_interval b)
{
    /* Real power on the a >= 0 part (C's pow is NaN for a < 0, b not integer). */
    a = rl_iv_intersect(a, rl_iv(0, INFINITY));
    if (rl_iv_is_empty(a) || rl_iv_is_empty(b))
        return rl_iv_empty();
    rl_interval r = rl_iv_exp(rl_iv_mul(b, rl_iv_log(a)));
    /* pow(0, 0) = 1 and pow(0, b<0) = inf are covered by the 0*inf = 0 rule
     * and exp(+inf) = inf; pow(0, b>0) = 0 by exp(-inf) = 0. */
    return r;
}

/* Does some integer m satisfy lo/pi - shift <= m <= hi/pi - shift (with a
 * margin that covers the rounding of the quotient)?  Returns the smallest
 * and largest candidate; *first > *last when there is none. */
static void multiples(double lo, double hi, double shift, long *first, long *last)
{
    double a = lo / PI_D - shift, b = hi / PI_D - shift;
    double ma = 1e-13 * (1 + fabs(a)), mb = 1e-13 * (1 + fabs(b));
    *first = (long)ceil(a - ma);
    *last = (long)floor(b + mb);
}

static bool is_even(long m) { return (m % 2) == 0; }

/* cos has maxima at 2k pi, minima at (2k+1) pi: multiples of pi, shift 0.
 * sin has maxima at pi/2 + 2k pi, minima at pi/2 + (2k+1) pi: shift 1/2. */
static rl_interval periodic(rl_interval a, double (*f)(double), double shift)
{
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    if (!(a.hi - a.lo < 2 * PI_D) || fabs(a.lo) > BIG_ARG || fabs(a.hi) > BIG_ARG)
        return rl_iv(-1, 1);
    /* a point (the centre of a Krawczyk step) needs one call of f */
    double fl = f(a.lo), fh = a.hi == a.lo ? fl : f(a.hi);
    double lo = dn2(fmin_d(fl, fh)), hi = up2(fmax_d(fl, fh));
    long first, last;
    multiples(a.lo, a.hi, shift, &first, &last);
    for (long m = first; m <= last; m++) {
        if (is_even(m))
            hi = 1;
        else
            lo = -1;
    }
    return rl_iv(clampd(lo, -1, 1), clampd(hi, -1, 1));
}

rl_interval rl_iv_cos(rl_interval a) { return periodic(a, cos, 0.0); }
rl_interval rl_iv_sin(rl_interval a) { return periodic(a, sin, 0.5); }

rl_interval rl_iv_tan(rl_interval a)
{
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    if (!(a.hi - a.lo < PI_D) || fabs(a.lo) > BIG_ARG || fabs(a.hi) > BIG_ARG)
        return entire();
    long first, last;
    multiples(a.lo, a.hi, 0.5, &first, &last);  /* poles at pi/2 + m pi */
    if (first <= last)
        return entire();
    return rl_iv(dn2(tan(a.lo)), up2(tan(a.hi)));
}

rl_interval rl_iv_asin(rl_interval a)
{
    a = rl_iv_intersect(a, rl_iv(-1, 1));
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    return rl_iv(dn2(asin(a.lo)), up2(asin(a.hi)));
}

rl_interval rl_iv_acos(rl_interval a)
{
    a = rl_iv_intersect(a, rl_iv(-1, 1));
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    return rl_iv(fmax_d(0, dn2(acos(a.hi))), up2(acos(a.lo)));
}

rl_interval rl_iv_atan(rl_interval a)
{
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    return rl_iv(dn2(atan(a.lo)), up2(atan(a.hi)));
}

rl_interval rl_iv_atan2(rl_interval y, rl_interval x)
{
    if (rl_iv_is_empty(y) || rl_iv_is_empty(x))
        return rl_iv_empty();
    rl_interval full = rl_iv(-up(PI_D), up(PI_D));
    /* The origin or the branch cut (negative x axis, where the sign of a zero
     * y picks +pi or -pi) inside the box: the whole range. */
    if (y.lo <= 0 && y.hi >= 0 && x.lo <= 0)
        return full;
    /* Otherwise atan2 is continuous on the box, which does not surround the
     * origin, so the extreme angles are at corners. */
    double c[4] = {atan2(y.lo, x.lo), atan2(y.lo, x.hi), atan2(y.hi, x.lo), atan2(y.hi, x.hi)};
    double lo = c[0], hi = c[0];
    for (int i = 1; i < 4; i++) {
        lo = fmin_d(lo, c[i]);
        hi = fmax_d(hi, c[i]);
    }
    return rl_iv(fmax_d(full.lo, dn2(lo)), fmin_d(full.hi, up2(hi)));
}

rl_interval rl_iv_abs(rl_interval a)
{
    if (rl_iv_is_empty(a))
        return rl_iv_empty();
    if (a.lo >= 0)
        return a;
    if (a.hi <= 0)
        return rl_iv_neg(a);
    return rl_iv(0, fmax_d(-a.lo, a.hi));
}

rl_interval rl_iv_min(rl_interval a, rl_interval b)
{
    if (rl_iv_is_empty(a) || rl_iv_is_empty(b))
        return rl_iv_empty();
    return rl_iv(fmin_d(a.lo, b.lo), fmin_d(a.hi, b.hi));
}

rl_interval rl_iv_max(rl_interval a, rl_interval b)
{
    if (rl_iv_is_empty(a) || rl_iv_is_empty(b))
        return rl_iv_empty();
    return rl_iv(fmax_d(a.lo, b.lo), fmax_d(a.hi, b.hi));
}

rl_interval rl_iv_hull(rl_interval a, rl_interval b)
{
    if (rl_iv_is_empty(a))
        return b;
    if (rl_iv_is_empty(b))
        return a;
    return rl_iv(fmin_d(a.lo, b.lo), fmax_d(a.hi, b.hi));
}

double rl_iv_width3(const rl_interval c[3])
{
    double w = 0;
    for (int i = 0; i < 3; i++)
        w += rl_iv_width(c[i]) * rl_iv_width(c[i]);
    return sqrt(w);
}
