/* Scene loading, lookup and destruction. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_impl.h"

#define MAX_SCENE_BYTES (64L << 20)

rl_status rl_scene_load(const char *path, rl_scene **out, rl_diag *diag)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (diag)
            diag->file = path;
        rl_diag_set(diag, 0, 0, "cannot open scene file");
        return RL_EIO;
    }
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n + 4096 + 1 > cap) {
            cap = cap ? 2 * cap : 8192;
            char *nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(f);
                return RL_ENOMEM;
            }
            buf = nb;
        }
        size_t k = fread(buf + n, 1, 4096, f);
        n += k;
        if (k < 4096 || (long)n > MAX_SCENE_BYTES)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad || (long)n > MAX_SCENE_BYTES) {
        free(buf);
        if (diag)
            diag->file = path;
        rl_diag_set(diag, 0, 0, bad ? "read error" : "scene file larger than 64 MiB");
        return RL_EIO;
    }
    buf[n] = 0;
    if (memchr(buf, 0, n)) {
        size_t at = (size_t)((char *)memchr(buf, 0, n) - buf);
        int line = 1, col = 1;
        for (size_t i = 0; i < at; i++, col++)
            if (buf[i] == '\n')
                line++, col = 0;
        free(buf);
        if (diag)
            diag->file = path;
        rl_diag_set(diag, line, col, "NUL byte in scene file");
        return RL_ESYNTAX;
    }
    rl_status st = rl_scene_parse(buf, path, out, diag);
    free(buf);
    return st;
}

void rl_scene_free(rl_scene *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->nobjects; i++)
        object_free(&s->objects[i]);
    free(s->objects);
    free(s->materials);
    free(s->lights);
    free(s->rays);
    for (int i = 0; i < s->nexpects; i++)
        free(s->expects[i].xfail);
    free(s->expects);
    free(s->effects);
    free(s->consts);
    free(s->file);
    free(s->trace_bvh.tree);
    free(s);
}

void rl_object_changed(rl_object *o)
{
    free(o->accel);
    o->accel = NULL;
    o->trace_box.state = 0;
}

void rl_scene_changed(rl_scene *s)
{
    for (int i = 0; i < s->nobjects; i++)
        rl_object_changed(&s->objects[i]);
    free(s->trace_bvh.tree);
    s->trace_bvh.tree = NULL;
    s->trace_bvh.state = 0;
}

#define FIND(fn, arr, count)                                  \
    int fn(const rl_scene *s, const char *name)               \
    {                                                         \
        for (int i = 0; i < s->count; i++)                    \
            if (!strcmp(s->arr[i].name, name))                \
                return i;                                     \
        return -1;                                            \
    }

FIND(rl_scene_find_object, objects, nobjects)
FIND(rl_scene_find_material, materials, nmaterials)
FIND(rl_scene_find_light, lights, nlights)
FIND(rl_scene_find_ray, rays, nrays)
