/* root_expr.c: an expression along a ray as a root finder's h(t)
 * (rl_root.h, rl_expr_ray). */
#include "rl_root.h"

#include <float.h>
#include <math.h>

static void point(const rl_expr_ray *c, double t, double v[3])
{
    rl_vec3 p = rl_v3_at(c->r.q, c->r.v, t);
    if (c->is_explicit)
        v[0] = p.x, v[1] = p.z;
    else
        v[0] = p.x, v[1] = p.y, v[2] = p.z;
}

double rl_expr_ray_h(const rl_expr_ray *c, double t)
{
    double v[3];
    point(c, t, v);
    double f = rl_expr_eval(c->f, v);
    return c->is_explicit ? c->r.q.y + c->r.v.y * t - f : f;
}

static double h_val(void *ctx, double t)
{
    return rl_expr_ray_h(ctx, t);
}

static double h_der(void *ctx, double t, double *dh)
{
    const rl_expr_ray *c = ctx;
    double v[3], g[3];
    point(c, t, v);
    double f = rl_expr_eval_grad(c->f, v, g);
    rl_vec3 V = c->r.v;
    if (c->is_explicit) {
        *dh = V.y - (g[0] * V.x + g[1] * V.z);
        return c->r.q.y + V.y * t - f;
    }
    *dh = g[0] * V.x + g[1] * V.y + g[2] * V.z;
    return f;
}

static rl_interval lin(double q, double v, rl_interval t)
{
    return rl_iv_add(rl_iv_point(q), rl_iv_mul_point(v, t));
}

static rl_interval dot_iv(const rl_interval *g, const double *w, int n)
{
    rl_interval s = rl_iv_mul_point(w[0], g[0]);
    for (int i = 1; i < n; i++)
        s = rl_iv_add(s, rl_iv_mul_point(w[i], g[i]));
    return s;
}

/* flags (may be NULL) gets the RL_IV_* bits: where h may be discontinuous
 * or unbounded on t, a sign change proves nothing. */
static rl_interval h_iv_impl(const rl_expr_ray *c, rl_interval t, rl_interval *dh, int *flags)
{
    rl_vec3 q = c->r.q, V = c->r.v;
    rl_interval x[3], g[3];
    if (c->is_explicit) {
        x[0] = lin(q.x, V.x, t), x[1] = lin(q.z, V.z, t);
        rl_interval f = rl_expr_eval_iv_flags(c->f, x, dh ? g : NULL, flags);
        const double w[2] = {V.x, V.z};
        if (dh)
            *dh = rl_iv_sub(rl_iv_point(V.y), dot_iv(g, w, 2));
        return rl_iv_sub(lin(q.y, V.y, t), f);
    }
    x[0] = lin(q.x, V.x, t), x[1] = lin(q.y, V.y, t), x[2] = lin(q.z, V.z, t);
    rl_interval f = rl_expr_eval_iv_flags(c->f, x, dh ? g : NULL, flags);
    const double w[3] = {V.x, V.y, V.z};
    if (dh)
        *dh = dot_iv(g, w, 3);
    return f;
}

static rl_interval h_iv(void *ctx, rl_interval t, rl_interval *dh)
{
    return h_iv_impl(ctx, t, dh, NULL);
}

static rl_interval h_iv_flags(void *ctx, rl_interval t, rl_interval *dh, int *flags)
{
    return h_iv_impl(ctx, t, dh, flags);
}

rl_interval rl_expr_ray_iv(const rl_expr_ray *c, rl_interval t, int *flags)
{
    return h_iv_impl(c, t, NULL, flags);
}

/* The ray's point at t in doubles, each coordinate with its rounding
 * bound: v, e get (x, z) for an explicit surface, (x, y, z) for an
 * implicit one; the return is y. */
static double ray_point(const rl_expr_ray *c, double t, double *v, double *e, double *ey)
{
    rl_vec3 q = c->r.q, V = c->r.v;
    v[0] = rl_coord_err(q.x, V.x, t, &e[0]);
    double y = rl_coord_err(q.y, V.y, t, ey);
    int kz = c->is_explicit ? 1 : 2;
    v[kz] = rl_coord_err(q.z, V.z, t, &e[kz]);
    if (!c->is_explicit)
        v[1] = y, e[1] = *ey;
    return y;
}

/* h = y - f's error: the two errors (s, their sum; INFINITY: none) and the
 * subtraction's rounding. */
static double minus_err(double s, double h)
{
    return s < INFINITY ? (1 + 0x1p-40) * s + DBL_EPSILON * fabs(h) : INFINITY;
}

static double h_err(void *ctx, double t, double *err)
{
    const rl_expr_ray *c = ctx;
    double v[3], e[3], ey, ef;
    double y = ray_point(c, t, v, e, &ey);
    if (!c->is_explicit)
        return rl_expr_eval_err(c->f, v, e, err);
    double h = y - rl_expr_eval_err(c->f, v, e, &ef);
    *err = minus_err(ey + ef, h);
    return h;
}

/* h_err, with f and its gradient at the point kept (explicit surfaces:
 * the only ones whose leaf solve proves a root at the point it reports). */
static double h_err_keep(void *ctx, double t, double *err)
{
    const rl_expr_ray *c = ctx;
    if (!c->kept || !c->is_explicit)
        return h_err(ctx, t, err);
    double v[3], e[3], ey, ef, g[2];
    double y = ray_point(c, t, v, e, &ey);
    double f = rl_expr_eval_err_grad(c->f, v, e, &ef, g);
    double h = y - f;
    *err = minus_err(ey + ef, h);
    /* past a failed bound the value may not be rl_expr_eval_grad's */
    *c->kept = (rl_expr_kept){ef < INFINITY, t, f, {g[0], g[1]}};
    return h;
}

/* |h~ - h| <= |y~ - y| + |f~(x~, z~) - f(x~, z~)| + |f(x~, z~) - f(x, z)| +
 * the subtraction's rounding: ey + E + LX ex + LZ ez + u |h~| (the middle
 * term by the mean-value theorem on the segment from (x, z) to (x~, z~),
 * which the caller vouches lies in the region of b); the value and the
 * kept gradient are rl_expr_eval's and rl_expr_eval_grad's bits. */
static double h_bound(void *ctx, double t, const double *b, bool keep, double *err)
{
    const rl_expr_ray *c = ctx;
    if (!c->is_explicit)
        return keep ? h_err_keep(ctx, t, err) : h_err(ctx, t, err);
    double v[3], e[3], ey, g[2];
    double y = ray_point(c, t, v, e, &ey);
    bool kept = keep && c->kept;
    double f = kept ? rl_expr_eval_grad(c->f, v, g) : rl_expr_eval(c->f, v), h = y - f;
    *err = minus_err(ey + b[0] + b[1] * e[0] + b[2] * e[1], h);
    if (kept)
        *c->kept = (rl_expr_kept){isfinite(f), t, f, {g[0], g[1]}};
    return h;
}

rl_root_fn rl_expr_ray_fn(const rl_expr_ray *c)
{
    rl_root_fn fn = {h_val, h_der, h_iv, (void *)c, h_iv_flags, h_err, h_err_keep, h_bound};
    return fn;
}
