/* The start grid of the curved effects, from the surface's derivative
 * bounds (SPEC 5: starts "spaced finely enough that every basin of a
 * global minimum has a start").
 *
 * Why this rule: inside a cell over which the partials p_u, p_v barely
 * change, the surface is close to its tangent plane, the mirror and
 * refraction systems are close to the plane's (which has one solution,
 * 1.148), and Newton from the cell's centre reaches the solution the cell
 * holds.  So the grid is refined until, over every 2D cell, the interval
 * enclosures of p_u and p_v are at most FRAC of the largest |p_u|, |p_v| on
 * the surface wide: the normal turns by less than about 30 degrees across a
 * cell, the bound the ray intersection's start grid uses (solver/param/
 * param.c).  A quarter (for the mirror's reflected direction, which turns
 * twice as fast) ran into the cap on Example 1.11's surface, whose interval
 * enclosures overestimate, and found no more images there in tests.  The cell to split is the worst one, along the
 * parameter whose halving narrows it most.  Interval overestimation only
 * adds starts.  The rule is a sampling argument, not a proof: completeness
 * is not certified by it. */
#include <math.h>

#include "curved_impl.h"

#define FRAC 0.5
#define SCALE_SAMPLES 9
#define MAX_PER_AXIS 96
#define MAX_STARTS 4096

/* The largest |p_u|, |p_v| at sample points: the scale the widths compare to. */
static void scales(const rl_fx_surface *s, double *su, double *sv)
{
    *su = *sv = 0;
    for (int i = 0; i < SCALE_SAMPLES; i++)
        for (int j = 0; j < SCALE_SAMPLES; j++) {
            rl_vec3 p, pu, pv;
            double u = s->umin + (s->umax - s->umin) * i / (SCALE_SAMPLES - 1);
            double v = s->vmin + (s->vmax - s->vmin) * j / (SCALE_SAMPLES - 1);
            if (!s->eval(s->ctx, u, v, &p, &pu, &pv))
                continue;
            *su = fmax(*su, rl_v3_len(pu)), *sv = fmax(*sv, rl_v3_len(pv));
        }
}

/* Relative variation of the partials over [u0, u1] x [v0, v1]. */
static double variation(const rl_fx_surface *s, double su, double sv, double u0, double u1, double v0, double v1)
{
    rl_interval p[3], pu[3], pv[3];
    s->eval_iv(s->ctx, rl_iv(u0, u1), rl_iv(v0, v1), p, pu, pv);
    double w = fmax(rl_iv_width3(pu) / su, rl_iv_width3(pv) / sv);
    return isfinite(w) ? w : INFINITY;
}

/* The worst cell of the nu x nv grid: its variation, and what halving it in
 * u (*wu) or in v (*wv) leaves. */
static double worst(const rl_fx_surface *s, double su, double sv, int nu, int nv, double *wu, double *wv)
{
    double du = (s->umax - s->umin) / nu, dv = (s->vmax - s->vmin) / nv, m = -1;
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nv; j++) {
            double u0 = s->umin + i * du, v0 = s->vmin + j * dv;
            double w = variation(s, su, sv, u0, u0 + du, v0, v0 + dv);
            if (w <= m)
                continue;
            m = w;
            *wu = fmax(variation(s, su, sv, u0, u0 + du / 2, v0, v0 + dv),
                       variation(s, su, sv, u0 + du / 2, u0 + du, v0, v0 + dv));
            *wv = fmax(variation(s, su, sv, u0, u0 + du, v0, v0 + dv / 2),
                       variation(s, su, sv, u0, u0 + du, v0 + dv / 2, v0 + dv));
        }
    return m;
}

bool fx_start_rule(const rl_fx_surface *s, int *nu, int *nv)
{
    double su, sv;
    *nu = *nv = 2;
    if (!s->eval_iv)
        return false;
    scales(s, &su, &sv);
    if (!(su > 0) || !(sv > 0))
        return false;
    while (*nu * *nv < MAX_STARTS) {
        double wu = 0, wv = 0, w = worst(s, su, sv, *nu, *nv, &wu, &wv);
        if (w <= FRAC)
            return true;
        bool split_u = (wu < wv || *nv >= MAX_PER_AXIS) && *nu < MAX_PER_AXIS;
        if (!split_u && *nv >= MAX_PER_AXIS)
            break;
        /* grow by a quarter (at least one): the cells shrink evenly */
        if (split_u)
            *nu += *nu / 4 > 0 ? *nu / 4 : 1;
        else
            *nv += *nv / 4 > 0 ? *nv / 4 : 1;
    }
    return false;
}
