/* surface_impl.h: private to the surface kinds (surf_*.c, surface.c) and the
 * tracer.  Shared pieces of the table entries.
 *
 *   rl_hit_fill(h, ray, t, err_t, N)   a hit at t with its point, normals
 *       and point error bound
 *   rl_hits_sort(h, n)                 by t
 *   rl_hits_flag(o, hits, n, tmin)     steps 2 and 3 of SPEC section 2: flag
 *       BEHIND (t < tmin) and OUTSIDE (psi < 0), so every kind flags alike
 *   rl_surface_any_hit                 any_hit from line_hits: the entry of
 *       every kind whose first-hit query is its cheapest any-hit
 *   rl_surface_no_*                    the entries of operations a kind lacks
 *   rl_surface_hull(pts, n, &lo, &hi)  box of points
 */
#ifndef RL_SURFACE_IMPL_H
#define RL_SURFACE_IMPL_H

#include "rl_surface.h"

void rl_hit_fill(rl_hit *h, rl_ray r, double t, double err_t, rl_vec3 N);
/* *dst = v where the caller asked for it (dst not NULL): the optional
 * outputs of a parametrization's eval */
static inline void rl_v3_put(rl_vec3 *dst, rl_vec3 v)
{
    if (dst)
        *dst = v;
}
void rl_hits_sort(rl_hit *h, int n);
void rl_hits_flag(const rl_object *o, rl_hit *hits, int n, double tmin);

bool rl_surface_any_hit(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, double tmin, double tmax,
                        rl_trace_stats *st);
bool rl_surface_no_residual(const rl_object *o, rl_vec3 p, double *f, double *dist);
bool rl_surface_no_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi);
bool rl_surface_no_edges(const rl_object *o, rl_vec3 p, double *dist);
bool rl_surface_no_grad_bound(const rl_object *o, rl_vec3 lo, rl_vec3 hi, double *g);
bool rl_surface_no_params(const rl_object *o, rl_param_fn *fn);
bool rl_surface_no_behind(const rl_object *o, rl_ray r, double tmin);
bool rl_surface_hull(const rl_vec3 *pts, int n, rl_vec3 *lo, rl_vec3 *hi);
/* Distance from p to the closed outline verts[idx[0..n-1]] (idx NULL: 0..n-1). */
double rl_surface_outline_dist(const rl_vec3 *verts, const int *idx, int n, rl_vec3 p);
/* |f| / |g| from f and its gradient, as residual() reports it */
bool rl_surface_dist(double f, rl_vec3 g, double *out_f, double *dist);

#endif
