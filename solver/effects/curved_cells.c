/* Interval exclusion of start cells (rl_effect_curved.h, rl_fx_cells_*):
 * a cell of the start grid whose enclosure shows that no point of it can
 * be an image holds no solution, so its start is skipped.  The surface's
 * enclosures over each cell (p and N = p_u x p_v) do not depend on the
 * source point, so they are taken once per grid; per point only the
 * condition is evaluated, a few interval operations per cell.
 *
 * Conditions (necessary at every image, real or imaginary):
 *   mirror:      (p - q) x R = 0 with R = S_p (N o N) - 2 (S_p o N) N, the
 *                reflection of S_p about N without the division (1.146b:
 *                p - q is parallel to the reflected line of sight);
 *   refraction:  n (p - q) x N / |p - q| = +-S_p x N / |S_p|: Snell's law
 *                on the tangential components (1.142 gives |R| = n |V| and
 *                R_t = n^2 V_t), + for real images (R along S_p), - for
 *                imaginary ones; a cell goes when both signs are excluded.
 *                (Coplanarity alone, one equation, kept a whole band of
 *                cells and made Example 1.13 three times slower.)
 * A cell is excluded when some component's enclosure misses 0.  Interval
 * arithmetic only widens, so an excluded cell truly holds no image: the
 * skipped starts lose nothing; the kept ones are not a proof of
 * completeness (a kept cell may hold two images, or its start may run to
 * another). */
#include <math.h>
#include <stdlib.h>

#include "curved_impl.h"

typedef rl_interval iv3[3];

static void iv_cross(const rl_interval a[3], const rl_interval b[3], rl_interval out[3])
{
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        out[i] = rl_iv_sub(rl_iv_mul(a[j], b[k]), rl_iv_mul(a[k], b[j]));
    }
}

static rl_interval iv_dot(const rl_interval a[3], const rl_interval b[3])
{
    return rl_iv_add(rl_iv_add(rl_iv_mul(a[0], b[0]), rl_iv_mul(a[1], b[1])), rl_iv_mul(a[2], b[2]));
}

static bool has_zero(rl_interval a)
{
    return !(a.lo > 0 || a.hi < 0);   /* NaN bounds keep the cell */
}

rl_fx_cells *rl_fx_cells_make(const rl_fx_surface *s, int nu, int nv)
{
    if (!s->eval_iv || nu <= 0 || nv <= 0)
        return NULL;
    rl_fx_cells *c = malloc(sizeof *c);
    if (!c)
        return NULL;
    c->nu = nu, c->nv = nv;
    c->p = malloc(sizeof *c->p * (size_t)nu * nv);
    c->n = malloc(sizeof *c->n * (size_t)nu * nv);
    if (!c->p || !c->n) {
        rl_fx_cells_free(c);
        return NULL;
    }
    double du = (s->umax - s->umin) / nu, dv = (s->vmax - s->vmin) / nv;
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nv; j++) {
            rl_interval pu[3], pv[3];
            size_t k = (size_t)i * nv + j;
            s->eval_iv(s->ctx, rl_iv(s->umin + i * du, s->umin + (i + 1) * du),
                       rl_iv(s->vmin + j * dv, s->vmin + (j + 1) * dv), c->p[k], pu, pv);
            iv_cross(pu, pv, c->n[k]);
        }
    return c;
}

void rl_fx_cells_free(rl_fx_cells *c)
{
    if (!c)
        return;
    free(c->p);
    free(c->n);
    free(c);
}

/* Both signs of Snell's tangential law fail somewhere over the cell. */
static bool refract_excluded(const rl_interval D[3], const rl_interval S[3], const rl_interval N[3], double n)
{
    rl_interval DN[3], SN[3];
    iv_cross(D, N, DN);
    iv_cross(S, N, SN);
    rl_interval kd = rl_iv_div(rl_iv_point(n), rl_iv_sqrt(iv_dot(D, D)));
    rl_interval ks = rl_iv_div(rl_iv_point(1), rl_iv_sqrt(iv_dot(S, S)));
    for (int sg = -1; sg <= 1; sg += 2) {
        bool out = false;
        for (int i = 0; i < 3 && !out; i++)
            out = !has_zero(rl_iv_sub(rl_iv_mul(kd, DN[i]), rl_iv_mul(rl_iv_point(sg), rl_iv_mul(ks, SN[i]))));
        if (!out)
            return false;
    }
    return true;
}

bool fx_cell_excluded(const rl_fx_cells *c, int k, rl_fx_ckind kind, rl_fx_source obs, double n, rl_vec3 q)
{
    const rl_interval *P = c->p[k], *N = c->n[k];
    double qq[3] = {q.x, q.y, q.z}, ss[3] = {obs.pos.x, obs.pos.y, obs.pos.z};
    rl_interval D[3], S[3], G[3];
    for (int i = 0; i < 3; i++) {
        D[i] = rl_iv_sub(P[i], rl_iv_point(qq[i]));
        S[i] = obs.far ? rl_iv_point(ss[i]) : rl_iv_sub(rl_iv_point(ss[i]), P[i]);
    }
    if (kind == RL_FX_CREFRACT)
        return refract_excluded(D, S, N, n);
    rl_interval nn = iv_dot(N, N), sn = rl_iv_mul(rl_iv_point(2), iv_dot(S, N)), R[3];
    for (int i = 0; i < 3; i++)
        R[i] = rl_iv_sub(rl_iv_mul(S[i], nn), rl_iv_mul(sn, N[i]));
    iv_cross(D, R, G);
    return !has_zero(G[0]) || !has_zero(G[1]) || !has_zero(G[2]);
}
