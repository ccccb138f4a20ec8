/* Shared pieces of the effect comparison (cmp_effect.h): the receiver seen
 * per pixel, segments rasterized through the pixel-exact camera, the SVG. */
#include "cmp_effect.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rl_camera.h"

bool fx_receiver_pixel(const fx_cmp *c, int x, int y, rl_hit *h)
{
    rl_ray ray;
    rl_view_ray(&c->plan.view, x, y, &ray);
    rl_trace_opts opts;
    memset(&opts, 0, sizeof opts);
    opts.first_only = true;
    rl_hit hits[RL_MAX_HITS];
    int n = rl_object_line_hits(c->s, c->run.effect->surface, ray, &opts, hits, RL_MAX_HITS, NULL);
    for (int i = 0; i < n; i++)
        if (!(hits[i].flags & (RL_HIT_BEHIND | RL_HIT_OUTSIDE))) {
            *h = hits[i];
            return true;
        }
    return false;
}

static void set_px(rl_mask *m, double px, double py)
{
    if (px >= 0 && py >= 0 && px < m->width && py < m->height)
        m->data[(size_t)py * m->width + (size_t)px] = 1;
}

/* Both ends must project; a long segment is sampled along its 3D length so
 * that a perspective projection is followed, at most 1e5 samples. */
void fx_draw_segment(const fx_cmp *c, rl_mask *m, rl_vec3 a, rl_vec3 b)
{
    double ax, ay, bx, by;
    if (!rl_view_project(&c->plan.view, a, &ax, &ay) || !rl_view_project(&c->plan.view, b, &bx, &by))
        return;
    double len = hypot(bx - ax, by - ay);
    int n = (int)fmin(1e5, ceil(4 * len)) + 1;
    for (int k = 0; k <= n; k++) {
        double px, py;
        if (rl_view_project(&c->plan.view, rl_v3_madd(a, rl_v3_sub(b, a), (double)k / n), &px, &py))
            set_px(m, px, py);
    }
}

rl_status fx_write_svg(const fx_cmp *c, const char *dir, const char *rel, rl_cmp_result *r, rl_diag *d)
{
    char path[4096], relp[300];
    snprintf(path, sizeof path, "%s/effect-%s.svg", dir, c->run.effect->name);
    FILE *f = fopen(path, "w");
    bool ok = f && rl_fx_svg(f, &c->run);
    if (f && fclose(f) != 0)
        ok = false;
    if (!ok) {
        rl_diag_set(d, 0, 0, "cannot write %s", path);
        return RL_EIO;
    }
    snprintf(relp, sizeof relp, "%s%seffect-%s.svg", rel ? rel : "", rel ? "/" : "", c->run.effect->name);
    rl_cmp_add_image(r, relp);
    return RL_OK;
}
