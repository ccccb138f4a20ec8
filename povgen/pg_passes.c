/* pg_passes.c: one .pov per pass from the same scene (docs/povgen.md).
 * Every pass declares the objects once (pg_declare_objects) and then
 * instantiates the ones it needs with the pass's textures and flags. */
#include "pg_impl.h"

#include "rl_surface.h"

#include <math.h>
#include <string.h>

#include "rl_render.h"
#include "rl_trace.h"

static const char *const pass_names[RL_PASS_COUNT] = {
    [RL_PASS_BEAUTY] = "beauty",   [RL_PASS_POSITION] = "position",     [RL_PASS_OBJECT] = "object",
    [RL_PASS_SHADOW] = "shadow",   [RL_PASS_MIRROR] = "mirror",         [RL_PASS_REFRACTION] = "refraction",
    [RL_PASS_PROBE] = "probe",
};

const char *rl_povgen_pass_name(rl_pov_pass p)
{
    return p >= 0 && p < RL_PASS_COUNT ? pass_names[p] : "?";
}

int rl_povgen_pass_parse(const char *name)
{
    for (int p = 0; p < RL_PASS_COUNT; p++)
        if (name && !strcmp(name, pass_names[p]))
            return p;
    return -1;
}

static const char *const flat_finish = "finish { ambient 0 diffuse 0 emission 1 }";

static void settings(pg_out *o, bool data, int trace_level)
{
    pg_printf(o, "global_settings { assumed_gamma 1.0 max_trace_level %d%s }\n", trace_level,
              data ? " ambient_light 0" : "");
    if (data)
        pg_printf(o, "// data pass: render with -A +FN16 File_Gamma=1.0 (linear, no anti-aliasing)\n"
                     "background { rgb 0 }\n");
}

static void instance(pg_out *o, int k, const char *texture, const char *flags)
{
    pg_printf(o, "object { RL_obj_%d%s%s %s }\n", k, flags ? " " : "", flags ? flags : "", texture);
}

/* ---- beauty ---- */

static void pass_beauty(pg_out *o, const rl_view *v)
{
    rl_render_opts ro;
    rl_render_opts_scene(o->s, &ro);
    settings(o, false, ro.depth);
    pg_beauty(o, v);   /* pg_beauty.c: the picture raylab render matches */
}

/* ---- position ---- */

static void channel(pg_out *o, char axis, double lo, double hi, const char *col)
{
    pg_printf(o, "  [1 function { max(0, min(1, (%c - (", axis);
    pg_num(o, lo);
    pg_printf(o, ")) * ");
    pg_num(o, 1 / (hi - lo));
    pg_printf(o, ")) } color_map { [0 rgb 0] [1 rgb %s] }]\n", col);
}

static void pass_position(pg_out *o, const rl_view *v)
{
    const rl_scene *s = o->s;
    rl_vec3 lo, hi;
    rl_povgen_position_box(s, &lo, &hi);
    settings(o, true, 1);
    pg_printf(o, "// channel c = (p_c - lo_c) / (hi_c - lo_c), clamped: rl_povgen_position_decode\n");
    pg_printf(o, "// lo ");
    pg_vec(o, lo);
    pg_printf(o, "  hi ");
    pg_vec(o, hi);
    pg_printf(o, "\n");
    pg_camera(o, v);
    /* average weighs its three entries 1/3 each: the maps go to 3 */
    pg_printf(o, "#declare RL_position = texture {\n pigment { average pigment_map {\n");
    channel(o, 'x', lo.x, hi.x, "<3, 0, 0>");
    channel(o, 'y', lo.y, hi.y, "<0, 3, 0>");
    channel(o, 'z', lo.z, hi.z, "<0, 0, 3>");
    pg_printf(o, " } }\n %s\n}\n", flat_finish);
    pg_declare_objects(o);
    for (int k = 0; k < s->nobjects; k++)
        if (rl_surface_type_of(s->objects[k].kind)->surface)
            instance(o, k, "texture { RL_position }", NULL);
}

/* ---- object ---- */

static void pass_object(pg_out *o, const rl_view *v)
{
    const rl_scene *s = o->s;
    settings(o, true, 1);
    pg_printf(o, "// object K has colour rl_povgen_object_color(K)\n");
    pg_camera(o, v);
    pg_declare_objects(o);
    if (s->nobjects > RL_POVGEN_MAX_IDS) {
        pg_fail(o, RL_ELIMIT, NULL, "more than %d objects for the object pass", RL_POVGEN_MAX_IDS);
        return;
    }
    for (int k = 0; k < s->nobjects; k++) {
        if (!rl_surface_type_of(s->objects[k].kind)->surface)
            continue;
        double c[3];
        rl_povgen_object_color(k, c);
        pg_printf(o, "object { RL_obj_%d texture { pigment { rgb ", k);
        pg_vec(o, rl_v3(c[0], c[1], c[2]));
        pg_printf(o, " } %s } }\n", flat_finish);
    }
}

/* ---- effects: shadow, mirror, refraction ---- */

static const char *const white_flat = "texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } }";

static void pass_shadow(pg_out *o, const rl_view *v, const rl_pass_plan *plan)
{
    const rl_scene *s = o->s;
    int li = plan->light;
    settings(o, true, 2);
    pg_printf(o, "// receivers white (diffuse 1, no ambient), one light; casters no_image\n");
    pg_camera(o, v);
    if (li < s->nlights) {
        rl_light l = s->lights[li];
        l.color = rl_v3(1, 1, 1);
        pg_light(o, &l, true);
    } else {
        pg_printf(o, "// the scene has no light: this pass is black\n");
    }
    pg_declare_objects(o);
    const char *recv = "texture { pigment { rgb 1 } finish { ambient 0 diffuse 1 } }";
    /* the effect's receiver first, then its caster (the order povgen has
     * always written; without an effect, file order) */
    if (plan->effect) {
        instance(o, plan->effect->surface, recv, NULL);
        instance(o, plan->effect->object, recv, "no_image");
        return;
    }
    for (int k = 0; k < s->nobjects; k++)
        if (plan->role[k] != RL_ROLE_ABSENT)
            instance(o, k, recv, plan->role[k] == RL_ROLE_CASTER ? "no_image" : NULL);
}

static void pass_mirror(pg_out *o, const rl_view *v, const rl_pass_plan *plan)
{
    const rl_scene *s = o->s;
    settings(o, true, 2);
    pg_printf(o, "// the mirror reflects only; the object is no_image, its image white\n");
    pg_camera(o, v);
    pg_declare_objects(o);
    const char *mirror = "texture { pigment { rgb 0 } finish { ambient 0 diffuse 0 reflection 1 } }";
    if (plan->effect) {
        instance(o, plan->effect->surface, mirror, NULL);
        instance(o, plan->effect->object, white_flat, "no_image");
        return;
    }
    int nm = 0;
    for (int k = 0; k < s->nobjects; k++) {
        if (plan->role[k] == RL_ROLE_MIRROR) {
            instance(o, k, mirror, NULL);
            nm++;
        } else if (plan->role[k] == RL_ROLE_IMAGE) {
            instance(o, k, white_flat, "no_image");
        }
    }
    if (nm == 0)
        pg_printf(o, "// the scene has no mirror effect and no reflecting material: this pass is black\n");
}

static void pass_refraction(pg_out *o, const rl_view *v, const rl_pass_plan *plan)
{
    const rl_scene *s = o->s;
    settings(o, true, 10);
    /* no_image would hide the object from refracted camera rays too (POV-Ray
     * 3.7, checked by rendering): the object stays visible, so a part of
     * it outside the body's silhouette shows directly (docs/povgen.md).
     * Nor no_reflection: POV-Ray follows total internal reflection as a
     * reflection ray (trace.cpp, TraceRefractionRay), and what is seen
     * after it is seen through the body; the pass has no mirrors, and the
     * body's finish reflects nothing, so no other reflection can show it. */
    pg_printf(o, "// what is seen through the body: the body clear, neither diffuse nor\n"
                 "// reflecting; the object white (not no_image: POV-Ray hides no_image\n"
                 "// objects from refracted rays as well; not no_reflection: total internal\n"
                 "// reflection inside the body is traced as a reflection ray)\n");
    pg_camera(o, v);
    pg_declare_objects(o);
    int nb = 0;
    for (int k = 0; k < s->nobjects && o->st == RL_OK; k++) {
        bool body = plan->role[k] == RL_ROLE_BODY, caster = plan->role[k] == RL_ROLE_OBJECT;
        if (body) {
            double ior = rl_scene_ior(s, k);
            if (!(ior > 0)) {
                pg_fail(o, RL_EINVAL, &s->objects[k], "refracting body without an index of refraction");
                return;
            }
            pg_printf(o, "object { RL_obj_%d texture { pigment { rgbf 1 } finish { ambient 0 diffuse 0 } }\n"
                         "  interior { ior ", k);
            pg_num(o, ior);
            pg_printf(o, " } }\n");
            nb++;
        } else if (caster) {
            instance(o, k, white_flat, NULL);
        }
    }
    if (nb == 0)
        pg_printf(o, "// the scene has no refraction effect and no glass material: this pass is black\n");
}

/* ---- probe ---- */

static void pass_probe(pg_out *o, const rl_view *v, const rl_povgen_opts *opts)
{
    const rl_scene *s = o->s;
    const char *rays = opts->rays_name ? opts->rays_name : "probe.rays";
    const char *hits = opts->hits_name ? opts->hits_name : "probe.hits";
    if (!rl_povgen_safe_filename(rays) || !rl_povgen_safe_filename(hits)) {
        pg_fail(o, RL_EINVAL, NULL, "probe file names must match [A-Za-z0-9._/+-]+ without ..");
        return;
    }
    settings(o, true, 1);
    pg_printf(o, "// probe: reads rays (count, then qx,qy,qz,vx,vy,vz per line), traces each\n"
                 "// against every surface, writes `x y z nx ny nz` (%%.15f) or `miss` per ray.\n"
                 "// Render at +W1 +H1: the work is done while parsing.\n");
    pg_camera(o, v);
    pg_declare_objects(o);
    int ns = 0;
    for (int k = 0; k < s->nobjects; k++)
        ns += rl_surface_type_of(s->objects[k].kind)->surface;
    if (ns == 0) {
        pg_fail(o, RL_EINVAL, NULL, "the probe pass needs a surface");
        return;
    }
    pg_printf(o, "#declare RL_all = %s\n", ns > 1 ? "union {" : "object {");
    for (int k = 0; k < s->nobjects; k++)
        if (rl_surface_type_of(s->objects[k].kind)->surface)
            pg_printf(o, "  object { RL_obj_%d }\n", k);
    pg_printf(o, "}\n");
    pg_printf(o,
              "#ifndef (RL_rays) #declare RL_rays = \"%s\"; #end\n"
              "#ifndef (RL_hits) #declare RL_hits = \"%s\"; #end\n"
              "#fopen RL_in RL_rays read\n"
              "#fopen RL_out RL_hits write\n"
              "#read (RL_in, RL_n)\n"
              "#for (RL_i, 1, RL_n)\n"
              "  #read (RL_in, RL_qx, RL_qy, RL_qz, RL_vx, RL_vy, RL_vz)\n"
              "  #declare RL_N = <0, 0, 0>;\n"
              "  #declare RL_P = trace(RL_all, <RL_qx, RL_qy, RL_qz>, <RL_vx, RL_vy, RL_vz>, RL_N);\n"
              "  #if (vlength(RL_N) = 0)\n"
              "    #write (RL_out, \"miss\\n\")\n"
              "  #else\n"
              "    #write (RL_out, vstr(3, RL_P, \" \", 0, 15), \" \", vstr(3, RL_N, \" \", 0, 15), \"\\n\")\n"
              "  #end\n"
              "#end\n"
              "#fclose RL_in\n"
              "#fclose RL_out\n",
              rays, hits);
}

rl_status rl_povgen_write(FILE *f, const rl_scene *s, const rl_povgen_opts *opts, rl_diag *diag)
{
    if (!f || !s || !opts)
        return RL_EINVAL;
    pg_out o = {.f = f, .st = RL_OK, .diag = diag, .s = s, .picture = opts->pass == RL_PASS_BEAUTY};
    rl_povgen_extent(s, &o.lo, &o.hi);
    o.radius = 0.5 * rl_v3_len(rl_v3_sub(o.hi, o.lo));
    if (!(o.radius > 0))
        o.radius = 1;
    rl_pass_plan plan;
    rl_status st = rl_povgen_plan(s, opts, &plan, diag);
    if (st != RL_OK) {
        rl_povgen_plan_free(&plan);
        return st;
    }
    const rl_view *v = &plan.view;
    pg_header(&o, rl_povgen_pass_name(opts->pass));
    switch (opts->pass) {
    case RL_PASS_BEAUTY: pass_beauty(&o, v); break;
    case RL_PASS_POSITION: pass_position(&o, v); break;
    case RL_PASS_OBJECT: pass_object(&o, v); break;
    case RL_PASS_SHADOW: pass_shadow(&o, v, &plan); break;
    case RL_PASS_MIRROR: pass_mirror(&o, v, &plan); break;
    case RL_PASS_REFRACTION: pass_refraction(&o, v, &plan); break;
    case RL_PASS_PROBE: pass_probe(&o, v, opts); break;
    default: pg_fail(&o, RL_EINVAL, NULL, "unknown pass"); break;
    }
    rl_povgen_plan_free(&plan);
    if (o.st == RL_OK && fflush(f) != 0)
        o.st = RL_EIO;
    return o.st;
}
