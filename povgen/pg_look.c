/* pg_look.c: what the picture looks like: header, camera, lights,
 * materials.  The camera is written as explicit vectors from rl_camera_view
 * (rl_camera.h explains why POV-Ray's left-handedness does not matter). */
#include "pg_impl.h"

#include <math.h>

#include "rl_render.h"

void rl_povgen_image_size(const rl_scene *s, int w, int h, int *ow, int *oh)
{
    if (w <= 0 || h <= 0) {
        w = s->camera.present ? s->camera.image_w : 0;
        h = s->camera.present ? s->camera.image_h : 0;
    }
    if (w <= 0 || h <= 0) {
        w = 320;
        h = 240;
    }
    *ow = w;
    *oh = h;
}

rl_status rl_povgen_view(const rl_scene *s, int w, int h, rl_view *v)
{
    rl_vec3 lo, hi;
    rl_povgen_extent(s, &lo, &hi);
    rl_vec3 c = rl_v3_scale(rl_v3_add(lo, hi), 0.5);
    double R = 0.5 * rl_v3_len(rl_v3_sub(hi, lo));
    rl_povgen_image_size(s, w, h, &w, &h);
    if (s->camera.present) {
        /* a far observer's rays start behind everything finite */
        double back = rl_v3_len(rl_v3_sub(s->camera.look_at, c)) + 2 * R + 1;
        return rl_camera_view(&s->camera, w, h, back, v);
    }
    /* no observer: look at the extent's centre from above and in front,
     * y up, with the extent filling about 80 % of the width */
    rl_camera cam = {0};
    cam.present = true;
    cam.look_at = c;
    cam.pos = rl_v3_madd(c, rl_v3_norm(rl_v3(0.55, 0.5, 1.0)), 3.2 * R);
    cam.up = rl_v3(0, 1, 0);
    cam.fov_deg = 45;
    return rl_camera_view(&cam, w, h, 0, v);
}

void pg_header(pg_out *o, const char *pass)
{
    const rl_scene *s = o->s;
    pg_printf(o, "// raylab povgen: pass %s\n", pass);
    char line[300];
    snprintf(line, sizeof line, "scene: %s", s->file ? s->file : "(string)");
    pg_comment(o, line);
    pg_printf(o, "#version 3.7;\n");
}

void pg_camera(pg_out *o, const rl_view *v)
{
    pg_printf(o, "// pixel (i, j) of a %d x %d render: rl_view_ray (solver/geom/rl_camera.h)\n", v->w, v->h);
    pg_printf(o, "camera {\n  %s\n  location ", v->ortho ? "orthographic" : "perspective");
    pg_vec(o, v->location);
    pg_printf(o, "\n  direction ");
    pg_vec(o, v->direction);
    pg_printf(o, "\n  right ");
    pg_vec(o, v->right);
    pg_printf(o, "\n  up ");
    pg_vec(o, v->up);
    pg_printf(o, "\n}\n");
}

void pg_light(pg_out *o, const rl_light *l, bool shadows)
{
    rl_vec3 col = l->color;
    if (!(col.x > 0 || col.y > 0 || col.z > 0))
        col = rl_v3(1, 1, 1);
    pg_printf(o, "light_source {\n  ");
    if (l->far) {
        /* parallel light along pos (its direction of travel), from well
         * outside the extent: POV-Ray casts no shadow from behind the
         * light's location */
        rl_vec3 c = rl_v3_scale(rl_v3_add(o->lo, o->hi), 0.5);
        rl_vec3 d = rl_v3_norm(l->pos);
        if (!(rl_v3_len(d) > 0)) {
            pg_fail(o, RL_EINVAL, NULL, "far light %s has no direction", l->name);
            return;
        }
        pg_vec(o, rl_v3_madd(c, d, -10 * o->radius - 10));
        pg_printf(o, "\n  color rgb ");
        pg_vec(o, col);
        pg_printf(o, "\n  parallel point_at ");
        pg_vec(o, c);
    } else {
        pg_vec(o, l->pos);
        pg_printf(o, "\n  color rgb ");
        pg_vec(o, col);
    }
    pg_printf(o, "%s\n}\n", shadows ? "" : "\n  shadowless");
}

static double clamp01(double x)
{
    return x < 0 ? 0 : x > 1 ? 1 : x;
}

void pg_texture(pg_out *o, int m)
{
    const rl_scene *s = o->s;
    if (m < 0 || m >= s->nmaterials) {
        pg_printf(o, "  texture { pigment { rgb 0.8 } finish { ambient %g diffuse 0.8 } }\n", RL_RENDER_AMBIENT);
        return;
    }
    const rl_material *mt = &s->materials[m];
    bool glass = mt->ior > 0 && mt->transmit > 0;
    rl_vec3 c = mt->color;
    pg_printf(o, "  // material %s\n", mt->name);
    pg_printf(o, "  texture {\n    pigment { ");
    if (glass) { /* the body's colour filters what it passes (rl_render.h) */
        pg_printf(o, "rgbf <");
        pg_num(o, clamp01(c.x));
        pg_printf(o, ", ");
        pg_num(o, clamp01(c.y));
        pg_printf(o, ", ");
        pg_num(o, clamp01(c.z));
        pg_printf(o, ", ");
        pg_num(o, clamp01(mt->transmit));
        pg_printf(o, ">");
    } else {
        pg_printf(o, "rgb ");
        pg_vec(o, c);
    }
    pg_printf(o, " }\n    finish { ");
    if (mt->reflect >= 1) {
        /* a mirror: reflection only */
        pg_printf(o, "ambient 0 diffuse 0 reflection 1");
    } else {
        pg_printf(o, "ambient %g diffuse ", glass ? 0.0 : RL_RENDER_AMBIENT);
        pg_num(o, clamp01(mt->diffuse));
        if (mt->reflect > 0) {
            pg_printf(o, " reflection ");
            pg_num(o, clamp01(mt->reflect));
        }
    }
    if (mt->emission.x > 0 || mt->emission.y > 0 || mt->emission.z > 0) {
        pg_printf(o, " emission rgb ");
        pg_vec(o, mt->emission);
    }
    pg_printf(o, " }\n  }\n");
    if (glass) {
        pg_printf(o, "  interior { ior ");
        pg_num(o, mt->ior);
        /* render { absorb K }: exp(-K d) over a path d inside the body,
         * POV-Ray's exponential fade (fade_power 1001, black fade_color) */
        rl_render_opts ro;
        rl_render_opts_scene(s, &ro);
        if (ro.absorb > 0) {
            pg_printf(o, " fade_distance ");
            pg_num(o, 1 / ro.absorb);
            pg_printf(o, " fade_power 1001 fade_color rgb 0");
        }
        pg_printf(o, " }\n");
    }
}
