/* Multi-start Newton for the curved effects (SPEC 5: split into points,
 * start from many guesses, keep the zero-residual solutions, drop
 * duplicates).  The Jacobian is taken by forward differences: the
 * residuals contain the unit normal, whose exact derivatives would need the
 * surface's second derivatives, and the final residual test, not the
 * Jacobian, decides what is kept. */
#include <math.h>
#include <string.h>

#include "curved_impl.h"
#include "rl_linalg.h"

typedef struct run {
    const rl_fx_surface *s;
    const fx_problem *pb;
    double tol;
    int max_iter;
} run;

static double wrap(double x, double lo, double period)
{
    return period > 0 ? lo + fmod(fmod(x - lo, period) + period, period) : x;
}

/* F at x and sol with its point, normal and |F| / scale; *fn (may be
 * NULL) gets the unscaled |F|, which the line search compares: a scaled
 * residual would reward running off to large |p|.  False where undefined. */
static bool eval(const run *r, const double x[3], double F[3], rl_fx_csol *sol, double *fn)
{
    rl_vec3 p, pu, pv;
    if (!r->s->eval(r->s->ctx, x[0], x[1], &p, &pu, &pv))
        return false;
    rl_vec3 N = rl_v3_cross(pu, pv);
    if (rl_v3_len2(N) == 0 || !r->pb->residual(r->pb->data, x, p, N, F))
        return false;
    double f = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    if (!isfinite(f))
        return false;
    if (fn)
        *fn = f;
    sol->u = x[0], sol->v = x[1], sol->lambda = x[2];
    sol->p = p, sol->N = N;
    sol->residual = f / (1 + rl_v3_len(p) + rl_v3_len(r->pb->q));
    sol->real = x[2] >= 0;
    return true;
}

/* dF/dx by forward differences at x, where F(x) = F0 and the surface point
 * and normal are sol's: the u and v columns cost one surface evaluation
 * each; the third unknown does not move the surface, so its column reuses
 * p and N (profiling put nearly all the time in evaluating p).  False when a
 * probe leaves the surface. */
static bool jacobian(const run *r, const double x[3], const double F0[3], const rl_fx_csol *at, double J[9])
{
    const double h[3] = {1e-7 * fmax(1, r->s->umax - r->s->umin), 1e-7 * fmax(1, r->s->vmax - r->s->vmin),
                         1e-7 * fmax(1, fabs(x[2]))};
    for (int j = 0; j < 3; j++) {
        double xp[3], Fp[3];
        rl_fx_csol tmp;
        memcpy(xp, x, sizeof xp);
        xp[j] += h[j];
        bool ok = j < 2 ? eval(r, xp, Fp, &tmp, NULL) : r->pb->residual(r->pb->data, xp, at->p, at->N, Fp);
        if (!ok)
            return false;
        for (int i = 0; i < 3; i++)
            J[3 * i + j] = (Fp[i] - F0[i]) / h[j];
    }
    return true;
}

static bool in_domain(const rl_fx_surface *s, const double x[3])
{
    const double su = 1e-12 * fmax(1, s->umax - s->umin), sv = 1e-12 * fmax(1, s->vmax - s->vmin);
    return (s->uperiod > 0 || (x[0] >= s->umin - su && x[0] <= s->umax + su)) &&
           (s->vperiod > 0 || (x[1] >= s->vmin - sv && x[1] <= s->vmax + sv));
}

/* One damped Newton step: halve it until the residual falls. */
static bool step(const run *r, double x[3], double F[3], rl_fx_csol *sol, double *fn)
{
    double J[9], dx[3], b[3] = {-F[0], -F[1], -F[2]};
    if (!jacobian(r, x, F, sol, J) || rl_solve3(J, b, dx, NULL) != RL_OK)
        return false;
    for (double a = 1; a > 1e-3; a /= 2) {
        double y[3] = {x[0] + a * dx[0], x[1] + a * dx[1], x[2] + a * dx[2]}, G[3];
        y[0] = wrap(y[0], r->s->umin, r->s->uperiod);
        y[1] = wrap(y[1], r->s->vmin, r->s->vperiod);
        rl_fx_csol t;
        double g;
        if (eval(r, y, G, &t, &g) && g < *fn) {
            memcpy(x, y, sizeof y);
            memcpy(F, G, sizeof G);
            *sol = t, *fn = g;
            return true;
        }
    }
    return false;
}

/* Far outside a bounded parameter range: a run that wandered there will
 * not come back to an in-domain solution; abandoning it saves the rest of
 * its iteration budget (most starts end this way on a wide domain). */
static bool strayed(const rl_fx_surface *s, const double x[3])
{
    double mu = 0.25 * (s->umax - s->umin), mv = 0.25 * (s->vmax - s->vmin);
    return (s->uperiod <= 0 && (x[0] < s->umin - mu || x[0] > s->umax + mu)) ||
           (s->vperiod <= 0 && (x[1] < s->vmin - mv || x[1] > s->vmax + mv));
}

/* Newton to the residual tolerance, then up to POLISH more steps while the
 * residual still falls: near a fold (where two images merge, at the breaks
 * of an edge) the Jacobian is nearly singular, the tolerance is met while
 * the point is still ~sqrt(tol) from the root, and unpolished runs from
 * different starts would not merge as duplicates. */
#define POLISH 4

static bool newton(const run *r, double x[3], rl_fx_csol *sol)
{
    double F[3], fn;
    if (!eval(r, x, F, sol, &fn))
        return false;
    for (int it = 0; it < r->max_iter && sol->residual > r->tol; it++)
        if (!step(r, x, F, sol, &fn) || strayed(r->s, x))
            return false;
    for (int it = 0; it < POLISH && sol->residual <= r->tol && fn > 0; it++)
        if (!step(r, x, F, sol, &fn))
            break;
    return sol->residual <= r->tol && in_domain(r->s, x);
}

/* The same solution: the same point and lambda to 1e-9; or, near a fold
 * (where two images merge: the breaks of an edge), a cluster of runs that
 * all stopped within tolerance of a nearly double root, ~sqrt(tol) apart:
 * close, and the system still solved to tolerance halfway between them.
 * Two distinct roots near a fold are apart by more than their midpoint's
 * residual allows, so they stay two. */
static bool duplicate(const run *r, const rl_fx_csol *a, const rl_fx_csol *b)
{
    double scale = 1 + rl_v3_len(a->p), d = rl_v3_len(rl_v3_sub(a->p, b->p));
    if (d <= 1e-9 * scale && fabs(a->lambda - b->lambda) <= 1e-9 * (1 + fabs(a->lambda)))
        return true;
    if (d > 1e-4 * scale || fabs(a->lambda - b->lambda) > 1e-4 * (1 + fabs(a->lambda)))
        return false;
    double mid[3] = {0.5 * (a->u + b->u), 0.5 * (a->v + b->v), 0.5 * (a->lambda + b->lambda)}, F[3];
    rl_fx_csol m;
    return fabs(a->u - b->u) < 0.5 * (r->s->umax - r->s->umin) && fabs(a->v - b->v) < 0.5 * (r->s->vmax - r->s->vmin) &&
           eval(r, mid, F, &m, NULL) && m.residual <= r->tol;
}

bool rl_fx_start_grid(const rl_fx_surface *s, const rl_fx_copts *o, int *nu, int *nv)
{
    if (o && o->nus > 0 && o->nvs > 0) {
        *nu = o->nus, *nv = o->nvs;
        return false;
    }
    if (o && o->nu > 0 && o->nv > 0) {
        *nu = o->nu, *nv = o->nv;
        return false;
    }
    bool met = fx_start_rule(s, nu, nv);
    if (!s->eval_iv)
        *nu = *nv = 16;
    return met;
}

/* How many cells the exclusion keeps for this point.  When that exceeds the
 * rule's own grid (wide enclosures: Example 1.13's ellipsoid keeps a third
 * of its cells), the fine cells would only cost more starts. */
static int kept_cells(const rl_fx_cells *c, const fx_problem *pb)
{
    int k = 0;
    for (int i = 0; i < c->nu * c->nv; i++)
        k += !fx_cell_excluded(c, i, pb->kind, pb->src, pb->n, pb->q);
    return k;
}

/* The k-th start: the explicit lists, else the centre of cell (i, j): no
 * start on a periodic seam or a pole. */
static void start_at(const rl_fx_surface *s, const rl_fx_copts *o, int nu, int nv, int i, int j, double x[3])
{
    if (o && o->nus > 0 && o->nvs > 0) {
        x[0] = o->us[i], x[1] = o->vs[j];
        return;
    }
    x[0] = s->umin + (s->umax - s->umin) * (i + 0.5) / nu;
    x[1] = s->vmin + (s->vmax - s->vmin) * (j + 0.5) / nv;
}

int fx_solve_all(const rl_fx_surface *s, const fx_problem *pb, const rl_fx_copts *o, rl_fx_csol *out, int max)
{
    run r = {s, pb, o && o->tol > 0 ? o->tol : 1e-12, o && o->max_iter > 0 ? o->max_iter : 60};
    int nu, nv, n = 0;
    bool seeded = o && o->nseeds > 0;
    if (seeded)
        nu = o->nseeds, nv = 1;
    else
        rl_fx_start_grid(s, o, &nu, &nv);
    /* With cell enclosures (not for explicit lists or seeds): the starts
     * are the centres of their cells that the exclusion keeps. */
    const rl_fx_cells *cells = !seeded && o && o->cells && o->nus == 0 && pb->kind != RL_FX_CSHADOW ? o->cells : NULL;
    if (cells && kept_cells(cells, pb) <= nu * nv)
        nu = cells->nu, nv = cells->nv;
    else
        cells = NULL;   /* enclosures too wide to prune: the rule's grid, every start */
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nv; j++) {
            double x[3] = {0, 0, 0};
            if (cells && fx_cell_excluded(cells, i * nv + j, pb->kind, pb->src, pb->n, pb->q))
                continue;
            if (seeded)
                memcpy(x, o->seeds[i], sizeof x);
            else
                start_at(s, o, nu, nv, i, j, x);
            rl_vec3 p, pu, pv;
            if (!s->eval(s->ctx, x[0], x[1], &p, &pu, &pv))
                continue;
            if (!seeded)
                x[2] = pb->start(pb->data, p, rl_v3_cross(pu, pv));
            rl_fx_csol sol;
            if (!isfinite(x[2]) || !newton(&r, x, &sol))
                continue;
            int dup = -1;
            for (int k = 0; k < n && dup < 0; k++)
                dup = duplicate(&r, &out[k], &sol) ? k : -1;
            if (dup >= 0) {
                if (sol.residual < out[dup].residual)
                    out[dup] = sol;     /* the cluster's best representative */
                continue;
            }
            if (n == max)
                return -1;
            out[n++] = sol;
        }
    return n;
}
