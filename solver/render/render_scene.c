/* render_scene.c: what a picture needs besides the surfaces: lights, the
 * scene's rays drawn as thin marks, the sky, and how a material looks.
 * povgen's beauty pass writes the same lights, marks and sky from these
 * functions, so that POV-Ray and rl_render_pixel see one scene. */
#include <stdlib.h>
#include <string.h>

#include "render_impl.h"

void rl_render_opts_default(rl_render_opts *o)
{
    memset(o, 0, sizeof *o);
    o->depth = RL_RENDER_DEPTH;
    o->threshold = RL_RENDER_THRESHOLD;
}

void rl_render_opts_scene(const rl_scene *s, rl_render_opts *o)
{
    rl_render_opts_default(o);
    if (s->render.depth > 0)
        o->depth = s->render.depth;
    if (s->render.threshold >= 0)
        o->threshold = s->render.threshold;
    if (s->render.absorb >= 0)
        o->absorb = s->render.absorb;
}

rl_look rl_render_look(const rl_scene *s, int k)
{
    rl_look lk = {.C = rl_v3(0.8, 0.8, 0.8), .D = 0.8, .A = RL_RENDER_AMBIENT, .opacity = 1};
    int m = k >= 0 && k < s->nobjects ? s->objects[k].material : -1;
    if (m < 0 || m >= s->nmaterials)
        return lk;
    const rl_material *mt = &s->materials[m];
    lk.C = mt->color;
    lk.E = mt->emission;
    lk.D = mt->diffuse;
    lk.R = mt->reflect;
    lk.body = mt->ior > 0 && mt->transmit > 0;
    if (lk.body) {
        /* POV-Ray's rgbf <C, T>: the filter colour is clamped to [0, 1] */
        lk.C = rl_v3(fmin(fmax(lk.C.x, 0), 1), fmin(fmax(lk.C.y, 0), 1), fmin(fmax(lk.C.z, 0), 1));
        lk.T = mt->transmit;
        lk.ior = mt->ior;
        lk.opacity = 1 - lk.T;
        lk.A = 0;
    }
    if (lk.R >= 1) { /* a mirror reflects only */
        lk.R = 1;
        lk.D = 0;
        lk.A = 0;
    }
    return lk;
}

bool rl_render_transmits(const rl_scene *s)
{
    for (int k = 0; k < s->nobjects; k++)
        if (rl_render_look(s, k).body)
            return true;
    return false;
}

rl_render_light rl_render_default_light(const rl_view *v, double radius)
{
    rl_render_light l = {.far = false, .color = rl_v3(1, 1, 1)};
    l.pos = rl_v3_add(v->location, rl_v3_scale(rl_v3_add(v->up, v->right), 2 * radius));
    return l;
}

/* povgen's pg_light: a colourless light is white; a far light is parallel,
 * placed ten extent radii behind the extent's centre. */
static rl_status scene_light(const rl_render_scene *rs, const rl_light *sl, rl_render_light *l)
{
    l->far = sl->far;
    l->color = sl->color;
    if (!(l->color.x > 0 || l->color.y > 0 || l->color.z > 0))
        l->color = rl_v3(1, 1, 1);
    l->pos = sl->pos;
    if (sl->far) {
        rl_vec3 c = rl_v3_scale(rl_v3_add(rs->lo, rs->hi), 0.5);
        l->dir = rl_v3_norm(sl->pos);
        if (!(rl_v3_len(l->dir) > 0))
            return RL_EINVAL;
        l->pos = rl_v3_madd(c, l->dir, -10 * rs->radius - 10);
    }
    return RL_OK;
}

int rl_render_ray_marks(const rl_scene *s, const rl_view *v, double radius, rl_vec3 lo, rl_render_mark *out,
                        int max)
{
    rl_trace_opts topts = {0};
    int n = 0;
    for (int i = 0; i < s->nrays && n < max; i++) {
        rl_ray r = {s->rays[i].q, s->rays[i].v};
        rl_hit hit;
        rl_vec3 end = rl_scene_first_hit(s, r, &topts, &hit, NULL)
                          ? hit.p
                          : rl_v3_madd(r.q, rl_v3_norm(r.v), 2 * radius + rl_v3_len(rl_v3_sub(r.q, lo)));
        /* a ray from the eye is seen end on: it would only cover the view */
        if (!(rl_v3_len(rl_v3_sub(end, r.q)) > 1e-9 * radius) || rl_v3_len(rl_v3_sub(r.q, v->location)) < 0.01 * radius)
            continue;
        out[n++] = (rl_render_mark){r.q, end, 0.0015 * radius};
    }
    return n;
}

rl_status rl_render_prepare(const rl_scene *s, const rl_view *v, rl_vec3 lo, rl_vec3 hi, rl_render_scene *rs)
{
    memset(rs, 0, sizeof *rs);
    rs->s = s;
    rs->view = *v;
    rs->lo = lo;
    rs->hi = hi;
    rs->transmits = rl_render_transmits(s);
    rs->radius = 0.5 * rl_v3_len(rl_v3_sub(hi, lo));
    if (!(rs->radius > 0)) /* as povgen */
        rs->radius = 1;
    int nl = s->nlights > 0 ? s->nlights : 1;
    rs->lights = calloc((size_t)nl, sizeof *rs->lights);
    rs->marks = calloc((size_t)s->nrays + 1, sizeof *rs->marks);
    if (!rs->lights || !rs->marks) {
        rl_render_release(rs);
        return RL_ENOMEM;
    }
    rs->nlights = nl;
    if (s->nlights == 0)
        rs->lights[0] = rl_render_default_light(v, rs->radius);
    for (int i = 0; i < s->nlights; i++)
        if (scene_light(rs, &s->lights[i], &rs->lights[i]) != RL_OK) {
            rl_render_release(rs);
            return RL_EINVAL;
        }
    rs->nmarks = rl_render_ray_marks(s, v, rs->radius, lo, rs->marks, s->nrays);
    if (rl_render_marks_prepare(rs) != RL_OK || rl_render_tiles_prepare(rs) != RL_OK) {
        rl_render_release(rs);
        return RL_ENOMEM;
    }
    return RL_OK;
}

void rl_render_release(rl_render_scene *rs)
{
    if (!rs)
        return;
    free(rs->lights);
    free(rs->marks);
    rl_render_marks_release(rs);
    rl_render_tiles_release(rs);
    rs->lights = NULL;
    rs->marks = NULL;
    rs->nlights = rs->nmarks = 0;
}

void rl_render_light_ray(const rl_render_light *l, rl_vec3 p, rl_vec3 *L, double *dist)
{
    rl_vec3 d = rl_v3_sub(l->pos, p);
    if (l->far) {
        /* POV-Ray: a parallel light's shadow ray runs to the plane through
         * its location, across the direction of travel */
        *L = rl_v3_scale(l->dir, -1);
        *dist = rl_v3_dot(d, *L);
        return;
    }
    *dist = rl_v3_len(d);
    *L = rl_v3_scale(d, 1 / *dist);
}

rl_vec3 rl_render_sky(rl_vec3 dir, int *cell)
{
    /* POV-Ray's checker: the parity of floor(x) + floor(y) + floor(z) of the
     * (inverse-scaled) point; a sky_sphere evaluates it at the direction */
    double k = 1 / RL_RENDER_SKY_SCALE;
    long v = (long)(floor(dir.x * k) + floor(dir.y * k) + floor(dir.z * k));
    if (cell)
        *cell = (int)((long)floor(dir.x * k) * 977 + (long)floor(dir.y * k) * 31 + (long)floor(dir.z * k));
    static const double a[3] = {RL_RENDER_SKY_A}, b[3] = {RL_RENDER_SKY_B};
    const double *c = (v & 1) ? b : a;
    return rl_v3(c[0], c[1], c[2]);
}

const char *rl_render_end_name(rl_render_end e)
{
    static const char *const names[] = {"branched", "left-scene", "absorbed", "reached-light",
                                        "energy-below-threshold", "too-many-splits", "blocked", "mark"};
    return e >= 0 && e <= RL_END_MARK ? names[e] : "?";
}

const char *rl_render_kind_name(rl_render_kind k)
{
    static const char *const names[] = {"primary", "reflected", "refracted", "shadow"};
    return k >= 0 && k <= RL_RAY_SHADOW ? names[k] : "?";
}
