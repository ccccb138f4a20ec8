/* cmp_render.c: POV-Ray's beauty pass against `raylab render` of the same
 * scene at the same size (the same pixel rays, the same shading model:
 * solver/render/rl_render.h).  Pixels are compared as render test suites
 * do (SPEC section 8: a pixel is off when a channel differs by more than
 * 0.016 linear; FAIL when more than 1 % are off), outside a one-pixel band
 * around every edge the solver's own rays see: a pixel is in the band when
 * the shape of its ray tree (objects met, lit or shadowed, the sky's cell)
 * differs from one of its eight neighbours', so silhouettes, shadow edges
 * and their mirror and refracted images are all excluded, and nothing else.
 * The worst pixel off the band is arbitrated with its ray tree. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmp_impl.h"
#include "rl_render.h"

#define PIXEL_FAIL 0.016
#define PERCENT_FAIL 1.0

typedef struct rcmp {
    int w, h;
    unsigned short *pov;   /* POV-Ray's 16-bit codes */
    float *mine;           /* the solver's linear picture */
    uint64_t *sig;
    unsigned char *band;
    long compared, off;
    double sum, worst;
    int wx, wy;
} rcmp;

static void mark_band(rcmp *c)
{
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            uint64_t me = c->sig[(size_t)y * c->w + x];
            bool edge = false;
            for (int dy = -1; dy <= 1 && !edge; dy++)
                for (int dx = -1; dx <= 1 && !edge; dx++) {
                    int u = x + dx, v = y + dy;
                    edge = u >= 0 && v >= 0 && u < c->w && v < c->h && c->sig[(size_t)v * c->w + u] != me;
                }
            c->band[(size_t)y * c->w + x] = edge;
        }
}

static double pixel_diff(const rcmp *c, size_t at, double *sum)
{
    double m = 0;
    for (int k = 0; k < 3; k++) {
        double e = fabs(c->pov[3 * at + k] / 65535.0 - c->mine[3 * at + k]);
        *sum += e;
        m = fmax(m, e);
    }
    return m;
}

static void measure(rcmp *c)
{
    c->worst = -1;
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            size_t at = (size_t)y * c->w + x;
            if (c->band[at])
                continue;
            double m = pixel_diff(c, at, &c->sum);
            c->compared++;
            c->off += m > PIXEL_FAIL;
            if (m > c->worst)
                c->worst = m, c->wx = x, c->wy = y;
        }
}

/* The differing pixel's ray tree as evidence.  The primary hit is checked
 * with the guaranteed (interval) method: when it is certified and a
 * numeric surface, which POV-Ray draws at picture accuracy (1e-3: hit and
 * normal move), is on the path, POV-Ray is blamed; with closed forms only,
 * both sides run the same formulas, so a difference is a wrong translation
 * (input); an uncertified hit proves nothing (unknown). */
static rl_blame judge(const rl_render_scene *rs, const rcmp *c, bool numeric, char *why, size_t n)
{
    rl_ray ray;
    rl_hit h;
    rl_view_ray(&rs->view, c->wx, c->wy, &ray);
    bool hit = rl_cmp_first_hit(rs->s, ray, rl_method_default(), &h);
    bool certain = !hit || rl_cmp_hit_certain(rs->s, &h);
    snprintf(why, n, "%s", !certain ? "solver's hit not certified" : numeric ? "numeric surface at picture accuracy"
                                                                             : "shading differs on closed forms");
    return !certain ? RL_BLAME_UNKNOWN : numeric ? RL_BLAME_POVRAY : RL_BLAME_INPUT;
}

/* The tree of the worst pixel, one node at a time, into the evidence. */
static void arbitrate(const rl_render_scene *rs, const rcmp *c, rl_cmp_result *r)
{
    rl_render_opts o;
    rl_render_opts_scene(rs->s, &o);
    rl_render_node nodes[48];
    rl_render_tree t = {nodes, 0, 48};
    size_t at = (size_t)c->wy * c->w + c->wx;
    rl_render_pixel(rs, c->wx, c->wy, &o, &t, NULL);
    char ev[RL_CMP_TEXT];
    int n = snprintf(ev, sizeof ev, "POV-Ray %.4f %.4f %.4f, raylab %.4f %.4f %.4f; tree:", c->pov[3 * at] / 65535.0,
                     c->pov[3 * at + 1] / 65535.0, c->pov[3 * at + 2] / 65535.0, c->mine[3 * at], c->mine[3 * at + 1],
                     c->mine[3 * at + 2]);
    bool numeric = false;
    for (int k = 0; k < t.n && n > 0 && n < (int)sizeof ev; k++) {
        const rl_render_node *nd = &t.nodes[k];
        const char *obj = nd->obj >= 0 ? rs->s->objects[nd->obj].name : "-";
        numeric |= nd->obj >= 0 && rl_cmp_is_numeric(&rs->s->objects[nd->obj]);
        n += snprintf(ev + n, sizeof ev - (size_t)n, " %d:%s %s t=%.4g %s;", nd->depth, rl_render_kind_name(nd->kind),
                      obj, nd->t, rl_render_end_name(nd->end));
    }
    char why[64];
    rl_blame b = judge(rs, c, numeric, why, sizeof why);
    rl_cmp_add_finding(r, "render", -1, c->wx, c->wy, b, why, "%s", ev);
}

static rl_status report_images(const rcmp *c, const char *outdir, const char *rel, rl_cmp_result *r, rl_diag *d)
{
    rl_image *mine = rl_image_create(c->w, c->h, 3), *diff = rl_image_create(c->w, c->h, 3);
    rl_status st = RL_ENOMEM;
    if (mine && diff) {
        for (size_t at = 0; at < (size_t)c->w * c->h; at++)
            for (int k = 0; k < 3; k++) {
                unsigned short code = (unsigned short)lrint(c->mine[3 * at + k] * 65535.0);
                mine->data[3 * at + k] = rl_cmp_display(code);
                /* the difference, 16 times brighter; the band in dark blue */
                double e = 16 * fabs(c->pov[3 * at + k] / 65535.0 - c->mine[3 * at + k]);
                diff->data[3 * at + k] = (float)fmin(1.0, e + (k == 2 && c->band[at] ? 0.25 : 0));
            }
        st = rl_cmp_write_report_image(outdir, rel, "render", "raylab", mine, r, d);
        if (st == RL_OK)
            st = rl_cmp_write_report_image(outdir, rel, "render", "diff", diff, r, d);
    }
    rl_image_free(mine);
    rl_image_free(diff);
    return st;
}

static rl_status render_mine(const rl_scene *s, rcmp *c, rl_render_scene *rs)
{
    rl_view v;
    rl_vec3 lo, hi;
    if (rl_povgen_view(s, c->w, c->h, &v) != RL_OK)
        return RL_EINVAL;
    rl_povgen_extent(s, &lo, &hi);
    rl_status st = rl_render_prepare(s, &v, lo, hi, rs);
    if (st != RL_OK)
        return st;
    rl_render_opts o;
    rl_render_opts_scene(s, &o);
    return rl_render_image(rs, &o, c->mine, c->sig);
}

static void add_checks(const rcmp *c, rl_cmp_result *r)
{
    double n = c->compared > 0 ? (double)c->compared : NAN;
    double pct = 100.0 * (double)c->off / n, band = 100.0 * (1 - n / ((double)c->w * c->h));
    rl_cmp_add_check(r, "render", "% px > 0.016", pct, 0.5 * PERCENT_FAIL, PERCENT_FAIL, 0, 0.1,
                     "%.3g%%: %ld of %ld px off the edge band differ by more than %.3g linear (allowed %.3g%%)",
                     pct, c->off, c->compared, PIXEL_FAIL, PERCENT_FAIL);
    rl_cmp_add_check(r, "render", "mean abs diff", c->sum / (3 * n), PIXEL_FAIL / 8, PIXEL_FAIL, 0, 1e-4,
                     "%.3g per channel, off the band (one quantum is 1.5e-5); max %.4g at pixel %d %d",
                     c->sum / (3 * n), c->worst, c->wx, c->wy);
    rl_cmp_add_check(r, "render", "edge band %", band, 100, 100, 0, 5,
                     "%.3g%% of the pixels: their ray tree differs from a neighbour's (not compared)", band);
}

rl_status rl_cmp_render(const rl_scene *s, const char *png, const char *outdir, const char *rel, rl_cmp_result *r,
                        rl_diag *d)
{
    rcmp c = {0};
    if (rl_image_read_rgb16(png, &c.w, &c.h, &c.pov, NULL) != RL_OK) {
        rl_diag_set(d, 0, 0, "%s: cannot read a PNG", png);
        return RL_EIO;
    }
    size_t np = (size_t)c.w * c.h;
    c.mine = malloc(np * 3 * sizeof *c.mine);
    c.sig = malloc(np * sizeof *c.sig);
    c.band = malloc(np);
    rl_render_scene rs = {0};
    rl_status st = c.mine && c.sig && c.band ? render_mine(s, &c, &rs) : RL_ENOMEM;
    if (st == RL_OK) {
        mark_band(&c);
        measure(&c);
        add_checks(&c, r);
        if (c.worst > PIXEL_FAIL)
            arbitrate(&rs, &c, r);
        st = report_images(&c, outdir, rel, r, d);
    } else {
        rl_diag_set(d, 0, 0, "raylab render of %s failed: %s", png, rl_status_str(st));
    }
    rl_render_release(&rs);
    free(c.pov);
    free(c.mine);
    free(c.sig);
    free(c.band);
    return st;
}
