/* cmp_arb_prove.c: the arbiter's local certificates (cmp_arbiter.h,
 * rl_arb_prove): a root of one object on the ray, with t in a given
 * interval, inside the object's bounds.
 *
 * Implicit, explicit, plane and polygon: g(t) = f(q + V t) at both ends,
 * in long double with a running error bound; opposite signs that the
 * bounds make certain prove a root between them (g is continuous there:
 * the evaluator refuses an end whose bound is infinite, and a pole inside
 * a bracket this short whose ends are finite would need f's own poles,
 * which the bundled scenes do not have).  Quadric: the closed form in
 * __float128 (products of doubles are exact in its 113 bits).  Parametric:
 * see param_prove.  Bounds: box and half-spaces are convex, so both ends
 * inside means the whole bracket is. */
#include "cmp_arbiter.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

#define U_LD (LDBL_EPSILON / 2)

/* The point q + V t and a bound on each coordinate's rounding. */
static void ray_point(rl_ray r, long double t, long double x[3], long double xe[3])
{
    long double q[3] = {r.q.x, r.q.y, r.q.z}, v[3] = {r.v.x, r.v.y, r.v.z};
    for (int i = 0; i < 3; i++) {
        x[i] = q[i] + v[i] * t;
        xe[i] = 2 * U_LD * (fabsl(q[i]) + 2 * fabsl(v[i] * t));
    }
}

/* Is the point certainly inside psi >= 0 (margin: the point's error)? */
static bool in_bounds(const rl_bounds *b, const long double x[3], long double xe)
{
    if (b->has_box) {
        long double lo[3] = {b->lo.x, b->lo.y, b->lo.z}, hi[3] = {b->hi.x, b->hi.y, b->hi.z};
        for (int i = 0; i < 3; i++)
            if (x[i] - xe < lo[i] || x[i] + xe > hi[i])
                return false;
    }
    for (int h = 0; h < b->nhalf; h++) {
        rl_vec3 n = b->half_n[h];
        long double d = n.x * x[0] + n.y * x[1] + n.z * x[2];
        long double e = 4 * U_LD * (fabsl(n.x * x[0]) + fabsl(n.y * x[1]) + fabsl(n.z * x[2])) +
                        xe * (fabsl(n.x) + fabsl(n.y) + fabsl(n.z));
        if (d + e > b->half_d[h])
            return false;
    }
    return true;
}

/* g(t) with its error bound, for the kinds with an equation in p. */
static long double g_at(const rl_object *o, rl_ray r, long double t, long double *err)
{
    long double x[3], xe[3];
    ray_point(r, t, x, xe);
    switch (o->kind) {
    case RL_SURF_IMPLICIT:
        return rl_arb_eval(o->func.f, x, xe, err);
    case RL_SURF_EXPLICIT: {
        long double xz[2] = {x[0], x[2]}, xze[2] = {xe[0], xe[2]}, ef;
        long double g = x[1] - rl_arb_eval(o->func.f, xz, xze, &ef);
        *err = ef + xe[1] + U_LD * fabsl(g);
        return g;
    }
    default: { /* plane, polygon: (p - p0) o N */
        long double n[3] = {o->plane.N.x, o->plane.N.y, o->plane.N.z}, p0[3] = {o->plane.p0.x, o->plane.p0.y, o->plane.p0.z}, g = 0, m = 0;
        for (int i = 0; i < 3; i++) {
            g += (x[i] - p0[i]) * n[i];
            m += (fabsl(x[i]) + xe[i] + fabsl(p0[i])) * fabsl(n[i]);
        }
        *err = 8 * U_LD * m + (xe[0] * fabsl(n[0]) + xe[1] * fabsl(n[1]) + xe[2] * fabsl(n[2]));
        return g;
    }
    }
}

/* Crossing-number test of the polygon, projected along N's largest axis;
 * the point must be farther than tol from every edge (else unproven). */
static bool in_polygon(const rl_vec3 *vs, const int *idx, int n, rl_vec3 N, const long double x[3], long double tol)
{
    double an[3] = {fabs(N.x), fabs(N.y), fabs(N.z)};
    int drop = an[0] > an[1] ? (an[0] > an[2] ? 0 : 2) : (an[1] > an[2] ? 1 : 2);
    int a = (drop + 1) % 3, b = (drop + 2) % 3;
    bool in = false;
    for (int i = 0; i < n; i++) {
        rl_vec3 p = vs[idx ? idx[i] : i], q = vs[idx ? idx[(i + 1) % n] : (i + 1) % n];
        long double pa = rl_v3_get(p, a), pb = rl_v3_get(p, b), qa = rl_v3_get(q, a), qb = rl_v3_get(q, b);
        long double ea = qa - pa, eb = qb - pb, len = sqrtl(ea * ea + eb * eb);
        long double cr = (x[a] - pa) * eb - (x[b] - pb) * ea;
        long double s = ((x[a] - pa) * ea + (x[b] - pb) * eb) / (len * len);
        if (len > 0 && fabsl(cr) / len <= tol && s >= -tol / len && s <= 1 + tol / len)
            return false; /* on an edge within the error: not decidable here */
        if ((pb > x[b]) != (qb > x[b]) && x[a] < pa + (x[b] - pb) * ea / eb)
            in = !in;
    }
    return in;
}

static bool sign_proof(const rl_object *o, rl_ray r, double t_lo, double t_hi, rl_arb_root *root)
{
    long double e0, e1, g0 = g_at(o, r, t_lo, &e0), g1 = g_at(o, r, t_hi, &e1);
    if (!(fabsl(g0) > e0 && fabsl(g1) > e1) || (g0 > 0) == (g1 > 0))
        return false;
    /* narrow the bracket by trisection so the reported t is tight */
    long double a = t_lo, b = t_hi, ga = g0;
    for (int it = 0; it < 200 && b - a > 4 * LDBL_EPSILON * (1 + fabsl(b)); it++) {
        long double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3, em1, em2;
        long double g1m = g_at(o, r, m1, &em1), g2m = g_at(o, r, m2, &em2);
        if (fabsl(g1m) <= em1 || fabsl(g2m) <= em2)
            break; /* sign no longer certain: keep the bracket proven so far */
        if ((g1m > 0) != (ga > 0))
            b = m1;
        else if ((g2m > 0) != (g1m > 0))
            a = m1, b = m2, ga = g1m;
        else
            a = m2, ga = g2m;
    }
    root->t_lo = (double)a, root->t_hi = (double)b;
    root->t = (double)((a + b) / 2);
    snprintf(root->how, sizeof root->how, "sign change of f: %.3Lg at t=%.12g, %.3Lg at t=%.12g (rounding bounds %.1Lg, %.1Lg)",
             g0, t_lo, g1, t_hi, e0, e1);
    return true;
}

/* The quadric's roots on the line in __float128 (a t^2 + 2 b t + c). */
typedef __float128 qd;

static qd qsqrt(qd x)
{
    if (x <= 0)
        return 0;
    qd y = sqrtl((long double)x);
    return (y + x / y) / 2; /* one Newton step from long double: 113 bits */
}

static int quadric_roots(const rl_quadric *Q, rl_ray r, double t[2], double et[2])
{
    qd qv[3] = {r.q.x, r.q.y, r.q.z}, vv[3] = {r.v.x, r.v.y, r.v.z}, bb[3] = {Q->b.x, Q->b.y, Q->b.z};
    qd a = 0, b = 0, c = -(qd)Q->D, m = fabsl(Q->D);
    for (int i = 0; i < 3; i++) {
        b += bb[i] * vv[i];
        c += 2 * bb[i] * qv[i];
        for (int j = 0; j < 3; j++) {
            a += vv[i] * Q->A[i][j] * vv[j];
            b += qv[i] * Q->A[i][j] * vv[j];
            c += qv[i] * Q->A[i][j] * qv[j];
            m += fabsl((long double)(qv[i] * Q->A[i][j] * qv[j]));
        }
    }
    qd d = b * b - a * c, ed = 1e-31Q * (b * b + (a < 0 ? -a : a) * (m + 1));
    if (a == 0 || d <= ed)
        return 0; /* linear or tangent: no certificate from the closed form */
    qd sd = qsqrt(d), x1 = -b - (b < 0 ? -sd : sd), r1 = x1 / a, r2 = c / x1;
    double w = (double)((qsqrt(d + ed) - qsqrt(d - ed)) / (a < 0 ? -a : a));
    t[0] = (double)(r1 < r2 ? r1 : r2), t[1] = (double)(r1 < r2 ? r2 : r1);
    et[0] = w + 4 * DBL_EPSILON * fabs(t[0]), et[1] = w + 4 * DBL_EPSILON * fabs(t[1]);
    return 2;
}

static bool quadric_proof(const rl_object *o, rl_ray r, double t_lo, double t_hi, rl_arb_root *root)
{
    double t[2], et[2];
    int n = quadric_roots(&o->quadric.Q, r, t, et);
    for (int i = 0; i < n; i++)
        if (t[i] - et[i] >= t_lo && t[i] + et[i] <= t_hi) {
            root->t = t[i], root->t_lo = t[i] - et[i], root->t_hi = t[i] + et[i];
            snprintf(root->how, sizeof root->how, "closed form in __float128: root %d of 2 at t=%.17g (+-%.2g)",
                     i + 1, t[i], et[i]);
            return true;
        }
    return false;
}

bool rl_arb_param_prove(const rl_object *o, rl_ray r, double t_lo, double t_hi, rl_arb_root *root);

bool rl_arb_prove(const rl_scene *s, int k, rl_ray r, double t_lo, double t_hi, rl_arb_root *root)
{
    const rl_object *o = &s->objects[k];
    bool ok;
    root->obj = k;
    switch (o->kind) {
    case RL_SURF_IMPLICIT:
    case RL_SURF_EXPLICIT:
    case RL_SURF_PLANE:
    case RL_SURF_POLYGON: ok = sign_proof(o, r, t_lo, t_hi, root); break;
    case RL_SURF_QUADRIC: ok = quadric_proof(o, r, t_lo, t_hi, root); break;
    case RL_SURF_PARAMETRIC: return rl_arb_param_prove(o, r, t_lo, t_hi, root);
    default: return false; /* meshes, polylines, points: no certificate here */
    }
    if (!ok)
        return false;
    long double x0[3], x1[3], e0[3], e1[3];
    ray_point(r, root->t_lo, x0, e0);
    ray_point(r, root->t_hi, x1, e1);
    long double em = fmaxl(fmaxl(e0[0], e0[1]), fmaxl(e0[2], fmaxl(e1[0], fmaxl(e1[1], e1[2]))));
    if (!in_bounds(&o->bounds, x0, em) || !in_bounds(&o->bounds, x1, em))
        return false;
    if (o->kind == RL_SURF_POLYGON) {
        long double tol = 1e-12L * (1 + fabsl(x0[0]) + fabsl(x0[1]) + fabsl(x0[2])) +
                          rl_v3_len(r.v) * (root->t_hi - root->t_lo);
        long double xm[3], em3[3];
        ray_point(r, root->t, xm, em3);
        if (!in_polygon(o->plane.verts, NULL, o->plane.nverts, o->plane.N, xm, tol))
            return false;
    }
    return true;
}
