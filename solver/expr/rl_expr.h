/* rl_expr.h: expressions f(x,y,z), f(x,z), p(u,v) components.
 *
 * One parsed tree per expression serves four evaluators: value, value plus
 * exact gradient (forward-mode, no finite differences), interval (inclusion,
 * outward rounded) with interval gradient, and printing in POV-Ray function
 * syntax.  The tree is compiled once to a flat instruction array with
 * constants folded; evaluation allocates nothing and is thread-safe.
 *
 * Grammar: numbers (C syntax: 1, 1.5, 2e-3), variables (names given by the
 * caller, at most RL_EXPR_MAXVARS), named constants (resolved at parse time
 * through the lookup callback; they become numbers in the tree), `pi`,
 * + - * / ^ (right-assoc, binds tighter than unary minus: -x^2 = -(x^2)),
 * unary minus and plus, parentheses, and the functions
 * sqrt exp log sin cos tan asin acos atan atan2(y,x) abs min(a,b) max(a,b)
 * pow(a,b).  `^` (or pow) with a constant integer exponent is an integer
 * power (defined for negative bases); otherwise a real power (a >= 0).
 * A constant subexpression that is not finite (1/0, sqrt(-1)) is an error.
 * Limits (expr_impl.h): nesting depth 64, 4096 nodes.
 *
 *   rl_expr_parse(text, env, &e, diag)   parse; on error diag->line/col is the
 *                                        1-based position in text, exit
 *                                        RL_ESYNTAX (RL_ELIMIT past a limit)
 *   rl_expr_free(e)                      NULL is fine
 *   rl_expr_nvars(e)
 *   rl_expr_is_const(e, &value)          true when no variable occurs
 *   rl_expr_eval(e, vars)                value
 *   rl_expr_eval_grad(e, vars, grad)     value; grad[i] = df/dvar_i (exact)
 *   rl_expr_eval_iv(e, vars, grad)       interval value over the box `vars`;
 *                                        grad (may be NULL) gets interval
 *                                        enclosures of each partial
 *   rl_expr_eval_iv_uv(p, u, v, val, du, dv)   the three components p[i]
 *                                        of a surface p(u, v) over the box
 *                                        u x v: val[i] and, when du or dv
 *                                        is not NULL, the partials' (each
 *                                        output may be NULL)
 *   rl_expr_eval_err_uv(p, u, v, val, err, du, dv)   the same at the point
 *                                        (u, v) with rl_expr_eval_err's
 *                                        bounds err[i] (inputs exact) and,
 *                                        when du, dv are not NULL, the
 *                                        partials; false where a bound is
 *                                        infinite
 *   rl_expr_eval_iv_flags(e, vars, grad, &flags)   the same, and *flags
 *                                        gets the RL_IV_* bits below: where
 *                                        any is set the enclosure is still
 *                                        valid for the points where f is
 *                                        defined, but f may have a pole, a
 *                                        domain edge or a jump in the box, so
 *                                        a sign change there proves no root
 *   rl_expr_eval_err(e, vars, var_err, &err)   value at vars, and *err a
 *                                        certified bound on its distance
 *                                        from f at any point within
 *                                        var_err[i] of vars[i] (var_err may
 *                                        be NULL: exact); INFINITY where it
 *                                        cannot bound it (some functions, a
 *                                        pole or domain edge within the
 *                                        error): ask rl_expr_eval_iv then
 *   rl_expr_eval_err_grad(e, vars, var_err, &err, grad)   both at once:
 *                                        value and *err bit for bit
 *                                        rl_expr_eval_err's, grad
 *                                        rl_expr_eval_grad's (one libm call
 *                                        per function instead of two)
 *   rl_expr_round_bound(e, box)          a bound on |rl_expr_eval(e, p) -
 *                                        f(p)| at every point p of doubles
 *                                        in the box (the rounding alone:
 *                                        p exact); INFINITY where it cannot
 *                                        bound it (operators beyond + - *
 *                                        ^0..3 exp sin cos abs, a range
 *                                        that is not finite)
 *   rl_expr_eval_iv2(e, vars, grad, hess)  the same with the Hessian's
 *                                        enclosure, hess[i * nvars + j] =
 *                                        d2f/dvar_i dvar_j over the box
 *                                        (the whole line at an undecided
 *                                        kink of abs, min, max)
 *   rl_expr_print_pov(e, names, buf, n)  POV-Ray SDL function text with the
 *                                        variables renamed to names[i];
 *                                        returns the length it needs (like
 *                                        snprintf); numbers printed %.17g
 */
#ifndef RL_EXPR_H
#define RL_EXPR_H

#include <stdbool.h>
#include <stddef.h>

#include "rl_interval.h"
#include "rl_status.h"

#define RL_EXPR_MAXVARS 4

/* Why an interval evaluation cannot vouch for continuity on its box. */
enum {
    RL_IV_UNBOUNDED = 1,  /* a subterm's enclosure reaches +-inf: a pole, or overflow */
    RL_IV_DOMAIN = 2,     /* an argument leaves its domain (sqrt, log, pow, asin, acos) */
    RL_IV_JUMP = 4        /* a branch cut inside the box (atan2 across the negative x axis) */
};

typedef struct rl_expr rl_expr;

typedef struct rl_expr_env {
    const char *const *vars; /* variable names, e.g. {"x","y","z"} */
    int nvars;
    /* Named constants: return true and set *value when `name` (not
     * NUL-terminated, `len` bytes) is known.  May be NULL. */
    bool (*lookup)(void *ctx, const char *name, size_t len, double *value);
    void *ctx;
} rl_expr_env;

rl_status rl_expr_parse(const char *text, const rl_expr_env *env, rl_expr **out, rl_diag *diag);
void rl_expr_free(rl_expr *e);
int rl_expr_nvars(const rl_expr *e);
bool rl_expr_is_const(const rl_expr *e, double *value);
double rl_expr_eval(const rl_expr *e, const double *vars);
double rl_expr_eval_grad(const rl_expr *e, const double *vars, double *grad);
rl_interval rl_expr_eval_iv(const rl_expr *e, const rl_interval *vars, rl_interval *grad);
void rl_expr_eval_iv_uv(rl_expr *const p[3], rl_interval u, rl_interval v, rl_interval val[3], rl_interval du[3],
                        rl_interval dv[3]);
bool rl_expr_eval_err_uv(rl_expr *const p[3], double u, double v, double val[3], double err[3], double du[3],
                         double dv[3]);
rl_interval rl_expr_eval_iv_flags(const rl_expr *e, const rl_interval *vars, rl_interval *grad, int *flags);
double rl_expr_eval_err(const rl_expr *e, const double *vars, const double *var_err, double *err);
double rl_expr_eval_err_grad(const rl_expr *e, const double *vars, const double *var_err, double *err, double *grad);
double rl_expr_round_bound(const rl_expr *e, const rl_interval *box);
rl_interval rl_expr_eval_iv2(const rl_expr *e, const rl_interval *vars, rl_interval *grad, rl_interval *hess);
size_t rl_expr_print_pov(const rl_expr *e, const char *const *names, char *buf, size_t n);

#endif
