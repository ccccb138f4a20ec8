/* Multi-start Newton for the curved effects (SPEC 5: split into points,
 * start from many guesses, keep the zero-residual solutions, drop
 * duplicates).  The Jacobian is taken by central differences: the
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

/* dF/dx by central differences; false when a probe leaves the surface. */
static bool jacobian(const run *r, const double x[3], double J[9])
{
    const double h[3] = {1e-6 * fmax(1, r->s->umax - r->s->umin), 1e-6 * fmax(1, r->s->vmax - r->s->vmin),
                         1e-6 * fmax(1, fabs(x[2]))};
    for (int j = 0; j < 3; j++) {
        double xp[3], xm[3], Fp[3], Fm[3];
        rl_fx_csol tmp;
        memcpy(xp, x, sizeof xp), memcpy(xm, x, sizeof xm);
        xp[j] += h[j], xm[j] -= h[j];
        if (!eval(r, xp, Fp, &tmp, NULL) || !eval(r, xm, Fm, &tmp, NULL))
            return false;
        for (int i = 0; i < 3; i++)
            J[3 * i + j] = (Fp[i] - Fm[i]) / (2 * h[j]);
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
    if (!jacobian(r, x, J) || rl_solve3(J, b, dx, NULL) != RL_OK)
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

static bool newton(const run *r, double x[3], rl_fx_csol *sol)
{
    double F[3], fn;
    if (!eval(r, x, F, sol, &fn))
        return false;
    for (int it = 0; it < r->max_iter && sol->residual > r->tol; it++)
        if (!step(r, x, F, sol, &fn))
            return false;
    return sol->residual <= r->tol && in_domain(r->s, x);
}

static bool duplicate(const rl_fx_csol *a, const rl_fx_csol *b)
{
    double scale = 1 + rl_v3_len(a->p);
    return rl_v3_len(rl_v3_sub(a->p, b->p)) <= 1e-9 * scale &&
           fabs(a->lambda - b->lambda) <= 1e-9 * (1 + fabs(a->lambda));
}

int fx_solve_all(const rl_fx_surface *s, const fx_problem *pb, const rl_fx_copts *o, rl_fx_csol *out, int max)
{
    run r = {s, pb, o && o->tol > 0 ? o->tol : 1e-12, o && o->max_iter > 0 ? o->max_iter : 60};
    int nu = o && o->nu > 0 ? o->nu : 16, nv = o && o->nv > 0 ? o->nv : 16, n = 0;
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nv; j++) {
            /* cell centres: no start on a periodic seam or a pole */
            double x[3] = {s->umin + (s->umax - s->umin) * (i + 0.5) / nu,
                           s->vmin + (s->vmax - s->vmin) * (j + 0.5) / nv, 0};
            rl_vec3 p, pu, pv;
            if (!s->eval(s->ctx, x[0], x[1], &p, &pu, &pv))
                continue;
            x[2] = pb->start(pb->data, p, rl_v3_cross(pu, pv));
            rl_fx_csol sol;
            if (!isfinite(x[2]) || !newton(&r, x, &sol))
                continue;
            bool dup = false;
            for (int k = 0; k < n && !dup; k++)
                dup = duplicate(&out[k], &sol);
            if (dup)
                continue;
            if (n == max)
                return -1;
            out[n++] = sol;
        }
    return n;
}
