/* render_tiles.c: what the primary rays of a square tile of pixels share:
 * the pyramid of lines through the tile (rl_render_tile_cone, also read
 * by the mark lists of render_marks.c) and the objects those lines can
 * reach (rl_render_pixel_objects).  Contracts in render_impl.h.
 *
 * A primary ray asked every object's box (the tracer's test before a
 * solve), though most objects are seen by few tiles.  A tile leaves an
 * object out only where that test is certain to skip it for each of the
 * tile's rays, so the first hit is the one the full loop finds.
 */
#include <stdlib.h>

#include "render_impl.h"
#include "rl_trace.h"

struct rl_render_object_tiles {
    int tile, tx, ty;        /* tx x ty tiles of tile x tile pixels */
    unsigned char *keep;     /* tile k: keep[k * nobjects + obj] */
};

/* The lines through the pixels i0..i1-1, j0..j1-1 of the view: the double
 * pyramid of the tile's outer pixel edges, d[k] its corner directions
 * (unit) and n[k] its planes' unit normals, pointing in.  Each pixel's ray
 * (through its centre: rl_view_ray) lies half a pixel inside, far more than
 * the planes' rounding (their normals are cross products of directions a
 * tile apart: good to u / (the tile's angle)).  False when a plane is
 * degenerate. */
bool rl_render_tile_cone(const rl_view *v, int i0, int j0, int i1, int j1, rl_tile_cone *tc)
{
    double x[4] = {(double)i0 / v->w - 0.5, (double)i1 / v->w - 0.5, (double)i1 / v->w - 0.5, (double)i0 / v->w - 0.5};
    double y[4] = {0.5 - (double)j0 / v->h, 0.5 - (double)j0 / v->h, 0.5 - (double)j1 / v->h, 0.5 - (double)j1 / v->h};
    rl_vec3 centre = rl_v3(0, 0, 0);
    for (int k = 0; k < 4; k++) {
        tc->d[k] = rl_v3_norm(rl_v3_add(v->direction, rl_v3_add(rl_v3_scale(v->right, x[k]), rl_v3_scale(v->up, y[k]))));
        centre = rl_v3_add(centre, tc->d[k]);
    }
    for (int k = 0; k < 4; k++) {
        rl_vec3 c = rl_v3_cross(tc->d[k], tc->d[(k + 1) % 4]);
        double l = rl_v3_len(c);
        if (!(l > 0 && l < INFINITY) || !(rl_v3_len(tc->d[k]) > 0.5))
            return false;
        tc->n[k] = rl_v3_scale(c, (rl_v3_dot(c, centre) < 0 ? -1 : 1) / l);
    }
    return true;
}


/* An object's box as the tiles test it: its corners from the eye and the
 * margin delta (box_outside); none when the tracer tests no box for it. */
typedef struct eye_box {
    bool some;
    rl_vec3 c[8];
    double delta;
} eye_box;

static void eye_box_of(const rl_object *o, rl_vec3 eye, eye_box *b)
{
    rl_vec3 lo, hi;
    b->some = rl_trace_skip_box(o, &lo, &hi);
    if (!b->some)
        return;
    double far = 0;
    for (int m = 0; m < 8; m++) {
        b->c[m] = rl_v3_sub(rl_v3(m & 1 ? hi.x : lo.x, m & 2 ? hi.y : lo.y, m & 4 ? hi.z : lo.z), eye);
        far = fmax(far, rl_v3_len(b->c[m]));
    }
    b->delta = 1e-6 * (1 + fabs(lo.x) + fabs(lo.y) + fabs(lo.z) + fabs(hi.x) + fabs(hi.y) + fabs(hi.z) + 8 * far);
    b->some = b->delta < INFINITY;
}

/* Whether every primary ray of the tile has the tracer skip the box lo..hi
 * (rl_trace_skip_box's: a line that misses it, or meets it only before
 * tmin).  True when all 8 corners lie more than delta outside one face of
 * the front nappe, delta = 1e-6 (1 + |lo|_1 + |hi|_1 + 8 D), D the farthest
 * corner from the eye: each ray's line (in the closed front nappe for t >=
 * 0, by half a pixel) meets the box, if at all, at t < -delta / |V|.  Its
 * slab test, good to a few u of each crossing, then finds no span or one
 * ending before 0, which ends more than its margin 1e-9 (|t0| + |t1|) <=
 * 2e-9 (D + |box|) before any tmin >= 0: skipped.  The plane distances'
 * own rounding (~1e-12 D) is far inside delta. */
static bool box_outside(const rl_tile_cone *tc, const eye_box *b)
{
    for (int k = 0; k < 4; k++) {
        int out = 0;
        for (int m = 0; m < 8; m++)
            out += rl_v3_dot(tc->n[k], b->c[m]) < -b->delta;
        if (out == 8)
            return true;
    }
    return false;
}

/* Square tiles of 8 pixels, larger when tiles x objects would pass 2^24. */
static void tile_grid(const rl_render_scene *rs, int per_tile, int *t, int *tx, int *ty)
{
    int w = rs->view.w, h = rs->view.h;
    *t = 8;
    while (*t < w + h && (double)((w + *t - 1) / *t) * ((h + *t - 1) / *t) * per_tile > 0x1p24)
        *t *= 2;
    *tx = (w + *t - 1) / *t;
    *ty = (h + *t - 1) / *t;
}

static void tile_objects(const rl_render_scene *rs, struct rl_render_object_tiles *ot, const eye_box *boxes,
                         size_t k)
{
    int n = rs->s->nobjects;
    unsigned char *keep = ot->keep + k * (size_t)n;
    int i0 = (int)(k % (size_t)ot->tx) * ot->tile, j0 = (int)(k / (size_t)ot->tx) * ot->tile;
    int i1 = i0 + ot->tile < rs->view.w ? i0 + ot->tile : rs->view.w;
    int j1 = j0 + ot->tile < rs->view.h ? j0 + ot->tile : rs->view.h;
    rl_tile_cone tc;
    bool cone = rl_render_tile_cone(&rs->view, i0, j0, i1, j1, &tc);
    for (int o = 0; o < n; o++)
        keep[o] = !(cone && boxes[o].some && box_outside(&tc, &boxes[o]));
}

/* None (every object for every primary ray) for an orthographic view,
 * whose rays do not share an origin, when memory runs out, or when the
 * tracer's object hierarchy answers the scene's queries: it passes by the
 * same objects a tile would leave out (both only skip what the box test
 * would), and the tiles x objects tests cost a third of a 1000-sphere
 * render. */
rl_status rl_render_tiles_prepare(rl_render_scene *rs)
{
    if (rs->view.ortho || rs->s->nobjects == 0 || rs->view.w <= 0 || rs->view.h <= 0 || rl_scene_bvh_on(rs->s, NULL))
        return RL_OK;
    struct rl_render_object_tiles *ot = calloc(1, sizeof *ot);
    if (!ot)
        return RL_OK;
    tile_grid(rs, rs->s->nobjects, &ot->tile, &ot->tx, &ot->ty);
    size_t ntiles = (size_t)ot->tx * (size_t)ot->ty;
    ot->keep = malloc(ntiles * (size_t)rs->s->nobjects);
    eye_box *boxes = malloc((size_t)rs->s->nobjects * sizeof *boxes);
    if (!ot->keep || !boxes) {
        free(ot->keep), free(ot), free(boxes);
        return RL_OK;
    }
    for (int o = 0; o < rs->s->nobjects; o++)
        eye_box_of(&rs->s->objects[o], rs->view.location, &boxes[o]);
    for (size_t k = 0; k < ntiles; k++)
        tile_objects(rs, ot, boxes, k);
    free(boxes);
    rs->object_tiles = ot;
    return RL_OK;
}

void rl_render_tiles_release(rl_render_scene *rs)
{
    if (rs->object_tiles) {
        free(rs->object_tiles->keep);
        free(rs->object_tiles);
    }
    rs->object_tiles = NULL;
}

const unsigned char *rl_render_pixel_objects(const rl_render_scene *rs, int i, int j)
{
    const struct rl_render_object_tiles *ot = rs->object_tiles;
    if (!ot || i < 0 || j < 0 || i >= rs->view.w || j >= rs->view.h)
        return NULL;
    size_t k = (size_t)(j / ot->tile) * (size_t)ot->tx + (size_t)(i / ot->tile);
    return ot->keep + k * (size_t)rs->s->nobjects;
}
