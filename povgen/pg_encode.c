/* pg_encode.c: the data passes' encodings and their decoders, the PNG
 * reader, and the probe's ray lists.  povgen writes the encodings, compare
 * and the tests decode them: both sides live here. */
#include "pg_impl.h"
#include "rl_lines.h"
#include "rl_rayio.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void rl_povgen_position_box(const rl_scene *s, rl_vec3 *lo, rl_vec3 *hi)
{
    rl_vec3 l, h;
    rl_povgen_extent(s, &l, &h);
    rl_vec3 d = rl_v3_sub(h, l);
    double m = fmax(d.x, fmax(d.y, d.z));
    if (!(m > 0))
        m = 1;
    double pad = 0.05 * m;
    *lo = rl_v3_sub(l, rl_v3(pad, pad, pad));
    *hi = rl_v3_add(h, rl_v3(pad, pad, pad));
}

bool rl_povgen_position_decode(rl_vec3 lo, rl_vec3 hi, const unsigned short rgb[3], rl_vec3 *p)
{
    for (int c = 0; c < 3; c++)
        if (rgb[c] == 0 || rgb[c] == 65535)
            return false;
    *p = rl_v3(lo.x + (hi.x - lo.x) * (rgb[0] / 65535.0), lo.y + (hi.y - lo.y) * (rgb[1] / 65535.0),
               lo.z + (hi.z - lo.z) * (rgb[2] / 65535.0));
    return true;
}

void rl_povgen_object_color(int k, double rgb[3])
{
    int id = k + 1;
    for (int c = 0; c < 3; c++) {
        rgb[c] = (id % 8) / 7.0;
        id /= 8;
    }
}

int rl_povgen_object_decode(const unsigned short rgb[3])
{
    int id = 0, scale = 1;
    for (int c = 0; c < 3; c++) {
        double level = rgb[c] / 65535.0 * 7.0;
        double r = floor(level + 0.5);
        if (fabs(level - r) > 0.25)
            return -2;
        id += (int)r * scale;
        scale *= 8;
    }
    return id - 1;
}

typedef struct ray_list {
    rl_ray *r;
    int n, cap;
} ray_list;

static rl_status ray_line(void *ctx, const char *line, int lineno, rl_diag *d)
{
    ray_list *l = ctx;
    rl_ray ray;
    int col;
    const char *why;
    int k = rl_ray_parse_line(line, &ray, &col, &why);
    if (k == 0)
        return RL_OK;
    if (k < 0) {
        rl_diag_set(d, lineno, col, "%s", why);
        return k == -2 ? RL_EINVAL : RL_ESYNTAX;
    }
    if (!rl_grow((void **)&l->r, &l->cap, l->n + 1, sizeof *l->r))
        return RL_ENOMEM;
    l->r[l->n++] = ray;
    return RL_OK;
}

rl_status rl_povgen_read_rays(const char *path, rl_ray **rays, int *n, rl_diag *diag)
{
    ray_list l = {NULL, 0, 0};
    rl_status st = rl_read_lines(path, ray_line, &l, diag);
    if (st != RL_OK) {
        free(l.r);
        return st;
    }
    *rays = l.r;
    *n = l.n;
    return RL_OK;
}

rl_status rl_povgen_write_ray_list(FILE *out, const rl_ray *rays, int n)
{
    if (fprintf(out, "%d,\n", n) < 0)
        return RL_EIO;
    for (int i = 0; i < n; i++) {
        double v[6] = {rays[i].q.x, rays[i].q.y, rays[i].q.z, rays[i].v.x, rays[i].v.y, rays[i].v.z};
        for (int k = 0; k < 6; k++) {
            if (!isfinite(v[k]))
                return RL_EINVAL;
            if (fprintf(out, "%.17g,", v[k] == 0 ? 0.0 : v[k]) < 0)
                return RL_EIO;
        }
        if (fputc('\n', out) == EOF)
            return RL_EIO;
    }
    return fflush(out) == 0 ? RL_OK : RL_EIO;
}
