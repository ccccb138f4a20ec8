/* cmp_arb_eval.c: an expression's value in long double with a running
 * error bound (the arbiter's own evaluator, cmp_arbiter.h).
 *
 * Why not the expression engine's interval evaluator: the arbiter must not
 * share code with the solver's search, and the interval evaluator is what
 * the interval root finder runs on.  This walks the parsed tree (the node
 * array of expr_impl.h, read only) and carries for every node a value v and
 * a bound e on |v - exact|, the textbook running error analysis:
 *   a +- b: ea + eb + u|v|          a b: |a| eb + |b| ea + ea eb + u|v|
 *   a / b:  (ea + |v| eb) / (|b| - eb) + u|v|          (infinite if eb >= |b|)
 *   monotone functions (exp, log, sqrt, atan, asin, acos, a^b, tan on one
 *   branch): the largest move of f between v - e and v + e, plus libm's
 *   error; sin and cos: e (Lipschitz 1) plus libm's error.
 * u is long double's unit roundoff; glibc's long double functions are
 * within a few ulps, counted as LIBM ulps.  A folded constant's error is
 * the distance from its double to the ends of its exact enclosure. */
#include "cmp_arbiter.h"

#include <float.h>
#include <math.h>

#include "expr_impl.h"

#define U_LD (LDBL_EPSILON / 2)
#define LIBM (16 * LDBL_EPSILON)

typedef struct vale {
    long double v, e;
} vale;

static vale mk(long double v, long double e)
{
    vale r = {v, isnan(e) ? INFINITY : e};
    return r;
}

static long double movel(long double (*f)(long double), vale a)
{
    long double f0 = f(a.v), f1 = f(a.v - a.e), f2 = f(a.v + a.e);
    long double m = fmaxl(fabsl(f1 - f0), fabsl(f2 - f0));
    return (1 + 4 * LIBM) * m + LIBM * (fabsl(f0) + fabsl(f1) + fabsl(f2));
}

static vale mul(vale a, vale b)
{
    long double v = a.v * b.v;
    return mk(v, fabsl(a.v) * b.e + fabsl(b.v) * a.e + a.e * b.e + U_LD * fabsl(v));
}

static vale powi(vale a, int n)
{
    vale r = {1, 0};
    for (int k = 0; k < (n < 0 ? -n : n); k++)
        r = mul(r, a);
    if (n < 0) {
        if (r.e >= fabsl(r.v))
            return mk(1 / r.v, INFINITY);
        long double v = 1 / r.v;
        return mk(v, fabsl(v) * r.e / (fabsl(r.v) - r.e) + U_LD * fabsl(v));
    }
    return r;
}

/* a^b for a > 0: monotone in each argument, so the extremes are at the
 * corners of [a +- ea] x [b +- eb]. */
static vale powr(vale a, vale b)
{
    if (a.v - a.e <= 0)
        return mk(powl(a.v, b.v), INFINITY);
    long double v = powl(a.v, b.v), m = 0;
    for (int i = -1; i <= 1; i += 2)
        for (int j = -1; j <= 1; j += 2)
            m = fmaxl(m, fabsl(powl(a.v + i * a.e, b.v + j * b.e) - v));
    return mk(v, (1 + 4 * LIBM) * m + 2 * LIBM * fabsl(v));
}

/* atan2 over a box that excludes the origin and the branch cut: its
 * extremes lie at the box's corners (the angle is monotone along each edge). */
static vale atan2e(vale y, vale x)
{
    long double v = atan2l(y.v, x.v);
    bool cut = x.v - x.e <= 0 && fabsl(y.v) <= y.e;
    if (cut || (fabsl(x.v) <= x.e && fabsl(y.v) <= y.e))
        return mk(v, INFINITY);
    long double m = 0;
    for (int i = -1; i <= 1; i += 2)
        for (int j = -1; j <= 1; j += 2)
            m = fmaxl(m, fabsl(atan2l(y.v + i * y.e, x.v + j * x.e) - v));
    return mk(v, (1 + 4 * LIBM) * m + LIBM * fabsl(v));
}

/* Unary functions: domain checks first (an error bound reaching outside
 * the domain is no bound). */
static vale unary(rl_expr_op op, vale a)
{
    long double lo = a.v - a.e, hi = a.v + a.e;
    switch (op) {
    case RL_OP_NEG: return mk(-a.v, a.e);
    case RL_OP_ABS: return mk(fabsl(a.v), a.e);
    case RL_OP_SIN: return mk(sinl(a.v), a.e + LIBM);
    case RL_OP_COS: return mk(cosl(a.v), a.e + LIBM);
    case RL_OP_EXP: return mk(expl(a.v), movel(expl, a));
    case RL_OP_ATAN: return mk(atanl(a.v), movel(atanl, a));
    case RL_OP_SQRT: return mk(sqrtl(a.v), lo < 0 ? INFINITY : movel(sqrtl, a));
    case RL_OP_LOG: return mk(logl(a.v), lo <= 0 ? INFINITY : movel(logl, a));
    case RL_OP_ASIN: return mk(asinl(a.v), lo < -1 || hi > 1 ? INFINITY : movel(asinl, a));
    case RL_OP_ACOS: return mk(acosl(a.v), lo < -1 || hi > 1 ? INFINITY : movel(acosl, a));
    case RL_OP_TAN: {
        bool branch = cosl(lo) * cosl(hi) > 0 && cosl(lo) * cosl(a.v) > 0 && hi - lo < 1;
        return mk(tanl(a.v), branch ? movel(tanl, a) : INFINITY);
    }
    default: return mk(NAN, INFINITY);
    }
}

static vale binary(rl_expr_op op, vale a, vale b)
{
    long double v;
    switch (op) {
    case RL_OP_ADD: v = a.v + b.v; return mk(v, a.e + b.e + U_LD * fabsl(v));
    case RL_OP_SUB: v = a.v - b.v; return mk(v, a.e + b.e + U_LD * fabsl(v));
    case RL_OP_MUL: return mul(a, b);
    case RL_OP_DIV:
        v = a.v / b.v;
        if (b.e >= fabsl(b.v))
            return mk(v, INFINITY);
        return mk(v, (a.e + fabsl(v) * b.e) / (fabsl(b.v) - b.e) + U_LD * fabsl(v));
    case RL_OP_POW: return powr(a, b);
    case RL_OP_ATAN2: return atan2e(a, b);
    case RL_OP_MIN: return mk(fminl(a.v, b.v), fmaxl(a.e, b.e));
    case RL_OP_MAX: return mk(fmaxl(a.v, b.v), fmaxl(a.e, b.e));
    default: return mk(NAN, INFINITY);
    }
}

static vale node(const rl_expr *e, int k, const long double *x, const long double *xe, int depth)
{
    const rl_expr_node *n = &e->nodes[k];
    if (depth > RL_EXPR_MAXNODES)
        return mk(NAN, INFINITY);
    switch (n->op) {
    case RL_OP_NUM: {
        long double d = n->num;
        return mk(d, fmaxl(d - (long double)n->num_iv.lo, (long double)n->num_iv.hi - d));
    }
    case RL_OP_VAR: return mk(x[n->arg], xe[n->arg]);
    case RL_OP_POWI: return powi(node(e, n->a, x, xe, depth + 1), n->arg);
    default: break;
    }
    vale a = node(e, n->a, x, xe, depth + 1);
    if (n->b < 0)
        return unary(n->op, a);
    return binary(n->op, a, node(e, n->b, x, xe, depth + 1));
}

long double rl_arb_eval(const rl_expr *e, const long double *x, const long double *xe, long double *err)
{
    vale r = node(e, e->root, x, xe, 0);
    *err = isfinite(r.v) ? r.e : INFINITY;
    return r.v;
}
