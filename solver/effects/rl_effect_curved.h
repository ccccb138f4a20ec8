/* rl_effect_curved.h: optical effects of a point on a curved surface, found
 * numerically (SPEC 5, 5.1 to 5.3), against a small callback interface of
 * the surface; the scene's kinds come in through their `params` entry
 * (curved_run.c builds the callbacks from it).
 *
 * The surface: p(u, v) with its partials over a box domain (or, for
 * mirror and refraction, f(p) = 0: rl_fx_isurf below), optionally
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
 * Along an edge (SPEC 5's quality algorithm: the object as points, refined
 * where a fragment breaks):
 *   rl_fx_query_point(qr, q, out, max)   the query's effect at one point
 *       (one of the three above, chosen by qr->kind; mirror and refraction
 *       on qr->isurf with qr->opts.cells its leaves when isurf is set)
 *   rl_fx_edge_breaks(qr, a, b, npts, stol, out, max)  the edge ab as npts
 *       points s = j / (npts - 1); wherever the number of real images
 *       changes between neighbours, bisection on s locates the change to
 *       stol (<= 0: 1e-9); out gets the bracket [s0, s1] and the counts on
 *       either side, in increasing s.  One change is located per sampling
 *       interval (more points find more).  A shadow counts 0 or 1 (the first
 *       hit casts it).  Returns the count, -1 when more than max or a
 *       point's solutions overflow RL_FX_MAX_CSOL.
 *
 *   rl_fx_bisect(count, ctx, stol, br)   narrow br = [s0, s1] (count(s0) =
 *       before != count(s1) = after) to stol, keeping a change inside; any
 *       counter (the edges of rl_fx_edge_breaks, the scene's shadows);
 *       false when count returns -1
 *
 * Each of the three point functions returns how many solutions it found (real and imaginary: real =
 * lambda >= 0), or -1 when there were more than max.  Every solution has a
 * residual below opts->tol relative to the problem's size (default 1e-12);
 * duplicates (the same point and lambda from several starts) are merged.
 * The search is Newton's method on the 3 unknowns from starts over the
 * domain, lambda started by least squares: the explicit lists us x vs when
 * given (the book's 24 starts of Example 1.11), else an nu x nv grid of
 * cell centres, nu = nv = 0 picking the grid by the rule of curved_starts.c
 * from the interval enclosures of the partials (eval_iv; without it a fixed
 * 16 x 16); seeds, when given, replace the grid (continuation from the
 * solutions of a nearby point, for locating breaks).  It is local, so a solution whose basin holds no start can be
 * missed: completeness is not certified here.
 *
 *   rl_fx_cells_make(surf, nu, nv)   the surface's enclosures over the cells
 *       of an nu x nv grid (p and p_u x p_v; NULL without eval_iv or on
 *       failure); set as opts->cells, the search skips every cell whose
 *       enclosure proves it holds no image (curved_cells.c), with the same
 *       grid.  rl_fx_cells_free(cells): NULL-safe.
 *   rl_fx_start_grid(surf, opts, &nu, &nv)   the grid fx_solve_all uses
 *       (explicit lists: their lengths); true when it came from the rule and
 *       the rule's criterion was met below its cap
 *
 * Implicit receivers f(p) = 0 (implicit kinds, every quadric), with no
 * parameters: the unknowns are p in R^3 and lambda, the equations f(p) = 0
 * and the three of 1.146b or 1.151b with N = grad f (curved_implicit.c).
 *   rl_fx_icells_make(is)        the start cells of the object's box: split
 *       while f's enclosure holds 0 and grad f's turns too much over the
 *       cell; cells where f's enclosure misses 0 hold no surface and go.
 *       The leaves as rl_fx_cells (nu = their count, nv = 1, p = the cell
 *       itself, n = grad f's enclosure), so fx_cell_excluded applies per
 *       source point.  NULL without eval_iv or on failure; *capped (may be
 *       NULL) says the leaf budget stopped the splitting.
 *   rl_fx_mirror_implicit(is, obs, q, cells, opts, out, max)
 *   rl_fx_refract_implicit(is, n, obs, q, cells, opts, out, max)
 *       the same contract as the parametric pair above (tol, duplicates,
 *       real flag, -1 past max); u = v = 0 (no parameters), N = grad f;
 *       only points inside the box and the object's bounds (is->inside).
 *       A start per kept cell (projected onto f = 0), so completeness is
 *       not certified: a cell may hold two images.
 *
 * Certification (curved_cert.c), where a proof is possible:
 *   rl_fx_can_certify(qr)   mirror or refraction on a p(u, v) surface with
 *       enclosures of p and of a normal field with its partials (eval_iv,
 *       normal_iv); false for shadows and implicit receivers
 *   rl_fx_certify(qr, q, x, n, st)   true only when it is proven that the
 *       images of q over the whole domain are among the n reported ones,
 *       x[k] = (u, v, lambda): branch and bound with Krawczyk's test on
 *       the 3-unknown system, every box either proven to hold no image or
 *       exactly one that is reported (to lie in that box with the same sign
 *       of lambda).  A box budget or width floor reached, or a proven image
 *       not reported, is false.  st (may be NULL) gets the work done.
 */
#ifndef RL_EFFECT_CURVED_H
#define RL_EFFECT_CURVED_H

#include <stdbool.h>

#include "rl_effect_plane.h"
#include "rl_interval.h"

typedef struct rl_fx_surface {
    /* p(u, v) and its partials; false where the surface is undefined */
    bool (*eval)(void *ctx, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv);
    void *ctx;
    double umin, umax, vmin, vmax;
    double uperiod, vperiod;    /* 0: not periodic */
    /* enclosures of p, p_u, p_v over a box (rl_param_fn's); NULL: none */
    void (*eval_iv)(void *ctx, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3],
                    rl_interval pv[3]);
    /* enclosures of a normal field G parallel to p_u x p_v and of G_u,
     * G_v over a box (rl_param_fn's normal_iv); NULL: no certification */
    void (*normal_iv)(void *ctx, rl_interval u, rl_interval v, rl_interval G[3], rl_interval Gu[3],
                      rl_interval Gv[3]);
} rl_fx_surface;

/* Enclosures over the cells of a start grid (rl_fx_cells_make). */
typedef struct rl_fx_cells {
    int nu, nv;
    rl_interval (*p)[3], (*n)[3];   /* per cell, u-major: p and N = p_u x p_v */
} rl_fx_cells;

typedef struct rl_fx_copts {
    int nu, nv;                 /* start grid; 0: 16 */
    int max_iter;               /* Newton steps per start; 0: 60 */
    double tol;                 /* relative residual; 0: 1e-12 */
    const double *us, *vs;      /* explicit start values (both or none) */
    int nus, nvs;
    const double (*seeds)[3];   /* continuation: starts (u, v, lambda) */
    int nseeds;                 /* > 0: these instead of any grid */
    const rl_fx_cells *cells;   /* the grid's enclosures: exclusion (may be NULL) */
} rl_fx_copts;

typedef struct rl_fx_csol {
    double u, v, lambda;
    rl_vec3 p, N;               /* the surface point and its normal p_u x p_v */
    double residual;            /* |F| / scale */
    bool real;                  /* lambda >= 0 */
} rl_fx_csol;

#define RL_FX_MAX_CSOL 64

typedef enum rl_fx_ckind { RL_FX_CMIRROR, RL_FX_CREFRACT, RL_FX_CSHADOW } rl_fx_ckind;

/* An implicit receiver: f with its exact gradient, f's and grad f's
 * enclosures over a box, the box searched and the object's bounds. */
typedef struct rl_fx_isurf {
    bool (*eval)(void *ctx, rl_vec3 p, double *f, rl_vec3 *g);   /* false: undefined */
    void (*eval_iv)(void *ctx, const rl_interval b[3], rl_interval *f, rl_interval g[3]);   /* NULL: none */
    bool (*inside)(void *ctx, rl_vec3 p);   /* the bounds; NULL: the box only */
    void *ctx;
    rl_vec3 lo, hi;
} rl_fx_isurf;

typedef struct rl_fx_query {
    rl_fx_ckind kind;
    const rl_fx_surface *surf;
    rl_fx_source src;           /* observer (mirror, refraction) or light (shadow) */
    double n;                   /* refraction: n1 / n2 */
    rl_fx_copts opts;
    const rl_fx_isurf *isurf;   /* set: mirror and refraction on it, not surf */
} rl_fx_query;

/* A change of the real image count along an edge, inside [s0, s1]. */
typedef struct rl_fx_break {
    double s0, s1;
    int before, after;          /* real images at s0 and at s1 */
} rl_fx_break;

int rl_fx_mirror_curved(const rl_fx_surface *s, rl_fx_source obs, rl_vec3 q, const rl_fx_copts *o,
                        rl_fx_csol *out, int max);
int rl_fx_refract_curved(const rl_fx_surface *s, double n, rl_fx_source obs, rl_vec3 q, const rl_fx_copts *o,
                         rl_fx_csol *out, int max);
int rl_fx_shadow_curved(const rl_fx_surface *s, rl_fx_source light, rl_vec3 q, const rl_fx_copts *o,
                        rl_fx_csol *out, int max);

rl_fx_cells *rl_fx_cells_make(const rl_fx_surface *s, int nu, int nv);
void rl_fx_cells_free(rl_fx_cells *c);
/* What rl_fx_certify spent: boxes examined, images proven unique. */
typedef struct rl_fx_cert_stats {
    long boxes;
    int proven;
    const char *why;            /* NULL when certified, else what stopped the proof */
    rl_interval at[3];          /* the box where it stopped */
} rl_fx_cert_stats;

bool rl_fx_can_certify(const rl_fx_query *qr);
bool rl_fx_certify(const rl_fx_query *qr, rl_vec3 q, const double (*x)[3], int n, rl_fx_cert_stats *st);
rl_fx_cells *rl_fx_icells_make(const rl_fx_isurf *is, bool *capped);
int rl_fx_mirror_implicit(const rl_fx_isurf *is, rl_fx_source obs, rl_vec3 q, const rl_fx_cells *cells,
                          const rl_fx_copts *o, rl_fx_csol *out, int max);
int rl_fx_refract_implicit(const rl_fx_isurf *is, double n, rl_fx_source obs, rl_vec3 q,
                           const rl_fx_cells *cells, const rl_fx_copts *o, rl_fx_csol *out, int max);
bool rl_fx_start_grid(const rl_fx_surface *s, const rl_fx_copts *o, int *nu, int *nv);
int rl_fx_query_point(const rl_fx_query *qr, rl_vec3 q, rl_fx_csol *out, int max);
typedef int (*rl_fx_count_fn)(void *ctx, double s);
bool rl_fx_bisect(rl_fx_count_fn count, void *ctx, double stol, rl_fx_break *br);
int rl_fx_edge_breaks(const rl_fx_query *qr, rl_vec3 a, rl_vec3 b, int npts, double stol, rl_fx_break *out,
                      int max);

#endif
