/* Start cells of an implicit receiver (rl_effect_curved.h,
 * rl_fx_icells_make): the object's box split into leaves, each with the
 * enclosures of f and grad f over it.
 *
 * Why this rule: a box where f's enclosure misses 0 holds no surface point,
 * so no image, and is dropped (interval arithmetic only widens, so nothing
 * is lost).  A box that may hold surface is split, along its longest side,
 * while grad f's enclosure is wide against its smallest magnitude there:
 * over a leaf the normal turns by less than about 30 degrees, the bound
 * the parametric rule (curved_starts.c) uses, so the surface in it is close
 * to its tangent plane, whose mirror and refraction systems have one
 * solution, and Newton from the leaf reaches the one it holds.  Breadth
 * first, so a leaf budget that runs out leaves cells of even size.  The rule
 * is a sampling argument, not a proof of completeness. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "curved_impl.h"

#define FRAC 0.5
#define MAX_LEAVES 4096
#define MAX_DEPTH 24
#define QCAP (8 * MAX_LEAVES)   /* cells examined, dropped ones included */

typedef struct icell {
    rl_interval b[3], f, g[3];
    int depth;
} icell;

static bool too_curved(const icell *c)
{
    double gmin2 = 0;
    for (int i = 0; i < 3; i++) {
        double m = c->g[i].lo > 0 ? c->g[i].lo : c->g[i].hi < 0 ? -c->g[i].hi : 0;
        gmin2 += m * m;
    }
    double w = rl_iv_width3(c->g);
    return !(w <= FRAC * sqrt(gmin2));
}

static bool holds_surface(const icell *c)
{
    return !(c->f.lo > 0 || c->f.hi < 0);   /* NaN bounds keep the cell */
}

static void enclose(const rl_fx_isurf *is, icell *c)
{
    is->eval_iv(is->ctx, c->b, &c->f, c->g);
}

/* The two halves of c along its longest side. */
static void split(const rl_fx_isurf *is, const icell *c, icell out[2])
{
    int ax = 0;
    for (int i = 1; i < 3; i++)
        if (rl_iv_width(c->b[i]) > rl_iv_width(c->b[ax]))
            ax = i;
    double m = rl_iv_mid(c->b[ax]);
    for (int k = 0; k < 2; k++) {
        out[k] = *c;
        out[k].depth = c->depth + 1;
        out[k].b[ax] = k == 0 ? rl_iv(c->b[ax].lo, m) : rl_iv(m, c->b[ax].hi);
        enclose(is, &out[k]);
    }
}

static rl_fx_cells *to_cells(const icell *leaf, int n)
{
    rl_fx_cells *c = malloc(sizeof *c);
    if (!c)
        return NULL;
    c->nu = n, c->nv = 1;
    c->p = malloc(sizeof *c->p * (size_t)(n > 0 ? n : 1));
    c->n = malloc(sizeof *c->n * (size_t)(n > 0 ? n : 1));
    if (!c->p || !c->n) {
        rl_fx_cells_free(c);
        return NULL;
    }
    for (int k = 0; k < n; k++) {
        memcpy(c->p[k], leaf[k].b, sizeof c->p[k]);
        memcpy(c->n[k], leaf[k].g, sizeof c->n[k]);
    }
    return c;
}

rl_fx_cells *rl_fx_icells_make(const rl_fx_isurf *is, bool *capped)
{
    if (capped)
        *capped = false;
    if (!is->eval_iv)
        return NULL;
    /* a queue: [head, tail) still to examine, [0, nleaf) kept as leaves in
     * a separate array; each cell is examined once */
    icell *q = malloc(sizeof *q * QCAP), *leaf = malloc(sizeof *leaf * MAX_LEAVES);
    if (!q || !leaf) {
        free(q), free(leaf);
        return NULL;
    }
    int head = 0, tail = 1, nleaf = 0;
    double lo[3] = {is->lo.x, is->lo.y, is->lo.z}, hi[3] = {is->hi.x, is->hi.y, is->hi.z};
    for (int i = 0; i < 3; i++)
        q[0].b[i] = rl_iv(lo[i], hi[i]);
    q[0].depth = 0;
    enclose(is, &q[0]);
    while (head < tail) {
        icell c = q[head++];
        if (!holds_surface(&c))
            continue;
        bool room = nleaf + (tail - head) + 2 <= MAX_LEAVES && tail + 2 <= QCAP;
        if (too_curved(&c) && c.depth < MAX_DEPTH && room) {
            split(is, &c, &q[tail]);
            tail += 2;
            continue;
        }
        if (too_curved(&c) && capped)
            *capped = true;
        leaf[nleaf++] = c;
    }
    rl_fx_cells *cells = to_cells(leaf, nleaf);
    free(q), free(leaf);
    return cells;
}
