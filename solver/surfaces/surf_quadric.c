/* Quadrics in closed form (SPEC section 1): a t^2 + 2 b t + c = 0 along the
 * line, both roots with their error bounds; the tangent root is a hit. */
#include <math.h>

#include "rl_linalg.h"
#include "rl_quadric.h"
#include "surface_impl.h"

static int quadric_hits(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                        rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)cfg, (void)opts;
    double t[2], err[2];
    bool tangent;
    int n = rl_quadric_roots(&o->quadric.Q, r, t, err, &tangent);
    if (st)
        st->evals++;
    if (n > max)
        n = max;
    for (int i = 0; i < n; i++) {
        rl_vec3 p = rl_v3_at(r.q, r.v, t[i]);
        rl_hit_fill(&hits[i], r, t[i], err[i], rl_quadric_grad(&o->quadric.Q, p));
        if (tangent)
            hits[i].flags |= RL_HIT_TANGENT;
    }
    return n;
}

static bool quadric_residual(const rl_object *o, rl_vec3 p, double *f, double *dist)
{
    return rl_surface_dist(rl_quadric_eval(&o->quadric.Q, p), rl_quadric_grad(&o->quadric.Q, p), f, dist);
}

/* Box of an ellipsoid p A p + 2 b.p - D = 0 (A positive definite): centre
 * c = -A^-1 b, half-width sqrt(k (A^-1)_ii) with k = D + c A c.  Other
 * quadrics are unbounded: false. */
static bool quadric_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    const rl_quadric_geom *g = &o->quadric;
    if (g->form == RL_QUAD_SPHERE && g->radius > 0) {
        rl_vec3 r = rl_v3(g->radius, g->radius, g->radius);
        *lo = rl_v3_sub(g->center, r);
        *hi = rl_v3_add(g->center, r);
        return true;
    }
    const double (*A)[3] = g->Q.A;
    double m2 = A[0][0] * A[1][1] - A[0][1] * A[1][0], d = rl_det3(&A[0][0]);
    if (!(A[0][0] > 0 && m2 > 0 && d > 0))
        return false;
    double inv[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            inv[i][j] = (A[i1][j1] * A[i2][j2] - A[i1][j2] * A[i2][j1]) / d;
        }
    double b[3] = {g->Q.b.x, g->Q.b.y, g->Q.b.z}, c[3];
    for (int i = 0; i < 3; i++)
        c[i] = -(inv[i][0] * b[0] + inv[i][1] * b[1] + inv[i][2] * b[2]);
    double k = g->Q.D;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            k += c[i] * A[i][j] * c[j];
    if (!(k > 0))
        return false;
    double h[3];
    for (int i = 0; i < 3; i++)
        h[i] = sqrt(k * inv[i][i]) * (1 + 1e-12);
    *lo = rl_v3(c[0] - h[0], c[1] - h[1], c[2] - h[2]);
    *hi = rl_v3(c[0] + h[0], c[1] + h[1], c[2] + h[2]);
    return true;
}

const rl_surface_type rl_surf_quadric = {
    "quadric", RL_FAMILY_CLOSED, true, quadric_hits, rl_surface_any_hit, quadric_residual, quadric_box,
    rl_surface_no_edges, rl_surface_no_grad_bound, rl_surface_no_params};
