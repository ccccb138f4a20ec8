/* pg_beauty.c: the beauty pass, the documentation picture that
 * `raylab render` reproduces pixel for pixel (solver/render/rl_render.h has
 * the shading model both follow).  Everything that is not a scene surface
 * comes from the render module, so the two cannot drift apart: the default
 * light, the sky, the scene's rays as marks, the ambient term, the trace
 * depth and the energy threshold. */
#include "pg_impl.h"
#include "rl_surface.h"

#include <stdlib.h>

#include "rl_render.h"

static void sky_and_limits(pg_out *o)
{
    /* adc_bailout is the energy threshold below which neither side traces
     * a ray; a checkered sky, so that glass shows what it bends */
    rl_render_opts ro;
    rl_render_opts_scene(o->s, &ro);
    pg_printf(o, "global_settings { adc_bailout ");
    pg_num(o, ro.threshold);
    pg_printf(o, " }\nsky_sphere { pigment { checker color rgb <%g, %g, %g> color rgb <%g, %g, %g> scale ",
              RL_RENDER_SKY_A, RL_RENDER_SKY_B);
    pg_num(o, RL_RENDER_SKY_SCALE);
    pg_printf(o, " } }\n");
}

static void lights(pg_out *o, const rl_view *v)
{
    const rl_scene *s = o->s;
    for (int i = 0; i < s->nlights; i++)
        pg_light(o, &s->lights[i], true);
    if (s->nlights == 0) {
        rl_render_light rl = rl_render_default_light(v, o->radius);
        rl_light l = {.far = false, .pos = rl.pos, .color = rl.color};
        pg_comment(o, "no light in the scene: one beside the camera");
        pg_light(o, &l, true);
    }
}

/* The scene's rays, from their start to their first hit (or on for the
 * scene's size when they miss): thin, flat yellow, casting no shadow. */
static void marks(pg_out *o, const rl_view *v)
{
    const rl_scene *s = o->s;
    rl_render_mark *mk = calloc((size_t)s->nrays + 1, sizeof *mk);
    if (!mk) {
        pg_fail(o, RL_ENOMEM, NULL, "out of memory");
        return;
    }
    int n = rl_render_ray_marks(s, v, o->radius, o->lo, mk, s->nrays);
    for (int i = 0; i < n && o->st == RL_OK; i++) {
        pg_printf(o, "cylinder { ");
        pg_vec(o, mk[i].a);
        pg_printf(o, ", ");
        pg_vec(o, mk[i].b);
        pg_printf(o, ", ");
        pg_num(o, mk[i].r);
        pg_printf(o, " no_shadow texture { pigment { rgb <%g, %g, %g> } finish { ambient 0 diffuse 0 emission 1 } } }\n",
                  RL_RENDER_MARK_COLOR);
    }
    free(mk);
}

void pg_beauty(pg_out *o, const rl_view *v)
{
    const rl_scene *s = o->s;
    sky_and_limits(o);
    pg_camera(o, v);
    lights(o, v);
    pg_declare_objects(o);
    for (int k = 0; k < s->nobjects && o->st == RL_OK; k++) {
        const rl_object *obj = &s->objects[k];
        pg_printf(o, "object { RL_obj_%d\n", k);
        if (!rl_surface_type_of(obj->kind)->surface && (obj->material < 0 || obj->material >= s->nmaterials))
            pg_printf(o, "  texture { pigment { rgb <0.75, 0.12, 0.08> } finish { ambient 0.2 diffuse 0.8 } }\n");
        else
            pg_texture(o, obj->material);
        pg_printf(o, "}\n");
    }
    marks(o, v);
}
