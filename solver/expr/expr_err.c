/* expr_err.c: a point value with a certified bound on its error.
 *
 * The same postfix code as expr_eval.c, each slot a double v and a bound e
 * with |v - x| <= e, x the exact value of the subterm at the exact inputs
 * (each within var_err of the double given) and the exact constants (the
 * enclosure the parser keeps beside each folded double).  Every operator
 * propagates e by a bound on its derivative over [v - e, v + e] (or its
 * Lipschitz constant) and adds its own rounding: u = 2^-53 of the result
 * for + - * / sqrt (correctly rounded), 4 u for libm's exp, log, sin, cos,
 * atan (2 ulps, the allowance the interval evaluator gives them too), and
 * 1e-300 for an underflow.  The propagated part is widened by 2^-40 to
 * cover the rounding of the bound's own arithmetic.  An operator the
 * bound does not reach (tan, asin, acos, atan2, pow; an argument within
 * its error of a pole or domain edge; an exp whose argument is off by more
 * than 0.01) gives an infinite bound: the caller then asks the interval
 * evaluator.  Why: a point enclosure this way costs a few times a value,
 * not the five or six of the interval evaluator (solver/accel/).
 */
#include <float.h>
#include <math.h>

#include "expr_impl.h"

#include <stdbool.h>

#define U (DBL_EPSILON / 2)
#define K (1 + 0x1p-40)
#define TINY 1e-300

typedef struct ve { double v, e; } ve;

static ve fail(void) { return (ve){NAN, INFINITY}; }

/* fmax, but a NaN bound (inf times 0 upstream) stays NaN: no bound. */
static double max_e(double a, double b) { return isnan(a) || isnan(b) ? NAN : fmax(a, b); }

/* n >= 2 or n < 0: |x^n - v^n| over |x - v| <= e. */
static ve powi_err(ve a, int n)
{
    double r = n == 2 ? a.v * a.v : n == 3 ? a.v * a.v * a.v : n == -1 ? 1 / a.v : n == -2 ? 1 / (a.v * a.v) : pow(a.v, n);
    double m = fabs(a.v) - a.e, M = fabs(a.v) + a.e, d;
    if (n > 0) {
        d = n == 2 ? 2 * M : n == 3 ? 3 * M * M : n * pow(M, n - 1);
    } else {
        if (!(a.e < 0.5 * fabs(a.v)))
            return fail();  /* near the pole at 0 */
        d = -n * pow(m, n - 1);
    }
    return (ve){r, K * d * a.e + 8 * U * fabs(r) + TINY};
}

static ve unary(rl_expr_op op, int arg, ve a)
{
    double r;
    switch (op) {
    case RL_OP_NEG: return (ve){-a.v, a.e};
    case RL_OP_ABS: return (ve){fabs(a.v), a.e};
    case RL_OP_POWI:
        if (arg == 0)
            return (ve){1, 0};
        return arg == 1 ? a : powi_err(a, arg);
    case RL_OP_EXP:
        if (!(a.e <= 0.01))
            return fail();
        r = exp(a.v);  /* exp(v) (exp(e) - 1) <= exp(v) e (1 + e) for e <= 1 */
        return (ve){r, K * r * (1 + 8 * U) * a.e * (1 + a.e) + 8 * U * r + TINY};
    case RL_OP_SQRT:
        if (!(a.e < 0.5 * a.v))
            return fail();  /* near the domain edge at 0 */
        r = sqrt(a.v);      /* |sqrt x - sqrt v| <= e / sqrt v */
        return (ve){r, K * (1 + 4 * U) * a.e / r + 2 * U * r + TINY};
    case RL_OP_LOG:
        if (!(a.e < 0.5 * a.v))
            return fail();
        r = log(a.v);  /* |log x - log v| <= e / (v - e) */
        return (ve){r, K * a.e / (a.v - a.e) + 8 * U * fabs(r) + TINY};
    case RL_OP_SIN: r = rl_expr_sin(a.v); break;
    case RL_OP_COS: r = rl_expr_cos(a.v); break;
    case RL_OP_ATAN: r = atan(a.v); break;
    default: return fail();
    }
    return (ve){r, K * a.e + 8 * U * fabs(r) + TINY};  /* sin, cos, atan: Lipschitz 1 */
}

static ve binary(rl_expr_op op, ve a, ve b)
{
    double r;
    switch (op) {
    case RL_OP_ADD: r = a.v + b.v; return (ve){r, K * (a.e + b.e) + 2 * U * fabs(r)};
    case RL_OP_SUB: r = a.v - b.v; return (ve){r, K * (a.e + b.e) + 2 * U * fabs(r)};
    case RL_OP_MUL:
        r = a.v * b.v;
        return (ve){r, K * (fabs(a.v) * b.e + fabs(b.v) * a.e + a.e * b.e) + 2 * U * fabs(r) + TINY};
    case RL_OP_DIV:
        if (!(b.e < 0.5 * fabs(b.v)))
            return fail();  /* near a pole */
        r = a.v / b.v;  /* |xa/xb - a/b| <= (|b| ea + |a| eb) / (|b| (|b| - eb)) */
        return (ve){r, K * (fabs(b.v) * a.e + fabs(a.v) * b.e) / (fabs(b.v) * (fabs(b.v) - b.e)) +
                           2 * U * fabs(r) + TINY};
    case RL_OP_MIN: return (ve){fmin(a.v, b.v), max_e(a.e, b.e)};
    case RL_OP_MAX: return (ve){fmax(a.v, b.v), max_e(a.e, b.e)};
    default: return fail();
    }
}

/* fmax, spelled out: the call to libm was a tenth of an evaluation. */
static inline double max_num(double a, double b)
{
    return isnan(b) ? a : a > b ? a : b;
}

/* One switch on the operator, the common ones spelled out with the same
 * arithmetic as unary() and binary() (bit for bit: tests/test_expr.c). */
double rl_expr_eval_err(const rl_expr *e, const double *vars, const double *var_err, double *err)
{
    ve st[RL_EXPR_STACK];
    ve *sp = st;
    double r;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        switch (in->op) {
        case RL_OP_NUM:
            *sp++ = (ve){in->num, K * max_num(in->num - in->num_iv.lo, in->num_iv.hi - in->num)};
            break;
        case RL_OP_VAR:
            *sp++ = (ve){vars[in->arg], var_err ? var_err[in->arg] : 0};
            break;
        case RL_OP_ADD:
            sp--;
            r = sp[-1].v + sp[0].v;
            sp[-1] = (ve){r, K * (sp[-1].e + sp[0].e) + 2 * U * fabs(r)};
            break;
        case RL_OP_MUL:
            sp--;
            r = sp[-1].v * sp[0].v;
            sp[-1] = (ve){r, K * (fabs(sp[-1].v) * sp[0].e + fabs(sp[0].v) * sp[-1].e + sp[-1].e * sp[0].e) +
                                 2 * U * fabs(r) + TINY};
            break;
        case RL_OP_COS:
            r = rl_expr_cos(sp[-1].v);
            sp[-1] = (ve){r, K * sp[-1].e + 8 * U * fabs(r) + TINY};
            break;
        default:
            if (in->arity == 1) {
                sp[-1] = unary(in->op, in->arg, sp[-1]);
            } else {
                sp--;
                sp[-1] = binary(in->op, sp[-1], sp[0]);
            }
            break;
        }
    }
    *err = isfinite(st[0].v) && st[0].e < INFINITY ? st[0].e : INFINITY;
    return st[0].v;
}

/* A slot of rl_expr_eval_err_grad: the value with its bound, the partials. */
typedef struct veg {
    ve a;
    double d[RL_EXPR_MAXVARS];
} veg;
_Static_assert(RL_EXPR_MAXVARS == 4, "rl_expr_eval_err_grad clears a slot's four partials by hand");

static inline void chain2_g(veg *a, int nv, double ca, const veg *b, double cb)
{
    for (int k = 0; k < nv; k++) {
        double d = a->d[k] != 0 ? ca * a->d[k] : 0;
        if (b->d[k] != 0)
            d += cb * b->d[k];
        a->d[k] = d;
    }
}

static inline void chain1_g(veg *a, int nv, double ca)
{
    for (int k = 0; k < nv; k++)
        a->d[k] = a->d[k] != 0 ? ca * a->d[k] : 0;
}

/* Value and bound with rl_expr_eval_err's arithmetic (its hot loop, or
 * unary() itself), the partials with rl_expr_eval_grad's chain rule: the
 * bits of both evaluations for the price of one pass (the hit's proof and
 * its normal at the same point).  An operator whose value unary() and
 * binary() might compute otherwise than expr_eval.c (the rest) sends the
 * whole evaluation to the two of them. */
static inline __attribute__((always_inline)) double err_grad_n(const rl_expr *e, const double *vars,
                                                               const double *var_err, double *err, double *grad,
                                                               int nv)
{
    veg st[RL_EXPR_STACK];
    veg *sp = st;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        double x, y, r;
        switch (in->op) {
        case RL_OP_NUM:
        case RL_OP_VAR:
            sp->a = in->op == RL_OP_NUM ? (ve){in->num, K * max_num(in->num - in->num_iv.lo, in->num_iv.hi - in->num)}
                                        : (ve){vars[in->arg], var_err ? var_err[in->arg] : 0};
            /* all RL_EXPR_MAXVARS, not nv: four stores, where the loop
             * over nv was a call to memset per operand */
            sp->d[0] = sp->d[1] = sp->d[2] = sp->d[3] = 0;
            if (in->op == RL_OP_VAR)
                sp->d[in->arg] = 1;
            sp++;
            break;
        case RL_OP_ADD:
        case RL_OP_SUB:
            sp--, x = sp[-1].a.v, y = sp->a.v;
            r = in->op == RL_OP_ADD ? x + y : x - y;
            sp[-1].a = (ve){r, K * (sp[-1].a.e + sp->a.e) + 2 * U * fabs(r)};
            chain2_g(&sp[-1], nv, 1, sp, in->op == RL_OP_ADD ? 1 : -1);
            break;
        case RL_OP_MUL:
            sp--, x = sp[-1].a.v, y = sp->a.v, r = x * y;
            sp[-1].a = (ve){r, K * (fabs(x) * sp->a.e + fabs(y) * sp[-1].a.e + sp[-1].a.e * sp->a.e) + 2 * U * fabs(r) +
                                   TINY};
            chain2_g(&sp[-1], nv, y, sp, x);
            break;
        case RL_OP_SIN:
        case RL_OP_COS:
            rl_expr_sincos(sp[-1].a.v, &x, &y);
            r = in->op == RL_OP_SIN ? x : y;
            sp[-1].a = (ve){r, K * sp[-1].a.e + 8 * U * fabs(r) + TINY};
            chain1_g(&sp[-1], nv, in->op == RL_OP_SIN ? y : -x);
            break;
        case RL_OP_NEG:
        case RL_OP_POWI:
        case RL_OP_EXP:
            x = sp[-1].a.v;
            sp[-1].a = unary(in->op, in->arg, sp[-1].a);
            chain1_g(&sp[-1], nv,
                     in->op == RL_OP_NEG    ? -1
                     : in->op == RL_OP_POWI ? (in->arg == 0 ? 0 : in->arg * rl_expr_powi_d(x, in->arg - 1))
                                            : sp[-1].a.v);
            break;
        default:
            rl_expr_eval_grad(e, vars, grad);
            return rl_expr_eval_err(e, vars, var_err, err);
        }
    }
    for (int k = 0; k < nv; k++)
        grad[k] = st[0].d[k];
    *err = isfinite(st[0].a.v) && st[0].a.e < INFINITY ? st[0].a.e : INFINITY;
    return st[0].a.v;
}

/* Two variables (every surface p(u, v), every y = f(x, z)) get their own
 * copy, the loops over the partials unrolled: the same operations on
 * the same numbers, a tenth fewer instructions (Example 1.8). */
double rl_expr_eval_err_grad(const rl_expr *e, const double *vars, const double *var_err, double *err, double *grad)
{
    if (e->nvars == 2)
        return err_grad_n(e, vars, var_err, err, grad, 2);
    return err_grad_n(e, vars, var_err, err, grad, e->nvars);
}

/* ---- a static bound on the rounding of rl_expr_eval over a box ---- */

/* A slot of the static bound: V encloses the exact subterm over the box,
 * e bounds |computed - exact| at every double point of the box. */
typedef struct vb {
    rl_interval V;
    double e;
} vb;

/* The bound of one operator of rl_expr_eval's (expr_eval.c) arithmetic
 * over the box, from the operands' (the same reasoning as unary() and
 * binary(), each |a| of a point replaced by the largest over the box, A =
 * mag(Va) + ea bounding the computed operand too); INFINITY for the
 * operators it does not reach. */
static double op_bound(rl_expr_op op, int arg, vb a, vb b, rl_interval r)
{
    double A = rl_iv_mag(a.V) + a.e, B = rl_iv_mag(b.V) + b.e;
    switch (op) {
    case RL_OP_NEG: case RL_OP_ABS: return a.e;
    case RL_OP_ADD: case RL_OP_SUB:  /* |(a~ +- b~) - (a +- b)| <= ea + eb, rounding u |a~ +- b~| */
        return K * (a.e + b.e + 2 * U * (rl_iv_mag(r) + a.e + b.e)) + TINY;
    case RL_OP_MUL:  /* |a~ b~ - a b| <= |a| eb + |b| ea + ea eb, rounding u |a~ b~| */
        return K * (rl_iv_mag(a.V) * b.e + rl_iv_mag(b.V) * a.e + a.e * b.e + 2 * U * A * B) + TINY;
    case RL_OP_POWI:
        if (arg == 0)
            return 0;
        if (arg == 1)
            return a.e;
        if (arg == 2)  /* |a~^2 - a^2| <= ea (2 |a| + ea), one rounding */
            return K * (a.e * (2 * rl_iv_mag(a.V) + a.e) + 2 * U * A * A) + TINY;
        if (arg == 3)  /* 3 A^2 ea, two roundings */
            return K * (3 * A * A * a.e + 4 * U * A * A * A) + TINY;
        return INFINITY;
    case RL_OP_EXP: {  /* exp(max) ea, libm within 2 ulps */
        double m = exp(a.V.hi + a.e) * (1 + 8 * U);
        return K * (m * a.e + 8 * U * m) + TINY;
    }
    case RL_OP_SIN: case RL_OP_COS:  /* Lipschitz 1, |r| <= 1, libm within 2 ulps */
        return K * (a.e + 8 * U) + TINY;
    default:
        return INFINITY;
    }
}

double rl_expr_round_bound(const rl_expr *e, const rl_interval *box)
{
    vb st[RL_EXPR_STACK];
    vb *sp = st;
    for (const rl_expr_ins *in = e->code, *end = e->code + e->ncode; in < end; in++) {
        if (in->arity == 0) {
            *sp++ = in->op == RL_OP_NUM ? (vb){in->num_iv, K * max_num(in->num - in->num_iv.lo, in->num_iv.hi - in->num)}
                                        : (vb){box[in->arg], 0};
            continue;
        }
        vb a = in->arity == 1 ? sp[-1] : sp[-2], b = in->arity == 1 ? (vb){rl_iv_point(0), 0} : sp[-1];
        sp -= in->arity - 1;
        rl_interval r = rl_expr_apply_iv(in->op, in->arg, a.V, b.V);
        double eb = op_bound(in->op, in->arg, a, b, r);
        if (!(eb < INFINITY) || rl_iv_is_empty(r) || !isfinite(r.lo) || !isfinite(r.hi))
            return INFINITY;
        sp[-1] = (vb){r, eb};
    }
    return st[0].e < INFINITY ? st[0].e : INFINITY;
}

bool rl_expr_eval_err_uv(rl_expr *const p[3], double u, double v, double val[3], double err[3], double du[3],
                         double dv[3])
{
    double x[2] = {u, v}, g[2];
    bool ok = true;
    for (int i = 0; i < 3; i++) {
        if (du && dv) {
            val[i] = rl_expr_eval_err_grad(p[i], x, NULL, &err[i], g);
            du[i] = g[0], dv[i] = g[1];
        } else {
            val[i] = rl_expr_eval_err(p[i], x, NULL, &err[i]);
        }
        ok = ok && err[i] < INFINITY;
    }
    return ok;
}
