/* accel_impl.h: what the structures share (private to solver/accel/).
 *
 * A structure is one malloc'd block that opens with accel_hdr; its arrays
 * follow in the same block, so free() of the block frees everything.
 *   span_add(l, a, b)        span_add_flags(l, a, b, 0, 0)
 *   span_add_flags(l, a, b, f, slope)  append [a, b] clipped to [l->t0, l->t1]; where
 *                            it overlaps the last span (the widening of
 *                            neighbouring cells) the two are cut at the
 *                            overlap's middle, so spans stay cell-sized
 *                            (a tight enclosure each) and disjoint but
 *                            for a shared end; one that begins before the
 *                            last span (cells sorted only up to their
 *                            widening) merges with the spans it reaches.
 *                            The list covers every span it was given.
 *                            f (SPAN_*, and the slope of a monotone span)
 *                            stays with the span only where it still
 *                            holds: a span cut keeps its monotony, a start
 *                            moved loses its sign, a merge loses all.
 *   slab_span(c, lo, hi, dims, &a, &b)   the ray's t over the cell lo..hi
 *                            (dims coordinates of the ray's q and v), within
 *                            [c->t0, c->t1], widened outward by more than
 *                            the rounding of the divisions: false when the
 *                            ray cannot be in the cell
 *   accel_*_build(o, info)   the block, or NULL (not applicable, no memory)
 *   accel_*_spans(a, c, a0, b0, l)  the cells' spans the ray must still
 *                            search, given its span a0..b0 in the root cell;
 *                            a traversal that can resume (height) stops when
 *                            l is full and sets l->stop to where it stopped
 *                            (the spans then cover [a0, l->stop]); the
 *                            octree lets the last span take the rest
 *   accel_leaf_solve_span(m, fn, s, ro, roots, max, st, carry)   the root
 *                            solve of one kept span, with what the structure
 *                            proved of it (s->flags) and the sign of h the
 *                            span before left at its end (*carry, updated)
 */
#ifndef ACCEL_IMPL_H
#define ACCEL_IMPL_H

#include <float.h>
#include <math.h>
#include <stdbool.h>

#include "rl_accel.h"
#include "rl_geom.h"
#include "rl_interval.h"

typedef enum { ACCEL_NONE, ACCEL_HEIGHT, ACCEL_OCTREE, ACCEL_PATCH } accel_type;

typedef struct accel_hdr {
    accel_type type;
    rl_accel_info info;
    double lo[3], hi[3];   /* the cells' union: the object's box */
    int axes[3], dims;     /* the coordinates the cells divide */
} accel_hdr;

typedef struct span_list {
    rl_accel_span *s;
    int n, max;
    double t0, t1;     /* the query's span: nothing outside it is kept */
    double stop;       /* < t1: a resumable traversal stopped there, full */
} span_list;

/* rl_accel_span.flags: facts about h on the span, each proven by a
 * certified enclosure over a cell that holds the ray's whole span (RL_IV_*
 * flags clear there, so h is continuous on it). */
enum {
    SPAN_UP = 1,     /* h' > 0 on the span: h strictly increasing */
    SPAN_DOWN = 2,   /* h' < 0: strictly decreasing */
    SPAN_POS = 4,    /* h(t0) > 0 */
    SPAN_NEG = 8     /* h(t0) < 0 */
};

/* The certified sign of h at t (0: not known), handed from one span's
 * solve to the next one's when they share that end. */
typedef struct leaf_carry {
    double t;
    int sign;
} leaf_carry;

/* The ray as the traversals read it: coordinates by index. */
typedef struct ray_ctx {
    double q[3], v[3];
    double t0, t1;
} ray_ctx;

/* One axis of slab_span: [*ta, *tb] cut to the t where q + v t lies in
 * [lo, hi], widened past the rounding of the two operations per end (2
 * ulps each way: 8 ulps plus an absolute floor keep the true span inside);
 * false when v = 0 and q is outside.  Inline: the height walk calls it
 * per ray. */
static inline bool slab_axis(double q, double v, double lo, double hi, double *ta, double *tb)
{
    double e0 = -INFINITY, e1 = INFINITY;
    if (!rl_bounds_slab_(q, v, lo, hi, &e0, &e1))
        return false;
    if (v == 0)
        return true;
    e0 -= 8 * DBL_EPSILON * fabs(e0) + 1e-300;
    e1 += 8 * DBL_EPSILON * fabs(e1) + 1e-300;
    if (e0 > *ta)
        *ta = e0;
    if (e1 < *tb)
        *tb = e1;
    return true;
}

void span_add(span_list *l, double a, double b);
void span_add_flags(span_list *l, double a, double b, int flags, double slope);
bool slab_span(const ray_ctx *c, const double *lo, const double *hi, const int *axes, int dims, double *a,
               double *b);
/* The interval of q + v [a, b] (outward rounded). */
rl_interval ray_coord_iv(const ray_ctx *c, int k, double a, double b);

/* The root solve of one kept span (accel_leaf.c): proven by one enclosure
 * where h is monotone there, else m->solve; stats added to *st. */
int accel_leaf_solve(const rl_root_method *m, const rl_root_fn *fn, double a, double b, const rl_root_opts *ro,
                     rl_root *roots, int max, rl_root_stats *st);
int accel_leaf_solve_span(const rl_root_method *m, const rl_root_fn *fn, const rl_accel_span *s,
                          const rl_root_opts *ro, rl_root *roots, int max, rl_root_stats *st, leaf_carry *carry);

void *accel_height_build(const rl_object *o, rl_accel_info *info);
void accel_height_spans(const void *a, const ray_ctx *c, double a0, double b0, span_list *l);
void *accel_octree_build(const rl_object *o, rl_accel_info *info);
void accel_octree_spans(const void *a, const ray_ctx *c, double a0, double b0, span_list *l);
/* Parametric: no spans (the tree is read by the interval method itself). */
void *accel_patch_build(const rl_object *o, rl_accel_info *info);
const struct rl_param_tree *accel_patch_tree(const void *a);

#endif
