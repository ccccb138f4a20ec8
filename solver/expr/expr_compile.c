/* expr_compile.c: tree -> postfix code for a value stack.
 *
 * Postfix keeps every evaluator a single loop over a flat array with no
 * recursion and no allocation; the stack depth is computed here once, so the
 * evaluators can use a fixed array of RL_EXPR_STACK slots.
 */
#include "expr_impl.h"

#include <stdlib.h>

int rl_expr_op_arity(rl_expr_op op)
{
    switch (op) {
    case RL_OP_NUM: case RL_OP_VAR:
        return 0;
    case RL_OP_ADD: case RL_OP_SUB: case RL_OP_MUL: case RL_OP_DIV:
    case RL_OP_POW: case RL_OP_ATAN2: case RL_OP_MIN: case RL_OP_MAX:
        return 2;
    default:
        return 1;
    }
}

/* Emits node i; returns the stack slots its evaluation needs. */
static int emit(rl_expr *e, int i)
{
    const rl_expr_node *n = &e->nodes[i];
    int depth = 1;
    int arity = rl_expr_op_arity(n->op);
    if (arity >= 1)
        depth = emit(e, n->a);
    if (arity == 2) {
        int db = emit(e, n->b) + 1;
        depth = db > depth ? db : depth;
    }
    rl_expr_ins ins = {n->op, arity, n->arg, n->num, n->num_iv};
    e->code[e->ncode++] = ins;
    return depth;
}

/* code -> fast (expr_impl.h): each fused run applies the operations the
 * run would, to the same operands in the same order. */
static void fuse(rl_expr *e)
{
    const rl_expr_ins *c = e->code;
    int n = e->ncode, k = 0;
    for (int i = 0; i < n; i++) {
        rl_expr_fast f = {(int)c[i].op, c[i].arity, c[i].arg, c[i].num};
        if (c[i].op == RL_OP_VAR && i + 1 < n && c[i + 1].op == RL_OP_POWI && c[i + 1].arg == 2) {
            f.op = RL_FUSE_SQV, f.arity = 0, i += 1;
        } else if (c[i].op == RL_OP_NUM && i + 2 < n && c[i + 1].op == RL_OP_VAR && c[i + 2].op == RL_OP_MUL) {
            f.op = RL_FUSE_MULCV, f.arity = 0, f.arg = c[i + 1].arg, i += 2;
        } else if (c[i].op == RL_OP_NUM && i + 1 < n && c[i + 1].op == RL_OP_MUL) {
            f.op = RL_FUSE_MULC, f.arity = 1, i += 1;
        } else if (c[i].op == RL_OP_VAR && i + 1 < n && c[i + 1].op == RL_OP_MUL) {
            f.op = RL_FUSE_MULV, f.arity = 1, i += 1;
        }
        e->fast[k++] = f;
    }
    e->nfast = k;
}

rl_status rl_expr_compile(rl_expr *e)
{
    free(e->code);
    free(e->fast);
    e->ncode = e->nfast = 0;
    e->code = malloc((size_t)e->nnodes * sizeof *e->code);
    e->fast = malloc((size_t)e->nnodes * sizeof *e->fast);
    if (!e->code || !e->fast)
        return RL_ENOMEM;
    e->stack = emit(e, e->root);
    fuse(e);
    return e->stack > RL_EXPR_STACK ? RL_ELIMIT : RL_OK;
}
