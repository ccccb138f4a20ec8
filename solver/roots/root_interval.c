/* root_interval.c: every root on [t0, t1], by branch and bound with interval
 * Newton (the default for implicit surfaces).
 *
 * A box X is dropped when the enclosure H(X) excludes 0 (or is empty: h is
 * undefined there), which is what makes the method never miss a root.  When
 * the derivative enclosure D(X) excludes 0, the Newton image
 * N = m - H(m) / D(X) (m the midpoint, H(m) a point enclosure) is taken: if N
 * lies strictly inside X, X holds exactly one root (a simple one) and the
 * box is contracted by Newton to width <= eps, flagged RL_ROOT_CERTIFIED;
 * if N misses X there is no root; otherwise X shrinks to N intersect X or is
 * halved.  A box no wider than eps with 0 in D(X) (a tangency, a cluster, a
 * multiple root) is reported RL_ROOT_UNRESOLVED at its midpoint; so are the
 * boxes left when the budget of box visits runs out.
 *
 * Boxes are visited depth first, left half first, so results come out
 * sorted.  Overlapping results are merged: two overlapping certified boxes
 * hold the same root (a second root between them would need h' = 0 where
 * D excludes it), so their intersection is kept; any other overlap merges to
 * an unresolved union.  stats: iv_evals counts interval evaluations,
 * divisions the bisections and Newton steps, evals stays 0.
 */
#include "root_impl.h"

#include <math.h>
#include <string.h>

#define STACK_MAX 256      /* depth-first: depth of halvings (<= ~64 per ulp range) */
#define VISIT_MAX 1000000  /* box visits per call */

typedef struct search {
    const rl_root_fn *fn;
    rl_root_opts o;
    rl_root_stats *st;
    rl_root *roots;
    int max, n;
    rl_interval last;      /* the box of the last root kept, for merging */
    bool have_last;
} search;

static bool certified(int flags) { return flags & RL_ROOT_CERTIFIED; }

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
            flags = RL_ROOT_UNRESOLVED;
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

static rl_interval hiv(search *s, rl_interval t, rl_interval *d)
{
    s->st->iv_evals++;
    return s->fn->hiv(s->fn->ctx, t, d);
}

/* One interval Newton step; *d is D(x).  Returns N(x) (not intersected). */
static rl_interval newton(search *s, rl_interval x, rl_interval d)
{
    double m = rl_iv_mid(x);
    rl_interval hm = hiv(s, rl_iv_point(m), NULL);
    s->st->divisions++;
    return rl_iv_sub(rl_iv_point(m), rl_iv_div(hm, d));
}

/* x holds exactly one root: contract it to width <= eps. */
static void contract(search *s, rl_interval x)
{
    for (int k = 0; k < s->o.max_iter && rl_iv_width(x) > s->o.eps; k++) {
        rl_interval d;
        hiv(s, x, &d);
        rl_interval nx = rl_iv_intersect(x, newton(s, x, d));
        if (rl_iv_is_empty(nx) || !(rl_iv_width(nx) < rl_iv_width(x)))
            break;  /* the limit of floating point: x is as tight as it gets */
        x = nx;
    }
    emit(s, x, RL_ROOT_CERTIFIED);
}

static int solve_interval(const rl_root_fn *fn, double t0, double t1, const rl_root_opts *opts,
                          rl_root *roots, int max, rl_root_stats *stats)
{
    rl_root_stats dummy;
    search s = {fn, rl_root_opts_resolve(opts, t0, t1), stats ? stats : &dummy, roots, max, 0,
                rl_iv_empty(), false};
    memset(s.st, 0, sizeof *s.st);
    if (!(t0 <= t1) || !fn->hiv)
        return 0;
    rl_interval stack[STACK_MAX];
    int sp = 0;
    long visits = 0;
    stack[sp++] = rl_iv(t0, t1);
    while (sp > 0) {
        rl_interval x = stack[--sp];
        if (++visits > VISIT_MAX) {
            emit(&s, x, RL_ROOT_UNRESOLVED);
            continue;
        }
        rl_interval d;
        rl_interval h = hiv(&s, x, &d);
        if (rl_iv_is_empty(h) || !rl_iv_contains(h, 0))
            continue;
        if (!rl_iv_contains(d, 0) && !rl_iv_is_empty(d)) {
            rl_interval n = newton(&s, x, d);
            if (n.lo > x.lo && n.hi < x.hi) {
                contract(&s, n);
                if (s.o.first_only && s.n > 0)
                    break;
                continue;
            }
            rl_interval nx = rl_iv_intersect(x, n);
            if (rl_iv_is_empty(nx))
                continue;
            if (rl_iv_width(nx) < 0.5 * rl_iv_width(x) && sp < STACK_MAX) {
                stack[sp++] = nx;
                continue;
            }
            x = nx;
            if (rl_iv_width(x) <= s.o.eps) {
                /* Monotone on a tiny box: the signs at its ends decide. */
                rl_interval ha = hiv(&s, rl_iv_point(x.lo), NULL), hb = hiv(&s, rl_iv_point(x.hi), NULL);
                if ((ha.hi < 0 && hb.lo > 0) || (ha.lo > 0 && hb.hi < 0)) {
                    emit(&s, x, RL_ROOT_CERTIFIED);
                    if (s.o.first_only)
                        break;
                    continue;
                }
                if ((ha.lo > 0 && hb.lo > 0) || (ha.hi < 0 && hb.hi < 0))
                    continue;
            }
        }
        double m = rl_iv_mid(x);
        if (rl_iv_width(x) <= s.o.eps || !(x.lo < m && m < x.hi) || sp + 2 > STACK_MAX) {
            emit(&s, x, RL_ROOT_UNRESOLVED);
            if (s.o.first_only)
                break;
            continue;
        }
        s.st->divisions++;
        stack[sp++] = rl_iv(m, x.hi);  /* right pushed first: left popped first */
        stack[sp++] = rl_iv(x.lo, m);
    }
    return s.n < max ? s.n : max;
}

const rl_root_method rl_root_interval = {"interval", true, solve_interval};
