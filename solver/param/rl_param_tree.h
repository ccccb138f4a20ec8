/* rl_param_tree.h: a hierarchy of (u, v) patches of a parametric surface
 * p(u, v), built once, read by the interval method (rl_param.h, opts->tree)
 * so that a ray starts from the patches its line meets instead of from the
 * whole (t, u, v) box.
 *
 * Contract.
 *   rl_param_tree_bytes(depth)   bytes rl_param_tree_init needs for a tree of
 *       that depth (1..RL_PARAM_TREE_MAX_DEPTH); 0 otherwise.
 *   rl_param_tree_init(mem, fn, derivs, depth)   builds the tree of fn in
 *       mem (that many bytes, aligned as malloc aligns) and returns it, or
 *       NULL when the domain is not finite or fn has no eval_iv.  Nothing
 *       points outside mem: the block is freed as one.  derivs(ctx, u, v,
 *       p, pu, pv) (may be NULL: fn->eval_iv, never smooth) puts in p, pu,
 *       pv what fn->eval_iv would over the box u x v, and says whether p is
 *       defined and continuously differentiable there (no pole, domain edge
 *       or jump), where the mean value theorem bounds p by its partials:
 *       one evaluation for both, a third of the build.
 *   The tree is a complete quadtree over fn's domain, cut at the doubles
 *   eu[0..n], ev[0..n] (n = 2^depth, eu[0] = umin, eu[n] = umax exactly),
 *   shared by neighbours, so the leaves tile the domain with no gap.
 *   Level l holds 4^l nodes, node (i, j) at box[rl_param_tree_node(l, i, j)];
 *   its patch is the union of the leaves (i << (depth - l) ...).
 *   box: encloses p over the patch, certified: a leaf's, where derivs says
 *       p is C1 over the widened patch, the mean value form pc + pu (u -
 *       cu) + pv (v - cv) over the patch cut by derivs' p over the widened
 *       one, else fn->eval_iv over the patch (outward rounded); an inner
 *       node's the hull of its children's; lo > hi when p is nowhere
 *       defined there (eval_iv empty).
 *   leaf[i * n + j]: over the leaf's patch widened by rl_param_inflate
 *       (u x v), the enclosures of p_u and p_v, and of p at the middle
 *       (cu, cv) of that widened patch (fn->eval_err where it gives a
 *       bound, else fn->eval_iv): all that a Krawczyk test of a box
 *       [ta, tb] x u x v needs, for every ray, without evaluating p.
 *       Where derivs says p is C1 over the widened patch, also a slab: a unit
 *       vector nrm (the normal at the middle, rounded: any vector would do)
 *       and an interval s holding nrm . p(u, v) over the (unwidened)
 *       patch, by the mean value form nrm . p(c) + (nrm . p_u)(u - cu) +
 *       (nrm . p_v)(v - cv) in interval arithmetic: a thin slab about the
 *       tangent plane that a ray must cross to meet the patch.
 *   whole: fn->eval_iv over the whole domain (what the method would compute
 *       per ray to close its span), size its largest width.
 *   quad[rl_param_tree_node(l, i, j)], l < depth: the boxes of node (l, i,
 *       j)'s four children (child m: (2 i + (m >> 1), 2 j + (m & 1))), the
 *       same doubles as box, laid out axis by axis for the traversal's
 *       four-at-once test; an empty child as lo = RL_PARAM_TREE_NONE, hi =
 *       -RL_PARAM_TREE_NONE on every axis, a box no ray meets whose slab
 *       ends stay finite (1 / |V| <= 1e20 on that path: 1e300 at most).
 * A tree is never written after init: threads read it without locks.  It
 * describes the fn it was built from only: domain recorded, checked by the
 * reader.
 */
#ifndef RL_PARAM_TREE_H
#define RL_PARAM_TREE_H

#include <stddef.h>

#include "rl_param.h"

#define RL_PARAM_TREE_MAX_DEPTH 9
#define RL_PARAM_TREE_NONE 1e280

typedef struct rl_param_tree_box {
    double lo[3], hi[3];
} rl_param_tree_box;

typedef struct rl_param_tree_quad {
    double lo[3][4], hi[3][4];
} rl_param_tree_quad;

typedef struct rl_param_tree_leaf {
    rl_interval u, v;          /* the patch, widened */
    double cu, cv;             /* their middles */
    rl_interval pu[3], pv[3];  /* p_u, p_v over u x v */
    rl_interval pc[3];         /* p at (cu, cv) */
    double nrm[3];             /* the slab, when has_slab */
    rl_interval s;
    bool has_slab;
} rl_param_tree_leaf;

typedef struct rl_param_tree {
    int depth, n;              /* n = 2^depth leaves a side */
    double umin, umax, vmin, vmax;
    double *eu, *ev;           /* n + 1 cuts each */
    rl_param_tree_box *box;    /* all levels, the root first */
    rl_param_tree_leaf *leaf;  /* n * n, row i: u */
    rl_param_tree_quad *quad;  /* inner nodes' children, by the node's index */
    rl_interval whole[3];
    double size;
    long live;                 /* leaves with a box */
} rl_param_tree;

static inline int rl_param_tree_node(int l, int i, int j)
{
    return (((1 << (2 * l)) - 1) / 3) + (i << l) + j;
}

size_t rl_param_tree_bytes(int depth);
typedef bool (*rl_param_tree_derivs)(void *ctx, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3],
                                     rl_interval pv[3]);

rl_param_tree *rl_param_tree_init(void *mem, const rl_param_fn *fn, rl_param_tree_derivs derivs, int depth);

#endif
