/* expr_iv.c: interval value and interval gradient over a box of variables.
 *
 * The same postfix code as expr_eval.c with intervals (rl_interval.h) as the
 * number type, so the result encloses the function on the whole box.  The
 * gradient is forward-mode with interval partials: it encloses every partial
 * derivative over the box, which is what interval Newton and the
 * branch-and-bound root finders need.  Non-smooth operators (abs, min, max)
 * give the hull of their one-sided derivatives, which still satisfies the
 * mean-value inclusion those methods rely on.
 */
#include "expr_impl.h"

#include <math.h>

rl_interval rl_expr_apply_iv(rl_expr_op op, int arg, rl_interval a, rl_interval b)
{
    switch (op) {
    case RL_OP_NUM: case RL_OP_VAR: return a;
    case RL_OP_NEG: return rl_iv_neg(a);
    case RL_OP_ADD: return rl_iv_add(a, b);
    case RL_OP_SUB: return rl_iv_sub(a, b);
    case RL_OP_MUL: return rl_iv_mul(a, b);
    case RL_OP_DIV: return rl_iv_div(a, b);
    case RL_OP_POWI: return rl_iv_powi(a, arg);
    case RL_OP_POW: return rl_iv_pow(a, b);
    case RL_OP_SQRT: return rl_iv_sqrt(a);
    case RL_OP_EXP: return rl_iv_exp(a);
    case RL_OP_LOG: return rl_iv_log(a);
    case RL_OP_SIN: return rl_iv_sin(a);
    case RL_OP_COS: return rl_iv_cos(a);
    case RL_OP_TAN: return rl_iv_tan(a);
    case RL_OP_ASIN: return rl_iv_asin(a);
    case RL_OP_ACOS: return rl_iv_acos(a);
    case RL_OP_ATAN: return rl_iv_atan(a);
    case RL_OP_ABS: return rl_iv_abs(a);
    case RL_OP_ATAN2: return rl_iv_atan2(a, b);
    case RL_OP_MIN: return rl_iv_min(a, b);
    case RL_OP_MAX: return rl_iv_max(a, b);
    }
    return rl_iv_empty();
}

typedef struct ivdual { rl_interval v, d[RL_EXPR_MAXVARS]; } ivdual;

/* r.d = ca a.d + cb b.d (b may be NULL). */
static void chain(ivdual *r, int nv, rl_interval ca, const ivdual *a, rl_interval cb, const ivdual *b)
{
    for (int k = 0; k < nv; k++) {
        rl_interval d = rl_iv_mul(ca, a->d[k]);
        r->d[k] = b ? rl_iv_add(d, rl_iv_mul(cb, b->d[k])) : d;
    }
}

static rl_interval pt(double x) { return rl_iv_point(x); }

static void apply_ivdual(rl_expr_op op, int arg, ivdual *a, const ivdual *b, int nv, int *flags)
{
    rl_interval x = a->v, y = b ? b->v : pt(0), v = rl_expr_apply_iv(op, arg, x, y);
    if (flags)
        *flags |= rl_expr_iv_check(op, x, y, v);
    rl_interval one = pt(1), zero = pt(0);
    ivdual r;
    r.v = v;
    switch (op) {
    case RL_OP_NUM: case RL_OP_VAR: return;
    case RL_OP_NEG: chain(&r, nv, pt(-1), a, zero, NULL); break;
    case RL_OP_ADD: chain(&r, nv, one, a, one, b); break;
    case RL_OP_SUB: chain(&r, nv, one, a, pt(-1), b); break;
    case RL_OP_MUL: chain(&r, nv, y, a, x, b); break;
    case RL_OP_DIV:
        chain(&r, nv, rl_iv_div(one, y), a, rl_iv_neg(rl_iv_div(v, y)), b);
        break;
    case RL_OP_POWI:
        chain(&r, nv, arg == 0 ? zero : rl_iv_mul(pt(arg), rl_iv_powi(x, arg - 1)), a, zero, NULL);
        break;
    case RL_OP_POW:
        chain(&r, nv, rl_iv_mul(y, rl_iv_pow(x, rl_iv_sub(y, one))), a,
              rl_iv_mul(v, rl_iv_log(x)), b);
        break;
    case RL_OP_SQRT: chain(&r, nv, rl_iv_div(pt(0.5), v), a, zero, NULL); break;
    case RL_OP_EXP: chain(&r, nv, v, a, zero, NULL); break;
    case RL_OP_LOG:
        chain(&r, nv, rl_iv_div(one, rl_iv_intersect(x, rl_iv(0, INFINITY))), a, zero, NULL);
        break;
    case RL_OP_SIN: chain(&r, nv, rl_iv_cos(x), a, zero, NULL); break;
    case RL_OP_COS: chain(&r, nv, rl_iv_neg(rl_iv_sin(x)), a, zero, NULL); break;
    case RL_OP_TAN: chain(&r, nv, rl_iv_add(one, rl_iv_sqr(v)), a, zero, NULL); break;
    case RL_OP_ASIN: case RL_OP_ACOS: {
        rl_interval c = rl_iv_div(one, rl_iv_sqrt(rl_iv_sub(one, rl_iv_sqr(rl_iv_intersect(x, rl_iv(-1, 1))))));
        chain(&r, nv, op == RL_OP_ASIN ? c : rl_iv_neg(c), a, zero, NULL);
        break;
    }
    case RL_OP_ATAN: chain(&r, nv, rl_iv_div(one, rl_iv_add(one, rl_iv_sqr(x))), a, zero, NULL); break;
    case RL_OP_ABS:
        chain(&r, nv, x.lo >= 0 ? one : x.hi <= 0 ? pt(-1) : rl_iv(-1, 1), a, zero, NULL);
        break;
    case RL_OP_ATAN2: {  /* atan2(x, y): x is the numerator here */
        rl_interval q = rl_iv_add(rl_iv_sqr(x), rl_iv_sqr(y));
        chain(&r, nv, rl_iv_div(y, q), a, rl_iv_neg(rl_iv_div(x, q)), b);
        break;
    }
    case RL_OP_MIN: case RL_OP_MAX: {
        bool a_wins = op == RL_OP_MIN ? x.hi < y.lo : x.lo > y.hi;
        bool b_wins = op == RL_OP_MIN ? y.hi < x.lo : y.lo > x.hi;
        for (int k = 0; k < nv; k++)
            r.d[k] = a_wins ? a->d[k] : b_wins ? b->d[k] : rl_iv_hull(a->d[k], b->d[k]);
        break;
    }
    }
    *a = r;
}

rl_interval rl_expr_eval_iv(const rl_expr *e, const rl_interval *vars, rl_interval *grad)
{
    return rl_expr_eval_iv_flags(e, vars, grad, NULL);
}

void rl_expr_eval_iv_uv(rl_expr *const p[3], rl_interval u, rl_interval v, rl_interval val[3], rl_interval du[3],
                        rl_interval dv[3])
{
    rl_interval x[2] = {u, v}, g[2];
    for (int i = 0; i < 3; i++) {
        rl_interval r = rl_expr_eval_iv(p[i], x, (du || dv) ? g : NULL);
        if (val)
            val[i] = r;
        if (du)
            du[i] = g[0];
        if (dv)
            dv[i] = g[1];
    }
}

/* The value alone: a third of Example 1.7's render is these evaluations
 * (the point enclosures that prove a root).  The operators it meets most
 * are called here directly, not through rl_expr_apply_iv's switch behind a
 * call per instruction; each is the same interval function on the same
 * operands, so the enclosure is the same to the bit. */
static rl_interval eval_value(const rl_expr *e, const rl_interval *vars, int *flags)
{
    rl_interval st[RL_EXPR_STACK];
    int sp = 0;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        if (in->arity == 0) {
            st[sp++] = in->op == RL_OP_NUM ? in->num_iv : vars[in->arg];
            continue;
        }
        rl_interval a, b = pt(0), r;
        if (in->arity == 1) {
            a = st[sp - 1];
        } else {
            sp--;
            a = st[sp - 1], b = st[sp];
        }
        switch (in->op) {
        case RL_OP_ADD: r = rl_iv_add(a, b); break;
        case RL_OP_SUB: r = rl_iv_sub(a, b); break;
        case RL_OP_MUL: r = rl_iv_mul(a, b); break;
        case RL_OP_NEG: r = rl_iv_neg(a); break;
        case RL_OP_POWI: r = rl_iv_powi(a, in->arg); break;
        case RL_OP_EXP: r = rl_iv_exp(a); break;
        case RL_OP_COS: r = rl_iv_cos(a); break;
        case RL_OP_SIN: r = rl_iv_sin(a); break;
        default: r = rl_expr_apply_iv(in->op, in->arg, a, b); break;
        }
        if (flags)
            *flags |= rl_expr_iv_check(in->op, a, b, r);
        st[sp - 1] = r;
    }
    return st[0];
}

rl_interval rl_expr_eval_iv_flags(const rl_expr *e, const rl_interval *vars, rl_interval *grad, int *flags)
{
    if (flags)
        *flags = 0;
    if (!grad)
        return eval_value(e, vars, flags);
    ivdual st[RL_EXPR_STACK];
    int sp = 0, nv = e->nvars;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        switch (in->arity) {
        case 0: {
            ivdual d;
            d.v = in->op == RL_OP_NUM ? in->num_iv : vars[in->arg];
            for (int k = 0; k < nv; k++)
                d.d[k] = pt(in->op == RL_OP_VAR && k == in->arg ? 1 : 0);
            st[sp++] = d;
            break;
        }
        case 1:
            apply_ivdual(in->op, in->arg, &st[sp - 1], NULL, nv, flags);
            break;
        default:
            sp--;
            apply_ivdual(in->op, in->arg, &st[sp - 1], &st[sp], nv, flags);
            break;
        }
    }
    for (int k = 0; k < nv; k++)
        grad[k] = st[0].d[k];
    return st[0].v;
}
