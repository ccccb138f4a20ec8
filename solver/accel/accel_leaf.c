/* accel_leaf.c: one span the structure kept, solved with the fewest
 * interval evaluations that still prove the answer.
 *
 * One enclosure H(S), D(S) over the span S decides most spans: 0 not in H
 * means no root; 0 not in D means h is strictly monotone on S, so at most
 * one root, and the signs of h at the ends (point enclosures, so the signs
 * are certain) say whether there is one.  That root is found with point
 * Newton safeguarded by its bracket (cheap double evaluations), then
 * proven: the point enclosures at t - w and t + w have strictly opposite
 * signs, and monotonicity on S makes it the only one.  It is reported
 * RL_ROOT_CERTIFIED with err = w <= eps, as the interval method reports
 * it.  Anything else (0 in D: a tangency, a cluster, a turn) goes to the
 * interval method unchanged, so nothing is decided on samples.
 *
 * A span the structure already proved monotone (SPAN_UP, SPAN_DOWN, with
 * |h'| >= slope: accel_height.c) needs no enclosure over it: from a
 * certified sign at its start (the structure's, the previous span's end,
 * or a point enclosure) h moving away from 0 has no root; moving towards
 * 0, the values in doubles guess whether h changes sign (the first one
 * where the structure's model puts the root, rl_accel_span.est: a guess,
 * like every value here), and a root is
 * proven by one point enclosure at the estimate t, whose signs at
 * t -+ eps/2 follow from the slope by the mean-value theorem (the two
 * point enclosures as above when that does not suffice), no root by the
 * point enclosure at the end.  Anything else goes the careful way above.
 * Point enclosures take the value with a certified error bound
 * (rl_root_fn.h_err, rl_expr_eval_err) when the callbacks give one.  A
 * root proven by the one enclosure at t is reported at t (its box holds
 * [t - eps/2, t + eps/2]), and that enclosure is asked through
 * h_err_keep, which may keep f's gradient there for the hit's normal
 * (rl_expr_kept): the same bits as an evaluation of its own, one pass
 * instead of two.  On a span that carries the tile's static bound
 * (rl_accel_span.bound) a point enclosure is the value in doubles widened
 * by that bound and the coordinates' rounding times f's slopes
 * (rl_root_fn.h_bound), which costs a value, not the error's propagation
 * through f.
 */
#include "accel_impl.h"

#include <float.h>
#include <math.h>
#include <stdbool.h>

/* A point enclosure of h(t): the value with its error bound from herr
 * when the callbacks give one, else the interval evaluation at the point. */
static rl_interval enclose_at(const rl_root_fn *fn, double (*herr)(void *, double, double *), double t,
                              rl_root_stats *st)
{
    st->iv_evals++;
    if (herr) {
        double e, v = herr(fn->ctx, t, &e);
        if (e < INFINITY)
            return rl_iv_around(v, e);
    }
    return fn->hiv(fn->ctx, rl_iv_point(t), NULL);
}

static rl_interval at(const rl_root_fn *fn, double t, rl_root_stats *st)
{
    return enclose_at(fn, fn->h_err, t, st);
}

/* at(), where the caller reports the root if the enclosure proves it:
 * the callbacks may keep what the hit needs there (rl_root_fn.h_err_keep). */
static rl_interval at_keep(const rl_root_fn *fn, double t, rl_root_stats *st)
{
    return enclose_at(fn, fn->h_err_keep ? fn->h_err_keep : fn->h_err, t, st);
}

/* at() or at_keep() (keep), from the structure's static bound b of the
 * span (rl_accel_span.bound) when there is one: a value and a few
 * products instead of the error's propagation through f. */
static rl_interval at_b(const rl_root_fn *fn, double t, const double *b, bool keep, rl_root_stats *st)
{
    if (b && fn->h_bound) {
        double e, v = fn->h_bound(fn->ctx, t, b, keep, &e);
        if (e < INFINITY) {
            st->iv_evals++;
            return rl_iv_around(v, e);
        }
    }
    return keep ? at_keep(fn, t, st) : at(fn, t, st);
}

/* The root in (a, b), where h(a) = ha and h(b) = hb differ in sign, by
 * regula falsi with the Anderson-Bjorck weighting of an end kept twice
 * (superlinear, and it needs only values: a value costs a quarter of a
 * value with derivative; inverse quadratic steps were tried and saved
 * under 1 % of the values).  Only an estimate: the caller proves it or
 * goes the careful way.
 * near > 0: the secant step past the last value is taken without a value
 * of its own (*guess set) once the quadratic through the last three
 * values puts |h| there below near, where the caller's proof from one
 * point enclosure is expected to hold: the value that would only confirm
 * it is saved (the caller asks again with near = 0 when the proof fails). */
static double illinois(const rl_root_fn *fn, double a, double b, double ha, double hb, double eps, double near,
                       bool *guess, rl_root_stats *st)
{
    double prev = b, hprev = hb, p2 = a, s0 = NAN;
    *guess = false;
    for (int k = 0; k < 100 && fabs(b - a) > 0.25 * eps; k++) {
        double lo = a < b ? a : b, hi = a < b ? b : a;
        double c = b - hb * (b - a) / (hb - ha);
        if (!(c > lo && c < hi))
            c = 0.5 * a + 0.5 * b;
        double hc = fn->h(fn->ctx, c);
        st->evals++;
        /* The secant through the last two estimates puts the root within
         * |hc / slope| of c: when that is far below eps, c is close enough
         * for the proof, which decides (one end of the bracket may stay
         * far behind: waiting for the bracket to close costs a dozen
         * values more). */
        if (hc == 0 || fabs(hc * (c - prev)) <= 0.0625 * eps * fabs(hc - hprev))
            return c;
        /* h(x) = h[p2, prev, c] (x - prev)(x - c) + (a third-order term)
         * at the secant's root x: the second divided difference of the
         * last three values (the slopes s0, s1 of two secants) stands in
         * for h[prev, c, x]; s0 is a secant of two values from the second
         * step on (ha may be a model). */
        double s1 = (hc - hprev) / (c - prev);
        if (near > 0 && k > 0) {
            double x = c - hc / s1;
            if (x > lo && x < hi && fabs((s1 - s0) * (x - prev) * (x - c)) <= near * fabs(c - p2)) {
                *guess = true;
                return x;
            }
        }
        p2 = prev, s0 = s1;
        prev = c, hprev = hc;
        if ((hc > 0) != (hb > 0)) {
            a = b, ha = hb;
        } else {
            /* the same end kept: shrink its weight (Anderson-Bjorck) */
            double w = 1 - hc / hb;
            ha *= w > 0 ? w : 0.5;
        }
        b = c, hb = hc;
    }
    return 0.5 * a + 0.5 * b;
}

/* 1: one certified root in *r; 0: none; -1: undecided here. */
static int monotone_root(const rl_root_fn *fn, double a, double b, double eps, rl_root *r, rl_root_stats *st)
{
    rl_interval ha = at(fn, a, st), hb = at(fn, b, st);
    int sa = rl_iv_sign(ha), sb = rl_iv_sign(hb);
    if (sa != 0 && sa == sb)
        return 0;
    if (sa == 0 || sb == 0)
        return -1;
    bool guess;
    double t = illinois(fn, a, b, rl_iv_mid(ha), rl_iv_mid(hb), eps, 0, &guess, st);
    double lo = fmax(a, t - 0.5 * eps), hi = fmin(b, t + 0.5 * eps);
    if (rl_iv_sign(at(fn, lo, st)) != sa || rl_iv_sign(at(fn, hi, st)) != -sa)
        return -1;
    double m = 0.5 * lo + 0.5 * hi;
    r->t = m, r->err = fmax(m - lo, hi - m), r->flags = RL_ROOT_CERTIFIED;
    return 1;
}

/* The signs at lo <= t <= hi from one point enclosure H at t, where
 * g = sd h grows at least as fast as slope > 0 (so by the mean-value
 * theorem g(hi) >= g(t) + slope (hi - t), g(lo) <= g(t) - slope (t - lo)):
 * true when those bounds are of strictly opposite signs, so that the one
 * root of the monotone span is in [lo, hi].  Saves one of the two point
 * enclosures of the plain proof.  In round to nearest: A = slope (hi - t)
 * in doubles is within 2.01 u A of the product of the exact difference
 * (two roundings, A >= 0), and the sum S = G.lo + A within u (|G.lo| + A);
 * S > 4 u (|G.lo| + A) + 1e-300 leaves G.lo + slope (hi - t) > 0 (the
 * 1e-300 covers an underflow), and the same of G.hi - slope (t - lo) < 0.
 * Four outward-rounded interval operations cost ten times as much (2 % of
 * Example 1.7's render). */
static bool slope_proof(const rl_root_fn *fn, double t, double lo, double hi, int sd, double slope,
                        const double *bound, rl_root_stats *st)
{
    if (!(slope > 0) || !(lo <= t && t <= hi))
        return false;
    rl_interval H = at_b(fn, t, bound, true, st);
    double gl = sd < 0 ? -H.hi : H.lo, gh = sd < 0 ? -H.lo : H.hi;
    double A = slope * (hi - t), B = slope * (t - lo);
    double up = gl + A, dn = gh - B;
    const double u4 = 2 * DBL_EPSILON;
    return up > u4 * (fabs(gl) + A) + 1e-300 && dn < -(u4 * (fabs(gh) + B) + 1e-300);
}

/* Regula falsi's bracket [*l, *u] in [a, b] with values *fl, *fu (of h's
 * sign sa at a and of the other, when the values say there is a root) from
 * as few values as it can: the structure's estimate est of the root (a
 * model of h, when inside the span) splits the span by its value's sign;
 * an end without a value takes the line with the least slope through the
 * other (h is beyond it, so that line has h's sign there when it crosses
 * 0 before), or the middle of the enclosure ha at a, else a value.  Only
 * guesses: the caller proves what they lead to. */
static void bracket(const rl_root_fn *fn, double a, double b, int sa, int sd, double slope, double est,
                    rl_interval ha, double *l, double *u, double *fl, double *fu, rl_root_stats *st)
{
    *l = a, *u = b, *fl = NAN, *fu = NAN;
    if (est > a && est < b) {
        double v = fn->h(fn->ctx, est);
        st->evals++;
        if (v != 0 && (v > 0) == (sa > 0))
            *l = est, *fl = v;
        else if (v != 0)
            *u = est, *fu = v;
    }
    if (isnan(*fu)) {
        double line = *fl + sd * slope * (b - *l);
        if (!isnan(line) && line != 0 && (line > 0) != (sa > 0)) {
            *fu = line;
        } else {
            *fu = fn->h(fn->ctx, b);
            st->evals++;
        }
    }
    if (isnan(*fl)) {
        *fl = rl_iv_is_empty(ha) ? *fu - sd * slope * (*u - a) : rl_iv_mid(ha);
        if (!((*fl > 0) == (sa > 0) && *fl != 0)) {
            *fl = fn->h(fn->ctx, a);
            st->evals++;
        }
    }
}

/* A span the structure proved monotone (sd: the sign of h'), sa the sign
 * of h at a when known (0: not yet).  h moving away from 0 from a certain
 * sign keeps it to b: no root, and b's sign is known without an
 * evaluation.  Moving towards 0, there is a root iff h(b) has the other
 * sign: the values in doubles guess which; a root is then found and proven
 * (strictly opposite signs at t -+ eps/2, from the slope or from two point
 * enclosures; unique by the monotony), no root is proven by the point
 * enclosure at b.
 * 1: one certified root in *r; 0: none; -1: undecided here.  *sb: the
 * certified sign at b (0: not known). */
static int monotone_span(const rl_root_fn *fn, double a, double b, int sa, int sd, double slope, double est,
                         const double *bound,
                         double eps, rl_root *r, rl_root_stats *st, int *sb)
{
    *sb = 0;
    rl_interval ha = rl_iv_empty();
    if (sa == 0)
        sa = rl_iv_sign(ha = at_b(fn, a, bound, false, st));
    if (sa == 0)
        return -1;
    if (sa == sd) {
        *sb = sa;
        return 0;
    }
    double l, u, fa, fb;
    bracket(fn, a, b, sa, sd, slope, est, ha, &l, &u, &fa, &fb, st);
    if ((fa > 0) == (sa > 0) && fb != 0 && (fb > 0) != (sa > 0)) {
        /* the slope proof holds where |h(t)| + its error < slope eps / 2 */
        bool guess;
        double t = illinois(fn, l, u, fa, fb, eps, 0.125 * slope * eps, &guess, st);
        double lo = fmax(a, t - 0.5 * eps), hi = fmin(b, t + 0.5 * eps);
        bool proven = guess && slope_proof(fn, t, lo, hi, sd, slope, bound, st);
        if (guess && !proven) {
            t = illinois(fn, l, u, fa, fb, eps, 0, &guess, st);
            lo = fmax(a, t - 0.5 * eps), hi = fmin(b, t + 0.5 * eps);
        }
        proven = proven || slope_proof(fn, t, lo, hi, sd, slope, bound, st);
        if (!proven && (rl_iv_sign(at_b(fn, lo, bound, false, st)) != sa ||
                        rl_iv_sign(at_b(fn, hi, bound, false, st)) != -sa))
            return -1;
        /* proven by the enclosure at t: reported at t, where the callbacks
         * kept the normal's gradient; [t - err, t + err] holds [lo, hi] */
        double m = proven ? t : 0.5 * lo + 0.5 * hi;
        r->t = m, r->err = fmax(m - lo, hi - m), r->flags = RL_ROOT_CERTIFIED;
        *sb = -sa;  /* past its one root h keeps the sign it has at hi */
        return 1;
    }
    int s = rl_iv_sign(at_b(fn, b, bound, false, st));
    if (s == sa)
        *sb = s;
    return s == sa ? 0 : -1;  /* the doubles missed a root, or h(b) ~ 0: the careful way */
}

int accel_leaf_solve_span(const rl_root_method *m, const rl_root_fn *fn, const rl_accel_span *s,
                          const rl_root_opts *ro, rl_root *roots, int max, rl_root_stats *st, leaf_carry *carry)
{
    int sa = s->flags & SPAN_POS ? 1 : s->flags & SPAN_NEG ? -1 : carry->t == s->t0 ? carry->sign : 0;
    int sd = s->flags & SPAN_UP ? 1 : s->flags & SPAN_DOWN ? -1 : 0;
    carry->t = s->t1, carry->sign = 0;
    if (sd != 0 && max > 0 && fn->h) {
        double eps = ro && ro->eps > 0 ? ro->eps : 1e-9;  /* the root methods' default */
        int k = monotone_span(fn, s->t0, s->t1, sa, sd, s->slope, s->est, s->bound, eps, &roots[0], st,
                              &carry->sign);
        if (k >= 0)
            return k;
        carry->sign = 0;
    }
    return accel_leaf_solve(m, fn, s->t0, s->t1, ro, roots, max, st);
}

int accel_leaf_solve(const rl_root_method *m, const rl_root_fn *fn, double a, double b, const rl_root_opts *ro,
                     rl_root *roots, int max, rl_root_stats *st)
{
    /* A span where h may be discontinuous or unbounded (a pole, a domain
     * edge: the RL_IV_* flags) proves nothing by signs or emptiness: the
     * interval method decides it, or reports it undecided. */
    int flags = 0;
    rl_interval d, h = fn->hiv_flags ? fn->hiv_flags(fn->ctx, rl_iv(a, b), &d, &flags) : fn->hiv(fn->ctx, rl_iv(a, b), &d);
    st->iv_evals++;
    if (!flags && (rl_iv_is_empty(h) || !rl_iv_contains(h, 0)))
        return 0;
    if (!flags && max > 0 && fn->h && !rl_iv_is_empty(d) && !rl_iv_contains(d, 0)) {
        double eps = ro && ro->eps > 0 ? ro->eps : 1e-9;  /* the root methods' default */
        int k = monotone_root(fn, a, b, eps, &roots[0], st);
        if (k >= 0)
            return k;
    }
    rl_root_stats one = {0};
    int k = m->solve(fn, a, b, ro, roots, max, &one);
    st->evals += one.evals, st->iv_evals += one.iv_evals, st->steps += one.steps;
    st->divisions += one.divisions, st->truncated |= one.truncated;
    return k;
}
