/* pg_plan.c: what each pass renders (rl_povgen.h, rl_pass_plan): the one
 * place that decides which objects take part and how, for povgen and
 * compare alike. */
#include <assert.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rl_povgen.h"
#include "rl_surface.h"

/* The effect kind a pass shows, or -1. */
static int effect_kind(rl_pov_pass pass)
{
    return pass == RL_PASS_SHADOW ? RL_EFFECT_SHADOW : pass == RL_PASS_MIRROR ? RL_EFFECT_MIRROR
           : pass == RL_PASS_REFRACTION ? RL_EFFECT_REFRACTION : -1;
}

/* The effect the pass shows: by name, else the first of the pass's kind;
 * NULL and no error when the scene has none (the pass goes by materials). */
static rl_status pick_effect(const rl_scene *s, const rl_povgen_opts *opts, rl_effect_kind kind,
                             const rl_effect **out, rl_diag *d)
{
    *out = NULL;
    const rl_effect *e = NULL;
    for (int i = 0; i < s->neffects && !e; i++)
        if (opts->effect ? !strcmp(s->effects[i].name, opts->effect) : s->effects[i].kind == kind)
            e = &s->effects[i];
    if (!e && opts->effect) {
        rl_diag_set(d, 0, 0, "no effect named %s", opts->effect);
        return RL_EINVAL;
    }
    if (!e)
        return RL_OK;
    if (e->kind != kind) {
        rl_diag_set(d, e->line, e->col, "effect %s is a %s, not a %s", e->name, rl_effect_kind_name(e->kind),
                    rl_effect_kind_name(kind));
        return RL_EINVAL;
    }
    if (e->object < 0 || e->object >= s->nobjects || e->surface < 0 || e->surface >= s->nobjects) {
        rl_diag_set(d, e->line, e->col, "effect %s refers to no object", e->name);
        return RL_EINVAL;
    }
    *out = e;
    return RL_OK;
}

static bool is_caster(const rl_object *o)
{
    return !rl_surface_type_of(o->kind)->surface || o->kind == RL_SURF_POLYHEDRON;
}

static rl_pass_role role_of(const rl_scene *s, const rl_pass_plan *p, int k)
{
    const rl_object *o = &s->objects[k];
    const rl_effect *e = p->effect;
    bool surface = rl_surface_type_of(o->kind)->surface;
    switch (p->pass) {
    case RL_PASS_SHADOW:
        if (e)
            return k == e->surface ? RL_ROLE_SURFACE : k == e->object ? RL_ROLE_CASTER : RL_ROLE_ABSENT;
        return surface ? RL_ROLE_SURFACE : RL_ROLE_CASTER;
    case RL_PASS_MIRROR:
        if (e)
            return k == e->surface ? RL_ROLE_MIRROR : k == e->object ? RL_ROLE_IMAGE : RL_ROLE_ABSENT;
        return rl_scene_reflects(s, k) ? RL_ROLE_MIRROR : is_caster(o) ? RL_ROLE_IMAGE : RL_ROLE_ABSENT;
    case RL_PASS_REFRACTION:
        if (e)
            return k == e->surface ? RL_ROLE_BODY : k == e->object ? RL_ROLE_OBJECT : RL_ROLE_ABSENT;
        return rl_scene_glass(s, k) ? RL_ROLE_BODY : is_caster(o) ? RL_ROLE_OBJECT : RL_ROLE_ABSENT;
    default:
        return surface ? RL_ROLE_SURFACE : RL_ROLE_ABSENT;
    }
}

rl_status rl_povgen_plan(const rl_scene *s, const rl_povgen_opts *opts, rl_pass_plan *p, rl_diag *d)
{
    assert(s && opts && p);
    memset(p, 0, sizeof *p);
    p->pass = opts->pass;
    int kind = effect_kind(opts->pass);
    if (kind >= 0) {
        rl_status st = pick_effect(s, opts, (rl_effect_kind)kind, &p->effect, d);
        if (st != RL_OK)
            return st;
    }
    p->light = p->effect && p->effect->light >= 0 ? p->effect->light : 0;
    rl_povgen_image_size(s, opts->w, opts->h, &p->w, &p->h);
    if (rl_povgen_view(s, p->w, p->h, &p->view) != RL_OK) {
        rl_diag_set(d, 0, 0, "the camera is degenerate (look_at, up, angle or width)");
        return RL_EINVAL;
    }
    p->nobjects = s->nobjects;
    p->role = calloc((size_t)(s->nobjects > 0 ? s->nobjects : 1), 1);
    if (!p->role)
        return RL_ENOMEM;
    for (int k = 0; k < s->nobjects; k++)
        p->role[k] = (unsigned char)role_of(s, p, k);
    return RL_OK;
}

void rl_povgen_plan_free(rl_pass_plan *p)
{
    if (!p)
        return;
    free(p->role);
    p->role = NULL;
}

bool rl_pass_visible(const rl_pass_plan *p, int k)
{
    int r = p->role[k];
    return r == RL_ROLE_SURFACE || r == RL_ROLE_MIRROR || r == RL_ROLE_BODY;
}

bool rl_pass_target(const rl_pass_plan *p, int k)
{
    int r = p->role[k];
    return r == RL_ROLE_IMAGE || r == RL_ROLE_OBJECT;
}

bool rl_pass_scene(const rl_pass_plan *p, int k)
{
    return p->role[k] != RL_ROLE_ABSENT;
}
