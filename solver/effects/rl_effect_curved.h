/* rl_effect_curved.h: optical effects of a point on a curved surface, found
 * numerically (SPEC 5, 5.1 to 5.3), against a small callback interface of
 * the surface, not against the scene's surface kinds (not wired into them
 * yet).
 *
 * The surface: p(u, v) with its partials over a box domain, optionally
 * periodic in u and/or v (parameters are wrapped as 1.139 says).  Normal
 * N = p_u x p_v (1.61b).
 *
 *   rl_fx_mirror_curved(surf, S, q, opts, out, max)   every (u, v, lambda)
 *       with p(u,v) - q = M - 2 (M o N^) N^, M = lambda S_p (1.146b, 1.147)
 *   rl_fx_refract_curved(surf, n, S, q, opts, out, max)   every solution of
 *       n^2 (p - q) = R + (sgn(R o N^) sqrt(n^2 |R|^2 - |R x N^|^2) - R o N^) N^,
 *       R = lambda S_p (1.151b, 1.152), n = n1 / n2 (object side over the
 *       observer's); the square root exists exactly where there is no
 *       total internal reflection (1.153), so none is reported
 *   rl_fx_shadow_curved(surf, L, q, opts, out, max)   every point where the
 *       line q + V_q t meets the surface, lambda = t, sorted by t; the shadow
 *       is the first with t > 0 (section 2)
 *
 * Each returns how many solutions it found (real and imaginary: real =
 * lambda >= 0), or -1 when there were more than max.  Every solution has a
 * residual below opts->tol relative to the problem's size (default 1e-12);
 * duplicates (the same point and lambda from several starts) are merged.
 * The search is Newton's method on the 3 unknowns from an nu x nv grid of
 * starts over the domain (default 16 x 16), lambda started by least squares;
 * it is local, so a solution whose basin holds no start can be missed:
 * completeness is not certified here.
 */
#ifndef RL_EFFECT_CURVED_H
#define RL_EFFECT_CURVED_H

#include <stdbool.h>

#include "rl_effect_plane.h"

typedef struct rl_fx_surface {
    /* p(u, v) and its partials; false where the surface is undefined */
    bool (*eval)(void *ctx, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv);
    void *ctx;
    double umin, umax, vmin, vmax;
    double uperiod, vperiod;    /* 0: not periodic */
} rl_fx_surface;

typedef struct rl_fx_copts {
    int nu, nv;                 /* start grid; 0: 16 */
    int max_iter;               /* Newton steps per start; 0: 60 */
    double tol;                 /* relative residual; 0: 1e-12 */
} rl_fx_copts;

typedef struct rl_fx_csol {
    double u, v, lambda;
    rl_vec3 p, N;               /* the surface point and its normal p_u x p_v */
    double residual;            /* |F| / scale */
    bool real;                  /* lambda >= 0 */
} rl_fx_csol;

int rl_fx_mirror_curved(const rl_fx_surface *s, rl_fx_source obs, rl_vec3 q, const rl_fx_copts *o,
                        rl_fx_csol *out, int max);
int rl_fx_refract_curved(const rl_fx_surface *s, double n, rl_fx_source obs, rl_vec3 q, const rl_fx_copts *o,
                         rl_fx_csol *out, int max);
int rl_fx_shadow_curved(const rl_fx_surface *s, rl_fx_source light, rl_vec3 q, const rl_fx_copts *o,
                        rl_fx_csol *out, int max);

#endif
