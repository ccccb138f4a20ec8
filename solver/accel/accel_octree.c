/* accel_octree.c: implicit f(x, y, z) = 0 as an octree of cells over the
 * object's box, a cell dead when 0 is not in F(cell) (rl_expr_eval_iv:
 * certified, so no point of a dead cell is on the surface) or when F is
 * empty there (f undefined: the interval solver drops such boxes too).
 *
 * Cells split while they are live, down to depth D; a node whose eight
 * children are all dead is dead.  A ray walks the live cells its line
 * crosses, front to back, and keeps their widened t-spans.  Cell edges are
 * the leaf grid's doubles, shared by neighbours: no gaps.
 */
#include "accel_impl.h"

#include <stdlib.h>
#include <string.h>

#define DEPTH 5

typedef struct onode {
    int child;          /* index of the first of 8 children; 0: a leaf */
    int live;
} onode;

typedef struct octree {
    accel_hdr h;
    int depth, n, nnodes;
    double *e[3];       /* n + 1 leaf-grid edges per axis, inside the block */
    onode *nodes;       /* nodes[0] is the root */
} octree;

typedef struct builder {
    const rl_expr *f;
    double *e[3];
    int depth;
    onode *nodes;
    int n, cap;
    long live_leaves;
} builder;

static int grow(builder *b)
{
    if (b->n + 8 > b->cap) {
        int cap = b->cap ? 2 * b->cap : 512;
        onode *p = realloc(b->nodes, (size_t)cap * sizeof *p);
        if (!p)
            return -1;
        b->nodes = p;
        b->cap = cap;
    }
    int k = b->n;
    b->n += 8;
    return k;
}

/* Node k at level l covering leaf cells ijk << (depth - l): live or not. */
static bool build_node(builder *b, int k, int l, const int *ijk)
{
    int s = b->depth - l;
    rl_interval v[3];
    for (int d = 0; d < 3; d++)
        v[d] = rl_iv(b->e[d][ijk[d] << s], b->e[d][(ijk[d] + 1) << s]);
    int flags = 0;
    rl_interval F = rl_expr_eval_iv_flags(b->f, v, NULL, &flags);
    b->nodes[k].child = 0;
    /* a pole or a domain edge in the cell (RL_IV_* flags): the enclosure
     * proves nothing, the cell stays for the solver to decide or report */
    b->nodes[k].live = flags || (!rl_iv_is_empty(F) && rl_iv_contains(F, 0));
    if (!b->nodes[k].live || l == b->depth) {
        b->live_leaves += b->nodes[k].live;
        return b->nodes[k].live;
    }
    int c = grow(b);
    if (c < 0)
        return true;  /* out of memory: a live leaf is always safe */
    b->nodes[k].child = c;
    bool any = false;
    for (int m = 0; m < 8; m++) {
        int sub[3] = {2 * ijk[0] + (m & 1), 2 * ijk[1] + ((m >> 1) & 1), 2 * ijk[2] + (m >> 2)};
        any |= build_node(b, c + m, l + 1, sub);
    }
    b->nodes[k].live = any;
    return any;
}

void *accel_octree_build(const rl_object *o, rl_accel_info *info)
{
    if (!o->bounds.has_box || !o->func.f)
        return NULL;
    int n = 1 << DEPTH;
    const double lo[3] = {o->bounds.lo.x, o->bounds.lo.y, o->bounds.lo.z};
    const double hi[3] = {o->bounds.hi.x, o->bounds.hi.y, o->bounds.hi.z};
    double *grid = malloc(3 * (size_t)(n + 1) * sizeof *grid);
    builder b = {o->func.f, {grid, grid + n + 1, grid + 2 * (n + 1)}, DEPTH, NULL, 0, 0, 0};
    if (!grid || grow(&b) < 0) {
        free(grid);
        return NULL;
    }
    b.n = 1;  /* the root alone: children follow it */
    for (int d = 0; d < 3; d++) {
        for (int i = 0; i < n; i++)
            b.e[d][i] = lo[d] + (hi[d] - lo[d]) * i / n;
        b.e[d][n] = hi[d];
    }
    build_node(&b, 0, 0, (const int[3]){0, 0, 0});
    size_t bytes = sizeof(octree) + 3 * (size_t)(n + 1) * sizeof(double) + (size_t)b.n * sizeof(onode);
    octree *t = malloc(bytes);
    if (t) {
        memset(&t->h, 0, sizeof t->h);
        t->h.type = ACCEL_OCTREE;
        memcpy(t->h.lo, lo, sizeof lo);
        memcpy(t->h.hi, hi, sizeof hi);
        t->h.axes[0] = 0, t->h.axes[1] = 1, t->h.axes[2] = 2, t->h.dims = 3;
        t->depth = DEPTH, t->n = n, t->nnodes = b.n;
        t->e[0] = (double *)(t + 1), t->e[1] = t->e[0] + n + 1, t->e[2] = t->e[1] + n + 1;
        memcpy(t->e[0], grid, 3 * (size_t)(n + 1) * sizeof(double));
        t->nodes = (onode *)(t->e[0] + 3 * (n + 1));
        memcpy(t->nodes, b.nodes, (size_t)b.n * sizeof(onode));
        info->type = "octree";
        info->bytes = bytes;
        info->cells = b.live_leaves;
        info->depth = DEPTH;
    }
    free(grid);
    free(b.nodes);
    return t;
}

typedef struct cell { double a, b; int k, ijk[3]; } cell;

static void visit(const octree *t, const ray_ctx *c, int l, const cell *x, span_list *out)
{
    const onode *nd = &t->nodes[x->k];
    if (!nd->live)
        return;
    if (!nd->child) {
        span_add(out, x->a, x->b);
        return;
    }
    cell ch[8];
    int n = 0, s = t->depth - l - 1;
    for (int m = 0; m < 8; m++) {
        cell *y = &ch[n];
        y->ijk[0] = 2 * x->ijk[0] + (m & 1), y->ijk[1] = 2 * x->ijk[1] + ((m >> 1) & 1);
        y->ijk[2] = 2 * x->ijk[2] + (m >> 2);
        y->k = nd->child + m;
        if (!t->nodes[y->k].live)
            continue;
        double lo[3], hi[3];
        for (int d = 0; d < 3; d++)
            lo[d] = t->e[d][y->ijk[d] << s], hi[d] = t->e[d][(y->ijk[d] + 1) << s];
        if (slab_span(c, lo, hi, t->h.axes, 3, &y->a, &y->b))
            n++;
    }
    for (int k = 1; k < n; k++)  /* front to back */
        for (int m = k; m > 0 && ch[m].a < ch[m - 1].a; m--) {
            cell sw = ch[m];
            ch[m] = ch[m - 1];
            ch[m - 1] = sw;
        }
    for (int m = 0; m < n; m++)
        visit(t, c, l + 1, &ch[m], out);
}

void accel_octree_spans(const void *a, const ray_ctx *c, double a0, double b0, span_list *l)
{
    cell root = {a0, b0, 0, {0, 0, 0}};
    visit(a, c, 0, &root, l);
}
