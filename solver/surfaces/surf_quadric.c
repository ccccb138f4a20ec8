/* Quadrics in closed form (SPEC section 1): a t^2 + 2 b t + c = 0 along the
 * line, both roots with their error bounds; the tangent root is a hit.
 * Coefficients beyond the double range (what is left after the tracer's
 * rescaling of the ray) are not a miss: the whole line is reported
 * undecided.  A gradient no larger than its own error (2 |F11| err, at a
 * cone's apex) defines no normal: flagged undefined. */
#include <float.h>

#include "rl_quadric.h"
#include "rl_trace.h"

static double max_abs_a(const rl_quadric *Q)
{
    double m = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m = fabs(Q->A[i][j]) > m ? fabs(Q->A[i][j]) : m;  /* not fmax: a call */
    return m;
}

/* The roots with the direction scaled by 2^k so that |F11| |V|^2 ~ 1: a
 * sphere of radius 1e-147 (|F11| = 1e294) or 1e150 would otherwise
 * overflow or underflow a = V F11 V and b^2 inside the double-double
 * arithmetic.  Exact (a power of two), so the roots are those of the ray
 * itself, t = t' 2^k; left alone within 2^+-16. */
static int balanced_roots(const rl_quadric *Q, double ma, rl_ray r, double t[2], double err[2], bool *tangent)
{
    double mv = rl_v3_max_abs_(r.v), mag = ma * mv * mv;
    int ea, ev, k = 0;
    if (mag >= 0x1p-32 && mag < 0x1p32)  /* the common case: no library call */
        return rl_quadric_roots(Q, r, t, err, tangent);
    if (ma > 0 && mv > 0) {
        frexp(ma, &ea);
        frexp(mv, &ev);
        k = -(ea + 2 * ev) / 2;
    }
    if (k <= 16 && k >= -16)
        return rl_quadric_roots(Q, r, t, err, tangent);
    rl_ray u = {r.q, rl_v3(ldexp(r.v.x, k), ldexp(r.v.y, k), ldexp(r.v.z, k))};
    int n = rl_quadric_roots(Q, u, t, err, tangent);
    for (int i = 0; i < n; i++)
        t[i] = ldexp(t[i], k), err[i] = ldexp(err[i], k);
    return n;
}

static bool small_terms(const rl_quadric *Q, double ma, rl_ray r)
{
    double mq = rl_v3_max_abs_(r.q), mb = rl_v3_max_abs_(Q->b);
    return ma * mq * mq < 1e300 && mb * mq < 1e300 && fabs(Q->D) < 1e300 && mq < 1e300;
}

static int quadric_hits(const rl_object *o, rl_ray r, const rl_solve_cfg *cfg, const rl_trace_opts *opts,
                        rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)cfg, (void)opts;
    double t[2], err[2];
    bool tangent;
    double ma = max_abs_a(&o->quad);
    int n = balanced_roots(&o->quad, ma, r, t, err, &tangent);
    if (st)
        st->evals++;
    /* c = q F11 q + 2 F21 o q - D is the first to overflow (the direction is
     * balanced); with its terms below 1e300 nothing can: no second look. */
    if (n == 0 && max > 0 && !small_terms(&o->quad, ma, r) && !rl_quadric_line_finite(&o->quad, r)) {
        rl_hit_fill(&hits[0], o, r, 0, DBL_MAX, rl_v3(0, 0, 0));
        hits[0].flags |= RL_HIT_UNRESOLVED;
        return 1;
    }
    if (n > max)
        n = max;
    for (int i = 0; i < n; i++) {
        rl_vec3 p = rl_v3_at(r.q, r.v, t[i]);
        rl_hit_fill(&hits[i], o, r, t[i], err[i], rl_quadric_grad(&o->quad, p));
        if (tangent)
            hits[i].flags |= RL_HIT_TANGENT;
        double lim = 6 * ma * hits[i].err;  /* squared: no sqrt; an overflow to inf is defined */
        if (rl_v3_len2(hits[i].N) <= lim * lim)
            hits[i].flags |= RL_HIT_NORMAL_UNDEFINED;
    }
    return n;
}

const rl_surface_type rl_surf_quadric = {"quadric", quadric_hits};
