/* Parametric surfaces p(u,v): q + V t = p(u,v) solved by a method of
 * rl_param.h over the ray's span inside the surface's enclosure.  The
 * enclosure (an interval evaluation of p over the whole domain, intersected
 * with the object's box if it has one) limits the span, so the guaranteed
 * method always has a finite box.  Default method: interval (guaranteed);
 * newton and gradient are the book's multi-start methods. */
#include <math.h>

#include "rl_geom.h"
#include "rl_param.h"
#include "rl_trace.h"

static void p_eval(void *ctx, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    const rl_object *o = ctx;
    double x[2] = {u, v}, g[3][2], val[3];
    for (int i = 0; i < 3; i++)
        val[i] = rl_expr_eval_grad(o->p[i], x, g[i]);
    if (p)
        *p = rl_v3(val[0], val[1], val[2]);
    if (pu)
        *pu = rl_v3(g[0][0], g[1][0], g[2][0]);
    if (pv)
        *pv = rl_v3(g[0][1], g[1][1], g[2][1]);
}

static void p_eval_iv(void *ctx, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3],
                      rl_interval pv[3])
{
    const rl_object *o = ctx;
    rl_interval x[2] = {u, v}, g[2];
    for (int i = 0; i < 3; i++) {
        rl_interval val = rl_expr_eval_iv(o->p[i], x, (pu || pv) ? g : NULL);
        if (p)
            p[i] = val;
        if (pu)
            pu[i] = g[0];
        if (pv)
            pv[i] = g[1];
    }
}

static rl_param_fn parametric_fn(const rl_object *o)
{
    rl_param_fn fn = {p_eval, p_eval_iv, (void *)o, o->umin, o->umax, o->vmin, o->vmax, o->uperiod, o->vperiod};
    return fn;
}

static int parametric_hits(const rl_object *o, rl_ray r, const rl_solve_cfg *cfg, const rl_trace_opts *opts,
                           rl_hit *hits, int max, rl_trace_stats *st)
{
    rl_param_fn fn = parametric_fn(o);
    rl_interval P[3];
    p_eval_iv((void *)o, rl_iv(o->umin, o->umax), rl_iv(o->vmin, o->vmax), P, NULL, NULL);
    rl_vec3 lo = rl_v3(P[0].lo, P[1].lo, P[2].lo), hi = rl_v3(P[0].hi, P[1].hi, P[2].hi);
    if (o->bounds.has_box) {
        lo = rl_v3(fmax(lo.x, o->bounds.lo.x), fmax(lo.y, o->bounds.lo.y), fmax(lo.z, o->bounds.lo.z));
        hi = rl_v3(fmin(hi.x, o->bounds.hi.x), fmin(hi.y, o->bounds.hi.y), fmin(hi.z, o->bounds.hi.z));
    }
    double t0, t1, tmin = opts ? opts->tmin : 0;
    const char *name = cfg->method ? cfg->method : "interval";
    /* march and bisect solve h(t) of implicit surfaces; a parametric one
     * keeps its default then. */
    const rl_param_method *m = rl_param_method_find(name);
    if (!m)
        m = rl_param_method_find("interval");
    if (!m)
        return 0;
    if (m->guaranteed) {
        /* The guaranteed search covers the enclosure only: that is where
         * every in-domain solution lies. */
        if (!rl_bounds_box_span(lo, hi, r, &t0, &t1))
            return 0;
        if (t0 < tmin)
            t0 = tmin;
        if (t1 < t0)
            return 0;
    } else {
        t0 = tmin;
        t1 = INFINITY;
    }
    rl_param_opts po = {0};
    po.eps = cfg->eps > 0 ? cfg->eps : 1e-12;
    po.nu = cfg->nu;
    po.nv = cfg->nv;
    po.t_start = 0;
    /* A first-hit query may stop at the first solution only when nothing
     * but the domain bounds the surface: a box or half-space could reject
     * it, and then the next one is needed. */
    po.first_only = opts && opts->first_only && !o->bounds.has_box && o->bounds.nhalf == 0;
    rl_param_sol sols[RL_MAX_HITS];
    rl_param_stats ps = {0};
    int n = m->solve(&fn, r.q, r.v, t0, t1, &po, sols, max < RL_MAX_HITS ? max : RL_MAX_HITS, &ps);
    if (n < 0)
        n = 0;
    for (int i = 0; i < n; i++) {
        rl_vec3 pu, pv;
        p_eval((void *)o, sols[i].u, sols[i].v, NULL, &pu, &pv);
        rl_hit_fill(&hits[i], o, r, sols[i].t, sols[i].err, rl_v3_cross(pu, pv));
        hits[i].u = sols[i].u;
        hits[i].v = sols[i].v;
        hits[i].residual = sols[i].J;
        if (sols[i].flags & RL_PSOL_OUTSIDE)
            hits[i].flags |= RL_HIT_OUTSIDE;
        if (sols[i].flags & RL_PSOL_CERTIFIED)
            hits[i].flags |= RL_HIT_CERTIFIED;
        if (sols[i].flags & RL_PSOL_UNRESOLVED) {
            hits[i].flags |= RL_HIT_UNRESOLVED;
            if (st)
                st->unresolved++;
        }
    }
    if (st) {
        st->evals += ps.evals;
        st->iv_evals += ps.iv_evals;
        st->iters += ps.iters;
        st->starts += ps.starts;
        st->rejected += ps.rejected_local_min;
    }
    return n;
}

const rl_surface_type rl_surf_parametric = {"parametric", parametric_hits};
