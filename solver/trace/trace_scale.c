/* trace_scale.c: any finite direction length and origin, and no NaN out
 * (contract in trace_impl.h).
 *
 * Direction.  The quadric's a = V F V overflows for |V| ~ 1e160 and
 * underflows for 1e-160; the implicit solvers' tolerances are relative to
 * |V|.  p(t) = q + V t = q + (V 2^-e)(t 2^e), and scaling by 2^e is exact,
 * so the solvers see a direction of length ~1 and the answer maps back with
 * no rounding.
 *
 * Origin.  A ray that starts at 1e150 and passes the unit sphere at the
 * origin: c = q F q loses the sphere entirely (and overflows from ~1e154),
 * and no double t near 1e150 can say where on the sphere it hits.  So the
 * origin moves along the line to q' = q + V s, the line's point nearest the
 * coordinate origin, computed with fma (one rounding, of the small result:
 * q' is as accurate as a point near the objects can be); the solvers work
 * in t' = t - s and the hit points come out of q' + V t'.  t = s + t' keeps
 * its rounding in err_t.
 *
 * Within 2^+-32 of a unit direction and for origins within 2^16 of the
 * coordinate origin or not 2^20 times farther out than the line passes,
 * nothing moves: the results are those of the
 * plain ray bit for bit (the book's dt in units of t included).
 */
#include "trace_impl.h"

#include <float.h>
#include <math.h>

#define SCALE_LIMIT 32
#define SHIFT_RATIO 0x1p20
#define SHIFT_FROM 0x1p16   /* origins nearer than this stay put */

static bool finite3(rl_vec3 a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }
static double max_abs(rl_vec3 a) { return rl_v3_max_abs_(a); }

/* Results the caller can print: never NaN or Inf. */
static inline void sanitize(rl_hit *h)
{
    /* One test for the common case: a sum of finite numbers that is finite
     * (a NaN or Inf anywhere makes it so; an overflow only sends a finite
     * hit the long way), and a normal that is not zero. */
    double sum = h->t + h->err_t + h->err + h->residual + h->p.x + h->p.y + h->p.z + h->N.x + h->N.y + h->N.z;
    if (isfinite(sum) && (h->n.x != 0 || h->n.y != 0 || h->n.z != 0) && !(h->flags & RL_HIT_NORMAL_UNDEFINED))
        return;
    if (!isfinite(h->t) || !finite3(h->p) || !isfinite(h->err_t) || !isfinite(h->err)) {
        h->flags |= RL_HIT_UNRESOLVED;
        /* t overflowed: the roots lie beyond the double range, in that
         * direction; t NaN or no finite error bound: anywhere. */
        h->err_t = isfinite(h->t) || isnan(h->t) || isnan(h->err_t) ? DBL_MAX : 0;
        h->t = isnan(h->t) ? 0 : h->t > 0 ? DBL_MAX : -DBL_MAX;
        h->p = rl_v3(0, 0, 0);
    }
    if (!(h->flags & RL_HIT_UNRESOLVED) && (!finite3(h->N) || (h->n.x == 0 && h->n.y == 0 && h->n.z == 0)))
        h->flags |= RL_HIT_NORMAL_UNDEFINED;
    if (h->flags & (RL_HIT_NORMAL_UNDEFINED | RL_HIT_UNRESOLVED))
        h->N = h->n = rl_v3(0, 0, 0);
    if (!isfinite(h->err_t))
        h->err_t = DBL_MAX;
    if (!isfinite(h->err))
        h->err = DBL_MAX;
    if (!isfinite(h->residual))
        h->residual = DBL_MAX;
}

/* The shift s of the origin (0: none) for a ray whose direction is ~unit. */
static double shift_of(rl_ray r, rl_vec3 *q2)
{
    if (max_abs(r.q) < SHIFT_FROM)
        return 0;  /* the point's rounding is under 2^-36 anyway: no work */
    double s = -rl_v3_dot(r.q, r.v) / rl_v3_dot(r.v, r.v);
    rl_vec3 q = rl_v3(fma(r.v.x, s, r.q.x), fma(r.v.y, s, r.q.y), fma(r.v.z, s, r.q.z));
    if (!isfinite(s) || !finite3(q) || !(max_abs(r.q) > SHIFT_RATIO * fmax(max_abs(q), DBL_MIN)))
        return 0;
    *q2 = q;
    return s;
}

/* The moved origin q' is on the line up to its rounding, dq (half an ulp
 * per component): a line that far off moves a root by N o dq / (N o u)
 * (first order; near a tangency that is large, as it should be) and the
 * point by that plus |dq|.  Where the first order does not hold (a tangent
 * or multiple root, no normal) the hit becomes an undecided span. */
static void shift_error(rl_hit *h, rl_vec3 u, rl_vec3 dq)
{
    if (h->flags & RL_HIT_UNRESOLVED)
        return;
    double nu = fabs(rl_v3_dot(h->N, u));
    double ndq = fabs(h->N.x) * dq.x + fabs(h->N.y) * dq.y + fabs(h->N.z) * dq.z;
    if ((h->flags & (RL_HIT_TANGENT | RL_HIT_NORMAL_UNDEFINED)) || !(nu > 0)) {
        h->flags |= RL_HIT_UNRESOLVED;
        return;
    }
    double dt = 2 * ndq / nu;  /* 2: the first order, with margin */
    h->err_t += dt;
    h->err += rl_v3_len(dq) + dt * rl_v3_len_safe(u);
}

static double half_ulp(double x) { return 0.5 * (nextafter(fabs(x), INFINITY) - fabs(x)); }

/* t' = t 2^e - s mapped back: t = (s + t') 2^-e, with the rounding of the
 * sum in err_t; rounded up where it lands among the subnormals. */
static void map_back(rl_hit *h, int e, double s)
{
    double t = s + h->t;
    double et = h->err_t + (s != 0 ? DBL_EPSILON * fabs(t) : 0);
    h->t = ldexp(t, -e);
    double eb = ldexp(et, -e);
    h->err_t = eb < DBL_MIN && et > 0 ? nextafter(eb, INFINITY) : eb;
}

bool rl_trace_behind(const rl_surface_type *type, const rl_object *o, rl_ray r, double tmin)
{
    double mv = max_abs(r.v);
    return mv >= 0x1p-32 && mv < 0x1p32 && max_abs(r.q) < SHIFT_FROM && type->behind(o, r, tmin);
}

int rl_trace_scaled(const rl_surface_type *type, const rl_object *o, rl_ray r, rl_solve_opts *cfg,
                    const rl_trace_opts *opts, rl_hit *hits, int max, rl_trace_stats *st)
{
    int e = 0, n;
    double mv = max_abs(r.v);
    if (mv >= 0x1p-32 && mv < 0x1p32 && max_abs(r.q) < SHIFT_FROM) {  /* the common case, first */
        n = type->line_hits(o, r, cfg, opts, hits, max, st);
        for (int i = 0; i < n; i++)
            sanitize(&hits[i]);
        return n;
    }
    if (!(mv >= 0x1p-32 && mv < 0x1p32))  /* compared first: frexp is a call */
        frexp(mv, &e);
    rl_ray u = r;
    if (e)
        u.v = rl_v3(ldexp(r.v.x, -e), ldexp(r.v.y, -e), ldexp(r.v.z, -e));
    double s = shift_of(u, &u.q);
    if (e == 0 && s == 0) {
        n = type->line_hits(o, r, cfg, opts, hits, max, st);
    } else {
        rl_trace_opts so = {{0}, 0, false};
        if (opts)
            so = *opts;
        so.tmin = ldexp(so.tmin, e) - s;
        cfg->dt = ldexp(cfg->dt, e);
        cfg->eps = ldexp(cfg->eps, e);
        n = type->line_hits(o, u, cfg, &so, hits, max, st);
        rl_vec3 dq = rl_v3(half_ulp(u.q.x), half_ulp(u.q.y), half_ulp(u.q.z));
        for (int i = 0; i < n; i++) {
            if (s != 0)
                shift_error(&hits[i], u.v, dq);
            map_back(&hits[i], e, s);
        }
    }
    for (int i = 0; i < n; i++)
        sanitize(&hits[i]);
    return n;
}
