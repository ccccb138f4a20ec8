/* curved_run.h: the curved path of an effect run (private to
 * curved_run.c, curved_frag.c).
 *
 *   fx_crun_init(c, cr)          the query: the receiver's parameters
 *       (mirror, refraction) or, without them, its f(p) = 0 and start
 *       leaves, the source, n, the start grid and its cells' enclosures
 *       (computed once); fx_crun_free(cr) after
 *   fx_crun_point(c, cr, q, pt)  the images of q into pt (imgs allocated),
 *       each flagged real and visible, multiplicity = real ones
 *   fx_crun_count(c, cr, q)      real images at q (a shadow: 0 or 1); -1 on
 *       overflow
 *   fx_crun_solve(cr, q, out, max)  mirror, refraction: the images of q
 *       without visibility (what counting needs); -1 on overflow
 */
#ifndef RL_CURVED_RUN_H
#define RL_CURVED_RUN_H

#include "effect_ctx.h"
#include "rl_effect_curved.h"
#include "rl_param.h"

typedef struct fx_crun {
    rl_param_fn fn;             /* receiver parameters (mirror, refraction) */
    rl_fx_surface surf;
    rl_fx_query query;
    rl_fx_cells *cells;         /* the start grid's enclosures, or the implicit leaves (owned) */
    bool implicit;              /* no parameters: solved on f(p) = 0 (isurf) */
    rl_fx_isurf isurf;
} fx_crun;

rl_status fx_crun_init(fx_ctx *c, fx_crun *cr);
void fx_crun_free(fx_crun *cr);
rl_status fx_crun_point(fx_ctx *c, fx_crun *cr, rl_vec3 q, rl_fx_point *pt);
int fx_crun_count(fx_ctx *c, fx_crun *cr, rl_vec3 q);
int fx_crun_solve(fx_crun *cr, rl_vec3 q, rl_fx_img *out, int max);

#endif
