/* expr_ivcheck.c: which interval results cannot vouch for continuity.
 *
 * The interval evaluator clips domains and returns unbounded enclosures at
 * poles; both stay valid inclusions, but a root finder that reads a sign
 * change as a root (intermediate value theorem) needs f continuous and
 * finite on the whole box.  Each operator reports here whether its box held
 * a pole (an infinite bound: 1/x, tan, log at 0, negative powers, or an
 * overflow), left the domain (sqrt, log, pow of a negative part; asin, acos
 * outside [-1, 1]), or crossed a branch cut (atan2 on the negative x axis).
 * An empty result from a non-empty input is a box entirely outside the
 * domain: no root there, and nothing to flag.
 */
#include "expr_impl.h"

#include <math.h>

static bool unbounded(rl_interval r)
{
    return !rl_iv_is_empty(r) && !(isfinite(r.lo) && isfinite(r.hi));
}

static int domain_check(rl_expr_op op, rl_interval a, rl_interval b)
{
    switch (op) {
    case RL_OP_SQRT: case RL_OP_LOG: case RL_OP_POW:
        return !rl_iv_is_empty(a) && a.lo < 0 && a.hi >= 0 ? RL_IV_DOMAIN : 0;
    case RL_OP_ASIN: case RL_OP_ACOS:
        return !rl_iv_is_empty(a) && (a.lo < -1 || a.hi > 1) && a.hi >= -1 && a.lo <= 1 ? RL_IV_DOMAIN : 0;
    case RL_OP_ATAN2:  /* atan2(y, x): a is y, b is x */
        return a.lo <= 0 && a.hi >= 0 && b.lo <= 0 && !rl_iv_is_empty(b) ? RL_IV_JUMP : 0;
    default:
        return 0;
    }
}

int rl_expr_iv_check(rl_expr_op op, rl_interval a, rl_interval b, rl_interval r)
{
    return (unbounded(r) ? RL_IV_UNBOUNDED : 0) | domain_check(op, a, b);
}
