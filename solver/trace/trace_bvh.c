/* trace_bvh.c: the object hierarchy of the scene queries (contract in
 * trace_bvh.h).  A scene of a thousand spheres asked every object's box on
 * every ray: the slab tests alone were most of a primary ray's cost.  The
 * tree is over the same widened boxes the plain loop tests (trace_box.c),
 * split at the median of the centres along the widest axis, at most
 * LEAF objects a leaf: a few slab tests a ray instead of one per object.
 *
 * Why the answer is the loop's, bit for bit.  The loop keeps, over the
 * objects its box test lets through, the least t of each one's first valid
 * root, the first object of equal t.  Its box test (with tmax the best t so
 * far) only skips objects without a valid root in [tmin, tmax], so the
 * minimiser (least t, then least index) is never skipped, in whatever order
 * the objects come: here they come nearest box first, with ties of t
 * broken by index, and the same test decides each.  A node's box is the
 * union of its children's (fmin / fmax: exact), so its slab span contains
 * theirs (the slab arithmetic is monotone in the planes); passing a node by
 * needs its span beyond [tmin, tmax] by 4e-9 (|t0| + |t1|), which is more
 * than any child's own margin 1e-9 (|t0'| + |t1'|) (|t'| <= max |t|): every
 * object under it would have been skipped.  A NaN or infinite margin never
 * passes a node by. */
#include "trace_bvh.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rl_geom.h"
#include "surface_impl.h"
#include "trace_box.h"
#include "trace_impl.h"

#define LEAF 4
#define STACK 64 /* the tree's depth is log2(n / LEAF) + 1 (median splits) */

typedef struct bvh_node {
    rl_vec3 lo, hi;
    int first, count; /* count > 0: a leaf, idx[first ..]; else children first, first + 1 */
} bvh_node;

/* One allocation (the scene frees it with free()): the nodes, the boxed
 * objects' indices in leaf order, then the objects without a box. */
struct rl_trace_bvh {
    int nnodes, nfree;
    bvh_node *nodes;
    int *idx, *free_objs;
};

typedef struct item {
    rl_vec3 lo, hi;
    double key;
    int k;
} item;

static int cmp_item(const void *a, const void *b)
{
    const item *x = a, *y = b;
    if (x->key != y->key)
        return x->key < y->key ? -1 : 1;
    return (x->k > y->k) - (x->k < y->k); /* qsort is not stable: the same tree every build */
}

static double axis_of(rl_vec3 v, int a)
{
    return a == 0 ? v.x : a == 1 ? v.y : v.z;
}

static void build_node(rl_trace_bvh *b, item *it, int n, int node, int *used, int *out)
{
    bvh_node *nd = &b->nodes[node];
    nd->lo = it[0].lo, nd->hi = it[0].hi;
    rl_vec3 clo = rl_v3_scale(rl_v3_add(it[0].lo, it[0].hi), 0.5), chi = clo;
    for (int i = 1; i < n; i++) {
        nd->lo = rl_v3(fmin(nd->lo.x, it[i].lo.x), fmin(nd->lo.y, it[i].lo.y), fmin(nd->lo.z, it[i].lo.z));
        nd->hi = rl_v3(fmax(nd->hi.x, it[i].hi.x), fmax(nd->hi.y, it[i].hi.y), fmax(nd->hi.z, it[i].hi.z));
        rl_vec3 c = rl_v3_scale(rl_v3_add(it[i].lo, it[i].hi), 0.5);
        clo = rl_v3(fmin(clo.x, c.x), fmin(clo.y, c.y), fmin(clo.z, c.z));
        chi = rl_v3(fmax(chi.x, c.x), fmax(chi.y, c.y), fmax(chi.z, c.z));
    }
    if (n <= LEAF) {
        nd->first = *out, nd->count = n;
        for (int i = 0; i < n; i++)
            b->idx[(*out)++] = it[i].k;
        return;
    }
    rl_vec3 ext = rl_v3_sub(chi, clo);
    int a = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
    for (int i = 0; i < n; i++)
        it[i].key = axis_of(it[i].lo, a) + axis_of(it[i].hi, a);
    qsort(it, (size_t)n, sizeof *it, cmp_item);
    int c = *used;
    *used += 2;
    nd->first = c, nd->count = 0;
    build_node(b, it, n / 2, c, used, out);
    build_node(b, it + n / 2, n - n / 2, c + 1, used, out);
}

/* The tree of s, or NULL (too few boxed objects, no memory). */
static rl_trace_bvh *build(const rl_scene *s)
{
    int n = s->nobjects, nb = 0;
    item *it = malloc((size_t)n * sizeof *it);
    if (!it)
        return NULL;
    for (int k = 0; k < n; k++)
        if (rl_trace_skip_box(&s->objects[k], &it[nb].lo, &it[nb].hi))
            it[nb++].k = k;
    rl_trace_bvh *b = NULL;
    size_t nodes = (size_t)(2 * nb - 1 > 0 ? 2 * nb - 1 : 1);
    if (nb > RL_TRACE_BVH_MIN)
        b = malloc(sizeof *b + nodes * sizeof(bvh_node) + (size_t)n * sizeof(int));
    if (b) {
        b->nodes = (bvh_node *)(b + 1);
        b->idx = (int *)(b->nodes + nodes);
        b->free_objs = b->idx + nb;
        b->nfree = 0;
        for (int k = 0, j = 0; k < n; k++) {
            if (j < nb && it[j].k == k)
                j++;
            else
                b->free_objs[b->nfree++] = k;
        }
        int used = 1, out = 0;
        build_node(b, it, nb, 0, &used, &out);
        b->nnodes = used;
    }
    free(it);
    return b;
}

const rl_trace_bvh *rl_trace_bvh_of(const rl_scene *s, const rl_trace_opts *opts)
{
    int acc = opts && opts->solve.accel ? opts->solve.accel : s->defaults.accel;
    if (acc < 0 || s->nobjects <= RL_TRACE_BVH_MIN)
        return NULL;
    rl_scene *w = (rl_scene *)s; /* a cache of the model, as the objects' boxes are */
    int st;
#pragma omp atomic read seq_cst
    st = w->trace_bvh.state;
    if (st == RL_TRACE_BOX_UNKNOWN) {
#pragma omp critical(rl_trace_bvh)
        {
            if (w->trace_bvh.state == RL_TRACE_BOX_UNKNOWN) {
                w->trace_bvh.tree = build(s);
                int now = w->trace_bvh.tree ? RL_TRACE_BOX_SOME : RL_TRACE_BOX_NONE;
#pragma omp atomic write seq_cst
                w->trace_bvh.state = now; /* readers see the tree before the state */
                (void)now;
            }
            st = w->trace_bvh.state;
        }
    }
    return st == RL_TRACE_BOX_SOME ? w->trace_bvh.tree : NULL;
}

bool rl_scene_bvh_on(const rl_scene *s, const rl_trace_opts *opts)
{
    return rl_trace_bvh_of(s, opts) != NULL;
}

/* Whether a line may meet an object under nd in [tmin, tmax]; *enter its
 * entry less the margin (the order of visit, and the cut-off later). */
static bool node_meets(const bvh_node *nd, rl_ray r, double tmin, double tmax, double *enter)
{
    double a, b;
    if (!rl_bounds_box_span(nd->lo, nd->hi, r, &a, &b))
        return false;
    double x = 4e-9 * (fabs(a) + fabs(b)) + 1e-299;
    *enter = a - x;
    return !(b + x < tmin || *enter > tmax);
}

typedef struct walk {
    const rl_scene *s;
    const rl_trace_bvh *b;
    rl_ray r;
    const rl_trace_opts *opts;
    double tmin;
    rl_trace_stats *st;
    /* first hit */
    const unsigned char *set;
    rl_hit *hit;
    bool found, unresolved;
} walk;

/* One object, as the plain loop asks it, and the tie rule of its order. */
static void first_object(walk *w, int k)
{
    if ((w->set && !w->set[k]) || rl_trace_box_skip(&w->s->objects[k], w->r, w->tmin, w->found ? w->hit->t : INFINITY))
        return;
    rl_hit buf[RL_MAX_HITS];
    int n = rl_object_line_hits(w->s, k, w->r, w->opts, buf, RL_MAX_HITS, w->st);
    for (int i = 0; i < n; i++) {
        if (buf[i].flags & RL_HIT_UNRESOLVED)
            w->unresolved = true;
        if (!rl_hit_valid(&buf[i]))
            continue;
        if (!w->found || buf[i].t < w->hit->t || (buf[i].t == w->hit->t && k < w->hit->obj)) {
            *w->hit = buf[i];
            w->found = true;
        }
        break; /* sorted: the first valid root is this object's hit */
    }
}

typedef struct entry {
    int node;
    double enter;
} entry;

/* Push the children of nd that the line may meet by tmax, the nearer last
 * (popped first). */
static int push_children(const walk *w, const bvh_node *nd, double tmax, entry *stack, int sp)
{
    double e0 = 0, e1 = 0;
    bool h0 = node_meets(&w->b->nodes[nd->first], w->r, w->tmin, tmax, &e0);
    bool h1 = node_meets(&w->b->nodes[nd->first + 1], w->r, w->tmin, tmax, &e1);
    assert(sp + 2 <= STACK);
    if (h0 && h1 && e1 < e0) {
        stack[sp++] = (entry){nd->first, e0};
        stack[sp++] = (entry){nd->first + 1, e1};
        return sp;
    }
    if (h1)
        stack[sp++] = (entry){nd->first + 1, e1};
    if (h0)
        stack[sp++] = (entry){nd->first, e0};
    return sp;
}

bool rl_trace_bvh_first(const rl_scene *s, const rl_trace_bvh *b, rl_ray r, const rl_trace_opts *opts,
                        const unsigned char *set, rl_hit *hit, bool *unresolved, rl_trace_stats *st)
{
    walk w = {s, b, r, opts, opts ? opts->tmin : 0, st, set, hit, false, false};
    /* the unboxed first: a ground plane's hit cuts off what lies beyond it */
    for (int i = 0; i < b->nfree; i++)
        first_object(&w, b->free_objs[i]);
    entry stack[STACK];
    int sp = 0;
    double e;
    if (node_meets(&b->nodes[0], r, w.tmin, w.found ? hit->t : INFINITY, &e))
        stack[sp++] = (entry){0, e};
    while (sp > 0) {
        entry x = stack[--sp];
        if (w.found && x.enter > hit->t)
            continue; /* entered past the best hit found since it was pushed */
        const bvh_node *nd = &b->nodes[x.node];
        if (nd->count == 0) {
            sp = push_children(&w, nd, w.found ? hit->t : INFINITY, stack, sp);
            continue;
        }
        for (int i = 0; i < nd->count; i++)
            first_object(&w, b->idx[nd->first + i]);
    }
    *unresolved = w.unresolved;
    return w.found;
}

/* One object as rl_scene_any_hit's loop asks it. */
static bool any_object(const walk *w, int k, double tmax)
{
    const rl_object *o = &w->s->objects[k];
    if (rl_trace_box_skip(o, w->r, w->tmin, tmax) || rl_trace_behind(rl_surface_type_of(o->kind), o, w->r, w->tmin))
        return false;
    rl_hit buf[RL_MAX_HITS];
    int n = rl_object_line_hits(w->s, k, w->r, w->opts, buf, RL_MAX_HITS, w->st);
    for (int i = 0; i < n; i++)
        if (rl_hit_valid(&buf[i]))
            return buf[i].t < tmax; /* sorted: this object's first hit */
    return false;
}

bool rl_trace_bvh_any(const rl_scene *s, const rl_trace_bvh *b, rl_ray r, const rl_trace_opts *q, double tmax,
                      rl_trace_stats *st)
{
    walk w = {s, b, r, q, q->tmin, st, NULL, NULL, false, false};
    for (int i = 0; i < b->nfree; i++)
        if (any_object(&w, b->free_objs[i], tmax))
            return true;
    entry stack[STACK];
    int sp = 0;
    double e;
    if (node_meets(&b->nodes[0], r, w.tmin, tmax, &e))
        stack[sp++] = (entry){0, e};
    while (sp > 0) {
        const bvh_node *nd = &b->nodes[stack[--sp].node];
        if (nd->count == 0) {
            sp = push_children(&w, nd, tmax, stack, sp);
            continue;
        }
        for (int i = 0; i < nd->count; i++)
            if (any_object(&w, b->idx[nd->first + i], tmax))
                return true;
    }
    return false;
}

void rl_trace_bvh_meets(const rl_scene *s, const rl_trace_bvh *b, rl_ray r, double tmin, unsigned char *mark)
{
    memset(mark, 0, (size_t)s->nobjects);
    for (int i = 0; i < b->nfree; i++)
        mark[b->free_objs[i]] = 1;
    walk w = {s, b, r, NULL, tmin, NULL, NULL, NULL, false, false};
    entry stack[STACK];
    int sp = 0;
    double e;
    if (node_meets(&b->nodes[0], r, tmin, INFINITY, &e))
        stack[sp++] = (entry){0, e};
    while (sp > 0) {
        const bvh_node *nd = &b->nodes[stack[--sp].node];
        if (nd->count == 0) {
            sp = push_children(&w, nd, INFINITY, stack, sp);
            continue;
        }
        for (int i = 0; i < nd->count; i++) {
            int k = b->idx[nd->first + i];
            mark[k] = !rl_trace_box_skip(&s->objects[k], r, tmin, INFINITY);
        }
    }
}
