/* Parametric surfaces p(u,v): q + V t = p(u,v) solved by a method of
 * rl_param.h over the ray's span inside the surface's enclosure.  The
 * enclosure (an interval evaluation of p over the whole domain, intersected
 * with the object's box if it has one) limits the span, so the guaranteed
 * method always has a finite box.  Default method: interval (guaranteed);
 * newton and gradient are the book's multi-start methods. */
#include <math.h>

#include <assert.h>

#include "rl_accel.h"
#include "rl_geom.h"
#include "rl_param.h"
#include "rl_param_tree.h"
#include "surf_bound.h"
#include "surface_impl.h"

static void p_eval(void *ctx, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    const rl_object *o = ctx;
    double x[2] = {u, v}, g[3][2], val[3];
    for (int i = 0; i < 3; i++)
        val[i] = rl_expr_eval_grad(o->param.p[i], x, g[i]);
    rl_v3_put(p, rl_v3(val[0], val[1], val[2]));
    rl_v3_put(pu, rl_v3(g[0][0], g[1][0], g[2][0]));
    rl_v3_put(pv, rl_v3(g[0][1], g[1][1], g[2][1]));
}

static void p_eval_iv(void *ctx, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3],
                      rl_interval pv[3])
{
    rl_expr_eval_iv_uv(((const rl_object *)ctx)->param.p, u, v, p, pu, pv);
}

/* p at a point with its certified error, the partials from the same
 * pass when asked for. */
static bool p_eval_err(void *ctx, double u, double v, double p[3], double err[3], rl_vec3 *pu, rl_vec3 *pv)
{
    double du[3], dv[3];
    bool d = pu || pv;
    bool ok = rl_expr_eval_err_uv(((const rl_object *)ctx)->param.p, u, v, p, err, d ? du : NULL, d ? dv : NULL);
    if (d) {
        rl_v3_put(pu, rl_v3(du[0], du[1], du[2]));
        rl_v3_put(pv, rl_v3(dv[0], dv[1], dv[2]));
    }
    return ok;
}

/* c += a x b, componentwise in intervals. */
static void iv_cross_add(const rl_interval a[3], const rl_interval b[3], rl_interval c[3])
{
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        c[i] = rl_iv_add(c[i], rl_iv_sub(rl_iv_mul(a[j], b[k]), rl_iv_mul(a[k], b[j])));
    }
}

/* G = p_u x p_v; G_u = p_uu x p_v + p_u x p_uv, G_v = p_uv x p_v + p_u x p_vv
 * from each component's Hessian. */
static void p_normal_iv(void *ctx, rl_interval u, rl_interval v, rl_interval G[3], rl_interval Gu[3],
                        rl_interval Gv[3])
{
    const rl_object *o = ctx;
    rl_interval x[2] = {u, v}, g[2], h[4], pu[3], pv[3], puu[3], puv[3], pvv[3];
    for (int i = 0; i < 3; i++) {
        rl_expr_eval_iv2(o->param.p[i], x, g, h);
        pu[i] = g[0], pv[i] = g[1], puu[i] = h[0], puv[i] = h[1], pvv[i] = h[3];
        G[i] = Gu[i] = Gv[i] = rl_iv_point(0);
    }
    iv_cross_add(pu, pv, G);
    iv_cross_add(puu, pv, Gu);
    iv_cross_add(pu, puv, Gu);
    iv_cross_add(puv, pv, Gv);
    iv_cross_add(pu, pvv, Gv);
}

static bool parametric_params(const rl_object *o, rl_param_fn *out)
{
    const rl_param_geom *g = &o->param;
    rl_param_fn fn = {p_eval, p_eval_iv, (void *)o, g->umin, g->umax, g->vmin, g->vmax, g->uperiod, g->vperiod,
                      p_normal_iv, p_eval_err};
    *out = fn;
    return true;
}

static void add_stats(rl_trace_stats *st, const rl_param_stats *ps)
{
    if (!st)
        return;
    st->evals += ps->evals;
    st->iv_evals += ps->iv_evals;
    st->iters += ps->iters;
    st->starts += ps->starts;
    st->rejected += ps->rejected_local_min;
}

static void fill(const rl_object *o, rl_ray r, const rl_param_sol *sol, rl_hit *h, rl_trace_stats *st)
{
    /* the interval method's solutions carry p_u, p_v at (u, v), from the
     * same p_eval */
    rl_vec3 pu = sol->pu, pv = sol->pv;
    if (!sol->has_partials)
        p_eval((void *)o, sol->u, sol->v, NULL, &pu, &pv);
    rl_hit_fill(h, r, sol->t, sol->err, rl_v3_cross(pu, pv));
    h->u = sol->u;
    h->v = sol->v;
    h->residual = sol->J;
    if (sol->flags & RL_PSOL_OUTSIDE)
        h->flags |= RL_HIT_OUTSIDE;
    if (sol->flags & RL_PSOL_CERTIFIED)
        h->flags |= RL_HIT_CERTIFIED;
    if (sol->flags & RL_PSOL_UNRESOLVED) {
        h->flags |= RL_HIT_UNRESOLVED;
        if (st)
            st->unresolved++;
    }
}

/* line_hits; with t_before > 0 also an any-hit query's end (rl_param_opts). */
static int hits_before(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                       double t_before, rl_hit *hits, int max, rl_trace_stats *st)
{
    assert(cfg->method && cfg->method->param);
    rl_param_fn fn;
    parametric_params(o, &fn);
    const rl_param_method *m = cfg->method->param;
    /* The patch tree (accel_patch.c) for the guaranteed method unless
     * `accel off`: the same answers from fewer boxes; it holds the
     * enclosure over the domain too, the same interval this would compute
     * again for every ray. */
    const rl_param_tree *tree = m->guaranteed && !(cfg->accel < 0) ? rl_accel_param_tree(o) : NULL;
    rl_interval P[3];
    if (tree)
        P[0] = tree->whole[0], P[1] = tree->whole[1], P[2] = tree->whole[2];
    else
        p_eval_iv((void *)o, rl_iv(fn.umin, fn.umax), rl_iv(fn.vmin, fn.vmax), P, NULL, NULL);
    rl_vec3 lo = rl_v3(P[0].lo, P[1].lo, P[2].lo), hi = rl_v3(P[0].hi, P[1].hi, P[2].hi);
    if (o->bounds.has_box) {
        lo = rl_v3(fmax(lo.x, o->bounds.lo.x), fmax(lo.y, o->bounds.lo.y), fmax(lo.z, o->bounds.lo.z));
        hi = rl_v3(fmin(hi.x, o->bounds.hi.x), fmin(hi.y, o->bounds.hi.y), fmin(hi.z, o->bounds.hi.z));
    }
    double t0, t1, tmin = opts ? opts->tmin : 0;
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
    po.tree = tree;
    po.t_before = po.first_only && tree ? t_before : 0;
    rl_param_sol sols[RL_MAX_HITS];
    rl_param_stats ps = {0};
    int n = m->solve(&fn, r.q, r.v, t0, t1, &po, sols, max < RL_MAX_HITS ? max : RL_MAX_HITS, &ps);
    if (n < 0)
        n = 0;
    for (int i = 0; i < n; i++)
        fill(o, r, &sols[i], &hits[i], st);
    add_stats(st, &ps);
    return n;
}

static int parametric_hits(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                           rl_hit *hits, int max, rl_trace_stats *st)
{
    return hits_before(o, r, cfg, opts, 0, hits, max, st);
}

/* rl_surface_any_hit, told tmax: a root proven inside [tmin, tmax) x
 * domain answers it unpolished (param_interval.c). */
static bool parametric_any_hit(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, double tmin, double tmax,
                               rl_trace_stats *st)
{
    rl_hit buf[RL_MAX_HITS];
    rl_trace_opts q = {*cfg, tmin, true};
    int n = hits_before(o, r, cfg, &q, tmax > tmin ? tmax : 0, buf, RL_MAX_HITS, st);
    rl_hits_flag(o, buf, n, tmin);
    for (int i = 0; i < n; i++)
        if (rl_hit_valid(&buf[i]))
            return buf[i].t < tmax;
    return false;
}

#define BOX_SPLIT 16

/* Interval enclosure of p(u, v) over the domain, hull of BOX_SPLIT^2 patches. */
static bool parametric_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    const rl_param_geom *g = &o->param;
    rl_vec3 l = rl_v3(INFINITY, INFINITY, INFINITY), h = rl_v3(-INFINITY, -INFINITY, -INFINITY);
    double du = (g->umax - g->umin) / BOX_SPLIT, dv = (g->vmax - g->vmin) / BOX_SPLIT;
    for (int i = 0; i < BOX_SPLIT; i++)
        for (int j = 0; j < BOX_SPLIT; j++) {
            rl_interval u = rl_iv(g->umin + i * du, i + 1 == BOX_SPLIT ? g->umax : g->umin + (i + 1) * du);
            rl_interval v = rl_iv(g->vmin + j * dv, j + 1 == BOX_SPLIT ? g->vmax : g->vmin + (j + 1) * dv);
            rl_interval c[3];
            p_eval_iv((void *)o, u, v, c, NULL, NULL);
            if (rl_iv_is_empty(c[0]) || rl_iv_is_empty(c[1]) || rl_iv_is_empty(c[2]))
                continue;
            rl_vec3 pts[2] = {rl_v3(c[0].lo, c[1].lo, c[2].lo), rl_v3(c[0].hi, c[1].hi, c[2].hi)};
            for (int k = 0; k < 2; k++) {
                l = rl_v3(fmin(l.x, pts[k].x), fmin(l.y, pts[k].y), fmin(l.z, pts[k].z));
                h = rl_v3(fmax(h.x, pts[k].x), fmax(h.y, pts[k].y), fmax(h.z, pts[k].z));
            }
        }
    if (!(isfinite(l.x) && isfinite(l.y) && isfinite(l.z) && isfinite(h.x) && isfinite(h.y) && isfinite(h.z)))
        return false;
    *lo = l;
    *hi = h;
    return true;
}

/* The largest partial of any component over one (u, v) cell. */
static double partials_box(const void *ctx, const rl_interval *b)
{
    const rl_object *o = ctx;
    double m = 0;
    for (int k = 0; k < 3; k++) {
        rl_interval g[2];
        rl_interval val = rl_expr_eval_iv(o->param.p[k], b, g);
        if (rl_iv_is_empty(val))
            continue;
        m = fmax(m, fmax(rl_iv_mag(g[0]), rl_iv_mag(g[1])));
    }
    return m;
}

static bool parametric_grad_bound(const rl_object *o, rl_vec3 lo, rl_vec3 hi, double *g)
{
    (void)lo, (void)hi;
    double l[2] = {o->param.umin, o->param.vmin}, h[2] = {o->param.umax, o->param.vmax};
    return rl_grad_bound_grid(partials_box, o, 2, l, h, 4 * RL_GRAD_SPLIT, g);
}

const rl_surface_type rl_surf_parametric = {
    "parametric", RL_FAMILY_PARAM, true, parametric_hits, parametric_any_hit, rl_surface_no_residual,
    parametric_box, rl_surface_no_edges, parametric_grad_bound, parametric_params, rl_surface_no_behind};
