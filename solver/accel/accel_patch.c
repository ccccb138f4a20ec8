/* accel_patch.c: parametric p(u, v): the (u, v) patch tree of
 * rl_param_tree.h, built from the object's own expressions, which the
 * interval method reads through rl_param_opts.tree (surf_parametric.c).
 *
 * Why it loses no root.  The tree holds enclosures only: every point
 * p(u, v) of a leaf's patch is in the leaf's box and in the box of every
 * node above it (param_tree.c: eval_iv outward rounded, hulls upward).  A
 * ray is q + V t = p(u, v) at a root, so the root's t is in the ray's span
 * through each of those boxes (param_interval.c: node_span, ends widened
 * past their two roundings, or span_in, outward rounded), and the
 * traversal, which drops a node only
 * when that span is empty, reaches the root's leaf with the root's t in
 * the leaf's span (node_span: the slab ends by the ray's rounded 1 / V,
 * three roundings inside an 8-ulp margin; an end that overflows or turns
 * NaN constrains nothing).  The search starts from the root node's box,
 * the hull of the leaves' boxes: an enclosure of p over the domain like
 * the whole domain's, so the span it leaves holds every root.  The leaves tile the domain (shared cuts, the ends
 * exactly umin, umax, vmin, vmax), so every root of [t0, t1] x domain is
 * in the box [ta, tb] x patch of some leaf.  On that box the method runs
 * the same step as on any of its boxes, with the enclosures the tree
 * holds in place of fresh ones: they are what eval_iv gives over the same
 * (widened) patch, and the Krawczyk operator encloses every solution of
 * the box for any centre inside it, so K inside the box proves one, K
 * disjoint proves none, and anything else is cut and bisected with fresh
 * enclosures as before: decided, or reported unresolved at the resolution
 * floor or when the budget runs out.  The other exclusions on a leaf are
 * enclosures too: its slab (where p is C1 over the widened patch, the mean
 * value theorem puts nrm . p of every point of the patch in s, so a root's
 * t is in the ray's span through the slab, and the leaf's box is tested
 * against that narrower span by node_span as above), and up to four more
 * Krawczyk steps, each on the last K widened within the leaf's widened
 * box E, with the same F' (valid over any part of E) and F at the new
 * centre: every solution of E is in each K, so none in a later box means
 * none in E, and a K whose intersection with the leaf's box X (t >= t0)
 * is empty leaves no solution in X (a shadow ray's own surface, behind
 * t0, is dropped so).  Each step's K is certified by its own rounding
 * bound (param_interval.c, krawczyk_at: the term (I - Y F')(X - c) as a
 * magnitude, every sum grown past its rounding); Y, the approximate
 * inverse, may be anything (the adjugate): it decides how much K
 * contracts, never whether K holds the solutions.  First-hit
 * queries stop at the first certified solution at or after t0 that no
 * waiting node or box can start before (nodes are keyed by their span's
 * start, a lower bound of every t below them); a proven box wholly before
 * t0 holds no first hit and is dropped unpolished; an any-hit query is
 * answered by a box proven to hold one root inside [t0, tmax) x domain, a
 * valid hit wherever in the box the root is.  Nothing is excluded by
 * samples; the only point values (Newton from the box's middle) choose
 * where to prove, and a hit is reported only from a Krawczyk proof.
 */
#include "accel_impl.h"

#include <stdlib.h>

#include "rl_param_tree.h"

/* 4096 leaves: measured on Example 1.8 (docs/benchmarks.md), depth 5 left
 * too many leaves undecided by one Krawczyk step, 7 cost more to build
 * than it saved at 160 x 120. */
#define DEPTH 6

typedef struct patch_accel {
    accel_hdr h;
    rl_param_tree *tree;
} patch_accel;

static void p_eval_iv(void *ctx, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3],
                      rl_interval pv[3])
{
    rl_expr_eval_iv_uv(((const rl_object *)ctx)->param.p, u, v, p, pu, pv);
}

/* p, p_u, p_v over u x v, as p_eval_iv gives them (the same evaluation:
 * the flags do not change the bounds); true when no RL_IV_* flag is
 * raised in any component: p is C1 there. */
static bool p_derivs(void *ctx, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3], rl_interval pv[3])
{
    const rl_object *o = ctx;
    rl_interval x[2] = {u, v}, g[2];
    bool smooth = true;
    for (int i = 0; i < 3; i++) {
        int flags = 0;
        p[i] = rl_expr_eval_iv_flags(o->param.p[i], x, g, &flags);
        pu[i] = g[0], pv[i] = g[1];
        smooth = smooth && !flags && !rl_iv_is_empty(p[i]);
    }
    return smooth;
}

/* The tree's middles, values only: asked for partials it says it has no
 * bound, and the caller takes eval_iv (rl_param_fn.eval_err). */
static bool p_eval_err(void *ctx, double u, double v, double p[3], double err[3], rl_vec3 *pu, rl_vec3 *pv)
{
    return !pu && !pv && rl_expr_eval_err_uv(((const rl_object *)ctx)->param.p, u, v, p, err, NULL, NULL);
}

void *accel_patch_build(const rl_object *o, rl_accel_info *info)
{
    if (o->kind != RL_SURF_PARAMETRIC)
        return NULL;
    const rl_param_geom *g = &o->param;
    rl_param_fn fn = {NULL, p_eval_iv, (void *)o, g->umin, g->umax, g->vmin, g->vmax, g->uperiod, g->vperiod, NULL,
                      p_eval_err};
    size_t head = (sizeof(patch_accel) + 15) & ~(size_t)15, bytes = head + rl_param_tree_bytes(DEPTH);
    patch_accel *a = malloc(bytes);
    if (!a)
        return NULL;
    *a = (patch_accel){0};
    a->tree = rl_param_tree_init((char *)a + head, &fn, p_derivs, DEPTH);
    if (!a->tree) {
        free(a);
        return NULL;
    }
    a->h.type = ACCEL_PATCH;
    *info = (rl_accel_info){.type = "patch", .bytes = bytes, .cells = a->tree->live, .depth = DEPTH};
    return a;
}

const rl_param_tree *accel_patch_tree(const void *a)
{
    return ((const patch_accel *)a)->tree;
}
