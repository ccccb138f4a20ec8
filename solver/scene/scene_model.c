/* What the scene model answers by itself: quantity names and the
 * refractive-index rule (rl_scene.h). */
#include <assert.h>
#include <string.h>

#include "rl_scene.h"

static const char *const quantity_names[RL_Q_COUNT] = {
    [RL_Q_A] = "a", [RL_Q_B] = "b", [RL_Q_C] = "c", [RL_Q_D] = "d", [RL_Q_T1] = "t1", [RL_Q_T2] = "t2",
    [RL_Q_ROOT] = "root", [RL_Q_ROOT_U] = "root_u", [RL_Q_ROOT_V] = "root_v", [RL_Q_NROOTS] = "nroots",
    [RL_Q_NHITS] = "nhits", [RL_Q_MISS] = "miss", [RL_Q_T] = "t", [RL_Q_HIT] = "hit",
    [RL_Q_NORMAL] = "normal", [RL_Q_UNIT_NORMAL] = "unit_normal", [RL_Q_NLEN] = "nlen",
    [RL_Q_VDOTN] = "vdotn", [RL_Q_VCROSSN] = "vcrossn", [RL_Q_DISC] = "disc", [RL_Q_REFLECT] = "reflect",
    [RL_Q_REFRACT] = "refract", [RL_Q_TIR] = "tir", [RL_Q_U] = "u", [RL_Q_V] = "v",
    [RL_Q_RESIDUAL] = "residual", [RL_Q_STEPS] = "steps", [RL_Q_DIVISIONS] = "divisions",
    [RL_Q_EVALS] = "evals", [RL_Q_ITERS] = "iters", [RL_Q_STARTS] = "starts", [RL_Q_REJECTED] = "rejected",
};

const char *rl_quantity_name(rl_quantity q)
{
    assert(q >= 0 && q < RL_Q_COUNT);
    return quantity_names[q];
}

int rl_quantity_find(const char *name, size_t len)
{
    for (int q = 0; q < RL_Q_COUNT; q++)
        if (quantity_names[q] && strlen(quantity_names[q]) == len && !memcmp(quantity_names[q], name, len))
            return q;
    return -1;
}

static const rl_material *material_of(const rl_scene *s, int k);

double rl_scene_ior(const rl_scene *s, int k)
{
    const rl_material *m = material_of(s, k);
    return m && m->ior > 0 ? m->ior : 0;
}

bool rl_scene_media_at(const rl_scene *s, int k, rl_vec3 V, rl_vec3 N, const rl_media *media, double *n1,
                       double *n2)
{
    if (media && media->n1 > 0 && media->n2 > 0) {
        *n1 = media->n1, *n2 = media->n2;
        return true;
    }
    double ior = rl_scene_ior(s, k);
    if (!(ior > 0))
        return false;
    bool entering = rl_v3_dot(V, N) < 0;
    *n1 = entering ? 1 : ior;
    *n2 = entering ? ior : 1;
    return true;
}

int rl_stop_find(const char *w, size_t len)
{
    static const char *const words[] = {[RL_STOP_ON_DELTA] = "delta", [RL_STOP_ON_RESIDUAL] = "residual",
                                        [RL_STOP_ON_BOTH] = "both"};
    for (int i = RL_STOP_ON_DELTA; i <= RL_STOP_ON_BOTH; i++)
        if (strlen(words[i]) == len && !memcmp(words[i], w, len))
            return i;
    return -1;
}

static const rl_material *material_of(const rl_scene *s, int k)
{
    int m = k >= 0 && k < s->nobjects ? s->objects[k].material : -1;
    return m >= 0 && m < s->nmaterials ? &s->materials[m] : NULL;
}

bool rl_scene_reflects(const rl_scene *s, int k)
{
    const rl_material *m = material_of(s, k);
    return m && m->reflect > 0;
}

bool rl_scene_glass(const rl_scene *s, int k)
{
    const rl_material *m = material_of(s, k);
    return m && m->ior > 0 && m->transmit > 0;
}

const rl_effect *rl_scene_find_effect(const rl_scene *s, rl_effect_kind kind)
{
    for (int i = 0; i < s->neffects; i++)
        if (s->effects[i].kind == kind)
            return &s->effects[i];
    return NULL;
}
