/* cmp_arbiter.c: the arbiter's second method and its rule (cmp_arbiter.h).
 *
 * The scan looks for a root earlier than a claimed first hit with a method
 * unlike the solver's: closed forms list every root (quadric in __float128
 * through rl_arb_prove, plane directly); numeric kinds are marched with
 * 2^14 equal steps over [t0, t1] (sign changes counted in long double),
 * each bracket proven and narrowed by trisection in rl_arb_prove.  A march
 * can step over an even number of roots, so the scan can only prove a
 * root, never its absence: it adds FAILs, it never clears a claim.
 * Parametric surfaces are not scanned (no 1-D function along the ray). */
#include "cmp_arbiter.h"

#include <math.h>
#include <stdio.h>

#define SCAN_STEPS 16384

static bool is_surface(const rl_object *o)
{
    return o->kind != RL_SURF_POLYLINE && o->kind != RL_SURF_POINTS && o->kind != RL_SURF_POLYHEDRON;
}

/* g(t) in double, for the march only (the proof re-evaluates with bounds). */
static double g_plain(const rl_object *o, rl_ray r, double t)
{
    rl_vec3 p = rl_v3_at(r.q, r.v, t);
    if (o->kind == RL_SURF_IMPLICIT) {
        double x[3] = {p.x, p.y, p.z};
        return rl_expr_eval(o->func.f, x);
    }
    double xz[2] = {p.x, p.z};
    return p.y - rl_expr_eval(o->func.f, xz);
}

/* Earliest proven root of object k in [t0, t1]. */
static bool scan_object(const rl_scene *s, int k, rl_ray r, double t0, double t1, rl_arb_root *root, int *nchanges)
{
    const rl_object *o = &s->objects[k];
    if (o->kind == RL_SURF_QUADRIC)
        return rl_arb_prove(s, k, r, t0, t1, root); /* the earlier root in [t0, t1] */
    if (o->kind == RL_SURF_PLANE || o->kind == RL_SURF_POLYGON) {
        double vn = rl_v3_dot(r.v, o->plane.N);
        if (vn == 0)
            return false;
        double t = rl_v3_dot(rl_v3_sub(o->plane.p0, r.q), o->plane.N) / vn, w = 1e-9 * (1 + fabs(t));
        return t - w >= t0 && t + w <= t1 && rl_arb_prove(s, k, r, t - w, t + w, root);
    }
    if (o->kind != RL_SURF_IMPLICIT && o->kind != RL_SURF_EXPLICIT)
        return false;
    double dt = (t1 - t0) / SCAN_STEPS, ta = t0, ga = g_plain(o, r, ta);
    for (int i = 1; i <= SCAN_STEPS; i++) {
        double tb = i == SCAN_STEPS ? t1 : t0 + i * dt, gb = g_plain(o, r, tb);
        if (isfinite(ga) && isfinite(gb) && (ga > 0) != (gb > 0)) {
            ++*nchanges;
            if (rl_arb_prove(s, k, r, ta, tb, root))
                return true;
        }
        ta = tb, ga = gb;
    }
    return false;
}

bool rl_arb_scan(const rl_scene *s, rl_ray r, double t0, double t1, rl_arb_root *root)
{
    bool found = false;
    int nchanges = 0;
    if (!(t1 > t0))
        return false;
    for (int k = 0; k < s->nobjects; k++) {
        rl_arb_root rk;
        if (is_surface(&s->objects[k]) && scan_object(s, k, r, t0, t1, &rk, &nchanges) &&
            (!found || rk.t < root->t)) {
            *root = rk;
            found = true;
            t1 = rk.t_hi; /* later objects need only look before it */
        }
    }
    if (found) {
        char how[sizeof root->how];
        snprintf(how, sizeof how, "scan (%d steps, %d sign changes) then %.200s", SCAN_STEPS, nchanges, root->how);
        snprintf(root->how, sizeof root->how, "%s", how);
    }
    return found;
}

bool rl_arb_prove_hit(const rl_scene *s, rl_ray r, const rl_hit *h, rl_arb_root *root)
{
    double w = fmax(h->err_t, 1e-6 * (1 + fabs(h->t)));
    return rl_arb_prove(s, h->obj, r, h->t - w, h->t + w, root);
}

/* POV-Ray's point proven a root of some object before the solver's hit. */
static bool pov_root_first(const rl_scene *s, rl_ray r, double tmin, double t_sol, const rl_pov_hit *pov,
                           rl_arb_root *root)
{
    double vl = rl_v3_len(r.v);
    double tp = rl_v3_dot(rl_v3_sub(pov->p, r.q), r.v) / (vl * vl);
    double off = rl_v3_len(rl_v3_sub(pov->p, rl_v3_at(r.q, r.v, tp)));
    rl_hit h = {0};
    h.t = tp, h.p = pov->p, h.n = rl_v3_len(pov->n) > 0 ? rl_v3_norm(pov->n) : rl_v3(0, 0, 0);
    for (int k = 0; k < s->nobjects; k++) {
        if (!is_surface(&s->objects[k]))
            continue;
        h.obj = k;
        /* POV-Ray's own error for this object, capped: a wider bracket
         * proves a root that need not be POV-Ray's point */
        double w = fmin(rl_cmp_pov_error(s, k, r, &h) + off, 1e-3 * (1 + fabs(tp) * vl)) / vl;
        if (rl_arb_prove(s, k, r, tp - w, tp + w, root) && root->t_lo >= tmin && root->t_hi < t_sol)
            return true;
    }
    return false;
}

bool rl_arb_judge(const rl_scene *s, rl_ray r, double tmin, const rl_hit *sol, const rl_pov_hit *pov, char *ev,
                  size_t n)
{
    double t_sol = sol ? sol->t - sol->err_t - 1e-12 * (1 + fabs(sol->t)) : INFINITY;
    rl_arb_root root;
    char solv[160];
    if (sol)
        snprintf(solv, sizeof solv, "the solver's first hit t=%.12g on %s", sol->t, s->objects[sol->obj].name);
    else
        snprintf(solv, sizeof solv, "the solver's miss");
    if (pov->hit && pov_root_first(s, r, tmin, t_sol, pov, &root)) {
        snprintf(ev, n, "arbiter: POV-Ray's point is a proven root of %s at t=%.12g in [%.12g, %.12g], inside the "
                 "bounds, before %s: %s", s->objects[root.obj].name, root.t, root.t_lo, root.t_hi, solv, root.how);
        return true;
    }
    if (sol && rl_arb_scan(s, r, tmin, fmin(t_sol, sol->t * (1 - 1e-9)), &root)) {
        snprintf(ev, n, "arbiter: a proven root of %s at t=%.12g in [%.12g, %.12g], inside the bounds, lies before "
                 "%s: %s", s->objects[root.obj].name, root.t, root.t_lo, root.t_hi, solv, root.how);
        return true;
    }
    return false;
}
