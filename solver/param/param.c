/* param.c: what every ray / parametric-surface solver shares.
 *
 * The method table, the defaults, the periodic wrap (1.139), the grid of
 * starts and its sampling rule, and the list of solutions kept sorted by t
 * with duplicates merged.  The multi-start driver runs a method's local run
 * from each start and applies the contract of rl_param.h to what comes back,
 * so newton and gradient differ only in their step.
 */
#include "param_impl.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "rl_linalg.h"
#include "rl_status.h"

const rl_param_method *const rl_param_methods[] = {
    &rl_param_newton,
    &rl_param_gradient,
    &rl_param_interval,
    NULL,
};

rl_param_opts rl_param_opts_resolve(const rl_param_opts *o, int default_iter)
{
    rl_param_opts r = {.eps = 1e-6};
    if (o)
        r = *o;
    if (r.max_iter <= 0)
        r.max_iter = default_iter;
    return r;
}

/* 1.139 with the domain's lower end as origin: without it a run that crosses
 * the seam lands outside [min, max] and is lost at the bound check. */
static double wrap1(double x, double lo, double m)
{
    if (!(m > 0) || !isfinite(x))
        return x;
    double y = fmod(fmod(x - lo, m) + m, m);
    if (y >= m) /* fmod(-tiny + m, m) rounds to m */
        y = 0;
    return lo + y;
}

void rl_param_wrap(const rl_param_fn *fn, double *u, double *v)
{
    *u = wrap1(*u, fn->umin, fn->uperiod);
    *v = wrap1(*v, fn->vmin, fn->vperiod);
}

/* Wrapped into [min, min + m), a point just below min sits near min + m;
 * so for a domain that spans a whole period the wrapped value is always in. */
static bool inside1(double x, double lo, double hi, double m, double tol)
{
    if (x >= lo - tol && x <= hi + tol)
        return true;
    return m > 0 && x - m >= lo - tol && x - m <= hi + tol;
}

bool rl_param_inside(const rl_param_fn *fn, double u, double v, double tol)
{
    return inside1(u, fn->umin, fn->umax, fn->uperiod, tol) &&
           inside1(v, fn->vmin, fn->vmax, fn->vperiod, tol);
}

/* Sampling rule for nu = nv = 0, from the domain and the derivative bounds.
 *
 * Newton from a start converges to the solutions of its cell when the
 * surface is close to its tangent plane over the cell: there the
 * linearization (1.138b) is nearly the surface itself.  The rule takes the
 * fewest starts along a parameter such that, over every cell between
 * neighbouring starts, the interval enclosures of both partials p_u and p_v
 * vary by at most half of their largest magnitude on the surface (they turn
 * by less than about 30 degrees).  The enclosures come from fn->eval_iv over
 * the cell in that parameter, at a few sample values of the other, so the
 * rule sees how fast the surface bends, not just how wide the domain is.
 * Interval overestimation only adds starts.  At least 3 along each
 * parameter (the book's nine), at most GRID_MAX; without eval_iv, 7 (the
 * book's density for angle-like parameters: 1.3 pi in 6 steps). */
#define GRID_MAX 33
#define GRID_SAMPLES 9

/* Enclosures over cell [a, b] of the parameter `along` (0: u, 1: v) at the
 * other parameter's value `at`. */
static void cell_partials(const rl_param_fn *fn, int along, double a, double b, double at, rl_interval pu[3],
                          rl_interval pv[3])
{
    rl_interval cell = rl_iv(a, b), pt = rl_iv_point(at), p[3];
    if (along == 0)
        fn->eval_iv(fn->ctx, cell, pt, p, pu, pv);
    else
        fn->eval_iv(fn->ctx, pt, cell, p, pu, pv);
}

static int grid_rule(const rl_param_fn *fn, int along)
{
    double lo = along ? fn->vmin : fn->umin, hi = along ? fn->vmax : fn->umax;
    double olo = along ? fn->umin : fn->vmin, ohi = along ? fn->umax : fn->vmax;
    if (!(hi - lo > 0))
        return 1;
    if (!fn->eval_iv)
        return 7;
    /* The scale: the largest |p_u|, |p_v| at sample points of the domain. */
    double su = 0, sv = 0;
    for (int i = 0; i < GRID_SAMPLES; i++)
        for (int j = 0; j < GRID_SAMPLES; j++) {
            rl_vec3 p, pu, pv;
            double u = fn->umin + (fn->umax - fn->umin) * i / (GRID_SAMPLES - 1);
            double v = fn->vmin + (fn->vmax - fn->vmin) * j / (GRID_SAMPLES - 1);
            fn->eval(fn->ctx, u, v, &p, &pu, &pv);
            su = fmax(su, rl_v3_len(pu));
            sv = fmax(sv, rl_v3_len(pv));
        }
    if (!(su > 0) || !(sv > 0))
        return 7;
    for (int n = 3; n < GRID_MAX; n++) {
        double h = (hi - lo) / (n - 1);
        bool flat = true;
        for (int c = 0; c < n - 1 && flat; c++)
            for (int j = 0; j < GRID_SAMPLES && flat; j++) {
                rl_interval pu[3], pv[3];
                double at = olo + (ohi - olo) * j / (GRID_SAMPLES - 1);
                cell_partials(fn, along, lo + c * h, lo + (c + 1) * h, at, pu, pv);
                flat = rl_iv_width3(pu) <= 0.5 * su && rl_iv_width3(pv) <= 0.5 * sv;
            }
        if (flat)
            return n;
    }
    return GRID_MAX;
}

void rl_param_grid(const rl_param_fn *fn, const rl_param_opts *o, int *nu, int *nv)
{
    *nu = o->nu > 0 ? o->nu : grid_rule(fn, 0);
    *nv = o->nv > 0 ? o->nv : grid_rule(fn, 1);
}

/* i-th of n points over [lo, hi], both ends included (the book's starts);
 * over a whole period the upper end is the lower one again, so it is left
 * out and the n points spread over [lo, lo + m). */
static double grid1(double lo, double hi, double m, int n, int i)
{
    if (n <= 1)
        return 0.5 * (lo + hi);
    if (m > 0 && hi - lo >= m)
        return lo + m * i / n;
    return lo + (hi - lo) * i / (n - 1);
}

void rl_param_grid_point(const rl_param_fn *fn, int nu, int nv, int k, double *u, double *v)
{
    *u = grid1(fn->umin, fn->umax, fn->uperiod, nu, k / nv);
    *v = grid1(fn->vmin, fn->vmax, fn->vperiod, nv, k % nv);
}

double rl_param_residual(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const double x[3],
                         double r[3], rl_vec3 *pu, rl_vec3 *pv, rl_param_stats *st)
{
    rl_vec3 p;
    fn->eval(fn->ctx, x[1], x[2], &p, pu, pv);
    if (st)
        st->evals++;
    rl_vec3 d = rl_v3_sub(p, rl_v3_at(q, V, x[0]));
    r[0] = d.x;
    r[1] = d.y;
    r[2] = d.z;
    return rl_v3_len2(d);
}

/* Keep the representative the bound check can use: in the domain first,
 * then the smaller residual. */
static bool better(const rl_param_sol *a, const rl_param_sol *b)
{
    bool ain = !(a->flags & RL_PSOL_OUTSIDE), bin = !(b->flags & RL_PSOL_OUTSIDE);
    if (ain != bin)
        return ain;
    return a->J < b->J;
}

/* Same point on the line: within the given tolerance, else within the
 * error bounds of both (so two real crossings 1e-4 apart, as a ray near
 * tangency makes, stay two, while two runs to one root become one).  Two
 * certified solutions are one only where their proven enclosures [t -
 * err, t + err] meet (up to the rounding of the test): a root proven
 * twice lies in both, and distinct roots closer than the estimate rule's
 * absolute 64 ulps of 1 (a ray of length 1e6 crossing a sheet 1e-10
 * thick: its two roots 3e-16 apart in t) stay two. */
static bool same_t(const rl_param_sol *a, const rl_param_sol *b, double tol)
{
    if (!(tol > 0) && (a->flags & b->flags & RL_PSOL_CERTIFIED))
        tol = (a->err + b->err) * (1 + 4 * DBL_EPSILON) + 4 * DBL_EPSILON * fabs(a->t);
    else if (!(tol > 0))
        tol = 4 * (a->err + b->err) + 64 * DBL_EPSILON * (1 + fabs(a->t));
    return fabs(a->t - b->t) <= tol;
}

/* a and b, unresolved both, as one: the hull of their spans, at the point
 * nearer the surface. */
static void join_unresolved(rl_param_sol *a, const rl_param_sol *b)
{
    double lo = fmin(a->t - a->err, b->t - b->err), hi = fmax(a->t + a->err, b->t + b->err);
    if (b->J < a->J) {
        a->u = b->u, a->v = b->v, a->J = b->J;
        a->has_partials = b->has_partials, a->pu = b->pu, a->pv = b->pv;
    }
    a->t = 0.5 * lo + 0.5 * hi;
    a->err = fmax(hi - a->t, a->t - lo);
}

void rl_param_resort(rl_param_sol *sols, int n, int i)
{
    for (int k = i; k + 1 < n && sols[k].t > sols[k + 1].t; k++) {
        rl_param_sol w = sols[k];
        sols[k] = sols[k + 1], sols[k + 1] = w;
    }
    for (int k = i; k > 0 && sols[k - 1].t > sols[k].t; k--) {
        rl_param_sol w = sols[k];
        sols[k] = sols[k - 1], sols[k - 1] = w;
    }
}

int rl_param_insert(rl_param_sol *sols, int n, int max, const rl_param_sol *s, double tol,
                    rl_param_stats *st)
{
    for (int i = 0; i < n; i++) {
        /* an undecided span is never dropped for another solution: two
         * become their hull, one beside a certified root stays beside it */
        int u = ((sols[i].flags & RL_PSOL_UNRESOLVED) != 0) + ((s->flags & RL_PSOL_UNRESOLVED) != 0);
        if (u == 1 || !same_t(&sols[i], s, tol))
            continue;
        if (st)
            st->merged++;
        if (u == 2) {
            join_unresolved(&sols[i], s);
            rl_param_resort(sols, n, i);
        } else if (better(s, &sols[i])) {
            int start = sols[i].start;
            sols[i] = *s;
            /* "first start that reached it" survives a better representative */
            if (start >= 0 && (s->start < 0 || start < s->start))
                sols[i].start = start;
        }
        return n;
    }
    int k = n;
    while (k > 0 && sols[k - 1].t > s->t)
        k--;
    if (n == max) {
        if (st)
            st->truncated = true;
        if (k == max || max == 0)
            return n;
        n--; /* the largest t goes: the first hits matter most */
    }
    memmove(sols + k + 1, sols + k, (size_t)(n - k) * sizeof *sols);
    sols[k] = *s;
    return n + 1;
}

/* First-order error in t at a converged x: the t-part of one more Newton
 * step.  sqrt(J)/|V| alone understates it when the ray meets the surface
 * at a slant; where the system is singular (tangency) that is all there is. */
double rl_param_t_error(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, const double x[3],
                        rl_param_stats *st)
{
    double F[3], d[3];
    rl_vec3 pu, pv;
    double J = rl_param_residual(fn, q, V, x, F, &pu, &pv, st);
    double A[9] = {V.x, -pu.x, -pv.x, V.y, -pu.y, -pv.y, V.z, -pu.z, -pv.z};
    double e = sqrt(J) / fmax(rl_v3_len(V), 1e-300);
    if (rl_solve3(A, F, d, NULL) == RL_OK)
        e = fabs(d[0]);
    return e + DBL_EPSILON * fabs(x[0]);
}

int rl_param_multistart(const rl_param_method *m, const rl_param_fn *fn, rl_vec3 q, rl_vec3 V,
                        double t0, double t1, const rl_param_opts *opts, rl_param_sol *sols,
                        int max, rl_param_stats *stats)
{
    rl_param_stats local = {0};
    rl_param_stats *st = stats ? stats : &local;
    rl_param_opts o = rl_param_opts_resolve(opts, 0);
    if (!(o.eps > 0) || !(t0 <= t1) || isnan(t0) || isnan(t1))
        return -RL_EINVAL;
    int nu, nv, n = 0;
    rl_param_grid(fn, &o, &nu, &nv);
    for (int k = 0; k < nu * nv; k++) {
        double x[3] = {o.t_start, 0, 0}, J;
        int iters = 0;
        rl_param_grid_point(fn, nu, nv, k, &x[1], &x[2]);
        st->starts++;
        int out = m->run(fn, q, V, &o, x, &J, &iters, st);
        if (out == RL_PRUN_LOCAL_MIN) {
            st->rejected_local_min++;
            continue;
        }
        if (out == RL_PRUN_DIVERGED) {
            st->diverged++;
            continue;
        }
        st->converged++;
        if (x[0] < t0 || x[0] > t1)
            continue;
        rl_param_sol s = {
            .t = x[0], .u = x[1], .v = x[2], .J = J,
            .err = rl_param_t_error(fn, q, V, x, st),
            .flags = rl_param_inside(fn, x[1], x[2], o.eps) ? 0 : RL_PSOL_OUTSIDE,
            .start = k,
        };
        n = rl_param_insert(sols, n, max, &s, o.merge_tol, st);
    }
    return n;
}
