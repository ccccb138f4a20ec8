/* rl_accel.h: acceleration structures that narrow what the guaranteed
 * solvers search, built once per object (at its first query, thread safe)
 * from the object's own expressions.  Every part of a ray they skip is
 * excluded by a certified interval enclosure (rl_expr_eval_iv over a cell),
 * never by samples, so no root the guaranteed method would find is lost.
 *
 *   rl_accel_root_solve(o, cfg, r, m, fn, t0, t1, ro, roots, max, rs)
 *       m->solve(fn, t0, t1, ...) with the same contract (roots sorted, at
 *       most max, stats in *rs), run only over the parts of [t0, t1] the
 *       object's structure cannot exclude, front to back; a first-only
 *       query stops at the first part that holds a root (an undecided zone
 *       is none, as for the method itself).  Where the answers of two parts
 *       meet at their shared end they are joined so that together they
 *       cover what both did (accel.c).  Falls back to one
 *       plain m->solve when the method is not the guaranteed one (marching
 *       must see the whole span to keep its book-defined behaviour), when
 *       cfg->accel < 0 (`accel off`), or when the object has no structure.
 *   rl_accel_spans(o, r, t0, t1, spans, max)  those parts, sorted, disjoint,
 *       inside [t0, t1]; returns how many (0: the ray can meet no root), or
 *       -1 when the object has no structure.  At most max (then the last
 *       one reaches t1).
 *   rl_accel_param_tree(o)   a parametric object's (u, v) patch tree
 *       (rl_param_tree.h), for rl_param_opts.tree; NULL when it has none.
 *   rl_accel_info(o, &info)   which structure the object has, its build
 *       time and size; false when it has none.  Builds it if needed.
 *
 * Structures (one file each): explicit y = f(x, z): a grid of (x, z) tiles
 * with certified enclosures of f, its gradient and a centre value, walked
 * by a 2D DDA that decides spans by the range and the mean-value theorem
 * (accel_height.c: the argument that nothing is lost is in its header);
 * implicit: an octree of cells with 0 in F(cell) (accel_octree.c);
 * parametric p(u, v): a quadtree of (u, v) patches with certified boxes of
 * p and, at the leaves, of p_u, p_v (accel_patch.c), searched by the
 * interval method itself.  What a
 * structure proved of a kept span (h monotone, |h'| >= slope, the sign of h
 * at its start, a static bound for point enclosures), and where a model of
 * h puts its root (a guess), travels in rl_accel_span to the leaf solve
 * (accel_leaf.c).  The structure is one malloc'd
 * block owned by the object (rl_object.accel) and freed with it.
 * RAYLAB_ACCEL_STATS=1 in the environment prints each build on stderr.
 */
#ifndef RL_ACCEL_H
#define RL_ACCEL_H

#include <stdbool.h>
#include <stddef.h>

#include "rl_root.h"
#include "rl_scene.h"

typedef struct rl_accel_span {
    double t0, t1;
    int flags;     /* what the structure proved of h there (accel_impl.h); 0: nothing */
    double slope;  /* monotone (flags): |h'| >= slope > 0 on the span */
    double est;    /* monotone: where a model puts the root, a guess only (outside the span: none) */
    const double *bound;  /* monotone, or NULL: rl_root_fn.h_bound's b for every t of the span */
} rl_accel_span;

typedef struct rl_accel_info {
    const char *type;     /* "height", "octree", "patch" */
    double build_s;       /* wall seconds to build */
    size_t bytes;         /* the whole block */
    long cells;           /* leaves (height: tiles; octree: non-empty cells;
                             patch: leaves where p is defined) */
    int depth;
} rl_accel_info;

#define RL_ACCEL_MAX_SPANS 256

int rl_accel_root_solve(const rl_object *o, const rl_solve_opts *cfg, rl_ray r, const rl_root_method *m,
                        const rl_root_fn *fn, double t0, double t1, const rl_root_opts *ro, rl_root *roots,
                        int max, rl_root_stats *rs);
int rl_accel_spans(const rl_object *o, rl_ray r, double t0, double t1, rl_accel_span *spans, int max);
bool rl_accel_info_of(const rl_object *o, rl_accel_info *info);
const struct rl_param_tree *rl_accel_param_tree(const rl_object *o);

#endif
