/* render_impl.h: private to solver/render/. */
#ifndef RL_RENDER_IMPL_H
#define RL_RENDER_IMPL_H

#include "rl_render.h"

/* How a surface looks, resolved from its material (rl_render.h's model). */
typedef struct rl_look {
    rl_vec3 C, E;
    double D, R, T, ior, A, opacity;
    bool body;           /* refracts: ior > 0 and T > 0 */
} rl_look;

/* The one place that reads an object's fields (rl_object is being
 * reorganised): its material's look. */
rl_look rl_render_look(const rl_scene *s, int k);

/* Some object is a body (rl_look.body): the only surfaces a shadow ray
 * goes through. */
bool rl_render_transmits(const rl_scene *s);

/* Tiles of pixels (render_tiles.c).  rl_render_tile_cone: the pyramid of
 * the lines through pixels i0..i1-1, j0..j1-1 (corner directions d, unit,
 * and the planes' inward unit normals n); false when degenerate.
 * rl_render_pixel_objects: which objects the primary ray of pixel (i, j)
 * may meet (set[k] != 0), for rl_scene_first_hit_in; NULL: all.  The rest
 * is the cache rl_render_prepare makes and rl_render_release frees. */
typedef struct rl_tile_cone {
    rl_vec3 d[4], n[4];
} rl_tile_cone;
bool rl_render_tile_cone(const rl_view *v, int i0, int j0, int i1, int j1, rl_tile_cone *tc);
const unsigned char *rl_render_pixel_objects(const rl_render_scene *rs, int i, int j);
rl_status rl_render_tiles_prepare(rl_render_scene *rs);
void rl_render_tiles_release(rl_render_scene *rs);

/* Marks (render_marks.c).  rl_render_mark_hit: the nearest mark hit beyond
 * tmin along r (unit direction), over the marks idx[0..n-1] (ascending) or
 * all of them (idx NULL).  rl_render_pixel_marks: the marks the primary ray
 * of pixel (i, j) can meet, their count in *n; NULL: test them all.  The
 * rest is the cache rl_render_prepare makes and rl_render_release frees. */
bool rl_render_mark_hit(const rl_render_scene *rs, rl_ray r, double tmin, const int *idx, int n, double *t);
const int *rl_render_pixel_marks(const rl_render_scene *rs, int i, int j, int *n);
rl_status rl_render_marks_prepare(rl_render_scene *rs);
void rl_render_marks_release(rl_render_scene *rs);

/* Direction to light l from p (unit) and the distance a shadow ray runs. */
void rl_render_light_ray(const rl_render_light *l, rl_vec3 p, rl_vec3 *L, double *dist);

/* First scene hit beyond tmin (r unit), over the objects with set[k]
 * (set NULL: all). */
bool rl_render_first_hit(const rl_scene *s, rl_ray r, double tmin, rl_hit *h);
bool rl_render_first_hit_in(const rl_scene *s, rl_ray r, double tmin, const unsigned char *set, rl_hit *h);

/* POV-Ray's greyscale weights (colour.h) and the largest component. */
static inline double rl_render_grey(rl_vec3 c) { return 0.297 * c.x + 0.589 * c.y + 0.114 * c.z; }
static inline double rl_render_max3(rl_vec3 c) { return fmax(c.x, fmax(c.y, c.z)); }
static inline rl_vec3 rl_render_mul(rl_vec3 a, rl_vec3 b) { return rl_v3(a.x * b.x, a.y * b.y, a.z * b.z); }

#endif
