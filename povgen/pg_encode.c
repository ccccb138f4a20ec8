/* pg_encode.c: the data passes' encodings and their decoders, the PNG
 * reader, and the probe's ray lists.  povgen writes the encodings, compare
 * and the tests decode them: both sides live here. */
#include "pg_impl.h"

#include <errno.h>
#include <math.h>
#include <png.h>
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

rl_status rl_povgen_read_png16(const char *path, int *w, int *h, unsigned short **rgb)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return RL_EIO;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    /* volatile: modified between setjmp and a possible longjmp */
    unsigned short *volatile out = NULL;
    png_bytep *volatile rows = NULL;
    if (!info) {
        png_destroy_read_struct(&png, NULL, NULL);
        fclose(f);
        return RL_ENOMEM;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        free(out);
        free(rows);
        fclose(f);
        return RL_EIO;
    }
    png_init_io(png, f);
    png_read_info(png, info);
    int ct = png_get_color_type(png, info), bd = png_get_bit_depth(png, info);
    if (ct == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if (ct == PNG_COLOR_TYPE_GRAY || ct == PNG_COLOR_TYPE_GRAY_ALPHA)
        png_set_gray_to_rgb(png);
    if (ct & PNG_COLOR_MASK_ALPHA)
        png_set_strip_alpha(png);
    if (bd < 16)
        png_set_expand_16(png);
    png_read_update_info(png, info);
    png_uint_32 W = png_get_image_width(png, info), H = png_get_image_height(png, info);
    size_t rb = png_get_rowbytes(png, info);
    if (rb != (size_t)W * 6 || W == 0 || H == 0 || W > 1 << 15 || H > 1 << 15)
        png_error(png, "unexpected layout");
    out = malloc((size_t)W * H * 3 * sizeof *out);
    rows = malloc(H * sizeof *rows);
    png_bytep data = malloc(rb * H);
    if (!out || !rows || !data) {
        free(data);
        png_error(png, "out of memory");
    }
    for (png_uint_32 j = 0; j < H; j++)
        rows[j] = data + j * rb;
    png_read_image(png, rows);
    for (size_t i = 0; i < (size_t)W * H * 3; i++)
        out[i] = (unsigned short)(data[2 * i] << 8 | data[2 * i + 1]); /* PNG is big-endian */
    free(data);
    free(rows);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    *w = (int)W;
    *h = (int)H;
    *rgb = out;
    return RL_OK;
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
    char buf[1024];
    rl_status st = RL_OK;
    while (fgets(buf, sizeof buf, f)) {
        line++;
        size_t len = strlen(buf);
        if (len == sizeof buf - 1 && buf[len - 1] != '\n') {
            rl_diag_set(diag, line, 1, "line too long");
            st = RL_ESYNTAX;
            break;
        }
        char *hash = strchr(buf, '#');
        if (hash)
            *hash = 0;
        char *p = buf, *end;
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
            p++;
        if (!*p)
            continue;
        double v[6];
        int i;
        for (i = 0; i < 6; i++) {
            while (*p == ' ' || *p == '\t')
                p++;
            errno = 0;
            v[i] = strtod(p, &end);
            if (end == p || !isfinite(v[i]) || errno == ERANGE)
                break;
            p = end;
        }
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
            p++;
        if (i < 6 || *p) {
            rl_diag_set(diag, line, (int)(p - buf) + 1, "expected `qx qy qz vx vy vz`");
            st = RL_ESYNTAX;
            break;
        }
        if (v[3] == 0 && v[4] == 0 && v[5] == 0) {
            rl_diag_set(diag, line, 1, "ray direction is zero");
            st = RL_EINVAL;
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
        r[cnt].q = rl_v3(v[0], v[1], v[2]);
        r[cnt].v = rl_v3(v[3], v[4], v[5]);
        cnt++;
    }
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
