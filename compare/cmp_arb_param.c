/* cmp_arb_param.c: the arbiter's certificate for a parametric surface
 * (cmp_arbiter.h): a root (t, u, v) of F = q + V t - p(u, v) = 0.
 *
 * Find it: the (u, v) of a 64 x 64 grid nearest the ray's point at the
 * middle of the bracket, then Newton in long double with a central
 * difference Jacobian (no solver/param/ code, no interval evaluation).
 * Prove it: a degree argument on a small box B around the Newton point x*
 * (Poincare-Bohl): if F(x) never points against L(x) = J (x - x*) on the
 * boundary of B, F has the degree of L (det J != 0), so a root in B.  The
 * test F o L > |err F| |L| runs on 6 x 5 x 5 points of the boundary with
 * F evaluated with its running error bound; the box is 1e-7 wide, where
 * F is linear to about 1e-14 for the smooth bundled surfaces.  This is a
 * sampled argument, not an interval proof: said so in docs/validate.md.
 * The box must lie inside the domain (a periodic parameter is wrapped
 * first; one whose domain is a whole period has no edge) and the point
 * inside the bounds. */
#include "cmp_arbiter.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

#define U_LD (LDBL_EPSILON / 2)

/* F(t, u, v) and its error bound (Euclidean length of the per-component bounds). */
static void resid(const rl_object *o, rl_ray r, const long double x[3], long double F[3], long double *eF)
{
    long double uv[2] = {x[1], x[2]}, z[2] = {0, 0}, q[3] = {r.q.x, r.q.y, r.q.z}, v[3] = {r.v.x, r.v.y, r.v.z};
    long double e2 = 0;
    for (int i = 0; i < 3; i++) {
        long double ep, p = rl_arb_eval(o->param.p[i], uv, z, &ep);
        F[i] = q[i] + v[i] * x[0] - p;
        long double e = ep + 4 * U_LD * (fabsl(q[i]) + fabsl(v[i] * x[0]) + fabsl(p));
        e2 += e * e;
    }
    *eF = sqrtl(e2);
}

static long double det3(long double J[3][3])
{
    return J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
           J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
}

static void jacobian(const rl_object *o, rl_ray r, const long double x[3], long double J[3][3])
{
    for (int c = 0; c < 3; c++) {
        long double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]}, Fp[3], Fm[3], e;
        long double h = 1e-7L * (1 + fabsl(x[c]));
        xp[c] += h, xm[c] -= h;
        resid(o, r, xp, Fp, &e);
        resid(o, r, xm, Fm, &e);
        for (int i = 0; i < 3; i++)
            J[i][c] = (Fp[i] - Fm[i]) / (2 * h);
    }
}

/* Newton from x; false when it does not settle or J is singular. */
static bool newton(const rl_object *o, rl_ray r, long double x[3], long double J[3][3])
{
    for (int it = 0; it < 60; it++) {
        long double F[3], e;
        resid(o, r, x, F, &e);
        jacobian(o, r, x, J);
        long double d = det3(J), dx[3];
        if (!(fabsl(d) > 0))
            return false;
        for (int c = 0; c < 3; c++) { /* Cramer: J dx = -F */
            long double M[3][3];
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    M[i][j] = j == c ? -F[i] : J[i][j];
            dx[c] = det3(M) / d;
        }
        long double step = 0;
        for (int c = 0; c < 3; c++)
            x[c] += dx[c], step = fmaxl(step, fabsl(dx[c]) / (1 + fabsl(x[c])));
        if (step < 1e-17L)
            return true;
    }
    return false;
}

/* The sampled degree argument on the box x* +- h (see the top). */
static bool degree_box(const rl_object *o, rl_ray r, const long double xs[3], long double J[3][3], const long double h[3])
{
    for (int face = 0; face < 6; face++)
        for (int a = 0; a < 5; a++)
            for (int b = 0; b < 5; b++) {
                long double d[3], s[2] = {-1 + a / 2.0L, -1 + b / 2.0L}, x[3], F[3], eF, L[3] = {0, 0, 0};
                int fix = face / 2, k = 0;
                for (int c = 0; c < 3; c++)
                    d[c] = c == fix ? (face % 2 ? 1 : -1) : s[k++];
                for (int c = 0; c < 3; c++)
                    x[c] = xs[c] + d[c] * h[c];
                resid(o, r, x, F, &eF);
                for (int i = 0; i < 3; i++)
                    for (int c = 0; c < 3; c++)
                        L[i] += J[i][c] * d[c] * h[c];
                long double dot = F[0] * L[0] + F[1] * L[1] + F[2] * L[2];
                if (!(dot > eF * sqrtl(L[0] * L[0] + L[1] * L[1] + L[2] * L[2])))
                    return false;
            }
    return true;
}

/* Wrap a periodic parameter into [lo, lo + period), then the box [x-h, x+h]
 * must lie in [lo, hi]. */
static bool in_domain(long double *x, long double h, double lo, double hi, double period)
{
    if (period > 0 && hi - lo >= period)
        return true; /* the domain is the whole period: the box may straddle the seam */
    if (period > 0)
        *x = lo + fmodl(fmodl(*x - lo, period) + period, period);
    return *x - h >= lo && *x + h <= hi;
}

static void grid_start(const rl_object *o, rl_ray r, double t, long double x[3])
{
    rl_vec3 p = rl_v3_at(r.q, r.v, t);
    double best = INFINITY;
    for (int i = 0; i <= 64; i++)
        for (int j = 0; j <= 64; j++) {
            double uv[2] = {o->param.umin + (o->param.umax - o->param.umin) * i / 64, o->param.vmin + (o->param.vmax - o->param.vmin) * j / 64};
            rl_vec3 s = rl_v3(rl_expr_eval(o->param.p[0], uv), rl_expr_eval(o->param.p[1], uv), rl_expr_eval(o->param.p[2], uv));
            double d = rl_v3_len2(rl_v3_sub(s, p));
            if (d < best)
                best = d, x[0] = t, x[1] = uv[0], x[2] = uv[1];
        }
}

bool rl_arb_param_prove(const rl_object *o, rl_ray r, double t_lo, double t_hi, rl_arb_root *root)
{
    long double x[3], J[3][3];
    grid_start(o, r, (t_lo + t_hi) / 2, x);
    if (!newton(o, r, x, J))
        return false;
    long double h[3] = {1e-7L * (1 + fabsl(x[0])), 1e-7L, 1e-7L};
    if (x[0] - h[0] < t_lo || x[0] + h[0] > t_hi)
        return false;
    if (!in_domain(&x[1], h[1], o->param.umin, o->param.umax, o->param.uperiod) || !in_domain(&x[2], h[2], o->param.vmin, o->param.vmax, o->param.vperiod))
        return false;
    jacobian(o, r, x, J);
    if (!degree_box(o, r, x, J, h))
        return false;
    rl_vec3 p = rl_v3_at(r.q, r.v, (double)x[0]);
    double slack = 1e-6 * (1 + rl_v3_len(p));
    const rl_bounds *b = &o->bounds;
    if (b->has_box && (p.x < b->lo.x + slack || p.y < b->lo.y + slack || p.z < b->lo.z + slack ||
                       p.x > b->hi.x - slack || p.y > b->hi.y - slack || p.z > b->hi.z - slack))
        return false;
    for (int k = 0; k < b->nhalf; k++)
        if (rl_v3_dot(b->half_n[k], p) > b->half_d[k] - slack * rl_v3_len(b->half_n[k]))
            return false;
    root->t = (double)x[0], root->t_lo = (double)(x[0] - h[0]), root->t_hi = (double)(x[0] + h[0]);
    snprintf(root->how, sizeof root->how,
             "degree argument on a 1e-7 box of (t,u,v) around t=%.12Lg u=%.10Lg v=%.10Lg, det J %.3Lg", x[0], x[1],
             x[2], det3(J));
    return true;
}
