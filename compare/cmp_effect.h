/* cmp_effect.h: private to compare/cmp_effect*.c, the effects against
 * POV-Ray's pass pictures (rl_cmp_effect in cmp_impl.h).
 *
 *   fx_shadow_checks(c, r, d)   the closed-form shadow region against the
 *       receiver's black pixels (cmp_effect_shadow.c)
 *   fx_image_checks(c, r, d)    image points on the object's pixels, and the
 *       rendered outline explained by the fragments (cmp_effect_image.c)
 *   fx_receiver_pixel(c, x, y, &h)  the camera ray of pixel (x, y) meets the
 *       effect's receiver (first valid hit in h)
 *   fx_draw_segment(c, m, a, b) the 3D segment ab projected, set in m
 *       (sampled every quarter pixel, clipped to the picture)
 *   fx_write_svg(c, dir, rel, r, d)  the effect's SVG into the report
 */
#ifndef RL_CMP_EFFECT_H
#define RL_CMP_EFFECT_H

#include "cmp_impl.h"
#include "rl_effect_eval.h"
#include "rl_mask.h"
#include "rl_povgen.h"

typedef struct fx_cmp {
    const rl_scene *s;
    rl_pov_pass pass;
    char pname[32];             /* fx-shadow, fx-mirror, fx-refraction */
    rl_pass_plan plan;
    int w, h;
    unsigned short *rgb;
    rl_fx_run run;
    bool have_run;
    rl_mask *mpov, *mfx;        /* POV-Ray's pixels; the prediction rasterized */
} fx_cmp;

rl_status fx_shadow_checks(fx_cmp *c, rl_cmp_result *r, rl_diag *d);
rl_status fx_image_checks(fx_cmp *c, rl_cmp_result *r, rl_diag *d);
bool fx_receiver_pixel(const fx_cmp *c, int x, int y, rl_hit *h);
void fx_draw_segment(const fx_cmp *c, rl_mask *m, rl_vec3 a, rl_vec3 b);
rl_status fx_write_svg(const fx_cmp *c, const char *dir, const char *rel, rl_cmp_result *r, rl_diag *d);

#endif
