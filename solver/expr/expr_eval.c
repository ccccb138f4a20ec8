/* expr_eval.c: point value, and value with exact gradient.
 *
 * The gradient is forward-mode automatic differentiation: each stack slot
 * carries the value and its partials with respect to the (at most four)
 * variables, and each operator applies its chain rule.  Derivatives are
 * therefore exact up to rounding, with no step size to choose.  Where the
 * function is not differentiable (abs at 0, min/max at a tie) the partials
 * of one branch are returned.
 */
#include <assert.h>
#include "expr_impl.h"

#include <math.h>

_Thread_local rl_expr_sc rl_expr_sc_cache;

double rl_expr_apply(rl_expr_op op, int arg, double a, double b)
{
    switch (op) {
    case RL_OP_NUM: case RL_OP_VAR: return a;
    case RL_OP_NEG: return -a;
    case RL_OP_ADD: return a + b;
    case RL_OP_SUB: return a - b;
    case RL_OP_MUL: return a * b;
    case RL_OP_DIV: return a / b;
    case RL_OP_POWI: return rl_expr_powi_d(a, arg);
    case RL_OP_POW: return pow(a, b);
    case RL_OP_SQRT: return sqrt(a);
    case RL_OP_EXP: return exp(a);
    case RL_OP_LOG: return log(a);
    case RL_OP_SIN: return rl_expr_sin(a);
    case RL_OP_COS: return rl_expr_cos(a);
    case RL_OP_TAN: return tan(a);
    case RL_OP_ASIN: return asin(a);
    case RL_OP_ACOS: return acos(a);
    case RL_OP_ATAN: return atan(a);
    case RL_OP_ABS: return fabs(a);
    case RL_OP_ATAN2: return atan2(a, b);
    case RL_OP_MIN: return fmin(a, b);
    case RL_OP_MAX: return fmax(a, b);
    }
    return NAN;
}

/* The hot loop, over the fused code (expr_impl.h: a third fewer
 * dispatches on Example 1.7's f, the same operations): the common
 * operators are spelled out so the compiler keeps them in registers; the
 * rest go through rl_expr_apply. */
double rl_expr_eval(const rl_expr *e, const double *vars)
{
    assert(e);
    double st[RL_EXPR_STACK];
    double *sp = st;  /* next free slot */
    for (const rl_expr_fast *in = e->fast, *end = e->fast + e->nfast; in < end; in++) {
        switch (in->op) {
        case RL_FUSE_SQV: *sp++ = vars[in->arg] * vars[in->arg]; break;
        case RL_FUSE_MULCV: *sp++ = in->num * vars[in->arg]; break;
        case RL_FUSE_MULC: sp[-1] *= in->num; break;
        case RL_FUSE_MULV: sp[-1] *= vars[in->arg]; break;
        case RL_OP_NUM: *sp++ = in->num; break;
        case RL_OP_VAR: *sp++ = vars[in->arg]; break;
        case RL_OP_ADD: sp--; sp[-1] += sp[0]; break;
        case RL_OP_SUB: sp--; sp[-1] -= sp[0]; break;
        case RL_OP_MUL: sp--; sp[-1] *= sp[0]; break;
        case RL_OP_DIV: sp--; sp[-1] /= sp[0]; break;
        case RL_OP_NEG: sp[-1] = -sp[-1]; break;
        case RL_OP_POWI: sp[-1] = in->arg == 2 ? sp[-1] * sp[-1] : rl_expr_powi_d(sp[-1], in->arg); break;
        case RL_OP_EXP: sp[-1] = exp(sp[-1]); break;
        case RL_OP_COS: sp[-1] = rl_expr_cos(sp[-1]); break;
        case RL_OP_SIN: sp[-1] = rl_expr_sin(sp[-1]); break;
        case RL_OP_SQRT: sp[-1] = sqrt(sp[-1]); break;
        default:
            if (in->arity == 1) {
                sp[-1] = rl_expr_apply((rl_expr_op)in->op, in->arg, sp[-1], 0);
            } else {
                sp--;
                sp[-1] = rl_expr_apply((rl_expr_op)in->op, in->arg, sp[-1], sp[0]);
            }
            break;
        }
    }
    return st[0];
}

typedef struct dual { double v, d[RL_EXPR_MAXVARS]; } dual;

/* r.d = ca a.d + cb b.d, skipping zero partials so that an infinite
 * coefficient (pow at 0, log at 0) does not turn a zero partial into NaN. */
static void chain(dual *r, int nv, double ca, const dual *a, double cb, const dual *b)
{
    for (int k = 0; k < nv; k++) {
        double d = a->d[k] != 0 ? ca * a->d[k] : 0;
        if (b && b->d[k] != 0)
            d += cb * b->d[k];
        r->d[k] = d;
    }
}

static void apply_dual(rl_expr_op op, int arg, dual *a, const dual *b, int nv)
{
    double x = a->v, y = b ? b->v : 0, v = rl_expr_apply(op, arg, x, y);
    dual r = {v, {0}};
    switch (op) {
    case RL_OP_NUM: case RL_OP_VAR: return;
    case RL_OP_NEG: chain(&r, nv, -1, a, 0, NULL); break;
    case RL_OP_ADD: chain(&r, nv, 1, a, 1, b); break;
    case RL_OP_SUB: chain(&r, nv, 1, a, -1, b); break;
    case RL_OP_MUL: chain(&r, nv, y, a, x, b); break;
    case RL_OP_DIV: chain(&r, nv, 1 / y, a, -v / y, b); break;
    case RL_OP_POWI: chain(&r, nv, arg == 0 ? 0 : arg * rl_expr_powi_d(x, arg - 1), a, 0, NULL); break;
    case RL_OP_POW: chain(&r, nv, y * pow(x, y - 1), a, v * log(x), b); break;
    case RL_OP_SQRT: chain(&r, nv, 0.5 / v, a, 0, NULL); break;
    case RL_OP_EXP: chain(&r, nv, v, a, 0, NULL); break;
    case RL_OP_LOG: chain(&r, nv, 1 / x, a, 0, NULL); break;
    case RL_OP_SIN: chain(&r, nv, rl_expr_cos(x), a, 0, NULL); break;
    case RL_OP_COS: chain(&r, nv, -rl_expr_sin(x), a, 0, NULL); break;
    case RL_OP_TAN: chain(&r, nv, 1 + v * v, a, 0, NULL); break;
    case RL_OP_ASIN: chain(&r, nv, 1 / sqrt(1 - x * x), a, 0, NULL); break;
    case RL_OP_ACOS: chain(&r, nv, -1 / sqrt(1 - x * x), a, 0, NULL); break;
    case RL_OP_ATAN: chain(&r, nv, 1 / (1 + x * x), a, 0, NULL); break;
    case RL_OP_ABS: chain(&r, nv, x < 0 ? -1 : 1, a, 0, NULL); break;
    case RL_OP_ATAN2: {
        double q = x * x + y * y;   /* atan2(y = x here, x = y here) */
        chain(&r, nv, y / q, a, -x / q, b);
        break;
    }
    case RL_OP_MIN: chain(&r, nv, x <= y ? 1 : 0, a, x <= y ? 0 : 1, b); break;
    case RL_OP_MAX: chain(&r, nv, x >= y ? 1 : 0, a, x >= y ? 0 : 1, b); break;
    }
    *a = r;
}

/* The common operators of the dual hot loop, with apply_dual's
 * arithmetic (the same value, the same chain rule, the same order), so
 * that the gradient is bit for bit what apply_dual gives (tests/test_expr.c
 * keeps that loop as the reference): the generic step costs a call, a
 * second switch and a copy of the slot per operator, two thirds of a
 * normal's evaluation. */
static inline void chain1(dual *a, int nv, double ca)
{
    for (int k = 0; k < nv; k++)
        a->d[k] = a->d[k] != 0 ? ca * a->d[k] : 0;
}

static inline void chain2(dual *a, int nv, double ca, const dual *b, double cb)
{
    for (int k = 0; k < nv; k++) {
        double d = a->d[k] != 0 ? ca * a->d[k] : 0;
        if (b->d[k] != 0)
            d += cb * b->d[k];
        a->d[k] = d;
    }
}

static inline __attribute__((always_inline)) double eval_grad_n(const rl_expr *e, const double *vars, double *grad,
                                                                int nv)
{
    dual st[RL_EXPR_STACK];
    dual *sp = st;  /* next free slot */
    for (const rl_expr_fast *in = e->fast, *end = e->fast + e->nfast; in < end; in++) {
        double x, y, v;
        switch (in->op) {
        /* The fused runs, each with the chain rule of the steps it stands
         * for: a pushed variable's partial is 1, a constant's 0, and the
         * generic step's 0 + cb * 1 stays a sum (it keeps the sign of a zero). */
        case RL_FUSE_SQV:
            x = vars[in->arg];
            for (int k = 0; k < nv; k++)
                sp->d[k] = 0;
            sp->d[in->arg] = 2 * rl_expr_powi_d(x, 1);
            sp->v = x * x;
            sp++;
            break;
        case RL_FUSE_MULCV:
            for (int k = 0; k < nv; k++)
                sp->d[k] = 0;
            sp->d[in->arg] = 0.0 + in->num;
            sp->v = in->num * vars[in->arg];
            sp++;
            break;
        case RL_FUSE_MULC:
            chain1(&sp[-1], nv, in->num);
            sp[-1].v = sp[-1].v * in->num;
            break;
        case RL_FUSE_MULV:
            x = sp[-1].v, y = vars[in->arg];
            chain1(&sp[-1], nv, y);
            sp[-1].d[in->arg] += x;
            sp[-1].v = x * y;
            break;
        case RL_OP_NUM:
        case RL_OP_VAR:
            sp->v = in->op == RL_OP_NUM ? in->num : vars[in->arg];
            for (int k = 0; k < nv; k++)
                sp->d[k] = 0;
            if (in->op == RL_OP_VAR)
                sp->d[in->arg] = 1;
            sp++;
            break;
        case RL_OP_ADD:
            sp--, x = sp[-1].v, y = sp->v;
            chain2(&sp[-1], nv, 1, sp, 1);
            sp[-1].v = x + y;
            break;
        case RL_OP_SUB:
            sp--, x = sp[-1].v, y = sp->v;
            chain2(&sp[-1], nv, 1, sp, -1);
            sp[-1].v = x - y;
            break;
        case RL_OP_MUL:
            sp--, x = sp[-1].v, y = sp->v;
            chain2(&sp[-1], nv, y, sp, x);
            sp[-1].v = x * y;
            break;
        case RL_OP_NEG:
            chain1(&sp[-1], nv, -1);
            sp[-1].v = -sp[-1].v;
            break;
        case RL_OP_POWI:
            x = sp[-1].v, v = rl_expr_powi_d(x, in->arg);
            chain1(&sp[-1], nv, in->arg == 0 ? 0 : in->arg * rl_expr_powi_d(x, in->arg - 1));
            sp[-1].v = v;
            break;
        case RL_OP_EXP:
            v = exp(sp[-1].v);
            chain1(&sp[-1], nv, v);
            sp[-1].v = v;
            break;
        case RL_OP_SIN:
            rl_expr_sincos(sp[-1].v, &x, &v);
            chain1(&sp[-1], nv, v);
            sp[-1].v = x;
            break;
        case RL_OP_COS:
            rl_expr_sincos(sp[-1].v, &x, &v);
            chain1(&sp[-1], nv, -x);
            sp[-1].v = v;
            break;
        default:
            if (in->arity == 1) {
                apply_dual((rl_expr_op)in->op, in->arg, &sp[-1], NULL, nv);
            } else {
                sp--;
                apply_dual((rl_expr_op)in->op, in->arg, &sp[-1], sp, nv);
            }
            break;
        }
    }
    for (int k = 0; k < nv; k++)
        grad[k] = st[0].d[k];
    return st[0].v;
}

/* Two variables (every surface p(u, v), every y = f(x, z)) get their own
 * copy, the loops over the partials unrolled, as rl_expr_eval_err_grad's:
 * the same operations on the same numbers, and Newton's steps on Example
 * 1.8 need not pay for certified values to be cheaper. */
double rl_expr_eval_grad(const rl_expr *e, const double *vars, double *grad)
{
    if (e->nvars == 2)
        return eval_grad_n(e, vars, grad, 2);
    return eval_grad_n(e, vars, grad, e->nvars);
}
