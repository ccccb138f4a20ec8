/* rl_geom.h: planes, polygons and bounds (SPEC sections 1 and 2).
 *
 *   rl_plane_from_vectors(p0, V, W, &N)       N = V x W; false if V || W
 *   rl_plane_from_intercepts(h, &p0, &N)      x/hx + y/hy + z/hz = 1 scaled
 *       by hx hy hz: N = [hy hz, hx hz, hx hy], p0 = [0 0 hz] (the book's
 *       choice in Examples 1.10 and 1.12); false if any h is 0
 *   rl_plane_hit(p0, N, ray, &t, &err)        the line's crossing; false when
 *       parallel (V o N = 0, including a line in the plane); err bounds t
 *   rl_polygon_newell(pts, n)                 Newell's normal (unnormalized,
 *       |N| = twice the area); zero for degenerate polygons
 *   rl_polygon_contains(pts, n, N, p)         even-odd test in the plane
 *       projected along N's dominant axis: convex and non-convex alike;
 *       points on an edge count as inside
 *   rl_bounds_contains(b, p, tol)             psi(p) >= 0, with slack tol
 *   rl_bounds_box_span(lo, hi, ray, &t0, &t1) the line's parameter interval
 *       inside the box (slab method); false when it misses.  Inline: the
 *       tracer asks it per ray and object, where passing two boxes and a
 *       ray by value cost as much as the test
 */
#ifndef RL_GEOM_H
#define RL_GEOM_H

#include <stdbool.h>

#include "rl_vec.h"

#define RL_MAX_HALFSPACES 16

/* psi(p) >= 0 (SPEC section 1): the AND of an optional box and half-spaces
 * n o p <= d. */
typedef struct rl_bounds {
    bool has_box;
    rl_vec3 lo, hi;
    int nhalf;
    rl_vec3 half_n[RL_MAX_HALFSPACES];
    double half_d[RL_MAX_HALFSPACES];
} rl_bounds;

bool rl_plane_from_vectors(rl_vec3 p0, rl_vec3 V, rl_vec3 W, rl_vec3 *N);
bool rl_plane_from_intercepts(rl_vec3 h, rl_vec3 *p0, rl_vec3 *N);
bool rl_plane_hit(rl_vec3 p0, rl_vec3 N, rl_ray r, double *t, double *err);
rl_vec3 rl_polygon_newell(const rl_vec3 *pts, int n);
bool rl_polygon_contains(const rl_vec3 *pts, int n, rl_vec3 N, rl_vec3 p);
bool rl_bounds_contains(const rl_bounds *b, rl_vec3 p, double tol);

/* One slab: narrows [*a, *b] to where the line is between l and h on that
 * axis; false when it is parallel to the slab and outside it. */
static inline bool rl_bounds_slab_(double q, double v, double l, double h, double *a, double *b)
{
    if (v == 0)
        return !(q < l || q > h);
    double ta = (l - q) / v, tb = (h - q) / v;
    if (ta > tb) {
        double tmp = ta;
        ta = tb;
        tb = tmp;
    }
    if (ta > *a)
        *a = ta;
    if (tb < *b)
        *b = tb;
    return true;
}

/* An empty interval after two axes ends it: a only grows and b only
 * shrinks, so that is the answer all three give. */
static inline bool rl_bounds_box_span(rl_vec3 lo, rl_vec3 hi, rl_ray r, double *t0, double *t1)
{
    double a = -INFINITY, b = INFINITY;
    if (!rl_bounds_slab_(r.q.x, r.v.x, lo.x, hi.x, &a, &b) || !rl_bounds_slab_(r.q.y, r.v.y, lo.y, hi.y, &a, &b) ||
        a > b || !rl_bounds_slab_(r.q.z, r.v.z, lo.z, hi.z, &a, &b) || a > b)
        return false;
    *t0 = a;
    *t1 = b;
    return true;
}

#endif
