/* expr_iv2.c: interval value, gradient and Hessian over a box of variables
 * (rl_expr_eval_iv2).
 *
 * Why: Krawczyk's test on a system that holds a surface's normal needs an
 * enclosure of the normal's derivatives, that is of the surface's second
 * derivatives, over a whole box.  Second-order forward mode on the same
 * postfix code as expr_iv.c: every operator is r = g(a, b) with the
 * enclosures of its partials g_a, g_b, g_aa, g_ab, g_bb over the box, and
 *   r'  = g_a a' + g_b b'
 *   r'' = g_a a'' + g_b b'' + g_aa a' a'^T + g_bb b' b'^T + g_ab (a' b'^T + b' a'^T).
 * Kinks (abs, min, max where the branch is not decided) have no second
 * derivative: the Hessian becomes the whole line, which callers read as
 * "not provable here". */
#include <math.h>

#include "expr_impl.h"

#define NV RL_EXPR_MAXVARS

typedef struct ivh {
    rl_interval v, d[NV], h[NV][NV];
} ivh;

typedef struct partials {
    rl_interval a, b, aa, ab, bb;
} partials;

static rl_interval pt(double x) { return rl_iv_point(x); }
static rl_interval mul(rl_interval a, rl_interval b) { return rl_iv_mul(a, b); }
static rl_interval add(rl_interval a, rl_interval b) { return rl_iv_add(a, b); }
static rl_interval div_(rl_interval a, rl_interval b) { return rl_iv_div(a, b); }

/* The partials of op at (x, y) with value v. */
static partials op_partials(rl_expr_op op, int arg, rl_interval x, rl_interval y, rl_interval v)
{
    rl_interval z = pt(0), one = pt(1), all = rl_iv(-INFINITY, INFINITY);
    partials p = {z, z, z, z, z};
    switch (op) {
    case RL_OP_NUM: case RL_OP_VAR: break;
    case RL_OP_NEG: p.a = pt(-1); break;
    case RL_OP_ADD: p.a = one, p.b = one; break;
    case RL_OP_SUB: p.a = one, p.b = pt(-1); break;
    case RL_OP_MUL: p.a = y, p.b = x, p.ab = one; break;
    case RL_OP_DIV: {
        rl_interval iy = div_(one, y), iy2 = rl_iv_sqr(iy);
        p.a = iy, p.b = rl_iv_neg(mul(x, iy2)), p.ab = rl_iv_neg(iy2), p.bb = mul(pt(2), mul(x, mul(iy2, iy)));
        break;
    }
    case RL_OP_POWI:
        p.a = arg == 0 ? z : mul(pt(arg), rl_iv_powi(x, arg - 1));
        p.aa = arg == 0 || arg == 1 ? z : mul(pt((double)arg * (arg - 1)), rl_iv_powi(x, arg - 2));
        break;
    case RL_OP_POW: {
        rl_interval lx = rl_iv_log(x), xm1 = rl_iv_pow(x, rl_iv_sub(y, one));
        p.a = mul(y, xm1), p.b = mul(v, lx);
        p.aa = mul(mul(y, rl_iv_sub(y, one)), rl_iv_pow(x, rl_iv_sub(y, pt(2))));
        p.ab = mul(xm1, add(one, mul(y, lx))), p.bb = mul(v, rl_iv_sqr(lx));
        break;
    }
    case RL_OP_SQRT: p.a = div_(pt(0.5), v), p.aa = div_(pt(-0.25), mul(x, v)); break;
    case RL_OP_EXP: p.a = v, p.aa = v; break;
    case RL_OP_LOG: {
        rl_interval ix = div_(one, rl_iv_intersect(x, rl_iv(0, INFINITY)));
        p.a = ix, p.aa = rl_iv_neg(rl_iv_sqr(ix));
        break;
    }
    case RL_OP_SIN: p.a = rl_iv_cos(x), p.aa = rl_iv_neg(v); break;
    case RL_OP_COS: p.a = rl_iv_neg(rl_iv_sin(x)), p.aa = rl_iv_neg(v); break;
    case RL_OP_TAN: p.a = add(one, rl_iv_sqr(v)), p.aa = mul(pt(2), mul(v, p.a)); break;
    case RL_OP_ASIN: case RL_OP_ACOS: {
        rl_interval xc = rl_iv_intersect(x, rl_iv(-1, 1));
        rl_interval c = div_(one, rl_iv_sqrt(rl_iv_sub(one, rl_iv_sqr(xc)))), c3 = mul(xc, rl_iv_powi(c, 3));
        p.a = op == RL_OP_ASIN ? c : rl_iv_neg(c), p.aa = op == RL_OP_ASIN ? c3 : rl_iv_neg(c3);
        break;
    }
    case RL_OP_ATAN: {
        rl_interval q = div_(one, add(one, rl_iv_sqr(x)));
        p.a = q, p.aa = mul(pt(-2), mul(x, rl_iv_sqr(q)));
        break;
    }
    case RL_OP_ABS:
        p.a = x.lo >= 0 ? one : x.hi <= 0 ? pt(-1) : rl_iv(-1, 1), p.aa = x.lo > 0 || x.hi < 0 ? z : all;
        break;
    case RL_OP_ATAN2: {   /* atan2(x, y): x is the numerator */
        rl_interval iq = div_(one, add(rl_iv_sqr(x), rl_iv_sqr(y))), iq2 = rl_iv_sqr(iq), xy = mul(x, y);
        p.a = mul(y, iq), p.b = rl_iv_neg(mul(x, iq));
        p.aa = mul(pt(-2), mul(xy, iq2)), p.bb = mul(pt(2), mul(xy, iq2));
        p.ab = mul(rl_iv_sub(rl_iv_sqr(x), rl_iv_sqr(y)), iq2);
        break;
    }
    case RL_OP_MIN: case RL_OP_MAX: {
        bool a_wins = op == RL_OP_MIN ? x.hi < y.lo : x.lo > y.hi;
        bool b_wins = op == RL_OP_MIN ? y.hi < x.lo : y.lo > x.hi;
        p.a = a_wins ? one : b_wins ? z : rl_iv(0, 1), p.b = b_wins ? one : a_wins ? z : rl_iv(0, 1);
        p.aa = p.ab = p.bb = a_wins || b_wins ? z : all;
        break;
    }
    }
    return p;
}

/* s + c x, skipping the work where c is exactly 0 or 1 (most operators'
 * second partials are 0, their first ones often 1). */
static rl_interval acc(rl_interval s, rl_interval c, rl_interval x)
{
    if (c.lo == 0 && c.hi == 0)
        return s;
    return add(s, c.lo == 1 && c.hi == 1 ? x : mul(c, x));
}

static void apply(rl_expr_op op, int arg, ivh *a, const ivh *b, int nv)
{
    static const ivh zero;
    const ivh *bb = b ? b : &zero;
    rl_interval v = rl_expr_apply_iv(op, arg, a->v, bb->v);
    partials g = op_partials(op, arg, a->v, bb->v, v);
    ivh r;
    r.v = v;
    rl_interval z = pt(0);
    for (int k = 0; k < nv; k++) {
        r.d[k] = acc(acc(z, g.a, a->d[k]), g.b, bb->d[k]);
        for (int l = 0; l <= k; l++) {   /* symmetric: the upper half is copied */
            rl_interval h = acc(acc(z, g.a, a->h[k][l]), g.b, bb->h[k][l]);
            h = acc(h, g.aa, mul(a->d[k], a->d[l]));
            h = acc(h, g.bb, mul(bb->d[k], bb->d[l]));
            if (!(g.ab.lo == 0 && g.ab.hi == 0))
                h = add(h, mul(g.ab, add(mul(a->d[k], bb->d[l]), mul(bb->d[k], a->d[l]))));
            r.h[k][l] = r.h[l][k] = h;
        }
    }
    *a = r;
}

rl_interval rl_expr_eval_iv2(const rl_expr *e, const rl_interval *vars, rl_interval *grad, rl_interval *hess)
{
    ivh st[RL_EXPR_STACK];
    int sp = 0, nv = e->nvars;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        if (in->arity == 0) {
            ivh *d = &st[sp++];
            d->v = in->op == RL_OP_NUM ? in->num_iv : vars[in->arg];
            for (int k = 0; k < nv; k++) {
                d->d[k] = pt(in->op == RL_OP_VAR && k == in->arg ? 1 : 0);
                for (int l = 0; l < nv; l++)
                    d->h[k][l] = pt(0);
            }
        } else if (in->arity == 1) {
            apply(in->op, in->arg, &st[sp - 1], NULL, nv);
        } else {
            sp--;
            apply(in->op, in->arg, &st[sp - 1], &st[sp], nv);
        }
    }
    for (int k = 0; k < nv; k++) {
        grad[k] = st[0].d[k];
        for (int l = 0; l < nv; l++)
            hess[k * nv + l] = st[0].h[k][l];
    }
    return st[0].v;
}
