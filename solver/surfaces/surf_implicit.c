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
#include "surf_singular.h"

typedef struct hctx {
    const rl_expr *f;
    bool explicit_;
    rl_ray r;
    int *iv_flags;  /* set during h_iv_flags: where the RL_IV_* bits go */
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
    rl_interval f = rl_expr_eval_iv_flags(c->f, x, dh ? g : NULL, c->iv_flags);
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

static rl_interval h_iv_flags(void *ctx, rl_interval t, rl_interval *dh, int *flags)
{
    hctx *c = ctx;
    c->iv_flags = flags;
    rl_interval r = h_iv(ctx, t, dh);
    c->iv_flags = NULL;
    return r;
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

static rl_vec3 grad_cb(const void *ctx, rl_vec3 p) { return normal_at(ctx, p); }

static bool usable(rl_vec3 N)
{
    return isfinite(N.x) && isfinite(N.y) && isfinite(N.z) && (N.x != 0 || N.y != 0 || N.z != 0);
}

/* One root to one hit.  An undecided span keeps no normal; at a multiple
 * root (or where grad f vanishes) the normal comes from the next derivative
 * (surf_singular.h), or is flagged undefined. */
static void root_to_hit(const hctx *c, const rl_object *o, const rl_root *rt, rl_hit *h, rl_trace_stats *st)
{
    rl_ray r = c->r;
    rl_vec3 p = rl_v3_at(r.q, r.v, rt->t);
    if (rt->flags & RL_ROOT_UNRESOLVED) {
        rl_hit_fill(h, o, r, rt->t, rt->err, rl_v3(0, 0, 0));
        h->flags |= RL_HIT_UNRESOLVED;
        if (st)
            st->unresolved++;
        return;
    }
    rl_vec3 N = normal_at(c, p);
    rl_hit_fill(h, o, r, rt->t, rt->err, N);
    h->residual = fabs(h_val((void *)c, rt->t));
    if (rt->flags & RL_ROOT_CERTIFIED)
        h->flags |= RL_HIT_CERTIFIED;
    if (rt->flags & RL_ROOT_MULTIPLE)
        h->flags |= RL_HIT_TANGENT;
    if (!c->explicit_ && ((rt->flags & RL_ROOT_MULTIPLE) || !usable(N))) {
        h->N = h->n = rl_singular_normal(grad_cb, c, p, r.v, 4 * h->err);
        if (!usable(h->n))
            h->flags |= RL_HIT_NORMAL_UNDEFINED;
    }
}

/* march and bisect read a sign change as a root; across a pole (1/x) or a
 * jump that is false.  Their bracket [t - err, t + err] is checked with the
 * interval evaluation: continuous there and 0 in the enclosure, the root
 * stands; otherwise the bracket is reported undecided. */
static void verify_root(hctx *c, rl_root *rt)
{
    int flags = 0;
    rl_interval h = h_iv_flags(c, rl_iv(rt->t - rt->err, rt->t + rt->err), NULL, &flags);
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
    hctx c = {o->f, o->kind == RL_SURF_EXPLICIT, r, NULL};
    rl_root_fn fn = {h_val, h_der, h_iv, &c, h_iv_flags};
    rl_root_opts ro = {0};
    ro.dt = cfg->dt;
    /* Default: 1e-12 in distance along the ray (interval Newton converges
     * quadratically, so the last digits are cheap), relative to the box
     * when it is smaller than 1: a surface of size 1e-30 is resolved too. */
    rl_vec3 ext = rl_v3_sub(o->bounds.hi, o->bounds.lo);
    double size = fmin(1, fmax(ext.x, fmax(ext.y, ext.z)));
    ro.eps = cfg->eps > 0 ? cfg->eps : 1e-12 * size / fmax(rl_v3_len(r.v), 1e-300);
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
        if (rs.truncated)
            cap_rest(&roots[n + k - 1], t1);
        for (int i = n; i < n + k; i++) {
            if (!m->needs_interval)
                verify_root(&c, &roots[i]);
            root_to_hit(&c, o, &roots[i], &hits[i], st);
        }
        n += k;
        if (rs.truncated)
            break;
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
