/* param_tree.c: the (u, v) patch hierarchy of rl_param_tree.h.
 *
 * Only enclosures go in: a leaf's box is fn->eval_iv over its patch, an
 * inner node's the hull of its children's boxes (the hull of sets that
 * each enclose p over a part encloses p over the union), so every point
 * p(u, v) of a patch is in the box of every node above it.  The leaves'
 * derivative enclosures are taken over the same widened patch that
 * param_interval.c's Krawczyk test uses, so that test reads them as if it
 * had evaluated them itself.  The hull of the children is used alone for
 * inner nodes: it is never looser than the hull's own pieces and saves a
 * third of the evaluations.
 */
#include "rl_param_tree.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "param_impl.h"

static size_t align16(size_t n) { return (n + 15) & ~(size_t)15; }

static size_t nodes_of(int depth) { return (size_t)rl_param_tree_node(depth + 1, 0, 0); }

size_t rl_param_tree_bytes(int depth)
{
    if (depth < 1 || depth > RL_PARAM_TREE_MAX_DEPTH)
        return 0;
    size_t n = (size_t)1 << depth;
    return align16(sizeof(rl_param_tree)) + align16(2 * (n + 1) * sizeof(double)) +
           align16(nodes_of(depth) * sizeof(rl_param_tree_box)) +
           align16(nodes_of(depth - 1) * sizeof(rl_param_tree_quad)) + n * n * sizeof(rl_param_tree_leaf);
}

static void set_box(rl_param_tree_box *b, const rl_interval P[3])
{
    for (int k = 0; k < 3; k++) {
        bool empty = rl_iv_is_empty(P[0]) || rl_iv_is_empty(P[1]) || rl_iv_is_empty(P[2]);
        b->lo[k] = empty ? INFINITY : P[k].lo;
        b->hi[k] = empty ? -INFINITY : P[k].hi;
    }
}

/* The slab of a leaf (rl_param_tree.h) over its patch U x V. */
static void build_slab(rl_param_tree_leaf *L, rl_interval U, rl_interval V)
{
    double m[2][3], n[3];
    for (int k = 0; k < 3; k++)
        m[0][k] = rl_iv_mid(L->pu[k]), m[1][k] = rl_iv_mid(L->pv[k]);
    for (int k = 0; k < 3; k++)
        n[k] = m[0][(k + 1) % 3] * m[1][(k + 2) % 3] - m[0][(k + 2) % 3] * m[1][(k + 1) % 3];
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0) || !isfinite(len))
        return;
    /* n . p_u first, then times (u - cu): the partials are nearly normal
     * to n, and the dot product before the product keeps that */
    rl_interval pc = rl_iv_point(0), nu = rl_iv_point(0), nv = rl_iv_point(0);
    for (int k = 0; k < 3; k++) {
        L->nrm[k] = n[k] / len;
        pc = rl_iv_add(pc, rl_iv_mul_point(L->nrm[k], L->pc[k]));
        nu = rl_iv_add(nu, rl_iv_mul_point(L->nrm[k], L->pu[k]));
        nv = rl_iv_add(nv, rl_iv_mul_point(L->nrm[k], L->pv[k]));
    }
    rl_interval du = rl_iv_sub(U, rl_iv_point(L->cu)), dv = rl_iv_sub(V, rl_iv_point(L->cv));
    rl_interval s = rl_iv_add(pc, rl_iv_add(rl_iv_mul(nu, du), rl_iv_mul(nv, dv)));
    L->s = s;
    L->has_slab = !rl_iv_is_empty(s) && isfinite(s.lo) && isfinite(s.hi);
}

/* The mean value form of p over U x V about the leaf's middle, cut by P
 * (an enclosure over the widened patch): valid where p is C1 there. */
static void mean_value_box(const rl_param_tree_leaf *L, rl_interval U, rl_interval V, const rl_interval P[3],
                           rl_interval B[3])
{
    rl_interval du = rl_iv_sub(U, rl_iv_point(L->cu)), dv = rl_iv_sub(V, rl_iv_point(L->cv));
    for (int k = 0; k < 3; k++)
        B[k] = rl_iv_intersect(P[k], rl_iv_add(L->pc[k], rl_iv_add(rl_iv_mul(L->pu[k], du), rl_iv_mul(L->pv[k], dv))));
}

static void build_leaf(rl_param_tree *t, const rl_param_fn *fn, rl_param_tree_derivs derivs, int i, int j)
{
    rl_interval U = rl_iv(t->eu[i], t->eu[i + 1]), V = rl_iv(t->ev[j], t->ev[j + 1]), P[3], Pw[3];
    rl_param_tree_leaf *L = &t->leaf[i * t->n + j];
    L->u = rl_param_inflate(U);
    L->v = rl_param_inflate(V);
    L->cu = rl_iv_mid(L->u);
    L->cv = rl_iv_mid(L->v);
    /* one evaluation gives the partials and says whether p is C1 there */
    bool smooth = false;
    if (derivs)
        smooth = derivs(fn->ctx, L->u, L->v, Pw, L->pu, L->pv);
    else
        fn->eval_iv(fn->ctx, L->u, L->v, Pw, L->pu, L->pv);
    double pc[3], e[3];
    if (fn->eval_err && fn->eval_err(fn->ctx, L->cu, L->cv, pc, e, NULL, NULL))
        for (int k = 0; k < 3; k++)
            L->pc[k] = rl_iv_around(pc[k], e[k]);
    else
        fn->eval_iv(fn->ctx, rl_iv_point(L->cu), rl_iv_point(L->cv), L->pc, NULL, NULL);
    /* where p is C1, the partials bound p too: no evaluation over U x V */
    if (smooth)
        mean_value_box(L, U, V, Pw, P);
    else
        fn->eval_iv(fn->ctx, U, V, P, NULL, NULL);
    set_box(&t->box[rl_param_tree_node(t->depth, i, j)], P);
    t->live += !rl_iv_is_empty(P[0]) && !rl_iv_is_empty(P[1]) && !rl_iv_is_empty(P[2]);
    if (smooth)
        build_slab(L, U, V);
}

/* Each inner node's children's boxes, axis by axis (rl_param_tree.h). */
static void build_quads(rl_param_tree *t)
{
    for (int l = 0; l < t->depth; l++)
        for (int i = 0; i < (1 << l); i++)
            for (int j = 0; j < (1 << l); j++) {
                rl_param_tree_quad *q = &t->quad[rl_param_tree_node(l, i, j)];
                for (int m = 0; m < 4; m++) {
                    const rl_param_tree_box *c = &t->box[rl_param_tree_node(l + 1, 2 * i + (m >> 1), 2 * j + (m & 1))];
                    bool empty = !(c->lo[0] <= c->hi[0]);
                    for (int k = 0; k < 3; k++) {
                        q->lo[k][m] = empty ? RL_PARAM_TREE_NONE : c->lo[k];
                        q->hi[k][m] = empty ? -RL_PARAM_TREE_NONE : c->hi[k];
                    }
                }
            }
}

/* Inner nodes bottom up: each the hull of its four children. */
static void build_inner(rl_param_tree *t)
{
    for (int l = t->depth - 1; l >= 0; l--)
        for (int i = 0; i < (1 << l); i++)
            for (int j = 0; j < (1 << l); j++) {
                rl_param_tree_box *b = &t->box[rl_param_tree_node(l, i, j)];
                for (int k = 0; k < 3; k++)
                    b->lo[k] = INFINITY, b->hi[k] = -INFINITY;
                for (int m = 0; m < 4; m++) {
                    const rl_param_tree_box *c = &t->box[rl_param_tree_node(l + 1, 2 * i + (m >> 1), 2 * j + (m & 1))];
                    if (!(c->lo[0] <= c->hi[0]))
                        continue;
                    for (int k = 0; k < 3; k++)
                        b->lo[k] = fmin(b->lo[k], c->lo[k]), b->hi[k] = fmax(b->hi[k], c->hi[k]);
                }
            }
}

static void cuts(double *e, int n, double lo, double hi)
{
    for (int i = 0; i <= n; i++)
        e[i] = i == n ? hi : lo + (hi - lo) * ((double)i / n);
}

rl_param_tree *rl_param_tree_init(void *mem, const rl_param_fn *fn, rl_param_tree_derivs derivs, int depth)
{
    size_t bytes = rl_param_tree_bytes(depth);
    if (!bytes || !fn->eval_iv || !(isfinite(fn->umin) && isfinite(fn->umax) && isfinite(fn->vmin) &&
                                    isfinite(fn->vmax) && fn->umin <= fn->umax && fn->vmin <= fn->vmax))
        return NULL;
    memset(mem, 0, bytes);
    char *m = mem;
    rl_param_tree *t = (rl_param_tree *)m;
    int n = 1 << depth;
    t->depth = depth, t->n = n;
    t->umin = fn->umin, t->umax = fn->umax, t->vmin = fn->vmin, t->vmax = fn->vmax;
    m += align16(sizeof *t);
    t->eu = (double *)m;
    t->ev = t->eu + n + 1;
    m += align16(2 * (size_t)(n + 1) * sizeof(double));
    t->box = (rl_param_tree_box *)m;
    m += align16(nodes_of(depth) * sizeof(rl_param_tree_box));
    t->quad = (rl_param_tree_quad *)m;
    m += align16(nodes_of(depth - 1) * sizeof(rl_param_tree_quad));
    t->leaf = (rl_param_tree_leaf *)m;
    cuts(t->eu, n, fn->umin, fn->umax);
    cuts(t->ev, n, fn->vmin, fn->vmax);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            build_leaf(t, fn, derivs, i, j);
    build_inner(t);
    build_quads(t);
    fn->eval_iv(fn->ctx, rl_iv(fn->umin, fn->umax), rl_iv(fn->vmin, fn->vmax), t->whole, NULL, NULL);
    for (int k = 0; k < 3; k++)
        t->size = fmax(t->size, rl_iv_width(t->whole[k]));
    return t;
}
