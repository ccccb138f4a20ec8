/* effect_ctx.h: one evaluation of an effect block, shared by the planar
 * (effect_eval.c) and the curved (curved_run.c) paths (private).
 *
 *   fx_fail(c, fmt, ...)        the message into c->why; RL_EINVAL
 *   fx_sources(c, gamma)        run->light and run->observer from the scene,
 *       gamma applied to the near one the series moves
 *   fx_picture(c)               run->picture from the effect's choice
 *   fx_curved_eval(c, per_edge) source points, images, breaks and fragments
 *       on a curved receiver (the caster is read, the sources are set)
 *   fx_curved_free(run)         what fx_curved_eval allocated; NULL-safe
 */
#ifndef RL_EFFECT_CTX_H
#define RL_EFFECT_CTX_H

#include <stddef.h>

#include "effect_impl.h"
#include "effect_scene.h"
#include "rl_effect_eval.h"

typedef struct fx_ctx {
    const rl_scene *s;
    const rl_effect *e;
    fx_caster caster;
    fx_receiver recv;
    rl_fx_run *run;
    char *why;
    size_t whyn;
} fx_ctx;

#ifdef __GNUC__
__attribute__((format(printf, 2, 3)))
#endif
rl_status fx_fail(fx_ctx *c, const char *fmt, ...);
rl_status fx_sources(fx_ctx *c, double gamma);
rl_status fx_picture(fx_ctx *c);
rl_status fx_curved_eval(fx_ctx *c, int per_edge);
void fx_curved_free(rl_fx_run *run);

#endif
