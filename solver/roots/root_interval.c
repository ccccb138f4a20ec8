/* root_interval.c: every root on [t0, t1], by branch and bound with interval
 * Newton (the default for implicit surfaces).
 *
 * A box X is dropped when the enclosure H(X) excludes 0 (or is empty: h is
 * undefined there), which is what makes the method never miss a root.  When
 * h is continuous on X (no RL_IV_* flag from fn->hiv_flags) and the
 * derivative enclosure D(X) excludes 0, the Newton image
 * N = m - H(m) / D(X) (m the midpoint, H(m) a point enclosure) is taken: if N
 * lies strictly inside X, X holds exactly one root (a simple one) and the
 * box is contracted by Newton to width <= eps, flagged RL_ROOT_CERTIFIED;
 * if N misses X there is no root; otherwise X shrinks to N intersect X or is
 * halved.  Newton and sign changes prove nothing across a pole or a jump, so
 * a flagged box is only ever halved.
 *
 * A box that cannot usefully be halved (no wider than eps, or at the
 * precision of t: its midpoint is one of its ends) is decided by decide():
 * a sign change of a continuous h is a root; an extremum of h (h' changes
 * sign) whose enclosure holds 0 is a multiple root within precision; all
 * else (a pole, a domain edge, a jump, a box whose evaluation is too coarse)
 * is an undecided span, RL_ROOT_UNRESOLVED, never a root.  When the budget
 * of box visits or the stack runs out, the rest of the span is one
 * undecided span: the work cap is reported, not hidden.
 *
 * Boxes are visited depth first, left half first, so results come out
 * sorted.  Overlapping results are merged: two overlapping certified boxes
 * hold the same root (a second root between them would need h' = 0 where
 * D excludes it), so their intersection is kept; any other overlap merges to
 * an unresolved union.  stats: iv_evals counts interval evaluations,
 * divisions the bisections and Newton steps, evals stays 0.
 */
#include "root_impl.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Depth first: the stack grows by one per halving, and halving a span of
 * 2e300 down to the ulp of 1e-300 takes under 2100 steps. */
#define STACK_MAX 2200
#define VISIT_MAX 1000000  /* box visits per call */
#define SPLIT_MAX 256      /* halvings decide() may ask for per call (tangent zones of g^2) */

typedef struct search {
    const rl_root_fn *fn;
    rl_root_opts o;
    rl_root_stats *st;
    rl_root *roots;
    int max, n;
    rl_interval last;      /* the box of the last root kept, for merging */
    bool have_last;
    int splits;            /* DECIDE_SPLIT answers so far */
} search;

static bool certified(int flags) { return flags & RL_ROOT_CERTIFIED; }
static bool is_root(int flags) { return !(flags & RL_ROOT_UNRESOLVED); }

static rl_root root_of(rl_interval x, int flags)
{
    double t = rl_iv_mid(x);
    rl_root r = {t, fmax(t - x.lo, x.hi - t), flags};
    return r;
}

static void emit(search *s, rl_interval x, int flags)
{
    if (s->have_last && s->n > 0 && x.lo <= s->last.hi && s->n <= s->max) {
        rl_root *prev = &s->roots[s->n - 1];
        if (certified(prev->flags) && certified(flags)) {
            x = rl_iv_intersect(s->last, x);
        } else {
            x = rl_iv_hull(s->last, x);
            flags = prev->flags == flags ? flags : RL_ROOT_UNRESOLVED;
        }
        *prev = root_of(x, flags);
        s->last = x;
        return;
    }
    if (s->n < s->max)
        s->roots[s->n] = root_of(x, flags);
    else
        s->st->truncated = true;
    s->n++;
    s->last = x;
    s->have_last = true;
}

/* H(t) and D(t); *flags nonzero when h may be discontinuous on t. */
static rl_interval hiv(search *s, rl_interval t, rl_interval *d, int *flags)
{
    s->st->iv_evals++;
    *flags = 0;
    if (s->fn->hiv_flags)
        return s->fn->hiv_flags(s->fn->ctx, t, d, flags);
    return s->fn->hiv(s->fn->ctx, t, d);
}

/* One interval Newton step; *d is D(x).  Returns N(x) (not intersected). */
static rl_interval newton(search *s, rl_interval x, rl_interval d)
{
    double m = rl_iv_mid(x);
    int fl;
    rl_interval hm = hiv(s, rl_iv_point(m), NULL, &fl);
    s->st->divisions++;
    if (fl)
        return x;  /* h(m) undefined or infinite: no contraction */
    return rl_iv_sub(rl_iv_point(m), rl_iv_div(hm, d));
}

/* x holds exactly one root: contract it to width <= eps. */
static void contract(search *s, rl_interval x)
{
    for (int k = 0; k < s->o.max_iter && rl_iv_width(x) > s->o.eps; k++) {
        rl_interval d;
        int fl;
        hiv(s, x, &d, &fl);
        rl_interval nx = rl_iv_intersect(x, newton(s, x, d));
        if (rl_iv_is_empty(nx) || !(rl_iv_width(nx) < rl_iv_width(x)))
            break;  /* the limit of floating point: x is as tight as it gets */
        x = nx;
    }
    emit(s, x, RL_ROOT_CERTIFIED);
}


/* Move the end *e of a precision-limited zone outward (dir -1 or +1), in
 * doubling steps from w, until h has a certified sign there or the span
 * [lim_lo, lim_hi] ends.  Returns that sign (0: none), *d gets D at *e. */
static int widen(search *s, double *e, int dir, double w, double lim_lo, double lim_hi, rl_interval *d,
                 int *flags)
{
    for (int k = 0; k < 64; k++, w *= 2) {
        rl_interval h = hiv(s, rl_iv_point(*e), d, flags);
        if (*flags || rl_iv_sign(h) != 0 || *e == (dir < 0 ? lim_lo : lim_hi))
            return *flags ? 0 : rl_iv_sign(h);
        double n = *e + dir * w;
        *e = dir < 0 ? fmax(n, lim_lo) : fmin(n, lim_hi);
    }
    return 0;
}

#define DECIDE_SPLIT (-1)

/* The extremum of h in x, where h' goes from sign sda to -sda: halve on
 * the sign of h' at points until it is 0 within its rounding or x cannot
 * be halved. */
static rl_interval extremum(search *s, rl_interval x, int sda)
{
    for (int k = 0; k < 1100; k++) {
        double m = rl_iv_mid(x);
        if (!(x.lo < m && m < x.hi))
            break;
        rl_interval d;
        int fl;
        hiv(s, rl_iv_point(m), &d, &fl);
        int sm = rl_iv_sign(d);
        if (fl || sm == 0)
            return rl_iv_point(m);
        if (sm == sda)
            x.lo = m;
        else
            x.hi = m;
    }
    return x;
}

/* A box too small to halve, with 0 in H(x).  Where the evaluation cannot
 * tell h from 0 (a tangency: h = (t - 3)^2 computed as x^2 + 1 - 1 is
 * indistinguishable from 0 over about sqrt(DBL_EPSILON)) the box grows to
 * the whole zone, to ends where h has a sign.  Opposite signs of a
 * continuous h: a root.  Equal signs with h' of opposite signs: an
 * extremum, located to the precision of h'; the zone around it where h
 * cannot be told from 0 is a multiple root if it is under 2^-38 of the
 * searched span (opts->span where the caller searches parts of a longer
 * one; g^2 at a crossing of g = 0: a few hundred ulps), undecided
 * if it is wider (about sqrt(DBL_EPSILON) of the surface's size: a grazing
 * ray whose h may as well stay above 0, a near miss).  This is the one
 * judgement within precision: a near miss by less than the evaluation's
 * rounding, on a surface under 1e-3 of its box, can pass for a tangent
 * (flagged so).  Ends clear of 0 on the same side with h' not turning: halved
 * on (the enclosure overestimates), down to the precision of t.  Anything
 * else: undecided.  *x becomes the zone; returns its
 * flags, or DECIDE_SPLIT when h at the extremum is clear of 0: the two
 * sides of it, sides[0] and sides[1], are to be searched. */
static int decide(search *s, rl_interval *x, bool clean, double t0, double t1, rl_interval *sides)
{
    if (!clean)
        return RL_ROOT_UNRESOLVED;
    rl_interval x0 = *x, da, db, dz;
    int fa, fb, fz;
    double w = fmax(rl_iv_width(*x), fmax(fabs(x->lo), fabs(x->hi)) * 0x1p-52);
    int sa = widen(s, &x->lo, -1, w, t0, t1, &da, &fa), sb = widen(s, &x->hi, 1, w, t0, t1, &db, &fb);
    rl_interval hz = hiv(s, *x, &dz, &fz);  /* the zone may have grown over a pole */
    if (fa || fb || fz)
        return RL_ROOT_UNRESOLVED;
    if (sa * sb < 0)
        return 0;  /* continuous, opposite signs: a root inside */
    bool grown = x->lo != x0.lo || x->hi != x0.hi;
    if (sa != 0 && sa == sb && rl_iv_sign(da) * rl_iv_sign(db) >= 0 && !grown) {
        /* Both ends clear of 0, h' not turning at the ends: H(x) holds 0
         * only by overestimation (g^2 beside a root of g), which halving
         * removes; x is no zone of precision yet. */
        double m = rl_iv_mid(x0);
        if (!(x0.lo < m && m < x0.hi))
            return RL_ROOT_UNRESOLVED;
        sides[0] = rl_iv(x0.lo, m);
        sides[1] = rl_iv(m, x0.hi);
        return DECIDE_SPLIT;
    }
    if (sa == 0 || sa != sb || rl_iv_sign(da) * rl_iv_sign(db) >= 0 || rl_iv_is_empty(hz))
        return RL_ROOT_UNRESOLVED;
    rl_interval e = extremum(s, *x, rl_iv_sign(da));
    hz = hiv(s, e, NULL, &fz);
    if (!fz && !rl_iv_contains(hz, 0)) {
        /* Not a root there; but with no h'' nothing says this extremum is
         * the only one (two roots of g^2 hide a maximum between them), so
         * the sides are searched on their own. */
        if (!(x->lo < e.lo && e.hi < x->hi))
            return RL_ROOT_UNRESOLVED;
        sides[0] = rl_iv(x->lo, e.lo);
        sides[1] = rl_iv(e.hi, x->hi);
        return DECIDE_SPLIT;
    }
    double m = rl_iv_mid(e), u = fmax(fabs(m), DBL_MIN) * DBL_EPSILON;
    rl_interval z = e;
    int za = widen(s, &z.lo, -1, u, x->lo, x->hi, &da, &fa), zb = widen(s, &z.hi, 1, u, x->lo, x->hi, &db, &fb);
    double tight = 0x1p-38 * (s->o.span > 0 ? s->o.span : t1 - t0);
    /* h' must still turn inside z: where the evaluation's uncertainty is
     * patchy, e may lie beside the true extremum and z miss it. */
    if (fa || fb || za != sa || zb != sa || rl_iv_width(z) > tight || rl_iv_sign(da) * rl_iv_sign(db) >= 0)
        return RL_ROOT_UNRESOLVED;
    *x = z;
    return RL_ROOT_MULTIPLE;
}

/* Newton on a continuous box whose D excludes 0.  Returns true when x is
 * finished (certified or dropped); else *x is what is left to halve. */
static bool newton_box(search *s, rl_interval *x, rl_interval d, rl_interval *stack, int *sp)
{
    rl_interval n = newton(s, *x, d);
    if (n.lo > x->lo && n.hi < x->hi) {
        contract(s, n);
        return true;
    }
    rl_interval nx = rl_iv_intersect(*x, n);
    if (rl_iv_is_empty(nx))
        return true;
    if (rl_iv_width(nx) < 0.5 * rl_iv_width(*x) && *sp < STACK_MAX) {
        stack[(*sp)++] = nx;
        return true;
    }
    *x = nx;
    if (rl_iv_width(*x) <= s->o.eps) {
        /* Monotone on a tiny box: the signs at its ends decide. */
        int fa, fb;
        rl_interval ha = hiv(s, rl_iv_point(x->lo), NULL, &fa), hb = hiv(s, rl_iv_point(x->hi), NULL, &fb);
        if (!fa && !fb && rl_iv_sign(ha) * rl_iv_sign(hb) < 0) {
            emit(s, *x, RL_ROOT_CERTIFIED);
            return true;
        }
        if (!fa && !fb && rl_iv_sign(ha) != 0 && rl_iv_sign(ha) == rl_iv_sign(hb))
            return true;
    }
    return false;
}

/* The mean-value form h(m) + D(x) (x - m) of a continuous h: where the
 * natural enclosure holds 0 only by overestimation (beside a tangency, g^2
 * beside a root of g) it is far tighter, and a box it clears needs no
 * halving. */
static bool mean_value_excludes(search *s, rl_interval x, rl_interval d)
{
    if (rl_iv_is_empty(d) || !isfinite(d.lo) || !isfinite(d.hi))
        return false;
    double m = rl_iv_mid(x);
    int fl;
    rl_interval hm = hiv(s, rl_iv_point(m), NULL, &fl);
    if (fl || rl_iv_is_empty(hm))
        return false;
    rl_interval mv = rl_iv_add(hm, rl_iv_mul(d, rl_iv_sub(x, rl_iv_point(m))));
    return !rl_iv_contains(mv, 0);
}

static bool stop_now(const search *s, int n_before)
{
    return s->o.first_only && s->n > n_before && is_root(s->roots[s->n - 1].flags);
}

static int solve_interval(const rl_root_fn *fn, double t0, double t1, const rl_root_opts *opts,
                          rl_root *roots, int max, rl_root_stats *stats)
{
    rl_root_stats dummy;
    search s = {fn, rl_root_opts_resolve(opts, t0, t1), stats ? stats : &dummy, roots, max, 0,
                rl_iv_empty(), false, 0};
    memset(s.st, 0, sizeof *s.st);
    if (!(t0 <= t1) || !(fn->hiv || fn->hiv_flags))
        return 0;
    static _Thread_local rl_interval stack[STACK_MAX];
    int sp = 0;
    long visits = 0;
    stack[sp++] = rl_iv(t0, t1);
    while (sp > 0) {
        rl_interval x = stack[--sp];
        int n_before = s.n;
        if (s.have_last && x.lo < s.last.hi) {  /* inside a zone decide() grew: done */
            if (x.hi <= s.last.hi)
                continue;
            x.lo = s.last.hi;
        }
        if (++visits > VISIT_MAX) {
            emit(&s, rl_iv(x.lo, t1), RL_ROOT_UNRESOLVED);  /* the rest lies right of x */
            break;
        }
        rl_interval d;
        int fl;
        rl_interval h = hiv(&s, x, &d, &fl);
        if (rl_iv_is_empty(h) || !rl_iv_contains(h, 0) || (!fl && mean_value_excludes(&s, x, d)))
            continue;
        if (!fl && !rl_iv_contains(d, 0) && !rl_iv_is_empty(d) && newton_box(&s, &x, d, stack, &sp)) {
            if (stop_now(&s, n_before))
                break;
            continue;
        }
        double m = rl_iv_mid(x);
        if (rl_iv_width(x) <= s.o.eps || !(x.lo < m && m < x.hi)) {
            rl_interval sides[2];
            int flags = decide(&s, &x, fl == 0, t0, t1, sides);
            if (flags == DECIDE_SPLIT && sp + 2 <= STACK_MAX && ++s.splits <= SPLIT_MAX) {
                stack[sp++] = sides[1];
                stack[sp++] = sides[0];
                continue;
            }
            emit(&s, x, flags == DECIDE_SPLIT ? RL_ROOT_UNRESOLVED : flags);
            if (stop_now(&s, n_before))
                break;
            continue;
        }
        if (sp + 2 > STACK_MAX) {
            emit(&s, rl_iv(x.lo, t1), RL_ROOT_UNRESOLVED);
            break;
        }
        s.st->divisions++;
        stack[sp++] = rl_iv(m, x.hi);  /* right pushed first: left popped first */
        stack[sp++] = rl_iv(x.lo, m);
    }
    return s.n < max ? s.n : max;
}

const rl_root_method rl_root_interval = {"interval", true, solve_interval};
