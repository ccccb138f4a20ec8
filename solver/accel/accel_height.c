/* accel_height.c: explicit y = f(x, z) as a pyramid of certified
 * [min f, max f] over (x, z) tiles.
 *
 * The box's x and z ranges are cut into 2^D x 2^D leaf tiles; each leaf's
 * range is rl_expr_eval_iv of f over the tile, each parent's the hull of
 * its four children (tighter than evaluating the parent).  A ray walks the
 * tiles its (x, z) footprint crosses, front to back; a tile is skipped when
 * the ray's y over its (widened) t-span, in outward-rounded intervals,
 * misses the tile's range: there y - f(x, z) cannot vanish.  The tiles'
 * edges are one array of doubles, shared by neighbours, so they cover the
 * box without gaps.  An empty range (f undefined on the whole tile) is
 * skipped, as the interval solver drops boxes where h is undefined.
 */
#include "accel_impl.h"

#include <stdlib.h>
#include <string.h>

#define DEPTH 6

typedef struct height {
    accel_hdr h;
    int depth, n;       /* n = 2^depth tiles a side */
    double *xs, *zs;    /* n + 1 edges each, inside the block */
    rl_interval *f;     /* level l at offset (4^l - 1) / 3, index j 2^l + i */
} height;

static size_t level_off(int l) { return (((size_t)1 << (2 * l)) - 1) / 3; }

static void edges(double *e, int n, double lo, double hi)
{
    for (int i = 0; i < n; i++)
        e[i] = lo + (hi - lo) * i / n;
    e[n] = hi;
}

static void fill_pyramid(height *g, const rl_expr *f)
{
    int n = g->n;
    rl_interval *leaf = g->f + level_off(g->depth);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            rl_interval v[2] = {rl_iv(g->xs[i], g->xs[i + 1]), rl_iv(g->zs[j], g->zs[j + 1])};
            int flags = 0;
            rl_interval F = rl_expr_eval_iv_flags(f, v, NULL, &flags);
            /* a pole or domain edge in the tile bounds nothing: all of y */
            leaf[(size_t)j * n + i] = flags ? rl_iv(-INFINITY, INFINITY) : F;
        }
    for (int l = g->depth - 1; l >= 0; l--) {
        int m = 1 << l;
        rl_interval *up = g->f + level_off(l), *dn = g->f + level_off(l + 1);
        for (int j = 0; j < m; j++)
            for (int i = 0; i < m; i++) {
                const rl_interval *c = dn + (size_t)(2 * j) * (2 * m) + 2 * i;
                up[(size_t)j * m + i] = rl_iv_hull(rl_iv_hull(c[0], c[1]), rl_iv_hull(c[2 * m], c[2 * m + 1]));
            }
    }
}

void *accel_height_build(const rl_object *o, rl_accel_info *info)
{
    if (!o->bounds.has_box || !o->func.f)
        return NULL;
    int n = 1 << DEPTH;
    size_t nodes = level_off(DEPTH + 1);
    size_t bytes = sizeof(height) + 2 * (size_t)(n + 1) * sizeof(double) + nodes * sizeof(rl_interval);
    height *g = malloc(bytes);
    if (!g)
        return NULL;
    memset(&g->h, 0, sizeof g->h);
    g->h.type = ACCEL_HEIGHT;
    const double lo[3] = {o->bounds.lo.x, o->bounds.lo.y, o->bounds.lo.z};
    const double hi[3] = {o->bounds.hi.x, o->bounds.hi.y, o->bounds.hi.z};
    memcpy(g->h.lo, lo, sizeof lo);
    memcpy(g->h.hi, hi, sizeof hi);
    g->h.axes[0] = 0, g->h.axes[1] = 2, g->h.dims = 2;
    g->depth = DEPTH, g->n = n;
    g->f = (rl_interval *)(g + 1);
    g->xs = (double *)(g->f + nodes);
    g->zs = g->xs + n + 1;
    edges(g->xs, n, lo[0], hi[0]);
    edges(g->zs, n, lo[2], hi[2]);
    fill_pyramid(g, o->func.f);
    info->type = "height";
    info->bytes = bytes;
    info->cells = (long)n * n;
    info->depth = DEPTH;
    return g;
}

typedef struct tile { double a, b; int i, j; } tile;

static void sort_tiles(tile *t, int n)
{
    for (int k = 1; k < n; k++)
        for (int m = k; m > 0 && t[m].a < t[m - 1].a; m--) {
            tile s = t[m];
            t[m] = t[m - 1];
            t[m - 1] = s;
        }
}

static void visit(const height *g, const ray_ctx *c, int l, const tile *t, span_list *out)
{
    rl_interval F = g->f[level_off(l) + (size_t)t->j * ((size_t)1 << l) + t->i];
    if (rl_iv_is_empty(F))
        return;
    rl_interval Y = ray_coord_iv(c, 1, t->a, t->b);
    if (Y.hi < F.lo || Y.lo > F.hi)
        return;
    if (l == g->depth) {
        span_add(out, t->a, t->b);
        return;
    }
    tile ch[4];
    int k = 0, s = g->depth - l - 1;  /* children's edges: every 2^s-th leaf edge */
    for (int dj = 0; dj < 2; dj++)
        for (int di = 0; di < 2; di++) {
            int ci = 2 * t->i + di, cj = 2 * t->j + dj;
            double lo[3] = {g->xs[ci << s], 0, g->zs[cj << s]};
            double hi[3] = {g->xs[(ci + 1) << s], 0, g->zs[(cj + 1) << s]};
            if (slab_span(c, lo, hi, g->h.axes, 2, &ch[k].a, &ch[k].b)) {
                ch[k].i = ci, ch[k].j = cj;
                k++;
            }
        }
    sort_tiles(ch, k);
    for (int m = 0; m < k; m++)
        visit(g, c, l + 1, &ch[m], out);
}

void accel_height_spans(const void *a, const ray_ctx *c, double a0, double b0, span_list *l)
{
    tile root = {a0, b0, 0, 0};
    visit(a, c, 0, &root, l);
}
