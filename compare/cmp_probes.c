/* cmp_probes.c: POV-Ray's trace() results for the scene's rays against the
 * solver's first hits (docs/validate.md, "probes").
 *
 * Per ray: hit/miss agreement; where both hit, the distance between the
 * points against a tolerance that adds POV-Ray's error for that object
 * (rl_cmp_pov_error) and the solver's own bound (rl_hit.err); the angle
 * between the normals against twice the normal's turn over POV-Ray's error
 * (the local curvature, measured with two neighbour rays).  A disagreement
 * is settled with the surface's own equation and the interval method; see
 * attribute(). */
#include "cmp_impl.h"
#include "rl_lines.h"
#include "cmp_arbiter.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

bool rl_cmp_parse_probe_line(const char *line, rl_pov_hit *ph)
{
    memset(ph, 0, sizeof *ph);
    while (isspace((unsigned char)*line))
        line++;
    if (!strncmp(line, "miss", 4)) {
        for (line += 4; isspace((unsigned char)*line); line++)
            ;
        return *line == 0;
    }
    double v[6];
    for (int i = 0; i < 6; i++) {
        char *end;
        errno = 0;
        v[i] = strtod(line, &end);
        if (end == line || errno == ERANGE || !isfinite(v[i]))
            return false;
        line = end;
    }
    while (isspace((unsigned char)*line))
        line++;
    if (*line)
        return false;
    ph->hit = true;
    ph->p = rl_v3(v[0], v[1], v[2]);
    ph->n = rl_v3(v[3], v[4], v[5]);
    return true;
}

typedef struct probe_list {
    const char *path;
    rl_pov_hit *ph;
    int n, cap;
} probe_list;

static rl_status probe_line(void *ctx, const char *line, int lineno, rl_diag *d)
{
    probe_list *l = ctx;
    if (!rl_grow((void **)&l->ph, &l->cap, l->n + 1, sizeof *l->ph))
        return RL_ENOMEM;
    if (!rl_cmp_parse_probe_line(line, &l->ph[l->n])) {
        rl_diag_set(d, lineno, 1, "%s:%d: expected `x y z nx ny nz` or `miss`", l->path, lineno);
        return RL_ESYNTAX;
    }
    l->n++;
    return RL_OK;
}

rl_status rl_cmp_read_probes(const char *path, rl_pov_hit **out, int *nout, rl_diag *d)
{
    probe_list l = {path, NULL, 0, 0};
    rl_status st = rl_read_lines(path, probe_line, &l, d);
    if (st != RL_OK) {
        free(l.ph);
        l.ph = NULL, l.n = 0;
    }
    *out = l.ph;
    *nout = l.n;
    return st;
}

static rl_ray scene_ray(const rl_scene *s, int i)
{
    rl_ray r = {s->rays[i].q, s->rays[i].v};
    return r;
}

/* The ray's parameter of point p (closest point on the line) and p's
 * distance from the line. */
static double ray_param(rl_ray r, rl_vec3 p, double *off)
{
    double t = rl_v3_dot(rl_v3_sub(p, r.q), r.v) / rl_v3_len2(r.v);
    *off = rl_v3_len(rl_v3_sub(p, rl_v3_at(r.q, r.v, t)));
    return t;
}

/* Local curvature of the hit's surface: the turn of the normal between the
 * hit and the hits of two neighbour rays, per unit of distance. */
static double curvature(const rl_scene *s, rl_ray r, const rl_hit *h)
{
    rl_vec3 v = rl_v3_norm(r.v);
    rl_vec3 a = fabs(v.x) < 0.9 ? rl_v3(1, 0, 0) : rl_v3(0, 1, 0);
    rl_vec3 e1 = rl_v3_norm(rl_v3_cross(v, a)), e2 = rl_v3_cross(v, e1);
    double delta = 1e-4 * (1 + rl_v3_len(h->p)), k = 0;
    rl_vec3 es[2] = {e1, e2};
    for (int i = 0; i < 2; i++) {
        rl_ray rr = {rl_v3_madd(r.q, es[i], delta), r.v};
        rl_hit h2;
        if (!rl_cmp_first_hit(s, rr, NULL, &h2) || h2.obj != h->obj)
            continue;
        double dp = rl_v3_len(rl_v3_sub(h2.p, h->p));
        if (dp > 0)
            k = fmax(k, rl_cmp_angle(h->n, h2.n) / dp);
    }
    return k;
}

/* POV-Ray's normals of closed forms differ from the exact ones by up to
 * 5e-11 rad in the bundled scenes (measured: more than double rounding
 * explains, origin not traced); the floor is twenty times that. */
#define RL_CMP_NORMAL_FLOOR 1e-9

typedef struct ray_eval {
    bool sol_hit;
    rl_hit hs;
    double tol;       /* hit-point tolerance */
} ray_eval;

/* What POV-Ray returned, read by the equations (attribution rule 3):
 * missed, beyond its accuracy, on no solution, outside the bounds, a later
 * root.  hc is the certified first hit when cert_hit. */
typedef struct pov_reading {
    const char *what;
    bool later_root;   /* POV-Ray's point is a later root of the line */
    bool off_root;     /* POV-Ray's point is farther from every root than its accuracy */
    int kobj;          /* the object it concerns, -1 unknown */
} pov_reading;

static void read_pov(const rl_scene *s, rl_ray ray, const rl_pov_hit *pov, const rl_hit *hc, bool cert_hit,
                     const char *ev_cert, pov_reading *pr, char *ev_pov, size_t nev)
{
    pr->later_root = pr->off_root = false;
    pr->kobj = cert_hit ? hc->obj : -1;
    rl_hit roots[RL_MAX_HITS];
    int nr = rl_cmp_line_roots(s, ray, roots, RL_MAX_HITS);
    if (!pov->hit) {
        pr->what = "missed a certified hit";
        snprintf(ev_pov, nev, "POV-Ray: miss; %s", ev_cert);
    } else {
        double off, tp = ray_param(ray, pov->p, &off);
        /* nearest root on the line, and which object POV-Ray's point lies on */
        int best = -1;
        double bd = INFINITY;
        for (int k = 0; k < nr; k++) {
            double dd = fabs(roots[k].t - tp) * rl_v3_len(ray.v);
            if (dd < bd) {
                bd = dd;
                best = k;
            }
        }
        char res[160] = "";
        int rk = best >= 0 ? roots[best].obj : pr->kobj;
        double f, dist;
        if (rk >= 0 && rl_cmp_residual(&s->objects[rk], pov->p, &f, &dist))
            snprintf(res, sizeof res, "; f(POV point) on %s = %.3g, distance to the surface %.3g",
                     s->objects[rk].name, f, dist);
        double tol_k = best >= 0 ? rl_cmp_pov_error(s, roots[best].obj, ray, &roots[best]) + roots[best].err : 0;
        bool first = best >= 0 && cert_hit && roots[best].obj == hc->obj && fabs(roots[best].t - hc->t) <= hc->err_t + roots[best].err_t;
        pr->off_root = bd > tol_k + off;
        if (first && bd > tol_k + off) {
            pr->what = "returned the first hit beyond its accuracy";
            snprintf(ev_pov, nev,
                     "POV-Ray: t=%.9g [%.9g %.9g %.9g]%s; the certified first root t=%.9g is %.3g away "
                     "(allowed %.2g by its accuracy)",
                     tp, pov->p.x, pov->p.y, pov->p.z, res, hc->t, bd, tol_k);
        } else if (best < 0 || bd > tol_k + off) {
            pr->what = "returned a point on no solution";
            snprintf(ev_pov, nev,
                     "POV-Ray: t=%.9g [%.9g %.9g %.9g], off the ray by %.2g%s; nearest root on the line "
                     "t=%.9g is %.3g away (allowed %.2g); %s",
                     tp, pov->p.x, pov->p.y, pov->p.z, off, res, best >= 0 ? roots[best].t : NAN, bd, tol_k, ev_cert);
        } else if (roots[best].flags & (RL_HIT_OUTSIDE | RL_HIT_BEHIND)) {
            pr->what = "returned a root outside the bounds";
            snprintf(ev_pov, nev, "POV-Ray: t=%.9g, the root t=%.9g of %s is %s%s; %s", tp,
                     roots[best].t, s->objects[roots[best].obj].name,
                     roots[best].flags & RL_HIT_BEHIND ? "behind the ray's start" : "outside its bounds", res,
                     ev_cert);
        } else {
            pr->later_root = cert_hit && tp > hc->t;
            pr->what = pr->later_root ? "skipped the first hit" : "returned another root";
            int rank = 0;
            for (int k = 0; k <= best; k++)
                rank += !(roots[k].flags & (RL_HIT_OUTSIDE | RL_HIT_BEHIND));
            snprintf(ev_pov, nev, "POV-Ray: t=%.9g = valid root #%d on %s%s; %s (the certified root POV-Ray skipped)",
                     tp, rank, s->objects[roots[best].obj].name, res, ev_cert);
        }
        if (pr->kobj < 0)
            pr->kobj = rk;
    }
}

/* The blame for what POV-Ray returned (attribution rule 4); mech says why. */
static rl_blame explain(const rl_scene *s, rl_ray ray, const rl_pov_hit *pov, const pov_reading *pr, const rl_hit *hc,
                        bool cert_hit, char *mech, size_t nmech)
{
    /* 3. Does a known POV-Ray failure explain it?  Numeric objects (its
     * isosurface and parametric are not guaranteed), or a quadric tangent
     * within the rounding of POV-Ray's discriminant.  Otherwise POV-Ray's
     * closed forms cannot be this far off: the input is doctored or the
     * scene was translated wrongly. */
    int kobj = pr->kobj;
    rl_blame b = RL_BLAME_INPUT;
    snprintf(mech, nmech, "no POV-Ray failure mode explains it for this kind (closed form): altered input or a wrong translation");
    if (kobj >= 0 && rl_cmp_is_numeric(&s->objects[kobj])) {
        b = RL_BLAME_POVRAY;
        snprintf(mech, nmech, "POV-Ray %s (accuracy %g) is not guaranteed to find the first root",
                 s->objects[kobj].kind == RL_SURF_PARAMETRIC ? "parametric" : "isosurface",
                 rl_cmp_accuracy(s, kobj));
    } else if (kobj >= 0 && s->objects[kobj].kind == RL_SURF_QUADRIC) {
        double disc, de;
        /* Tangent to the first object: POV-Ray's d <= 0 test drops that
         * root, and the ray goes on to miss, or to the next surface. */
        if (rl_cmp_quadric_tangent(s, kobj, ray, &disc, &de) && (!pov->hit || pr->later_root)) {
            b = RL_BLAME_POVRAY;
            snprintf(mech, nmech, "tangent ray: discriminant %.3g within its rounding %.3g, POV-Ray's d <= 0 is a miss",
                     disc, de);
        }
    }
    /* An isosurface's point lies within its accuracy of a crossing: the
     * bisection keeps the first bracket the gradient bound cannot exclude,
     * and povgen's max_gradient is a proven bound.  A point farther from
     * every root is no failure mode of it: altered input or a wrong
     * translation (a parametric's enclosure has no such guarantee). */
    if (b == RL_BLAME_POVRAY && pr->off_root && s->objects[kobj].kind != RL_SURF_PARAMETRIC) {
        b = RL_BLAME_INPUT;
        snprintf(mech, nmech, "an isosurface (proven max_gradient) answers within its accuracy %g of a crossing: "
                 "altered input or a wrong translation", rl_cmp_accuracy(s, kobj));
    }
    /* The certified first hit lies on an edge of a polygon or mesh face:
     * a ray through the boundary of two faces (or touching a solid at an
     * edge) is a hit by the book's definition, and POV-Ray's triangle and
     * polygon tests may drop such boundary points. */
    double edge;
    if (b == RL_BLAME_INPUT && cert_hit && (!pov->hit || pr->later_root) &&
        rl_cmp_on_edge(&s->objects[hc->obj], hc->p, 4 * hc->err + 1e-12 * (1 + rl_v3_len(hc->p)), &edge)) {
        b = RL_BLAME_POVRAY;
        snprintf(mech, nmech, "the first hit lies on a face's edge (%.2g from it): a boundary point POV-Ray's "
                 "triangle test can drop", edge);
    }
    return b;
}

/* Settle a disagreement on ray i (docs/validate.md, attribution rules).
 * Returns the blame, and appends the finding with its evidence. */
static rl_blame attribute(const rl_scene *s, int i, const ray_eval *ev, const rl_pov_hit *pov, rl_cmp_result *r)
{
    rl_ray ray = scene_ray(s, i);
    /* 0. The independent arbiter (cmp_arbiter.h) first: a root proven
     * before the solver's first hit makes the solver wrong, whatever the
     * interval method below says (that is the solver's own code). */
    char ev_arb[RL_CMP_TEXT];
    if (rl_arb_judge(s, ray, RL_POV_MIN_ISECT_DEPTH / rl_v3_len(ray.v), ev->sol_hit ? &ev->hs : NULL, pov, ev_arb,
                     sizeof ev_arb)) {
        rl_cmp_add_finding(r, "probes", i, -1, -1, RL_BLAME_SOLVER, "a proven root before the solver's hit", "%s", ev_arb);
        return RL_BLAME_SOLVER;
    }
    rl_hit hc;
    bool cert_hit = rl_cmp_first_hit(s, ray, rl_method_default(), &hc);
    bool cert_sure = !cert_hit || rl_cmp_hit_certain(s, &hc);
    char ev_sol[160], ev_cert[200], ev_pov[1024];
    const rl_hit *hs = &ev->hs;
    if (ev->sol_hit)
        snprintf(ev_sol, sizeof ev_sol, "solver: %s at t=%.9g [%.9g %.9g %.9g] (err %.2g)",
                 s->objects[hs->obj].name, hs->t, hs->p.x, hs->p.y, hs->p.z, hs->err);
    else
        snprintf(ev_sol, sizeof ev_sol, "solver: miss");
    if (cert_hit)
        snprintf(ev_cert, sizeof ev_cert, "interval method: %s at t=%.9g (err %.2g, %s)", s->objects[hc.obj].name,
                 hc.t, hc.err_t, rl_cmp_hit_certain(s, &hc) ? "certified" : "NOT certified");
    else
        snprintf(ev_cert, sizeof ev_cert, "interval method: no root in the bounds (certified miss)");

    /* 1. Is the solver's answer the guaranteed one? */
    bool solver_right = cert_sure && ev->sol_hit == cert_hit &&
                        (!cert_hit || (hs->obj == hc.obj && fabs(hs->t - hc.t) * rl_v3_len(ray.v) <=
                                                                 hs->err + hc.err + ev->tol));
    if (!cert_sure) {
        rl_cmp_add_finding(r, "probes", i, -1, -1, RL_BLAME_UNKNOWN, "no certified answer",
                           "%s; %s; POV-Ray: %s", ev_sol, ev_cert, pov->hit ? "hit" : "miss");
        return RL_BLAME_UNKNOWN;
    }
    if (!solver_right) {
        rl_cmp_add_finding(r, "probes", i, -1, -1, RL_BLAME_SOLVER, "the solver's first hit is not the certified one",
                           "%s; %s", ev_sol, ev_cert);
        return RL_BLAME_SOLVER;
    }

    /* 2. The solver is right: what did POV-Ray return, by the equations? */
    pov_reading pr;
    read_pov(s, ray, pov, &hc, cert_hit, ev_cert, &pr, ev_pov, sizeof ev_pov);
    /* 3. Does a known POV-Ray failure explain it? */
    char mech[200];
    rl_blame b = explain(s, ray, pov, &pr, &hc, cert_hit, mech, sizeof mech);
    /* 4. Upholding the solver against POV-Ray on a numeric object needs its
     * hit proven by the arbiter too: "certified" above is its own code. */
    rl_arb_root own;
    if (b == RL_BLAME_POVRAY && ev->sol_hit && rl_cmp_is_numeric(&s->objects[hs->obj]) &&
        !rl_arb_prove_hit(s, ray, hs, &own)) {
        b = RL_BLAME_UNKNOWN;
        snprintf(mech, sizeof mech, "the arbiter cannot prove the solver's hit (no certificate inside the domain and "
                 "bounds), so POV-Ray is not proven wrong");
    }
    rl_cmp_add_finding(r, "probes", i, -1, -1, b, pr.what, "%s; %s; %s", ev_pov, ev_sol, mech);
    return b;
}

rl_status rl_cmp_probes(const rl_scene *s, const rl_pov_hit *ph, int n, rl_cmp_result *r)
{
    int nr = s->nrays;
    if (n != nr) {
        /* a truncated (or overlong) output is no evidence: ERROR, not FAIL */
        rl_cmp_check *c = rl_cmp_add_check(r, "probes", "ray count", fabs((double)(n - nr)), 0, 0, 0, 0,
                                           "%s, pass probes: POV-Ray wrote %d lines for %d rays (must be equal)",
                                           r->scene, n, nr);
        if (c)
            c->verdict = RL_ERROR;
    }
    int m = n < nr ? n : nr;
    double *ratio = calloc((size_t)m + 1, sizeof *ratio), *dist = calloc((size_t)m + 1, sizeof *dist);
    double *ang = calloc((size_t)m + 1, sizeof *ang), *aratio = calloc((size_t)m + 1, sizeof *aratio);
    if (!ratio || !dist || !ang || !aratio) {
        free(ratio), free(dist), free(ang), free(aratio);
        return RL_ENOMEM;
    }
    int nboth = 0, nagree = 0, nblame[5] = {0};
    double tol_min = INFINITY, tol_max = 0, atol_max = 0;
    for (int i = 0; i < m; i++) {
        rl_ray ray = scene_ray(s, i);
        ray_eval ev;
        memset(&ev, 0, sizeof ev);
        ev.sol_hit = rl_cmp_first_hit(s, ray, NULL, &ev.hs);
        const rl_pov_hit *pov = &ph[i];
        if (!ev.sol_hit && !pov->hit) {
            nagree++;
            continue;
        }
        if (ev.sol_hit) {
            ev.tol = rl_cmp_pov_error(s, ev.hs.obj, ray, &ev.hs) + ev.hs.err;
        }
        if (ev.sol_hit && pov->hit) {
            double d = rl_v3_len(rl_v3_sub(pov->p, ev.hs.p));
            if (d <= ev.tol) {
                nagree++;
                dist[nboth] = d;
                ratio[nboth] = d / ev.tol;
                double e_pov = ev.tol - ev.hs.err;
                double atol = 2 * curvature(s, ray, &ev.hs) * e_pov + RL_CMP_NORMAL_FLOOR;
                ang[nboth] = rl_cmp_angle(rl_v3_norm(pov->n), ev.hs.n);
                aratio[nboth] = ang[nboth] / atol;
                if (ang[nboth] > atol)
                    rl_cmp_add_finding(r, "probes", i, -1, -1, RL_BLAME_UNKNOWN, "normals differ",
                                       "angle %.3g rad > %.3g; POV-Ray [%.9g %.9g %.9g], solver [%.9g %.9g %.9g]",
                                       ang[nboth], atol, pov->n.x, pov->n.y, pov->n.z, ev.hs.n.x, ev.hs.n.y, ev.hs.n.z);
                tol_min = fmin(tol_min, ev.tol);
                tol_max = fmax(tol_max, ev.tol);
                atol_max = fmax(atol_max, atol);
                nboth++;
                continue;
            }
        }
        nblame[attribute(s, i, &ev, pov, r)]++;
    }
    char intro[96];
    snprintf(intro, sizeof intro, "%d of %d rays agree (hit/miss and point); %d disagree", nagree, m, m - nagree);
    rl_cmp_add_blame_checks(r, "probes", "disagreements", nblame, intro, "rays", "; listed below");
    if (nboth > 0) {
        rl_cmp_stats_t sd, sr, sa, sar;
        rl_cmp_stats(dist, nboth, &sd);
        rl_cmp_stats(ratio, nboth, &sr);
        rl_cmp_stats(ang, nboth, &sa);
        rl_cmp_stats(aratio, nboth, &sar);
        rl_cmp_add_check(r, "probes", "hit distance / tolerance", sr.max, 1, 1, 0, 0.05,
                         "max %.3g, p95 %.3g, RMS %.3g over %d hits; tolerance per ray = POV-Ray error "
                         "(accuracy, or rounding of its closed form) + solver err = %.3g .. %.3g; worst ratio %.3g "
                         "(limit 1)",
                         sd.max, sd.p95, sd.rms, nboth, tol_min, tol_max, sr.max);
        rl_cmp_add_check(r, "probes", "normal angle / tolerance", sar.max, 1, 1, 0, 0.05,
                         "max %.3g rad, p95 %.3g, RMS %.3g; tolerance per ray = 2 x curvature x POV-Ray error "
                         "+ %.0e (floor), up to %.3g rad; worst ratio %.3g (limit 1)",
                         sa.max, sa.p95, sa.rms, RL_CMP_NORMAL_FLOOR, atol_max, sar.max);
    }
    free(ratio), free(dist), free(ang), free(aratio);
    return RL_OK;
}
