/* rl_render.h: backward ray tracing of a whole picture (SPEC section 4),
 * shaded exactly as povgen's beauty pass asks POV-Ray 3.7 to shade, so that
 * the two images agree to the quantum wherever the geometry agrees.
 *
 *   rl_render_prepare(s, view, lo, hi, &rs)   lights (a default one beside
 *       the camera when the scene has none), the scene's rays as thin flat
 *       marks (and what their test needs of each, once), the extent, the
 *       objects each tile of pixels can see;
 *       release with rl_render_release (NULL-safe fields)
 *   rl_render_opts_default(&o)                depth 10, threshold 1/255
 *   rl_render_opts_scene(scene, &o)           those, then the scene's render { }
 *   rl_render_pixel(rs, i, j, o, tree, &sig)  colour of pixel (i, j) through
 *       exactly the camera's ray (rl_view_ray); tree (may be NULL) receives
 *       every ray of the pixel's tree; sig (may be NULL) a hash of the tree's
 *       shape (objects met, lit or shadowed, bodies crossed) for edge bands
 *   rl_render_image(rs, o, rgb, sig)          every pixel, OpenMP over tiles;
 *       the result does not depend on the thread count (each pixel is
 *       computed alone, in the same order of operations)
 *   rl_render_forward(rs, fo, rgb, &stats)    forward tracing from the lights
 *       (render_forward.c): a light map seen from the camera
 *   rl_render_sky(dir)                        the checkered sky
 *   rl_render_end_name(e), rl_render_kind_name(k)
 *
 * The shading model (the one the beauty pass writes; POV-Ray's
 * ComputeLightedTexture reduced to one layer, no highlights, no Fresnel):
 *   material colour C, diffuse D, reflect R, transmit T, ior, emission E;
 *   a body (ior > 0 and T > 0) has opacity 1 - T, anything else opacity 1;
 *   ambient A = RL_RENDER_AMBIENT, 0 for mirrors (R >= 1) and bodies.
 *   local = opacity C (A + E) + sum over unshadowed lights of
 *           opacity D (n^ o l^) C light_colour     (n^ facing the ray)
 *   colour = local + R reflected + C T refracted  (refracted only in a body;
 *           on total internal reflection the refracted term is the reflected
 *           ray's colour, unfiltered, and the R term is dropped)
 * Energy: a ray carries POV-Ray's weight (1 for primary rays; times R for a
 * reflection, times max(C T) for a refraction or its TIR) and is not traced
 * (black) when the weight is below o->threshold or the path already holds
 * o->depth rays: POV-Ray's adc_bailout and max_trace_level.  What comes
 * back through the surface of a body the ray is inside falls by
 * exp(-o->absorb d), d the way from the ray's start (POV-Ray's fade; an
 * opaque object inside a body is not faded where it is seen).
 * Shadow rays are hard: a light is hidden by the first opaque surface hit
 * between SHADOW_TOLERANCE (1e-3) and the light; a body on the way lets it
 * through filtered by C T at each crossing, unbent (rl_render_shadow; in a
 * scene without bodies any hit on the way hides it: rl_scene_any_hit).
 * Marks (the scene's rays) are flat colour and cast no shadow.
 */
#ifndef RL_RENDER_H
#define RL_RENDER_H

#include <stdbool.h>
#include <stdint.h>

#include "rl_camera.h"
#include "rl_scene.h"
#include "rl_status.h"
#include "rl_trace.h"
#include "rl_vec.h"

#define RL_RENDER_AMBIENT 0.08
#define RL_RENDER_DEPTH 10                 /* POV-Ray's max_trace_level */
#define RL_RENDER_THRESHOLD (1.0 / 255.0)  /* POV-Ray's default adc_bailout */
#define RL_RENDER_SHADOW_TOL 1.0e-3        /* POV-Ray's SHADOW_TOLERANCE */
#define RL_RENDER_MIN_DEPTH 1.0e-4         /* POV-Ray's MIN_ISECT_DEPTH */
/* The sky: POV-Ray's checker of these two colours, scale RL_RENDER_SKY_SCALE,
 * evaluated at the unit ray direction. */
#define RL_RENDER_SKY_A 0.72, 0.77, 0.86
#define RL_RENDER_SKY_B 0.95, 0.96, 0.98
#define RL_RENDER_SKY_SCALE 0.125
/* The scene's rays: capped cylinders of this colour, flat. */
#define RL_RENDER_MARK_COLOR 1.0, 0.8, 0.1

typedef struct rl_render_light {
    bool far;          /* parallel light travelling along dir */
    rl_vec3 pos;       /* near: position; far: POV-Ray's location */
    rl_vec3 dir;       /* far: unit direction of travel */
    rl_vec3 color;
} rl_render_light;

typedef struct rl_render_mark {
    rl_vec3 a, b;      /* axis ends */
    double r;
} rl_render_mark;

/* What the mark test needs, and which objects each tile of pixels can
 * see, derived once by rl_render_prepare (render_marks.c, render_tiles.c). */
struct rl_render_mark_cache;
struct rl_render_object_tiles;

typedef struct rl_render_scene {
    const rl_scene *s;
    rl_view view;
    rl_render_light *lights;
    int nlights;
    rl_render_mark *marks;
    int nmarks;
    struct rl_render_mark_cache *mark_cache;     /* private to solver/render/ */
    struct rl_render_object_tiles *object_tiles; /* private to solver/render/ */
    rl_vec3 lo, hi;    /* extent of the scene's finite parts */
    double radius;     /* half its diagonal */
    bool transmits;    /* some object is a body: shadow rays pass through it */
} rl_render_scene;

typedef struct rl_render_opts {
    int depth;         /* most rays along one path (>= 1) */
    double threshold;  /* weight below which a ray is not traced */
    double absorb;     /* per unit distance inside a body (>= 0) */
    int threads;       /* 0: OpenMP's default */
    /* called now and then from one thread with the rows finished so far */
    void (*progress)(void *ctx, int rows_done, int rows);
    void *progress_ctx;
} rl_render_opts;

typedef enum rl_render_kind {
    RL_RAY_PRIMARY, RL_RAY_REFLECTED, RL_RAY_REFRACTED, RL_RAY_SHADOW
} rl_render_kind;

/* Why a branch ended (SPEC section 4's five criteria, and the kinds of
 * leaves a picture has). */
typedef enum rl_render_end {
    RL_END_BRANCHED,   /* it hit and spawned children */
    RL_END_LEFT,       /* (1) left the scene: sky colour */
    RL_END_ABSORBED,   /* (2) met an opaque absorbing body (no child rays) */
    RL_END_LIGHT,      /* (3) shadow ray reached the light */
    RL_END_ENERGY,     /* (4) weight below the threshold: not traced */
    RL_END_DEPTH,      /* (5) too many splits: not traced */
    RL_END_BLOCKED,    /* shadow ray met a surface first */
    RL_END_MARK,       /* met one of the scene's rays (flat colour) */
} rl_render_end;

typedef struct rl_render_node {
    int parent;        /* index of the parent node, -1 for the primary ray */
    int depth;         /* rays above it on its path */
    rl_render_kind kind;
    int obj;           /* object hit, -1 none */
    rl_vec3 q, p;      /* start and hit (or end) point */
    double t;          /* distance to p (unit direction) */
    rl_vec3 energy;    /* factor its colour is multiplied by in the pixel */
    double weight;     /* POV-Ray's weight, compared with the threshold */
    rl_render_end end;
} rl_render_node;

typedef struct rl_render_tree {
    rl_render_node *nodes;
    int n, cap;        /* nodes are appended while there is room */
} rl_render_tree;

rl_status rl_render_prepare(const rl_scene *s, const rl_view *v, rl_vec3 lo, rl_vec3 hi, rl_render_scene *rs);
void rl_render_release(rl_render_scene *rs);
void rl_render_opts_default(rl_render_opts *o);
/* The defaults, then the scene's `render { depth threshold absorb }`. */
void rl_render_opts_scene(const rl_scene *s, rl_render_opts *o);

/* The light povgen's beauty pass adds to a scene without one. */
rl_render_light rl_render_default_light(const rl_view *v, double radius);
/* The scene's rays as marks: from the start to the first hit (or on for the
 * scene's size), skipping rays seen end on.  Returns the count (<= max). */
int rl_render_ray_marks(const rl_scene *s, const rl_view *v, double radius, rl_vec3 lo, rl_render_mark *out,
                        int max);

/* cell (may be NULL): an id of the checker cell */
rl_vec3 rl_render_sky(rl_vec3 dir, int *cell);
rl_vec3 rl_render_pixel(const rl_render_scene *rs, int i, int j, const rl_render_opts *o, rl_render_tree *tree,
                        uint64_t *sig);
/* rgb: w*h*3 floats, row 0 at the top, linear; sig: w*h hashes or NULL. */
rl_status rl_render_image(const rl_render_scene *rs, const rl_render_opts *o, float *rgb, uint64_t *sig);

/* The light reaching q from direction L at distance dist: false when an
 * opaque surface hides it; else *filter is the product of C T over the
 * bodies crossed (*crossings of them), faded by exp(-absorb d) over each
 * stretch d inside a body. */
bool rl_render_shadow(const rl_scene *s, rl_vec3 q, rl_vec3 L, double dist, double absorb, rl_vec3 *filter,
                      int *crossings);

const char *rl_render_end_name(rl_render_end e);
const char *rl_render_kind_name(rl_render_kind k);

/* Forward tracing (SPEC section 4): rays from every light in all
 * directions, stratified over the sphere, followed through mirrors and
 * bodies; each ray that reaches a diffuse surface deposits its energy
 * there, and the deposit is splatted into the camera pixel it projects to
 * when the camera sees that point (its primary ray hits it). */
typedef struct rl_forward_opts {
    long rays;         /* per light */
    uint64_t seed;
    int depth;
    double threshold;
    int threads;
} rl_forward_opts;

typedef struct rl_forward_stats {
    long emitted;
    long deposited;    /* rays that deposited on a diffuse surface */
    long seen;         /* ... where the camera sees the deposit */
    long direct;       /* rays that would enter the observer's eye directly */
} rl_forward_stats;

/* rgb: w*h*3, linear energy per pixel, scaled so that a surface facing a
 * unit light at unit distance would read its Lambert value. */
rl_status rl_render_forward(const rl_render_scene *rs, const rl_forward_opts *fo, float *rgb, rl_forward_stats *st);

#endif
