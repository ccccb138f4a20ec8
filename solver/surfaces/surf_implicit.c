/* Implicit f(x,y,z) = 0 and explicit y = f(x,z) surfaces: h(t) = f(q + V t)
 * (explicit: y - f(x,z)) on the ray's span inside the object's box, handed
 * to a root finder of rl_root.h.  Derivatives are exact (the expression's
 * forward mode), the interval enclosure comes from the same tree.
 * Default method: interval, the one that cannot miss a root. */
#include <math.h>
#include <string.h>

#include "rl_geom.h"
#include "rl_root.h"
#include "rl_trace.h"

typedef struct hctx {
    const rl_expr *f;
    bool explicit_;
    rl_ray r;
} hctx;

static void point(const hctx *c, double t, double v[3])
{
    rl_vec3 p = rl_v3_at(c->r.q, c->r.v, t);
    if (c->explicit_)
        v[0] = p.x, v[1] = p.z;
    else
        v[0] = p.x, v[1] = p.y, v[2] = p.z;
}

static double h_val(void *ctx, double t)
{
    hctx *c = ctx;
    double v[3];
    point(c, t, v);
    double f = rl_expr_eval(c->f, v);
    return c->explicit_ ? c->r.q.y + c->r.v.y * t - f : f;
}

static double h_der(void *ctx, double t, double *dh)
{
    hctx *c = ctx;
    double v[3], g[3];
    point(c, t, v);
    double f = rl_expr_eval_grad(c->f, v, g);
    rl_vec3 V = c->r.v;
    if (c->explicit_) {
        *dh = V.y - (g[0] * V.x + g[1] * V.z);
        return c->r.q.y + V.y * t - f;
    }
    *dh = g[0] * V.x + g[1] * V.y + g[2] * V.z;
    return f;
}

static rl_interval lin(double q, double v, rl_interval t)
{
    return rl_iv_add(rl_iv_point(q), rl_iv_mul(rl_iv_point(v), t));
}

static rl_interval h_iv(void *ctx, rl_interval t, rl_interval *dh)
{
    hctx *c = ctx;
    rl_vec3 q = c->r.q, V = c->r.v;
    rl_interval x[3], g[3];
    if (c->explicit_) {
        x[0] = lin(q.x, V.x, t), x[1] = lin(q.z, V.z, t);
    } else {
        x[0] = lin(q.x, V.x, t), x[1] = lin(q.y, V.y, t), x[2] = lin(q.z, V.z, t);
    }
    rl_interval f = rl_expr_eval_iv(c->f, x, dh ? g : NULL);
    if (c->explicit_) {
        if (dh)
            *dh = rl_iv_sub(rl_iv_point(V.y),
                            rl_iv_add(rl_iv_mul(g[0], rl_iv_point(V.x)), rl_iv_mul(g[1], rl_iv_point(V.z))));
        return rl_iv_sub(lin(q.y, V.y, t), f);
    }
    if (dh)
        *dh = rl_iv_add(rl_iv_add(rl_iv_mul(g[0], rl_iv_point(V.x)), rl_iv_mul(g[1], rl_iv_point(V.y))),
                        rl_iv_mul(g[2], rl_iv_point(V.z)));
    return f;
}

/* Raw normal (1.61a): grad f, or [-df/dx, 1, -df/dz] for y = f(x,z). */
static rl_vec3 normal_at(const hctx *c, rl_vec3 p)
{
    double g[3];
    if (c->explicit_) {
        double v[2] = {p.x, p.z};
        rl_expr_eval_grad(c->f, v, g);
        return rl_v3(-g[0], 1, -g[1]);
    }
    double v[3] = {p.x, p.y, p.z};
    rl_expr_eval_grad(c->f, v, g);
    return rl_v3(g[0], g[1], g[2]);
}

static int implicit_hits(const rl_object *o, rl_ray r, const rl_solve_cfg *cfg, const rl_trace_opts *opts,
                         rl_hit *hits, int max, rl_trace_stats *st)
{
    double t0, t1;
    if (!rl_bounds_box_span(o->bounds.lo, o->bounds.hi, r, &t0, &t1))
        return 0;
    double tmin = opts ? opts->tmin : 0;
    if (t0 < tmin)
        t0 = tmin;
    if (t1 < t0)
        return 0;
    /* newton and gradient solve parametric surfaces; an implicit one keeps
     * its default then (a mixed scene takes --method for the kinds it fits). */
    const rl_root_method *m = rl_root_method_find(cfg->method ? cfg->method : "interval");
    if (!m)
        m = rl_root_method_find("interval");
    if (!m)
        return 0;
    hctx c = {o->f, o->kind == RL_SURF_EXPLICIT, r};
    rl_root_fn fn = {h_val, h_der, h_iv, &c};
    rl_root_opts ro = {0};
    ro.dt = cfg->dt;
    /* Default: 1e-12 in distance along the ray (interval Newton converges
     * quadratically, so the last digits are cheap). */
    ro.eps = cfg->eps > 0 ? cfg->eps : 1e-12 / fmax(rl_v3_len(r.v), 1e-300);
    ro.stop = cfg->stop;
    ro.first_only = opts && opts->first_only;
    rl_root roots[RL_MAX_HITS];
    rl_root_stats rs = {0};
    int n = 0;
    /* A first-hit query stops at the first root the method finds; if the
     * bounds reject it, search on past it. */
    for (;;) {
        int k = m->solve(&fn, t0, t1, &ro, roots + n, (max < RL_MAX_HITS ? max : RL_MAX_HITS) - n, &rs);
        if (k <= 0)
            break;
        for (int i = n; i < n + k; i++) {
            rl_hit *h = &hits[i];
            rl_vec3 p = rl_v3_at(r.q, r.v, roots[i].t);
            rl_hit_fill(h, o, r, roots[i].t, roots[i].err, normal_at(&c, p));
            h->residual = fabs(h_val(&c, roots[i].t));
            if (roots[i].flags & RL_ROOT_CERTIFIED)
                h->flags |= RL_HIT_CERTIFIED;
            if (roots[i].flags & RL_ROOT_UNRESOLVED) {
                h->flags |= RL_HIT_UNRESOLVED;
                if (st)
                    st->unresolved++;
            }
        }
        n += k;
        if (!ro.first_only || n >= max || rl_bounds_contains(&o->bounds, hits[n - 1].p, 0))
            break;
        double next = roots[n - 1].t + roots[n - 1].err + ro.eps;
        if (!(next < t1))
            break;
        t0 = next;
    }
    if (st) {
        st->evals += rs.evals;
        st->iv_evals += rs.iv_evals;
        st->steps += rs.steps;
        st->divisions += rs.divisions;
    }
    return n;
}

const rl_surface_type rl_surf_implicit = {"implicit", implicit_hits};
const rl_surface_type rl_surf_explicit = {"explicit", implicit_hits};
