/* expr_impl.h: private to the expression engine (expr_*.c).
 *
 * The parser builds a tree of nodes in one array (children by index, so the
 * tree is freed with one call); constant subtrees are folded as they are
 * built, each folded constant keeping an interval enclosure of its exact
 * value beside the double.  The compiler flattens the tree to postfix code
 * for a small value stack; every evaluator runs the same code with its own
 * number type (double, dual, interval, interval dual), the value loop a
 * copy with its commonest runs fused (rl_expr_fast).
 */
#ifndef RL_EXPR_IMPL_H
#define RL_EXPR_IMPL_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "rl_expr.h"

#define RL_EXPR_MAXDEPTH 64    /* nesting of parentheses, calls, signs, ^ */
#define RL_EXPR_MAXNODES 4096  /* bounds every recursion over the tree */
#define RL_EXPR_STACK 256      /* evaluation stack; depth <= 3 per nesting level */

typedef enum rl_expr_op {
    RL_OP_NUM, RL_OP_VAR,
    RL_OP_NEG,
    RL_OP_ADD, RL_OP_SUB, RL_OP_MUL, RL_OP_DIV,
    RL_OP_POWI,   /* a ^ n, n a constant integer (arg) */
    RL_OP_POW,    /* a ^ b, real power */
    RL_OP_SQRT, RL_OP_EXP, RL_OP_LOG, RL_OP_SIN, RL_OP_COS, RL_OP_TAN,
    RL_OP_ASIN, RL_OP_ACOS, RL_OP_ATAN, RL_OP_ABS,
    RL_OP_ATAN2, RL_OP_MIN, RL_OP_MAX
} rl_expr_op;

typedef struct rl_expr_node {
    rl_expr_op op;
    int arg;            /* variable index, or the integer exponent of POWI */
    int a, b;           /* children, -1 when absent */
    double num;         /* NUM: value */
    rl_interval num_iv; /* NUM: enclosure of the exact value */
} rl_expr_node;

typedef struct rl_expr_ins {
    rl_expr_op op;
    int arity;  /* copied from rl_expr_op_arity so the loops need no call */
    int arg;
    double num;
    rl_interval num_iv;
} rl_expr_ins;

/* The value loop's own code (rl_expr_eval): the postfix code with the
 * commonest runs fused into one instruction each, the same operations in
 * the same order (so the same bits), fewer dispatches.  op is an
 * rl_expr_op or one of these. */
enum {
    RL_FUSE_SQV = 64,  /* VAR k, POWI 2: push x_k * x_k */
    RL_FUSE_MULCV,     /* NUM c, VAR k, MUL: push c * x_k */
    RL_FUSE_MULC,      /* NUM c, MUL: top = top * c */
    RL_FUSE_MULV       /* VAR k, MUL: top = top * x_k */
};

typedef struct rl_expr_fast {
    int op, arity, arg;
    double num;
} rl_expr_fast;

struct rl_expr {
    int nvars;
    rl_expr_node *nodes;
    int nnodes, root;
    rl_expr_ins *code;
    int ncode, stack;  /* instructions; stack slots the code needs */
    rl_expr_fast *fast;
    int nfast;
};

/* One function of the grammar: name in our text, name in POV-Ray SDL. */
typedef struct rl_expr_func {
    const char *name;
    rl_expr_op op;
    int nargs;
    const char *pov;
} rl_expr_func;

extern const rl_expr_func rl_expr_funcs[]; /* terminated by name == NULL */

int rl_expr_op_arity(rl_expr_op op);

/* Apply one operator to numbers (folding) and to intervals. */
double rl_expr_apply(rl_expr_op op, int arg, double a, double b);
rl_interval rl_expr_apply_iv(rl_expr_op op, int arg, rl_interval a, rl_interval b);

/* The RL_IV_* flags (rl_expr.h) one operator raises: r = op(a, b) over
 * the input enclosures a, b (b unused by unary operators). */
int rl_expr_iv_check(rl_expr_op op, rl_interval a, rl_interval b, rl_interval r);

/* a^n in doubles as every point evaluator computes it (the small powers
 * multiplied out, so the value, its partials and its error bound all see
 * the same bits).  Inline: the evaluators' hot loops call it. */
static inline double rl_expr_powi_d(double a, int n)
{
    switch (n) {
    case 0: return 1;
    case 1: return a;
    case 2: return a * a;
    case 3: return a * a * a;
    case -1: return 1 / a;
    case -2: return 1 / (a * a);
    default: return pow(a, n);
    }
}

/* Tree -> code; RL_ELIMIT when the stack would exceed RL_EXPR_STACK. */
rl_status rl_expr_compile(rl_expr *e);

/* sin x and cos x, remembered per thread for the last two arguments
 * (by their bits: the same double, the same answer, for glibc's sincos
 * gives sin's and cos's bits), each computed when first asked for.  Why:
 * the three components of a parametric p(u, v) take sin and cos of the
 * same u and v, Example 1.8 five libm calls for two arguments, a tenth of
 * its render; a surface that asks for one of them once (Example 1.7's
 * cos) pays one compare.  The cache starts empty (have 0). */
typedef struct rl_expr_sc {
    uint64_t bits[2];
    double s[2], c[2];
    int have[2]; /* bit 0: s holds sin, bit 1: c holds cos */
    int next;
} rl_expr_sc;
extern _Thread_local rl_expr_sc rl_expr_sc_cache;

/* The entry of x, made when missing; want: the bits of have it needs. */
static inline int rl_expr_sc_entry(double x, int want)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    rl_expr_sc *k = &rl_expr_sc_cache;
    int i = k->have[0] && k->bits[0] == b ? 0 : k->have[1] && k->bits[1] == b ? 1 : -1;
    if (i < 0) {
        i = k->next;
        k->next = 1 - i;
        k->bits[i] = b;
        k->have[i] = 0;
    }
    int miss = want & ~k->have[i];
    if (miss == 3) {
        k->s[i] = sin(x); /* one sincos call: GCC pairs them */
        k->c[i] = cos(x);
    } else if (miss == 1)
        k->s[i] = sin(x);
    else if (miss == 2)
        k->c[i] = cos(x);
    k->have[i] |= want;
    return i;
}

static inline void rl_expr_sincos(double x, double *s, double *c)
{
    int i = rl_expr_sc_entry(x, 3);
    *s = rl_expr_sc_cache.s[i], *c = rl_expr_sc_cache.c[i];
}

static inline double rl_expr_sin(double x) { return rl_expr_sc_cache.s[rl_expr_sc_entry(x, 1)]; }
static inline double rl_expr_cos(double x) { return rl_expr_sc_cache.c[rl_expr_sc_entry(x, 2)]; }

#endif
