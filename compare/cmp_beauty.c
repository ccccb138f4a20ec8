/* The report's picture of every scene: POV-Ray's beauty pass, and the same
 * picture with the probe rays' first hits drawn over it, the solver's as
 * red dots and POV-Ray's (from the probe pass) as green rings, projected
 * through the camera povgen wrote (rl_povgen_view).  A ring around a dot is
 * agreement; a lone dot or ring is a hit only one side found.  This is
 * what parametric scenes, which have no pixel passes, show in the report.
 * The picture carries no check of its own: the probe checks are the
 * evidence, the picture shows where they are. */
#include <math.h>
#include <stdlib.h>

#include "cmp_impl.h"
#include "rl_camera.h"

static void put(rl_image *img, int x, int y, float r, float g, float b)
{
    if (x < 0 || y < 0 || x >= img->width || y >= img->height)
        return;
    float *p = rl_image_at(img, x, y);
    p[0] = r, p[1] = g, p[2] = b;
}

static void dot(rl_image *img, double px, double py)
{
    int x = (int)floor(px), y = (int)floor(py);
    for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++)
            put(img, x + dx, y + dy, 1, 0.1f, 0.1f);
}

static void ring(rl_image *img, double px, double py)
{
    int x = (int)floor(px), y = (int)floor(py);
    for (int k = -3; k <= 3; k++) {
        put(img, x + k, y - 3, 0.1f, 1, 0.2f);
        put(img, x + k, y + 3, 0.1f, 1, 0.2f);
        put(img, x - 3, y + k, 0.1f, 1, 0.2f);
        put(img, x + 3, y + k, 0.1f, 1, 0.2f);
    }
}

rl_status rl_cmp_beauty(const rl_scene *s, const char *png, const rl_pov_hit *ph, int nph, const char *outdir,
                        const char *rel, rl_cmp_result *r, rl_diag *d)
{
    int w, h;
    unsigned short *rgb = NULL;
    if (rl_image_read_rgb16(png, &w, &h, &rgb, NULL) != RL_OK) {
        rl_diag_set(d, 0, 0, "%s: cannot read a PNG", png);
        return RL_EIO;
    }
    rl_view view;
    rl_status st = rl_povgen_view(s, w, h, &view);
    rl_image *pic = st == RL_OK ? rl_image_create(w, h, 3) : NULL, *over = pic ? rl_image_create(w, h, 3) : NULL;
    if (st == RL_OK && !over)
        st = RL_ENOMEM;
    if (st == RL_OK) {
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                const unsigned short *q = rgb + 3 * ((size_t)y * w + x);
                float *a = rl_image_at(pic, x, y), *b = rl_image_at(over, x, y);
                for (int c = 0; c < 3; c++)
                    a[c] = b[c] = rl_cmp_display(q[c]);
            }
        rl_trace_opts o = {{0}, 0, true};
        for (int i = 0; i < s->nrays; i++) {
            rl_ray ray = {s->rays[i].q, s->rays[i].v};
            rl_hit hit;
            double px, py;
            if (i < nph && ph[i].hit && rl_view_project(&view, ph[i].p, &px, &py))
                ring(over, px, py);
            if (rl_scene_first_hit(s, ray, &o, &hit, NULL) && rl_view_project(&view, hit.p, &px, &py))
                dot(over, px, py);
        }
        st = rl_cmp_write_report_image(outdir, rel, "beauty", "pov", pic, r, d);
        if (st == RL_OK && s->nrays > 0)
            st = rl_cmp_write_report_image(outdir, rel, "beauty", "probes", over, r, d);
    }
    rl_image_free(pic);
    rl_image_free(over);
    free(rgb);
    return st;
}
