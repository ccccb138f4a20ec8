/* pg_encode.c: the data passes' encodings and their decoders, the PNG
 * reader, and the probe's ray lists.  povgen writes the encodings, compare
 * and the tests decode them: both sides live here. */
#include "pg_impl.h"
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

rl_status rl_povgen_read_rays(const char *path, rl_ray **rays, int *n, rl_diag *diag)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        rl_diag_set(diag, 0, 0, "cannot open %s: %s", path, strerror(errno));
        return RL_EIO;
    }
    rl_ray *r = NULL;
    int cnt = 0, cap = 0, line = 0;
    char *buf = NULL;
    size_t bcap = 0;
    rl_status st = RL_OK;
    while (getline(&buf, &bcap, f) > 0) {
        line++;
        rl_ray ray;
        int col;
        const char *why;
        int k = rl_ray_parse_line(buf, &ray, &col, &why);
        if (k == 0)
            continue;
        if (k < 0) {
            rl_diag_set(diag, line, col, "%s", why);
            st = k == -2 ? RL_EINVAL : RL_ESYNTAX;
            break;
        }
        if (cnt == cap) {
            cap = cap ? 2 * cap : 64;
            rl_ray *nr = realloc(r, (size_t)cap * sizeof *nr);
            if (!nr) {
                st = RL_ENOMEM;
                break;
            }
            r = nr;
        }
        r[cnt++] = ray;
    }
    free(buf);
    if (st == RL_OK && ferror(f)) {
        rl_diag_set(diag, line, 0, "read error");
        st = RL_EIO;
    }
    fclose(f);
    if (st != RL_OK) {
        free(r);
        return st;
    }
    *rays = r;
    *n = cnt;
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
