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

rl_status rl_expr_compile(rl_expr *e)
{
    free(e->code);
    e->ncode = 0;
    e->code = malloc((size_t)e->nnodes * sizeof *e->code);
    if (!e->code)
        return RL_ENOMEM;
    e->stack = emit(e, e->root);
    return e->stack > RL_EXPR_STACK ? RL_ELIMIT : RL_OK;
}
