/* Mirror and refracted images against POV-Ray's pass (cmp_effect.h).
 *
 * Image points: every visible real image, projected, must land within one
 * pixel (its pixel or an 8-neighbour) of a set pixel: the images are of the
 * object's edges, so they lie on the outline of its rendered image, where
 * the pixel itself may be just outside.
 *
 * Explained outline: the rendered image's outline pixels must lie within
 * EXPLAIN_PX of the predicted fragments (every real image, visible or not:
 * the pass hides the object from camera rays only) or of the receiver's
 * own outline in the picture (its silhouette, where the camera rays stop
 * meeting it, and a polygon mirror's edges), which clip the image.  On a
 * curved receiver the image of a face can also end at a fold of the
 * mapping (a caustic: Example 1.11's wave folds the pyramid's image), which
 * is no image of an edge and is not traced yet; there the check warns
 * instead of failing, and the image points' check carries the verdict. */
#include "cmp_effect.h"

#include <math.h>
#include <stdlib.h>

#include "rl_camera.h"
#include "rl_optics.h"

#define EXPLAIN_PX 1.5

/* Distance (px) from each visible image point to the nearest object pixel:
 * warn beyond POINT_WARN (one pixel and a diagonal), fail beyond
 * POINT_FAIL.  Why not 0: an image point lies on the outline of the image
 * (it images an edge), and at a vertex the image ends in a spike thinner
 * than a pixel, which one sample per pixel does not always catch (Example
 * 1.11's p2: 1.4 to 2 px). */
#define POINT_WARN 1.5
#define POINT_FAIL 2.5

static rl_status image_points(fx_cmp *c, rl_cmp_result *r, rl_diag *d)
{
    double *dist2 = malloc((size_t)c->w * c->h * sizeof *dist2);
    rl_status st = dist2 ? rl_mask_edt(c->mpov, dist2, d) : RL_ENOMEM;
    long checked = 0, over = 0, outside = 0;
    double worst = 0;
    int wx = -1, wy = -1;
    for (int i = 0; st == RL_OK && i < c->run.npoints; i++)
        for (int k = 0; k < c->run.points[i].nimgs; k++) {
            const rl_fx_img *im = &c->run.points[i].imgs[k];
            double px, py;
            if (!im->visible)
                continue;
            if (!rl_view_project(&c->plan.view, im->p, &px, &py) || px < 0 || py < 0 || px >= c->w || py >= c->h) {
                outside++;
                continue;
            }
            checked++;
            double dd = sqrt(dist2[(size_t)py * c->w + (size_t)px]);
            over += dd > POINT_WARN;
            if (dd > worst)
                worst = dd, wx = (int)px, wy = (int)py;
        }
    if (st == RL_OK)
        rl_cmp_add_check(r, c->pname, "image point distance max", checked ? worst : INFINITY, POINT_WARN, POINT_FAIL,
                         0, 0,
                         "effect %s: %ld visible image points in the picture, the farthest %.3g px from an object "
                         "pixel (pixel %d %d), %ld beyond %.1f px; %ld project outside; warn > %.1f, fail > %.1f px",
                         c->run.effect->name, checked, worst, wx, wy, over, POINT_WARN, outside, POINT_WARN,
                         POINT_FAIL);
    free(dist2);
    return st;
}

/* The fragments: planes' segments (mirror points project where the image
 * is seen), curved runs' polylines of real images. */
static void draw_fragments(fx_cmp *c, rl_mask *m)
{
    for (int e = 0; e < c->run.nedges; e++) {
        const rl_fx_edge *ed = &c->run.edges[e];
        if (ed->frag.kind == RL_FRAG_SEGMENT)
            fx_draw_segment(c, m, ed->frag.a, ed->frag.b);
        for (int p = 0; p < ed->npolys; p++) {
            const rl_fx_poly *pl = &ed->polys[p];
            for (int k = 0; pl->real && k < pl->n; k++) {
                rl_vec3 a = c->run.points[pl->pt[k]].imgs[pl->im[k]].p;
                rl_vec3 b = k + 1 < pl->n ? c->run.points[pl->pt[k + 1]].imgs[pl->im[k + 1]].p : a;
                fx_draw_segment(c, m, a, b);
            }
        }
    }
}

/* The receiver's outline: silhouette pixels (a neighbour's camera ray meets
 * it and this one's does not, or back), and a polygon's edges. */
static rl_status draw_receiver(fx_cmp *c, rl_mask *m, rl_diag *d)
{
    size_t np = (size_t)c->w * c->h;
    int *ids = calloc(np, sizeof *ids);
    if (!ids)
        return RL_ENOMEM;
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            rl_hit h;
            ids[(size_t)y * c->w + x] = fx_receiver_pixel(c, x, y, &h);
        }
    rl_mask *band = NULL;
    rl_status st = rl_mask_band(ids, c->w, c->h, &band, d);
    for (size_t i = 0; st == RL_OK && i < np; i++)
        m->data[i] |= band->data[i];
    for (int i = 0; i < c->run.noutline; i++)
        fx_draw_segment(c, m, c->run.outline[i], c->run.outline[(i + 1) % c->run.noutline]);
    rl_mask_free(band);
    free(ids);
    return st;
}

static rl_status explained(fx_cmp *c, rl_cmp_result *r, rl_diag *d)
{
    rl_mask *expl = rl_mask_create(c->w, c->h), *outline = NULL;
    size_t np = (size_t)c->w * c->h;
    double *dist2 = malloc(np * sizeof *dist2);
    rl_status st = expl && dist2 ? RL_OK : RL_ENOMEM;
    if (st == RL_OK) {
        draw_fragments(c, c->mfx);
        for (size_t i = 0; i < np; i++)
            expl->data[i] = c->mfx->data[i];
        st = draw_receiver(c, expl, d);
    }
    if (st == RL_OK)
        st = rl_mask_edt(expl, dist2, d);
    if (st == RL_OK)
        st = rl_mask_outline(c->mpov, &outline, d);
    long n = 0, bad = 0;
    double worst = 0;
    for (size_t i = 0; st == RL_OK && i < np; i++)
        if (outline->data[i]) {
            n++;
            double dd = sqrt(dist2[i]);
            bad += dd > EXPLAIN_PX;
            worst = fmax(worst, dd);
        }
    bool curved = c->run.curved;
    if (st == RL_OK)
        rl_cmp_add_check(r, c->pname, "unexplained outline pixels", bad, 0, curved ? INFINITY : 0, 0, 0,
                         "effect %s: %ld of %ld outline pixels of the rendered image lie farther than %.1f px from "
                         "the predicted fragments and the receiver's outline (worst %.3g px); %s",
                         c->run.effect->name, bad, n, EXPLAIN_PX, worst,
                         curved ? "warn > 0 (folds of a curved mirror's image are not traced yet)" : "limit 0");
    rl_mask_free(expl);
    rl_mask_free(outline);
    free(dist2);
    return st;
}

/* First valid hit of object k along r; its t, or INFINITY. */
static double first_t(const fx_cmp *c, int k, rl_ray r)
{
    rl_trace_opts opts = {{0}, 0, true};
    rl_hit hits[RL_MAX_HITS];
    int n = rl_object_line_hits(c->s, k, r, &opts, hits, RL_MAX_HITS, NULL);
    for (int i = 0; i < n; i++)
        if (!(hits[i].flags & (RL_HIT_BEHIND | RL_HIT_OUTSIDE)))
            return hits[i].t;
    return INFINITY;
}

/* The pixel's path is the effect's single refraction: into the body, then
 * straight to the object.  POV-Ray's pass (max_trace_level 10) also shows
 * the object after internal reflections (ghosts), which 1.151 does not
 * describe; those pixels are left out of the outline check. */
static bool single_refraction(const fx_cmp *c, int x, int y)
{
    rl_hit h;
    if (!fx_receiver_pixel(c, x, y, &h))
        return false;
    rl_ray ray;
    rl_view_ray(&c->plan.view, x, y, &ray);
    double n1 = 1, n2 = 1;
    rl_vec3 R;
    if (!rl_scene_media_at(c->s, h.obj, ray.v, h.N, NULL, &n1, &n2) || !rl_refract(ray.v, h.N, n1 / n2, &R))
        return false;
    rl_ray next = rl_hit_spawn(&h, R);
    return first_t(c, c->run.effect->object, next) < first_t(c, c->run.effect->surface, next);
}

rl_status fx_image_checks(fx_cmp *c, rl_cmp_result *r, rl_diag *d)
{
    long ghosts = 0;
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            size_t i = (size_t)y * c->w + x;
            const unsigned short *px = c->rgb + 3 * i;
            c->mpov->data[i] = px[0] > 32767 || px[1] > 32767 || px[2] > 32767;
            if (c->mpov->data[i] && c->pass == RL_PASS_REFRACTION && !single_refraction(c, x, y))
                c->mpov->data[i] = 0, ghosts++;
        }
    if (c->pass == RL_PASS_REFRACTION)
        rl_cmp_add_check(r, c->pname, "ghost pixels", ghosts, INFINITY, INFINITY, 0, 0,
                         "%ld object pixels seen after internal reflections, not by one refraction: not "
                         "the effect's (information)", ghosts);
    rl_status st = image_points(c, r, d);
    return st == RL_OK ? explained(c, r, d) : st;
}
