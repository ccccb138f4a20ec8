/* cmp_effect.c: the effects of SPEC section 5 against POV-Ray's pass
 * pictures (rl_cmp_effect; docs/validate.md, "effects").  The effect the
 * pass shows (the plan's) is evaluated again with the camera as observer,
 * so its predictions are of the picture POV-Ray rendered:
 *   shadow (a plane or polygon receiver, a convex caster): the closed-form
 *     shadow (vertex shadows, segments and rays of Table 1.5), projected
 *     with the pixel-exact camera and filled as their convex hull, against
 *     the receiver's black pixels: IoU and outline distance, the image
 *     passes' rules (rl_cmp_mask_checks);
 *   mirror, refraction: every predicted visible image point, projected,
 *     lands on (within one pixel of) the object's pixels of the pass; and
 *     no outline pixel of the rendered image lies farther than
 *     EXPLAIN_PX from the predicted fragments or the receiver's own
 *     outline (its silhouette in the picture and its boundary).
 * A curved shadow receiver is not compared here (the pixel pass checks it
 * ray by ray). */
#include "cmp_impl.h"
#include "cmp_band.h"
#include "cmp_effect.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rl_camera.h"
#include "rl_image.h"
#include "rl_mask.h"

#define COMPARE_PER_EDGE 20

static rl_status fx_load(fx_cmp *c, const char *effect, const char *png, rl_diag *d)
{
    rl_status st = rl_image_read_rgb16(png, &c->w, &c->h, &c->rgb, NULL);
    if (st != RL_OK) {
        rl_diag_set(d, 0, 0, "%s: cannot read a PNG", png);
        return st;
    }
    rl_povgen_opts po = {.pass = c->pass, .w = c->w, .h = c->h, .effect = effect};
    if ((st = rl_povgen_plan(c->s, &po, &c->plan, d)) != RL_OK)
        return st;
    c->mpov = rl_mask_create(c->w, c->h);
    c->mfx = rl_mask_create(c->w, c->h);
    return c->mpov && c->mfx ? RL_OK : RL_ENOMEM;
}

/* The plan's effect, observed from the camera POV-Ray renders from, at
 * gamma 1 (the scene's own light and observer). */
static rl_status fx_eval(fx_cmp *c, rl_diag *d)
{
    rl_scene tmp = *c->s;
    rl_effect e = *c->plan.effect;
    e.has_observer = false, e.ngamma = 0;
    /* images along the edges, not only at the vertices: the fragments are
     * what the picture is checked against */
    if (e.kind != RL_EFFECT_SHADOW && e.per_edge == 0)
        e.per_edge = COMPARE_PER_EDGE;
    tmp.effects = &e, tmp.neffects = 1;
    char why[256] = "";
    rl_status st = rl_fx_run_eval(&tmp, 0, 0, 0, &c->run, why, sizeof why);
    /* a tracer hierarchy built in the copy (not in the scene) is the copy's */
    if (tmp.trace_bvh.tree != c->s->trace_bvh.tree)
        free(tmp.trace_bvh.tree);
    if (st != RL_OK) {
        rl_diag_set(d, e.line, e.col, "effect %s: %s", e.name, why);
        return st;
    }
    c->have_run = true;
    c->run.effect = c->plan.effect;
    return RL_OK;
}

static void fx_free(fx_cmp *c)
{
    if (c->have_run)
        rl_fx_run_free(&c->run);
    rl_povgen_plan_free(&c->plan);
    free(c->rgb);
    rl_mask_free(c->mpov);
    rl_mask_free(c->mfx);
}

static rl_status fx_report(fx_cmp *c, const char *outdir, const char *rel, rl_cmp_result *r, rl_diag *d)
{
    if (!outdir)
        return RL_OK;
    rl_image *img = rl_image_create(c->w, c->h, 3);
    if (!img)
        return RL_ENOMEM;
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            size_t i = (size_t)y * c->w + x;
            float *p = rl_image_at(img, x, y);
            for (int k = 0; k < 3; k++)
                p[k] = rl_cmp_display(c->rgb[3 * i + k]);
            if (c->mfx->data[i])
                p[0] = 1, p[1] = 0.1f, p[2] = 0.1f;
        }
    char what[80];
    snprintf(what, sizeof what, "%s-overlay", c->run.effect->name);
    rl_status st = rl_cmp_write_report_image(outdir, rel, "effect", what, img, r, d);
    rl_image_free(img);
    if (st == RL_OK)
        st = fx_write_svg(c, outdir, rel, r, d);
    return st;
}

rl_status rl_cmp_effect(const rl_scene *s, rl_pov_pass pass, const char *effect, const char *png,
                        const char *outdir, const char *rel, rl_cmp_result *r, rl_diag *d)
{
    fx_cmp c;
    memset(&c, 0, sizeof c);
    c.s = s, c.pass = pass;
    snprintf(c.pname, sizeof c.pname, "fx-%s", rl_povgen_pass_name(pass));
    rl_status st = fx_load(&c, effect, png, d);
    if (st == RL_OK && !c.plan.effect) {
        fx_free(&c);
        return RL_OK;   /* the pass goes by materials: no effect to check */
    }
    if (st == RL_OK)
        st = fx_eval(&c, d);
    if (st == RL_OK && pass == RL_PASS_SHADOW && c.run.curved) {
        rl_cmp_add_check(r, c.pname, "not compared", 0, INFINITY, INFINITY, 0, 0,
                         "effect %s: a curved receiver's shadow is checked pixel by pixel by the shadow pass",
                         c.run.effect->name);
        fx_free(&c);
        return RL_OK;
    }
    if (st == RL_OK)
        st = pass == RL_PASS_SHADOW ? fx_shadow_checks(&c, r, d) : fx_image_checks(&c, r, d);
    if (st == RL_OK)
        st = fx_report(&c, outdir, rel, r, d);
    fx_free(&c);
    return st;
}
