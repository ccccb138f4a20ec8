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
    case RL_OP_SIN: r = sin(a.v); break;
    case RL_OP_COS: r = cos(a.v); break;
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
            r = cos(sp[-1].v);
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
