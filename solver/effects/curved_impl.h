/* curved_impl.h: the multi-start Newton search behind rl_effect_curved.h
 * (private).  A problem is a residual F(u, v, w) = 0 in three unknowns,
 * the third (lambda or t) started by a rule at each surface point. */
#ifndef RL_CURVED_IMPL_H
#define RL_CURVED_IMPL_H

#include "rl_effect_curved.h"

typedef struct fx_problem {
    /* F at x = [u v w] with p(u, v) and N = p_u x p_v; false where F is
     * undefined (off the surface's definition, total internal reflection). */
    bool (*residual)(const void *data, const double x[3], rl_vec3 p, rl_vec3 N, double F[3]);
    /* the third unknown's start at surface point p */
    double (*start)(const void *data, rl_vec3 p, rl_vec3 N);
    const void *data;
    rl_vec3 q;                  /* the source point, for the residual's scale */
    rl_fx_ckind kind;           /* for the cell exclusion (shadow: none) */
    rl_fx_source src;
    double n;                   /* refraction: n1 / n2 */
} fx_problem;

/* Cell k of c proves that it holds no image of q (curved_cells.c); n is
 * refraction's n1 / n2. */
bool fx_cell_excluded(const rl_fx_cells *c, int k, rl_fx_ckind kind, rl_fx_source obs, double n, rl_vec3 q);

/* The rule of curved_starts.c: true when its criterion was met (else the
 * grid is at the rule's cap); false at once without eval_iv. */
bool fx_start_rule(const rl_fx_surface *s, int *nu, int *nv);

/* The implicit search (curved_implicit.c): pb's residual with x = [0 0
 * lambda] and N = grad f, from a start in each of cells' kept leaves. */
int fx_solve_implicit(const rl_fx_isurf *is, const fx_problem *pb, const rl_fx_cells *cells, const rl_fx_copts *o,
                      rl_fx_csol *out, int max);

int fx_solve_all(const rl_fx_surface *s, const fx_problem *pb, const rl_fx_copts *o, rl_fx_csol *out, int max);

#endif
