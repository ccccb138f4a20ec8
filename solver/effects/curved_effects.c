/* The three effects on a curved surface as residuals for fx_solve_all
 * (and mirror, refraction for fx_solve_implicit, which passes x = [0 0
 * lambda] and N = grad f):
 * mirror (1.146b, 1.147), refraction (1.151b, 1.152; 1.153 follows), shadow (the line
 * q + V_q t against p(u, v), as section 2's least squares). */
#include <math.h>
#include <stdlib.h>

#include "curved_impl.h"

typedef struct effect_data {
    rl_fx_source src;           /* observer (mirror, refraction) or light (shadow) */
    rl_vec3 q;
    double n;                   /* refraction: n1 / n2 */
} effect_data;

static rl_vec3 toward_observer(const effect_data *d, rl_vec3 p)
{
    return d->src.far ? d->src.pos : rl_v3_sub(d->src.pos, p);
}

static void set_F(double F[3], rl_vec3 r)
{
    F[0] = r.x, F[1] = r.y, F[2] = r.z;
}

/* p - q - (M - 2 (M o N^) N^), M = lambda S_p */
static bool mirror_F(const void *data, const double x[3], rl_vec3 p, rl_vec3 N, double F[3])
{
    const effect_data *d = data;
    rl_vec3 n = rl_v3_norm(N), M = rl_v3_scale(toward_observer(d, p), x[2]);
    set_F(F, rl_v3_sub(rl_v3_sub(p, d->q), rl_v3_madd(M, n, -2 * rl_v3_dot(M, n))));
    return true;
}

/* least squares of p - q = lambda Refl(S_p) */
static double mirror_start(const void *data, rl_vec3 p, rl_vec3 N)
{
    const effect_data *d = data;
    rl_vec3 n = rl_v3_norm(N), S = toward_observer(d, p);
    rl_vec3 R = rl_v3_madd(S, n, -2 * rl_v3_dot(S, n));
    return rl_v3_dot(rl_v3_sub(p, d->q), R) / rl_v3_len2(S);
}

/* n^2 (p - q) - (R + (sgn(R o N^) sqrt(n^2 |R|^2 - |R x N^|^2) - R o N^) N^).
 * The root exists exactly when p - q, refracted forward, is not totally
 * reflected (1.153): at a solution n sin(angle of p - q) = sin(angle of R)
 * <= 1, so the residual's domain already excludes total internal
 * reflection. */
static bool refract_F(const void *data, const double x[3], rl_vec3 p, rl_vec3 N, double F[3])
{
    const effect_data *d = data;
    rl_vec3 n = rl_v3_norm(N), R = rl_v3_scale(toward_observer(d, p), x[2]);
    double rn = rl_v3_dot(R, n), disc = d->n * d->n * rl_v3_len2(R) - rl_v3_len2(rl_v3_cross(R, n));
    if (disc < 0)
        return false;
    double k = (rn >= 0 ? 1 : -1) * sqrt(disc) - rn;
    set_F(F, rl_v3_sub(rl_v3_scale(rl_v3_sub(p, d->q), d->n * d->n), rl_v3_madd(R, n, k)));
    return true;
}

/* |R| = n |p - q|, on the side the ray crosses to */
static double refract_start(const void *data, rl_vec3 p, rl_vec3 N)
{
    const effect_data *d = data;
    rl_vec3 S = toward_observer(d, p), V = rl_v3_sub(p, d->q);
    double side = rl_v3_dot(V, N) * rl_v3_dot(S, N) >= 0 ? 1 : -1;
    return side * d->n * rl_v3_len(V) / rl_v3_len(S);
}

static rl_vec3 light_dir(const effect_data *d)
{
    return d->src.far ? rl_v3_scale(d->src.pos, -1) : rl_v3_sub(d->q, d->src.pos);
}

/* q + V t - p(u, v), t the third unknown */
static bool shadow_F(const void *data, const double x[3], rl_vec3 p, rl_vec3 N, double F[3])
{
    const effect_data *d = data;
    (void)N;
    set_F(F, rl_v3_sub(rl_v3_madd(d->q, light_dir(d), x[2]), p));
    return true;
}

static double shadow_start(const void *data, rl_vec3 p, rl_vec3 N)
{
    const effect_data *d = data;
    rl_vec3 V = light_dir(d);
    (void)N;
    return rl_v3_dot(rl_v3_sub(p, d->q), V) / rl_v3_len2(V);
}

int rl_fx_mirror_curved(const rl_fx_surface *s, rl_fx_source obs, rl_vec3 q, const rl_fx_copts *o,
                        rl_fx_csol *out, int max)
{
    effect_data d = {obs, q, 1};
    fx_problem pb = {mirror_F, mirror_start, &d, q, RL_FX_CMIRROR, obs, 1};
    return fx_solve_all(s, &pb, o, out, max);
}

int rl_fx_refract_curved(const rl_fx_surface *s, double n, rl_fx_source obs, rl_vec3 q, const rl_fx_copts *o,
                         rl_fx_csol *out, int max)
{
    effect_data d = {obs, q, n};
    fx_problem pb = {refract_F, refract_start, &d, q, RL_FX_CREFRACT, obs, n};
    return n > 0 ? fx_solve_all(s, &pb, o, out, max) : 0;
}

int rl_fx_mirror_implicit(const rl_fx_isurf *is, rl_fx_source obs, rl_vec3 q, const rl_fx_cells *cells,
                          const rl_fx_copts *o, rl_fx_csol *out, int max)
{
    effect_data d = {obs, q, 1};
    fx_problem pb = {mirror_F, mirror_start, &d, q, RL_FX_CMIRROR, obs, 1};
    return fx_solve_implicit(is, &pb, cells, o, out, max);
}

int rl_fx_refract_implicit(const rl_fx_isurf *is, double n, rl_fx_source obs, rl_vec3 q,
                           const rl_fx_cells *cells, const rl_fx_copts *o, rl_fx_csol *out, int max)
{
    effect_data d = {obs, q, n};
    fx_problem pb = {refract_F, refract_start, &d, q, RL_FX_CREFRACT, obs, n};
    return n > 0 ? fx_solve_implicit(is, &pb, cells, o, out, max) : 0;
}

static int by_t(const void *a, const void *b)
{
    double x = ((const rl_fx_csol *)a)->lambda, y = ((const rl_fx_csol *)b)->lambda;
    return (x > y) - (x < y);
}

int rl_fx_shadow_curved(const rl_fx_surface *s, rl_fx_source light, rl_vec3 q, const rl_fx_copts *o,
                        rl_fx_csol *out, int max)
{
    effect_data d = {light, q, 1};
    if (rl_v3_len2(light_dir(&d)) == 0)
        return 0;
    fx_problem pb = {shadow_F, shadow_start, &d, q, RL_FX_CSHADOW, light, 1};
    int n = fx_solve_all(s, &pb, o, out, max);
    if (n > 1)
        qsort(out, (size_t)n, sizeof *out, by_t);
    return n;
}
