/* expr_parse.c: text -> tree, by recursive descent (grammar in rl_expr.h).
 *
 *   expr    = term { ("+" | "-") term }
 *   term    = unary { ("*" | "/") unary }
 *   unary   = ("-" | "+") unary | power
 *   power   = primary [ "^" unary ]          right-assoc, above unary minus
 *   primary = number | name | name "(" expr { "," expr } ")" | "(" expr ")"
 *
 * Anything else is an error at its column: the tree is the only thing the
 * POV-Ray printer sees, so text outside the grammar can never reach SDL.
 * Numbers are decimal only (strtod would also take hex, inf and nan).
 * Nesting is bounded (RL_EXPR_MAXDEPTH) so hostile input cannot exhaust the
 * C stack, and so is the node count.  Constants fold as nodes are built.
 */
#include "expr_impl.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const rl_expr_func rl_expr_funcs[] = {
    {"sqrt", RL_OP_SQRT, 1, "sqrt"}, {"exp", RL_OP_EXP, 1, "exp"},
    {"log", RL_OP_LOG, 1, "ln"},     /* POV-Ray's log is log10; ln is natural */
    {"sin", RL_OP_SIN, 1, "sin"},    {"cos", RL_OP_COS, 1, "cos"},
    {"tan", RL_OP_TAN, 1, "tan"},    {"asin", RL_OP_ASIN, 1, "asin"},
    {"acos", RL_OP_ACOS, 1, "acos"}, {"atan", RL_OP_ATAN, 1, "atan"},
    {"abs", RL_OP_ABS, 1, "abs"},    {"atan2", RL_OP_ATAN2, 2, "atan2"},
    {"min", RL_OP_MIN, 2, "min"},    {"max", RL_OP_MAX, 2, "max"},
    {"pow", RL_OP_POW, 2, "pow"},    {NULL, RL_OP_NUM, 0, NULL},
};

static const double PI_D = 3.141592653589793;

typedef struct parser {
    const char *text, *s;
    const rl_expr_env *env;
    rl_expr *e;
    int cap, depth;
    rl_diag *diag;
    rl_status err;
} parser;

static void fail(parser *p, const char *at, rl_status code, const char *fmt, ...)
{
    if (p->err != RL_OK)
        return;
    int line = 1, col = 1;
    for (const char *c = p->text; c < at; c++) {
        if (*c == '\n') {
            line++;
            col = 1;
        } else {
            col++;
        }
    }
    char msg[200];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    rl_diag_set(p->diag, line, col, "%s", msg);
    p->err = code;
}

static void skip_ws(parser *p)
{
    while (*p->s == ' ' || *p->s == '\t' || *p->s == '\n' || *p->s == '\r')
        p->s++;
}

static bool accept(parser *p, char c)
{
    skip_ws(p);
    if (*p->s != c)
        return false;
    p->s++;
    return true;
}

static int new_node(parser *p, const char *at, rl_expr_node n)
{
    if (p->err)
        return -1;
    if (p->e->nnodes == RL_EXPR_MAXNODES) {
        fail(p, at, RL_ELIMIT, "expression longer than %d nodes", RL_EXPR_MAXNODES);
        return -1;
    }
    if (p->e->nnodes == p->cap) {
        int cap = p->cap ? 2 * p->cap : 32;
        rl_expr_node *nodes = realloc(p->e->nodes, (size_t)cap * sizeof *nodes);
        if (!nodes) {
            fail(p, at, RL_ENOMEM, "out of memory");
            return -1;
        }
        p->e->nodes = nodes;
        p->cap = cap;
    }
    p->e->nodes[p->e->nnodes] = n;
    return p->e->nnodes++;
}

static int num_node(parser *p, const char *at, double v, rl_interval iv)
{
    rl_expr_node n = {RL_OP_NUM, 0, -1, -1, v, iv};
    return new_node(p, at, n);
}

/* Folding happens here, so a constant subtree never reaches the code. */
static int op_node(parser *p, const char *at, rl_expr_op op, int arg, int a, int b)
{
    if (p->err || a < 0 || (rl_expr_op_arity(op) == 2 && b < 0))
        return -1;
    rl_expr_node *na = &p->e->nodes[a], *nb = b >= 0 ? &p->e->nodes[b] : NULL;
    if (na->op == RL_OP_NUM && (!nb || nb->op == RL_OP_NUM)) {
        double v = rl_expr_apply(op, arg, na->num, nb ? nb->num : 0);
        rl_interval iv = rl_expr_apply_iv(op, arg, na->num_iv, nb ? nb->num_iv : rl_iv_point(0));
        if (!isfinite(v)) {
            fail(p, at, RL_ESYNTAX, "constant expression is not finite");
            return -1;
        }
        /* Reuse the left child's slot: folded subtrees leave no garbage behind
         * when they are the newest nodes, as they always are here. */
        p->e->nnodes = a;
        return num_node(p, at, v, iv);
    }
    rl_expr_node n = {op, arg, a, b, 0, rl_iv_point(0)};
    return new_node(p, at, n);
}

/* a ^ b and pow(a, b): a constant integer exponent makes an integer power,
 * defined for negative bases (the real power is NaN there). */
static int power_node(parser *p, const char *at, int a, int b)
{
    if (p->err || a < 0 || b < 0)
        return -1;
    const rl_expr_node *nb = &p->e->nodes[b];
    if (nb->op == RL_OP_NUM && nb->num == floor(nb->num) && fabs(nb->num) <= 1 << 20) {
        int n = (int)nb->num;
        p->e->nnodes = b;  /* drop the exponent node: it lives in arg */
        return op_node(p, at, RL_OP_POWI, n, a, -1);
    }
    return op_node(p, at, RL_OP_POW, 0, a, b);
}

static int parse_expr(parser *p);
static int parse_unary(parser *p);

static int parse_number(parser *p)
{
    const char *start = p->s, *c = p->s;
    while (isdigit((unsigned char)*c))
        c++;
    if (*c == '.') {
        c++;
        while (isdigit((unsigned char)*c))
            c++;
    }
    if (c == start + 1 && *start == '.') {
        fail(p, start, RL_ESYNTAX, "malformed number");
        return -1;
    }
    if (*c == 'e' || *c == 'E') {
        const char *x = c + 1;
        if (*x == '+' || *x == '-')
            x++;
        if (!isdigit((unsigned char)*x)) {
            fail(p, c, RL_ESYNTAX, "malformed exponent");
            return -1;
        }
        while (isdigit((unsigned char)*x))
            x++;
        c = x;
    }
    if (isalpha((unsigned char)*c) || *c == '_' || *c == '.') {
        fail(p, c, RL_ESYNTAX, "unexpected '%c' after a number", *c);
        return -1;
    }
    char buf[64];
    size_t len = (size_t)(c - start);
    if (len >= sizeof buf) {
        fail(p, start, RL_ESYNTAX, "number too long");
        return -1;
    }
    memcpy(buf, start, len);
    buf[len] = 0;
    double v = strtod(buf, NULL);
    if (!isfinite(v)) {
        fail(p, start, RL_ESYNTAX, "number out of range");
        return -1;
    }
    p->s = c;
    return num_node(p, start, v, rl_iv_point(v));
}

static int parse_call(parser *p, const char *name, size_t len)
{
    const rl_expr_func *f = rl_expr_funcs;
    while (f->name && !(strlen(f->name) == len && memcmp(f->name, name, len) == 0))
        f++;
    if (!f->name) {
        fail(p, name, RL_ESYNTAX, "unknown function '%.*s'", (int)len, name);
        return -1;
    }
    int args[2] = {-1, -1}, n = 0;
    if (!accept(p, ')')) {
        do {
            if (n == 2) {
                fail(p, name, RL_ESYNTAX, "too many arguments to '%s'", f->name);
                return -1;
            }
            args[n++] = parse_expr(p);
            if (p->err)
                return -1;
        } while (accept(p, ','));
        if (!accept(p, ')')) {
            fail(p, p->s, RL_ESYNTAX, "expected ',' or ')'");
            return -1;
        }
    }
    if (n != f->nargs) {
        fail(p, name, RL_ESYNTAX, "'%s' takes %d argument%s, not %d", f->name, f->nargs,
             f->nargs == 1 ? "" : "s", n);
        return -1;
    }
    if (f->op == RL_OP_POW)
        return power_node(p, name, args[0], args[1]);
    return op_node(p, name, f->op, 0, args[0], args[1]);
}

static int parse_name(parser *p)
{
    const char *name = p->s;
    while (isalnum((unsigned char)*p->s) || *p->s == '_')
        p->s++;
    size_t len = (size_t)(p->s - name);
    if (accept(p, '('))
        return parse_call(p, name, len);
    const rl_expr_env *env = p->env;
    for (int i = 0; env && i < env->nvars; i++)
        if (strlen(env->vars[i]) == len && memcmp(env->vars[i], name, len) == 0) {
            rl_expr_node n = {RL_OP_VAR, i, -1, -1, 0, rl_iv_point(0)};
            return new_node(p, name, n);
        }
    if (len == 2 && memcmp(name, "pi", 2) == 0)
        return num_node(p, name, PI_D, rl_iv(PI_D, nextafter(PI_D, INFINITY)));
    double v;
    if (env && env->lookup && env->lookup(env->ctx, name, len, &v)) {
        if (!isfinite(v)) {
            fail(p, name, RL_ESYNTAX, "constant '%.*s' is not finite", (int)len, name);
            return -1;
        }
        return num_node(p, name, v, rl_iv_point(v));
    }
    for (const rl_expr_func *f = rl_expr_funcs; f->name; f++)
        if (strlen(f->name) == len && memcmp(f->name, name, len) == 0) {
            fail(p, name, RL_ESYNTAX, "function '%s' needs '('", f->name);
            return -1;
        }
    fail(p, name, RL_ESYNTAX, "unknown name '%.*s'", (int)len, name);
    return -1;
}

static int parse_primary(parser *p)
{
    skip_ws(p);
    const char *at = p->s;
    if (isdigit((unsigned char)*at) || *at == '.')
        return parse_number(p);
    if (isalpha((unsigned char)*at) || *at == '_')
        return parse_name(p);
    if (accept(p, '(')) {
        int n = parse_expr(p);
        if (p->err)
            return -1;
        if (!accept(p, ')')) {
            fail(p, p->s, RL_ESYNTAX, "expected ')'");
            return -1;
        }
        return n;
    }
    if (*at == 0)
        fail(p, at, RL_ESYNTAX, "expected an operand, found the end");
    else if (isprint((unsigned char)*at))
        fail(p, at, RL_ESYNTAX, "expected an operand, found '%c'", *at);
    else
        fail(p, at, RL_ESYNTAX, "unexpected byte 0x%02x", (unsigned char)*at);
    return -1;
}

static int parse_power(parser *p)
{
    int base = parse_primary(p);
    skip_ws(p);
    const char *at = p->s;
    if (p->err || !accept(p, '^'))
        return base;
    int ex = parse_unary(p);
    return power_node(p, at, base, ex);
}

static int parse_unary(parser *p)
{
    skip_ws(p);
    if (++p->depth > RL_EXPR_MAXDEPTH) {
        fail(p, p->s, RL_ELIMIT, "nested deeper than %d", RL_EXPR_MAXDEPTH);
        return -1;
    }
    const char *at = p->s;
    int n;
    if (accept(p, '-'))
        n = op_node(p, at, RL_OP_NEG, 0, parse_unary(p), -1);
    else if (accept(p, '+'))
        n = parse_unary(p);
    else
        n = parse_power(p);
    p->depth--;
    return n;
}

static int parse_term(parser *p)
{
    int n = parse_unary(p);
    for (;;) {
        skip_ws(p);
        const char *at = p->s;
        rl_expr_op op;
        if (accept(p, '*'))
            op = RL_OP_MUL;
        else if (accept(p, '/'))
            op = RL_OP_DIV;
        else
            return n;
        n = op_node(p, at, op, 0, n, parse_unary(p));
    }
}

static int parse_expr(parser *p)
{
    int n = parse_term(p);
    for (;;) {
        skip_ws(p);
        const char *at = p->s;
        rl_expr_op op;
        if (accept(p, '+'))
            op = RL_OP_ADD;
        else if (accept(p, '-'))
            op = RL_OP_SUB;
        else
            return n;
        n = op_node(p, at, op, 0, n, parse_term(p));
    }
}

rl_status rl_expr_parse(const char *text, const rl_expr_env *env, rl_expr **out, rl_diag *diag)
{
    *out = NULL;
    if (!text)
        return RL_EINVAL;
    if (env && (env->nvars < 0 || env->nvars > RL_EXPR_MAXVARS)) {
        rl_diag_set(diag, 0, 0, "at most %d variables", RL_EXPR_MAXVARS);
        return RL_EINVAL;
    }
    rl_expr *e = calloc(1, sizeof *e);
    if (!e)
        return RL_ENOMEM;
    e->nvars = env ? env->nvars : 0;
    parser p = {text, text, env, e, 0, 0, diag, RL_OK};
    e->root = parse_expr(&p);
    skip_ws(&p);
    if (!p.err && *p.s)
        fail(&p, p.s, RL_ESYNTAX, "unexpected '%c' after the expression", *p.s);
    if (!p.err)
        p.err = rl_expr_compile(e);
    if (p.err) {
        if (p.err == RL_ELIMIT || p.err == RL_ENOMEM)
            rl_diag_set(diag, 1, 1, "%s", rl_status_str(p.err)); /* kept only if none yet */
        rl_expr_free(e);
        return p.err;
    }
    *out = e;
    return RL_OK;
}

void rl_expr_free(rl_expr *e)
{
    if (!e)
        return;
    free(e->nodes);
    free(e->code);
    free(e->fast);
    free(e);
}

int rl_expr_nvars(const rl_expr *e) { return e->nvars; }

bool rl_expr_is_const(const rl_expr *e, double *value)
{
    const rl_expr_node *r = &e->nodes[e->root];
    if (r->op != RL_OP_NUM)
        return false;
    if (value)
        *value = r->num;
    return true;
}
