/* Implicit f(x,y,z) = 0 and explicit y = f(x,z) surfaces: h(t) = f(q + V t)
 * (explicit: y - f(x,z)) on the ray's span inside the object's box, handed
 * to the root finder of the resolved method (rl_expr_ray, rl_root.h).
 * Derivatives are exact (the expression's forward mode), the interval
 * enclosure comes from the same tree. */
#include <assert.h>
#include <math.h>

#include "rl_accel.h"
#include "rl_geom.h"
#include "rl_root.h"
#include "surf_bound.h"
#include "surf_singular.h"
#include "surface_impl.h"

/* Raw normal (1.61a): grad f, or [-df/dx, 1, -df/dz] for y = f(x,z). */
static rl_vec3 normal_at(const rl_object *o, rl_vec3 p, double *f)
{
    double g[3];
    if (o->kind == RL_SURF_EXPLICIT) {
        double v[2] = {p.x, p.z};
        double h = rl_expr_eval_grad(o->func.f, v, g);
        if (f)
            *f = p.y - h;
        return rl_v3(-g[0], 1, -g[1]);
    }
    double v[3] = {p.x, p.y, p.z};
    double h = rl_expr_eval_grad(o->func.f, v, g);
    if (f)
        *f = h;
    return rl_v3(g[0], g[1], g[2]);
}

static void add_stats(rl_trace_stats *st, const rl_root_stats *rs)
{
    if (!st)
        return;
    st->evals += rs->evals;
    st->iv_evals += rs->iv_evals;
    st->steps += rs->steps;
    st->divisions += rs->divisions;
}

static rl_vec3 grad_cb(const void *ctx, rl_vec3 p)
{
    return normal_at(ctx, p, NULL);
}

static bool usable(rl_vec3 N)
{
    return isfinite(N.x) && isfinite(N.y) && isfinite(N.z) && (N.x != 0 || N.y != 0 || N.z != 0);
}

/* One root to one hit.  An undecided span keeps no normal; at a multiple
 * root (or where grad f vanishes) the normal comes from the next derivative
 * (surf_singular.h), or is flagged undefined. */
static void fill(const rl_object *o, const rl_expr_ray *c, const rl_root *root, rl_hit *h, rl_trace_stats *st)
{
    if (root->flags & RL_ROOT_UNRESOLVED) {
        rl_hit_fill(h, c->r, root->t, root->err, rl_v3(0, 0, 0));
        h->flags |= RL_HIT_UNRESOLVED;
        if (st)
            st->unresolved++;
        return;
    }
    /* The residual comes with the gradient: the same operations on the
     * same point as rl_expr_ray_h(c, root->t), bit for bit, at no cost. */
    double f;
    rl_vec3 p = rl_v3_at(c->r.q, c->r.v, root->t), N;
    const rl_expr_kept *k = c->kept;
    if (c->is_explicit && k && k->valid && k->t == root->t) {
        /* the leaf solve's proof ran at this point: normal_at's bits */
        f = p.y - k->f;
        N = rl_v3(-k->g[0], 1, -k->g[1]);
    } else {
        N = normal_at(o, p, &f);
    }
    rl_hit_fill(h, c->r, root->t, root->err, N);
    h->residual = fabs(f);
    if (root->flags & RL_ROOT_CERTIFIED)
        h->flags |= RL_HIT_CERTIFIED;
    if (root->flags & RL_ROOT_MULTIPLE)
        h->flags |= RL_HIT_TANGENT;
    if (!c->is_explicit && ((root->flags & RL_ROOT_MULTIPLE) || !usable(N))) {
        h->N = h->n = rl_singular_normal(grad_cb, o, p, c->r.v, 4 * h->err);
        if (!usable(h->n))
            h->flags |= RL_HIT_NORMAL_UNDEFINED;
    }
}

/* march and bisect read a sign change as a root; across a pole (1/x) or a
 * jump that is false.  Their bracket [t - err, t + err] is checked with the
 * interval evaluation: continuous there and 0 in the enclosure, the root
 * stands; otherwise the bracket is reported undecided. */
static void verify_root(const rl_expr_ray *c, rl_root *rt)
{
    int flags = 0;
    rl_interval h = rl_expr_ray_iv(c, rl_iv(rt->t - rt->err, rt->t + rt->err), &flags);
    if (flags || !rl_iv_contains(h, 0) || !isfinite(rt->t))
        rt->flags |= RL_ROOT_UNRESOLVED;
}

/* More roots than the list holds: the last slot becomes the undecided rest
 * of the span, so the cap is reported, never silent. */
static void cap_rest(rl_root *last, double t1)
{
    double lo = last->t - last->err;
    last->t = 0.5 * lo + 0.5 * t1;
    last->err = fmax(last->t - lo, t1 - last->t);
    last->flags = RL_ROOT_UNRESOLVED;
}

/* Default: 1e-12 in distance along the ray (interval Newton converges
 * quadratically, so the last digits are cheap), relative to the box when it
 * is smaller than 1: a surface of size 1e-30 is resolved too.  rl_fmin
 * and rl_fmax: inline, the same answers as libm's on these non-negative
 * values, where libm's are calls, four a ray. */
static double default_eps(const rl_object *o, rl_ray r)
{
    rl_vec3 ext = rl_v3_sub(o->bounds.hi, o->bounds.lo);
    double size = rl_fmin(1, rl_fmax(ext.x, rl_fmax(ext.y, ext.z)));
    return 1e-12 * size / rl_fmax(rl_v3_len(r.v), 1e-300);
}

static int implicit_hits(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                         rl_hit *hits, int max, rl_trace_stats *st)
{
    assert(cfg->method && cfg->method->root);
    double t0, t1;
    if (!rl_bounds_box_span(o->bounds.lo, o->bounds.hi, r, &t0, &t1))
        return 0;
    double tmin = opts ? opts->tmin : 0;
    if (t0 < tmin)
        t0 = tmin;
    if (t1 < t0)
        return 0;
    const rl_root_method *m = cfg->method->root;
    rl_expr_kept kept = {0};
    rl_expr_ray c = {o->func.f, o->kind == RL_SURF_EXPLICIT, r, &kept};
    rl_root_fn fn = rl_expr_ray_fn(&c);
    rl_root_opts ro = {0};
    ro.dt = cfg->dt;
    ro.eps = cfg->eps > 0 ? cfg->eps : default_eps(o, r);
    ro.stop = (int)cfg->stop;
    ro.first_only = opts && opts->first_only;
    rl_root roots[RL_MAX_HITS];
    rl_root_stats rs = {0};
    int n = 0, cap = max < RL_MAX_HITS ? max : RL_MAX_HITS;
    /* A first-hit query stops at the first root the method finds; if the
     * bounds reject it, search on past it. */
    for (;;) {
        int k = rl_accel_root_solve(o, cfg, r, m, &fn, t0, t1, &ro, roots + n, cap - n, &rs);
        if (k <= 0)
            break;
        if (rs.truncated)
            cap_rest(&roots[n + k - 1], t1);
        for (int i = n; i < n + k; i++) {
            if (!m->needs_interval)
                verify_root(&c, &roots[i]);
            fill(o, &c, &roots[i], &hits[i], st);
        }
        n += k;
        if (rs.truncated || !ro.first_only || n >= cap || rl_bounds_contains(&o->bounds, hits[n - 1].p, 0))
            break;
        double next = roots[n - 1].t + roots[n - 1].err + ro.eps;
        if (!(next < t1))
            break;
        t0 = next;
    }
    add_stats(st, &rs);
    return n;
}

static bool implicit_residual(const rl_object *o, rl_vec3 p, double *f, double *dist)
{
    double h;
    rl_vec3 g = normal_at(o, p, &h);
    return rl_surface_dist(h, g, f, dist);
}

/* |grad f| over one box of the variables (explicit: of y - f, so the
 * y-partial is 1). */
static double grad_box(const void *ctx, const rl_interval *b)
{
    const rl_object *o = ctx;
    rl_interval g[3];
    rl_interval val = rl_expr_eval_iv(o->func.f, b, g);
    if (rl_iv_is_empty(val))
        return 0;
    if (o->kind == RL_SURF_EXPLICIT)
        return sqrt(rl_iv_mag(g[0]) * rl_iv_mag(g[0]) + 1 + rl_iv_mag(g[1]) * rl_iv_mag(g[1]));
    return sqrt(rl_iv_mag(g[0]) * rl_iv_mag(g[0]) + rl_iv_mag(g[1]) * rl_iv_mag(g[1]) +
                rl_iv_mag(g[2]) * rl_iv_mag(g[2]));
}

static bool implicit_grad_bound(const rl_object *o, rl_vec3 lo, rl_vec3 hi, double *g)
{
    if (o->kind == RL_SURF_EXPLICIT) {
        double l[2] = {lo.x, lo.z}, h[2] = {hi.x, hi.z};
        return rl_grad_bound_grid(grad_box, o, 2, l, h, 4 * RL_GRAD_SPLIT, g);
    }
    double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
    return rl_grad_bound_grid(grad_box, o, 3, l, h, RL_GRAD_SPLIT, g);
}

/* p(x, z) = [x, f(x, z), z]: the explicit surface's own parameters. */
static void explicit_eval(void *ctx, double x, double z, rl_vec3 *p, rl_vec3 *px, rl_vec3 *pz)
{
    const rl_object *o = ctx;
    double v[2] = {x, z}, g[2];
    double y = rl_expr_eval_grad(o->func.f, v, g);
    rl_v3_put(p, rl_v3(x, y, z));
    rl_v3_put(px, rl_v3(1, g[0], 0));
    rl_v3_put(pz, rl_v3(0, g[1], 1));
}

static void explicit_eval_iv(void *ctx, rl_interval x, rl_interval z, rl_interval p[3], rl_interval px[3],
                             rl_interval pz[3])
{
    const rl_object *o = ctx;
    rl_interval v[2] = {x, z}, g[2];
    rl_interval y = rl_expr_eval_iv(o->func.f, v, (px || pz) ? g : NULL);
    if (p)
        p[0] = x, p[1] = y, p[2] = z;
    if (px)
        px[0] = rl_iv_point(1), px[1] = g[0], px[2] = rl_iv_point(0);
    if (pz)
        pz[0] = rl_iv_point(0), pz[1] = g[1], pz[2] = rl_iv_point(1);
}

/* G = [-f_x, 1, -f_z] = -(p_x x p_z), its partials from f's Hessian. */
static void explicit_normal_iv(void *ctx, rl_interval x, rl_interval z, rl_interval G[3], rl_interval Gx[3],
                               rl_interval Gz[3])
{
    const rl_object *o = ctx;
    rl_interval v[2] = {x, z}, g[2], h[4], zero = rl_iv_point(0);
    rl_expr_eval_iv2(o->func.f, v, g, h);
    G[0] = rl_iv_neg(g[0]), G[1] = rl_iv_point(1), G[2] = rl_iv_neg(g[1]);
    Gx[0] = rl_iv_neg(h[0]), Gx[1] = zero, Gx[2] = rl_iv_neg(h[1]);
    Gz[0] = rl_iv_neg(h[2]), Gz[1] = zero, Gz[2] = rl_iv_neg(h[3]);
}

static bool explicit_params(const rl_object *o, rl_param_fn *fn)
{
    rl_param_fn f = {explicit_eval, explicit_eval_iv, (void *)o, o->bounds.lo.x, o->bounds.hi.x,
                     o->bounds.lo.z, o->bounds.hi.z, 0, 0, explicit_normal_iv, NULL};
    *fn = f;
    return true;
}

const rl_surface_type rl_surf_implicit = {
    "implicit", RL_FAMILY_ROOT, true, implicit_hits, rl_surface_any_hit, implicit_residual, rl_surface_no_box,
    rl_surface_no_edges, implicit_grad_bound, rl_surface_no_params, rl_surface_no_behind};
const rl_surface_type rl_surf_explicit = {
    "explicit", RL_FAMILY_ROOT, true, implicit_hits, rl_surface_any_hit, implicit_residual, rl_surface_no_box,
    rl_surface_no_edges, implicit_grad_bound, explicit_params, rl_surface_no_behind};
