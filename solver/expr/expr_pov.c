/* expr_pov.c: print a tree in POV-Ray 3.7 function syntax.
 *
 * POV-Ray's function parser has + - * / and calls but no power operator, so
 * powers print as pow(); its `log` is log10 and `ln` the natural log (names
 * from rl_expr_funcs).  Every binary operation is parenthesized and negative
 * numbers are wrapped, so the text never depends on POV-Ray's precedence.
 * Only the tree is printed, never the user's text: what reaches SDL is
 * numbers, the caller's variable names, operators and known function names.
 */
#include "expr_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

typedef struct out { char *buf; size_t n, len; } out;

/* snprintf semantics: writes what fits, always terminated, counts it all. */
static void put(out *o, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = o->len < o->n ? vsnprintf(o->buf + o->len, o->n - o->len, fmt, ap)
                          : vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (k > 0)
        o->len += (size_t)k;
}

static const char *func_name(rl_expr_op op)
{
    for (const rl_expr_func *f = rl_expr_funcs; f->name; f++)
        if (f->op == op)
            return f->pov;
    return "?";
}

static void print(out *o, const rl_expr *e, int i, const char *const *names)
{
    const rl_expr_node *n = &e->nodes[i];
    const char *sym = NULL;
    switch (n->op) {
    case RL_OP_NUM:
        put(o, n->num < 0 || (n->num == 0 && signbit(n->num)) ? "(%.17g)" : "%.17g", n->num);
        return;
    case RL_OP_VAR:
        put(o, "%s", names[n->arg]);
        return;
    case RL_OP_NEG:
        put(o, "(-");
        print(o, e, n->a, names);
        put(o, ")");
        return;
    case RL_OP_POWI:
        put(o, "pow(");
        print(o, e, n->a, names);
        put(o, ", %d)", n->arg);
        return;
    case RL_OP_ADD: sym = " + "; break;
    case RL_OP_SUB: sym = " - "; break;
    case RL_OP_MUL: sym = " * "; break;
    case RL_OP_DIV: sym = " / "; break;
    default: break;
    }
    if (sym) {
        put(o, "(");
        print(o, e, n->a, names);
        put(o, "%s", sym);
        print(o, e, n->b, names);
        put(o, ")");
        return;
    }
    put(o, "%s(", func_name(n->op));
    print(o, e, n->a, names);
    if (rl_expr_op_arity(n->op) == 2) {
        put(o, ", ");
        print(o, e, n->b, names);
    }
    put(o, ")");
}

size_t rl_expr_print_pov(const rl_expr *e, const char *const *names, char *buf, size_t n)
{
    out o = {buf, n, 0};
    if (n)
        buf[0] = 0;
    print(&o, e, e->root, names);
    return o.len;
}
