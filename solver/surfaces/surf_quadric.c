/* Quadrics in closed form (SPEC section 1): a t^2 + 2 b t + c = 0 along the
 * line, both roots with their error bounds; the tangent root is a hit.
 * Coefficients beyond the double range (what is left after the tracer's
 * rescaling of the ray) are not a miss: the whole line is reported
 * undecided.  A gradient no larger than its own error (2 |F11| err, at a
 * cone's apex) defines no normal: flagged undefined. */
#include <float.h>
#include <math.h>

#include "rl_linalg.h"
#include "rl_quadric.h"
#include "surface_impl.h"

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

static int quadric_hits(const rl_object *o, rl_ray r, const rl_solve_opts *cfg, const rl_trace_opts *opts,
                        rl_hit *hits, int max, rl_trace_stats *st)
{
    (void)cfg, (void)opts;
    const rl_quadric *Q = &o->quadric.Q;
    double t[2], err[2];
    bool tangent;
    double ma = max_abs_a(Q);
    int n = balanced_roots(Q, ma, r, t, err, &tangent);
    if (st)
        st->evals++;
    /* c = q F11 q + 2 F21 o q - D is the first to overflow (the direction is
     * balanced); with its terms below 1e300 nothing can: no second look. */
    if (n == 0 && max > 0 && !small_terms(Q, ma, r) && !rl_quadric_line_finite(Q, r)) {
        rl_hit_fill(&hits[0], r, 0, DBL_MAX, rl_v3(0, 0, 0));
        hits[0].flags |= RL_HIT_UNRESOLVED;
        return 1;
    }
    if (n > max)
        n = max;
    for (int i = 0; i < n; i++) {
        rl_vec3 p = rl_v3_at(r.q, r.v, t[i]);
        rl_hit_fill(&hits[i], r, t[i], err[i], rl_quadric_grad(Q, p));
        if (tangent)
            hits[i].flags |= RL_HIT_TANGENT;
        double lim = 6 * ma * hits[i].err;  /* squared: no sqrt; an overflow to inf is defined */
        if (rl_v3_len2(hits[i].N) <= lim * lim)
            hits[i].flags |= RL_HIT_NORMAL_UNDEFINED;
    }
    return n;
}

static bool quadric_residual(const rl_object *o, rl_vec3 p, double *f, double *dist)
{
    return rl_surface_dist(rl_quadric_eval(&o->quadric.Q, p), rl_quadric_grad(&o->quadric.Q, p), f, dist);
}

/* Box of an ellipsoid p A p + 2 b.p - D = 0 (A positive definite): centre
 * c = -A^-1 b, half-width sqrt(k (A^-1)_ii) with k = D + c A c.  Other
 * quadrics are unbounded: false. */
static bool quadric_box(const rl_object *o, rl_vec3 *lo, rl_vec3 *hi)
{
    const rl_quadric_geom *g = &o->quadric;
    if (g->form == RL_QUAD_SPHERE && g->radius > 0) {
        rl_vec3 r = rl_v3(g->radius, g->radius, g->radius);
        *lo = rl_v3_sub(g->center, r);
        *hi = rl_v3_add(g->center, r);
        return true;
    }
    const double (*A)[3] = g->Q.A;
    double m2 = A[0][0] * A[1][1] - A[0][1] * A[1][0], d = rl_det3(&A[0][0]);
    if (!(A[0][0] > 0 && m2 > 0 && d > 0))
        return false;
    double inv[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            inv[i][j] = (A[i1][j1] * A[i2][j2] - A[i1][j2] * A[i2][j1]) / d;
        }
    double b[3] = {g->Q.b.x, g->Q.b.y, g->Q.b.z}, c[3];
    for (int i = 0; i < 3; i++)
        c[i] = -(inv[i][0] * b[0] + inv[i][1] * b[1] + inv[i][2] * b[2]);
    double k = g->Q.D;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            k += c[i] * A[i][j] * c[j];
    if (!(k > 0))
        return false;
    double h[3];
    for (int i = 0; i < 3; i++)
        h[i] = sqrt(k * inv[i][i]) * (1 + 1e-12);
    *lo = rl_v3(c[0] - h[0], c[1] - h[1], c[2] - h[2]);
    *hi = rl_v3(c[0] + h[0], c[1] + h[1], c[2] + h[2]);
    return true;
}

/* An ellipsoid as c + M s: A = L L^T (Cholesky; A of f or of -f positive
 * definite), M = sqrt(k) L^-T, so (p - c) A (p - c) = k |s|^2 = k on the unit
 * sphere s.  For an axis-aligned one M is diag(radii).  False for every
 * other quadric (no natural closed parametrization). */
static bool ellipsoid_frame(const rl_quadric_geom *g, rl_vec3 *c, double M[3][3])
{
    double A[3][3], b[3] = {g->Q.b.x, g->Q.b.y, g->Q.b.z}, D = g->Q.D, sg = g->Q.A[0][0] < 0 ? -1 : 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            A[i][j] = sg * g->Q.A[i][j];
    double L[3][3] = {{0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j <= i; j++) {
            double sum = A[i][j];
            for (int k = 0; k < j; k++)
                sum -= L[i][k] * L[j][k];
            if (i == j && !(sum > 0))
                return false;
            L[i][j] = i == j ? sqrt(sum) : sum / L[j][j];
        }
    /* c = -A^-1 b by the two triangular solves */
    double y[3], x[3];
    for (int i = 0; i < 3; i++) {
        y[i] = -sg * b[i];
        for (int k = 0; k < i; k++)
            y[i] -= L[i][k] * y[k];
        y[i] /= L[i][i];
    }
    for (int i = 2; i >= 0; i--) {
        x[i] = y[i];
        for (int k = i + 1; k < 3; k++)
            x[i] -= L[k][i] * x[k];
        x[i] /= L[i][i];
    }
    double k = sg * D + (x[0] * (A[0][0] * x[0] + A[0][1] * x[1] + A[0][2] * x[2]) +
                  x[1] * (A[1][0] * x[0] + A[1][1] * x[1] + A[1][2] * x[2]) +
                  x[2] * (A[2][0] * x[0] + A[2][1] * x[1] + A[2][2] * x[2]));
    if (!(k > 0))
        return false;
    /* M = sqrt(k) L^-T: column j solves L^T m = sqrt(k) e_j */
    for (int j = 0; j < 3; j++)
        for (int i = 2; i >= 0; i--) {
            double v = i == j ? sqrt(k) : 0;
            for (int r = i + 1; r < 3; r++)
                v -= L[r][i] * M[r][j];
            M[i][j] = v / L[i][i];
        }
    *c = rl_v3(x[0], x[1], x[2]);
    return true;
}

/* s(t, tau) = [sin t sin tau, cos t, sin t cos tau] and its partials
 * (Example 1.13), mapped by M; the normal p_t x p_tau points outward. */
static void ellipsoid_eval(void *ctx, double t, double tau, rl_vec3 *p, rl_vec3 *pt, rl_vec3 *ptau)
{
    rl_vec3 c;
    double M[3][3];
    if (!ellipsoid_frame(&((const rl_object *)ctx)->quadric, &c, M))
        return;
    double st = sin(t), ct = cos(t), sa = sin(tau), ca = cos(tau);
    double s[3][3] = {{st * sa, ct, st * ca}, {ct * sa, -st, ct * ca}, {st * ca, 0, -st * sa}};
    rl_vec3 *out[3] = {p, pt, ptau};
    for (int k = 0; k < 3; k++) {
        if (!out[k])
            continue;
        double r[3];
        for (int i = 0; i < 3; i++)
            r[i] = M[i][0] * s[k][0] + M[i][1] * s[k][1] + M[i][2] * s[k][2];
        *out[k] = k == 0 ? rl_v3_add(c, rl_v3(r[0], r[1], r[2])) : rl_v3(r[0], r[1], r[2]);
    }
}

static void ellipsoid_eval_iv(void *ctx, rl_interval t, rl_interval tau, rl_interval p[3], rl_interval pt[3],
                              rl_interval ptau[3])
{
    rl_vec3 c;
    double M[3][3];
    if (!ellipsoid_frame(&((const rl_object *)ctx)->quadric, &c, M))
        return;
    rl_interval st = rl_iv_sin(t), ct = rl_iv_cos(t), sa = rl_iv_sin(tau), ca = rl_iv_cos(tau);
    rl_interval s[3][3] = {{rl_iv_mul(st, sa), ct, rl_iv_mul(st, ca)},
                           {rl_iv_mul(ct, sa), rl_iv_neg(st), rl_iv_mul(ct, ca)},
                           {rl_iv_mul(st, ca), rl_iv_point(0), rl_iv_neg(rl_iv_mul(st, sa))}};
    rl_interval *out[3] = {p, pt, ptau};
    double cc[3] = {c.x, c.y, c.z};
    for (int k = 0; k < 3; k++)
        for (int i = 0; out[k] && i < 3; i++) {
            rl_interval r = rl_iv_point(k == 0 ? cc[i] : 0);
            for (int j = 0; j < 3; j++)
                r = rl_iv_add(r, rl_iv_mul(rl_iv_point(M[i][j]), s[k][j]));
            out[k][i] = r;
        }
}

/* p = c + M s(t, tau) with s on the unit sphere: the normal M^-T s, here
 * G = cof(M) s = det(M) M^-T s, is exactly parallel to p_t x p_tau (the
 * cofactors in intervals from M's own entries) and, unlike p_t x p_tau,
 * does not vanish at the poles; G_t = cof(M) s_t, G_tau = cof(M) s_tau. */
static void ellipsoid_normal_iv(void *ctx, rl_interval t, rl_interval tau, rl_interval G[3], rl_interval Gt[3],
                                rl_interval Gtau[3])
{
    rl_vec3 c;
    double M[3][3];
    if (!ellipsoid_frame(&((const rl_object *)ctx)->quadric, &c, M))
        return;
    rl_interval st = rl_iv_sin(t), ct = rl_iv_cos(t), sa = rl_iv_sin(tau), ca = rl_iv_cos(tau), C[3][3];
    rl_interval s[3][3] = {{rl_iv_mul(st, sa), ct, rl_iv_mul(st, ca)},
                           {rl_iv_mul(ct, sa), rl_iv_neg(st), rl_iv_mul(ct, ca)},
                           {rl_iv_mul(st, ca), rl_iv_point(0), rl_iv_neg(rl_iv_mul(st, sa))}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            C[i][j] = rl_iv_sub(rl_iv_mul(rl_iv_point(M[i1][j1]), rl_iv_point(M[i2][j2])),
                                rl_iv_mul(rl_iv_point(M[i1][j2]), rl_iv_point(M[i2][j1])));
        }
    rl_interval *out[3] = {G, Gt, Gtau};
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++) {
            out[k][i] = rl_iv_point(0);
            for (int j = 0; j < 3; j++)
                out[k][i] = rl_iv_add(out[k][i], rl_iv_mul(C[i][j], s[k][j]));
        }
}

static bool quadric_params(const rl_object *o, rl_param_fn *fn)
{
    rl_vec3 c;
    double M[3][3];
    if (!ellipsoid_frame(&o->quadric, &c, M))
        return false;
    rl_param_fn f = {ellipsoid_eval, ellipsoid_eval_iv, (void *)o, 0, RL_PI, 0, 2 * RL_PI, 0, 2 * RL_PI,
                     ellipsoid_normal_iv, NULL};
    *fn = f;
    return true;
}

const rl_surface_type rl_surf_quadric = {
    "quadric", RL_FAMILY_CLOSED, true, quadric_hits, rl_surface_any_hit, quadric_residual, quadric_box,
    rl_surface_no_edges, rl_surface_no_grad_bound, quadric_params, rl_surface_no_behind};
