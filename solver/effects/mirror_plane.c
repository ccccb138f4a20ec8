/* Mirror images of points and segments in a plane mirror {p0, V, W}
 * (SPEC 5.2): the exact linear systems 1.148a/b and the geometric
 * construction 1.149/1.150, computed independently so that each checks the
 * other, and the segment images of Table 1.7. */
#include <math.h>
#include <stddef.h>

#include "effect_impl.h"
#include "rl_linalg.h"

/* Solve c0 x + c1 y + c2 z = r for [x y z] (the book's row form
 * r [c0; c1; c2]^-1). */
static rl_status solve_cols(rl_vec3 c0, rl_vec3 c1, rl_vec3 c2, rl_vec3 r, double x[3])
{
    const double A[9] = {c0.x, c1.x, c2.x, c0.y, c1.y, c2.y, c0.z, c1.z, c2.z};
    const double b[3] = {r.x, r.y, r.z};
    return rl_solve3(A, b, x, NULL);
}

static rl_vec3 unit_normal(const rl_fx_mirror *m)
{
    return rl_v3_norm(rl_v3_cross(m->V, m->W));
}

/* q0 = q + 2((p0 - q) o N^) N^ (1.149). */
static rl_vec3 mirror_point(const rl_fx_mirror *m, rl_vec3 q)
{
    rl_vec3 n = unit_normal(m);
    return rl_v3_madd(q, n, 2 * rl_v3_dot(rl_v3_sub(m->p0, q), n));
}

rl_status rl_mirror_exact(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 q, rl_fx_image *out)
{
    rl_vec3 n = unit_normal(m), S = obs.pos, q0 = mirror_point(m, q);
    double x[3];
    if (obs.far) {
        /* 1.148b: [t tau lambda] = (q - p0) [V; W; 2 (S o N^) N^ - S]^-1 */
        rl_vec3 c2 = rl_v3_sub(rl_v3_scale(n, 2 * rl_v3_dot(S, n)), S);
        rl_status st = solve_cols(m->V, m->W, c2, rl_v3_sub(q, m->p0), x);
        if (st != RL_OK)
            return st;
    } else {
        /* 1.148a: [alpha beta lambda] = (q0 - p0) [V; W; p0 - S]^-1,
         * t = alpha / (lambda + 1), tau = beta / (lambda + 1); lambda = -1
         * means the line of sight from S to q0 runs parallel to the mirror. */
        rl_status st = solve_cols(m->V, m->W, rl_v3_sub(m->p0, S), rl_v3_sub(q0, m->p0), x);
        if (st != RL_OK)
            return st;
        double k = x[2] + 1;
        if (k == 0 || !isfinite(x[0] / k) || !isfinite(x[1] / k))
            return RL_ESINGULAR;
        x[0] /= k, x[1] /= k;
    }
    out->t = x[0], out->tau = x[1], out->lambda = x[2];
    out->p = rl_v3_madd(rl_v3_madd(m->p0, m->V, x[0]), m->W, x[1]);
    out->q0 = q0;
    out->real = x[2] >= 0;
    return RL_OK;
}

rl_status rl_mirror_geometric(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 q, rl_fx_image *out)
{
    rl_vec3 N = rl_v3_cross(m->V, m->W), q0 = mirror_point(m, q);
    rl_vec3 S_q0 = obs.far ? obs.pos : rl_v3_sub(obs.pos, q0);
    double den = rl_v3_dot(S_q0, N);
    if (den == 0)
        return RL_ESINGULAR;
    double s = rl_v3_dot(rl_v3_sub(m->p0, q0), N) / den;
    /* q' = q0 + s S_q0 (1.150).  lambda: q0 - q' = lambda (q' - S) near
     * (so lambda = s / (1 - s)), q0 - q' = -lambda S far (lambda = s). */
    double lambda = obs.far ? s : s / (1 - s);
    if (!isfinite(lambda))
        return RL_ESINGULAR;
    rl_vec3 p = rl_v3_madd(q0, S_q0, s);
    double x[3];
    rl_status st = solve_cols(m->V, m->W, N, rl_v3_sub(p, m->p0), x);
    if (st != RL_OK)
        return st;
    rl_vec3 S_p0 = obs.far ? obs.pos : rl_v3_sub(obs.pos, m->p0);
    out->p = p, out->q0 = q0;
    out->t = x[0], out->tau = x[1], out->lambda = lambda;
    /* Real when q is on the observer's side: v_q sigma >= 0. */
    out->real = rl_v3_dot(rl_v3_sub(q, m->p0), N) * rl_v3_dot(S_p0, N) >= 0;
    return RL_OK;
}

/* Reality of each end from the sign of v_q sigma (lambda = v_q / sigma);
 * false when sigma = 0 (the observer in the mirror plane). */
static bool ends(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 a, rl_vec3 b, bool *ra, bool *rb)
{
    rl_vec3 N = rl_v3_cross(m->V, m->W);
    double sigma = rl_v3_dot(obs.far ? obs.pos : rl_v3_sub(obs.pos, m->p0), N);
    *ra = rl_v3_dot(rl_v3_sub(a, m->p0), N) * sigma >= 0;
    *rb = rl_v3_dot(rl_v3_sub(b, m->p0), N) * sigma >= 0;
    return sigma != 0;
}

/* Table 1.7 for the part whose ends have reality `want`. */
static rl_frag_kind segment_part(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 a, rl_vec3 b, bool want,
                                 rl_fragment *out)
{
    bool ra, rb;
    out->kind = RL_FRAG_NONE;
    if (!ends(m, obs, a, b, &ra, &rb) || (ra != want && rb != want))
        return RL_FRAG_NONE;
    rl_vec3 pts[4] = {mirror_point(m, a), mirror_point(m, b), a, a};
    if (ra != rb && !fx_crossing(m->p0, rl_v3_cross(m->V, m->W), a, b, &pts[3]))
        return RL_FRAG_NONE;
    *out = fx_recipe(ra == rb ? "SAB" : ra == want ? "SAD" : "SDB", pts);
    return out->kind;
}

rl_frag_kind rl_mirror_segment(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 a, rl_vec3 b, rl_fragment *out)
{
    return segment_part(m, obs, a, b, true, out);
}

rl_frag_kind rl_mirror_segment_imag(const rl_fx_mirror *m, rl_fx_source obs, rl_vec3 a, rl_vec3 b,
                                    rl_fragment *out)
{
    return segment_part(m, obs, a, b, false, out);
}
