/* rl_scene.h: the parsed scene model, shared by the solver, povgen and compare.
 *
 * One scene file drives everything (docs/scene-format.md is the grammar).
 * The parser fills an rl_scene; nothing downstream reads the text again, so
 * POV-Ray SDL is always written from these fields, never from user text.
 *
 *   rl_scene_load(path, &scene, diag)   parse a file; on error diag has
 *                                       file:line:col and RL_ESYNTAX/RL_EINVAL/RL_EIO
 *   rl_scene_parse(text, name, &scene, diag)   the same from a string
 *   rl_scene_free(scene)                NULL is fine
 *   rl_scene_find_object(s, name)       index or -1 (also _material, _light, _ray)
 *   rl_object_changed(o)                after editing an object's kind, geometry
 *                                       or bounds once it has been queried: drops
 *                                       what the solver derived from them (accel,
 *                                       trace_box), to be derived again
 *   rl_scene_changed(s)                 after editing objects of s once it has
 *                                       been queried: rl_object_changed for each
 *                                       and drops the tracer's object hierarchy
 *                                       (trace_bvh), which spans them all
 *   rl_quantity_name(q), rl_quantity_find(name, len)   expect quantities
 *   rl_scene_ior(s, k)                  the one refractive-index rule
 *
 * Ownership: the scene owns every array and expression in it.  Names are
 * identifiers [A-Za-z_][A-Za-z0-9_]* (at most RL_NAME_MAX-1 bytes), checked by
 * the parser, so they are safe to print into SDL as they are.
 */
#ifndef RL_SCENE_H
#define RL_SCENE_H

#include <stdbool.h>
#include <stddef.h>

#include "rl_camera.h"
#include "rl_expr.h"
#include "rl_geom.h"
#include "rl_method.h"
#include "rl_quadric.h"
#include "rl_status.h"
#include "rl_vec.h"

#define RL_NAME_MAX 64

/* Resource caps, refused by the parser with a message (docs/scene-format.md):
 * rays per scene (named and probes together: each is a POV-Ray trace() and
 * a solver query in validate), and multi-start counts (each start is one
 * Newton run per ray and object). */
#define RL_MAX_RAYS 100000
#define RL_MAX_STARTS_1D 10000
#define RL_MAX_STARTS 1000000

/* The kinds; what each one is (hits, bounds, residual, parameters) is its
 * entry in the surface table (rl_surface.h), one file per kind. */
typedef enum rl_surface_kind {
    RL_SURF_PLANE,      /* plane {p0, N} (from any of its three forms) */
    RL_SURF_POLYGON,    /* plane bounded by a polygon */
    RL_SURF_QUADRIC,    /* p F11 p^T + 2 F21 o p - D = 0 */
    RL_SURF_IMPLICIT,   /* f(x,y,z) = 0 */
    RL_SURF_EXPLICIT,   /* y = f(x,z), as y - f(x,z) = 0 */
    RL_SURF_PARAMETRIC, /* p(u,v) over a domain */
    RL_SURF_POLYHEDRON, /* vertices and faces: a closed set of polygons */
    RL_SURF_POLYLINE,   /* vertices joined by edges: casts effects, no surface */
    RL_SURF_POINTS,     /* isolated points: cast effects, no surface */
    RL_SURF_KIND_COUNT
} rl_surface_kind;

typedef enum rl_plane_form { RL_PLANE_NORMAL, RL_PLANE_PARAMETRIC, RL_PLANE_INTERCEPT } rl_plane_form;

/* The named quadric forms; RL_QUAD_RAW is a matrix or coefficients. */
typedef enum rl_quadric_form {
    RL_QUAD_RAW, RL_QUAD_SPHERE, RL_QUAD_ELLIPSOID, RL_QUAD_CYLINDER, RL_QUAD_CONE, RL_QUAD_PARABOLOID,
    RL_QUAD_HYPERBOLOID
} rl_quadric_form;

/* Per-kind geometry.  Exactly one member of rl_object's union is live,
 * chosen by its kind (the comment at each member says which). */
typedef struct rl_plane_geom {
    rl_plane_form form;
    rl_vec3 p0, N;              /* normal form, always filled */
    rl_vec3 V, W;               /* parametric form (N = V x W) */
    int nverts;                 /* polygon outline (RL_SURF_POLYGON), else 0 */
    rl_vec3 *verts;
} rl_plane_geom;

typedef struct rl_quadric_geom {
    rl_quadric Q;
    rl_quadric_form form;       /* as written; a rotated sphere is RAW */
    rl_vec3 center;             /* RL_QUAD_SPHERE: centre and radius */
    double radius;
} rl_quadric_geom;

typedef struct rl_func_geom {
    rl_expr *f;                 /* implicit f(x,y,z) or explicit f(x,z) */
} rl_func_geom;

typedef struct rl_param_geom {
    rl_expr *p[3];              /* components in (u, v) */
    double umin, umax, vmin, vmax, uperiod, vperiod;   /* period 0: none */
} rl_param_geom;

typedef struct rl_mesh_geom {
    int nverts;
    rl_vec3 *verts;
    /* polyhedron faces: face k has face_len[k] vertex indices at
     * face_idx[face_start[k] ..] */
    int nfaces;
    int *face_start, *face_len, *face_idx;
    bool closed;                /* polyline */
} rl_mesh_geom;

/* Stopping tests of march and bisect (rl_root.h's RL_STOP_* bits). */
typedef enum rl_stop {
    RL_STOP_DEFAULT = 0,        /* both */
    RL_STOP_ON_DELTA = 1,
    RL_STOP_ON_RESIDUAL = 2,
    RL_STOP_ON_BOTH = 3
} rl_stop;

/* Solver settings, as a scene's `solver { }`, an object, an expect's
 * `with` list or the command line give them.  Zero / NULL: not set (the
 * next level decides; rl_trace_resolve_opts says in which order). */
typedef struct rl_solve_opts {
    const rl_method *method;
    double dt, eps;
    int nu, nv;                 /* multi-start grid */
    rl_stop stop;
    int accel;                  /* `accel on|off`: 1, -1; 0 unset (on: see solver/accel/accel.c) */
} rl_solve_opts;

/* Refractive indices of an expect's `with n1 N n2 N`: 0 means from the
 * materials (rl_scene_ior). */
typedef struct rl_media {
    double n1, n2;
} rl_media;

/* Settings that only the POV-Ray passes read. */
typedef struct rl_pov_hints {
    double accuracy;            /* POV-Ray's accuracy for a numeric object; 0: derived */
} rl_pov_hints;

typedef struct rl_object {
    char name[RL_NAME_MAX];
    int line, col;              /* where it is defined */
    rl_surface_kind kind;
    int material;               /* index into scene->materials, -1: default */
    rl_bounds bounds;
    rl_solve_opts solve;        /* per-object settings; unset: scene default */
    rl_pov_hints pov;
    void *accel;                /* solver/accel's structure, built at the first query; freed with the object */
    /* The tracer's box test (solver/trace/trace_box.c), derived from kind,
     * geometry and bounds at the first query; state 0: not yet */
    struct { int state; rl_vec3 lo, hi; } trace_box;
    union {
        rl_plane_geom plane;        /* RL_SURF_PLANE, RL_SURF_POLYGON */
        rl_quadric_geom quadric;    /* RL_SURF_QUADRIC */
        rl_func_geom func;          /* RL_SURF_IMPLICIT, RL_SURF_EXPLICIT */
        rl_param_geom param;        /* RL_SURF_PARAMETRIC */
        rl_mesh_geom mesh;          /* RL_SURF_POLYHEDRON, RL_SURF_POLYLINE, RL_SURF_POINTS */
    };
} rl_object;

typedef struct rl_material {
    char name[RL_NAME_MAX];
    rl_vec3 color;     /* diffuse colour, linear */
    double diffuse;    /* 0..1 */
    double reflect;    /* mirror fraction, 0..1 */
    double ior;        /* index of refraction of the body; 0: opaque */
    double transmit;   /* fraction passed through, 0..1 (glass: 1) */
    rl_vec3 emission;
} rl_material;

typedef struct rl_light {
    char name[RL_NAME_MAX];
    bool far;                   /* far: a direction the light travels along */
    rl_vec3 pos;                /* near: position; far: direction of travel */
    rl_vec3 color;
} rl_light;

typedef struct rl_ray_def {
    char name[RL_NAME_MAX];     /* empty for anonymous probe rays */
    rl_vec3 q, v;
    int line;
} rl_ray_def;

/* What an expect may ask of a ray (docs/scene-format.md lists them); the
 * names are rl_quantity_name's, resolved when the scene is read. */
typedef enum rl_quantity {
    RL_Q_A, RL_Q_B, RL_Q_C, RL_Q_D, RL_Q_T1, RL_Q_T2,          /* the quadric's line */
    RL_Q_ROOT, RL_Q_ROOT_U, RL_Q_ROOT_V, RL_Q_NROOTS,           /* roots, bounds not applied */
    RL_Q_NHITS, RL_Q_MISS,
    RL_Q_T, RL_Q_HIT, RL_Q_NORMAL, RL_Q_UNIT_NORMAL, RL_Q_NLEN, /* at the (k-th) valid hit */
    RL_Q_VDOTN, RL_Q_VCROSSN, RL_Q_DISC, RL_Q_REFLECT, RL_Q_REFRACT, RL_Q_TIR,
    RL_Q_U, RL_Q_V, RL_Q_RESIDUAL,
    RL_Q_STEPS, RL_Q_DIVISIONS, RL_Q_EVALS, RL_Q_ITERS, RL_Q_STARTS, RL_Q_REJECTED,  /* counts */
    RL_Q_COUNT
} rl_quantity;

/* expect RAY.QUANTITY[INDEX] [with OPTS] = VALUES tol TOL [xfail "why"] */
typedef struct rl_expect {
    int line, col;
    char ray[RL_NAME_MAX];
    rl_quantity quantity;
    int index;                  /* 1-based, 0: none */
    char object[RL_NAME_MAX];   /* `on OBJECT`: restrict to one object */
    rl_solve_opts opts;
    rl_media media;
    int nvalues;
    double values[3];
    double tol;
    bool rel;                   /* tol is relative */
    char *xfail;                /* reason, or NULL */
} rl_expect;

/* effect NAME { key value ... }: queries of SPEC section 5 (shadow, mirror,
 * refraction of points and segments).  The parser checks the references;
 * the effects module (solver/effects) interprets them. */
typedef enum rl_effect_kind { RL_EFFECT_SHADOW, RL_EFFECT_MIRROR, RL_EFFECT_REFRACTION } rl_effect_kind;

/* The picture plane the effect is projected onto: the camera's image plane
 * (through look_at, axes right and up), or a coordinate plane through the
 * origin (xy: u = x, v = y; yz: u = y, v = z; zx: u = z, v = x). */
typedef enum rl_picture_kind { RL_PICTURE_VIEW, RL_PICTURE_XY, RL_PICTURE_YZ, RL_PICTURE_ZX } rl_picture_kind;

#define RL_EFFECT_MAX_GAMMA 16
#define RL_EFFECT_MAX_STARTS 64

typedef struct rl_effect {
    char name[RL_NAME_MAX];
    int line, col;
    rl_effect_kind kind;
    int object;                 /* caster */
    int surface;                /* receiver / mirror / refracting body */
    int light;                  /* shadow: light index */
    bool has_observer;          /* false: the scene camera is the observer */
    bool observer_far;
    rl_vec3 observer;           /* near: S; far: the book's S (towards the observer) */
    int ngamma;                 /* 0: the series {1} */
    double gamma[RL_EFFECT_MAX_GAMMA];   /* scale a near light (shadow) or a near observer */
    rl_picture_kind picture;
    int per_edge;               /* points per edge, ends included; 0: the vertices only */
    /* curved receivers: explicit starts u x v (the book's lists); 0: the rule */
    int nstarts_u, nstarts_v;
    double starts_u[RL_EFFECT_MAX_STARTS], starts_v[RL_EFFECT_MAX_STARTS];
} rl_effect;

const char *rl_effect_kind_name(rl_effect_kind k);   /* "shadow", "mirror", "refraction" */

typedef struct rl_scene {
    char *file;                 /* as given to the loader */
    rl_object *objects;   int nobjects;
    rl_material *materials; int nmaterials;
    rl_light *lights;     int nlights;
    rl_camera camera;
    rl_ray_def *rays;     int nrays;       /* named rays and probe rays, in file order */
    rl_expect *expects;   int nexpects;
    rl_effect *effects;   int neffects;
    struct { char name[RL_NAME_MAX]; double value; } *consts; int nconsts;
    rl_solve_opts defaults;     /* `solver { ... }` */
    rl_media media;             /* `solver { n1 N n2 N }` */
    /* `render { depth N threshold X absorb K }`: how a branch of backward
     * tracing ends, for raylab render and POV-Ray's beauty pass alike;
     * depth 0, threshold or absorb negative: not set (the defaults) */
    struct {
        int depth;
        double threshold, absorb;
    } render;
    /* The tracer's object hierarchy (solver/trace/trace_bvh.c), derived
     * from the objects' boxes at the first query; state 0: not yet */
    struct { int state; void *tree; } trace_bvh;
} rl_scene;

rl_status rl_scene_load(const char *path, rl_scene **out, rl_diag *diag);
rl_status rl_scene_parse(const char *text, const char *name, rl_scene **out, rl_diag *diag);
void rl_scene_free(rl_scene *s);
int rl_scene_find_object(const rl_scene *s, const char *name);
int rl_scene_find_material(const rl_scene *s, const char *name);
int rl_scene_find_light(const rl_scene *s, const char *name);
int rl_scene_find_ray(const rl_scene *s, const char *name);
void rl_object_changed(rl_object *o);
void rl_scene_changed(rl_scene *s);

/* The quantity's name in expects, and back (-1: no such quantity). */
const char *rl_quantity_name(rl_quantity q);
int rl_quantity_find(const char *name, size_t len);

/* The one refractive-index rule.  rl_scene_ior: the ior of object k's
 * body, its material's; 0 when the body is opaque (no material, or ior 0).
 * rl_scene_media_at: the indices n1 (the ray's side) and n2 (the far side)
 * for a ray along V meeting object k where its raw normal is N (outward, as
 * grad f is): entering (V o N < 0) from air into the body, else leaving it;
 * `media`, when both its indices are set (> 0), overrides.  False (n1, n2
 * untouched) when the body is opaque: no refraction.  The relative index of
 * (1.142) is n1 / n2. */
double rl_scene_ior(const rl_scene *s, int k);
bool rl_scene_media_at(const rl_scene *s, int k, rl_vec3 V, rl_vec3 N, const rl_media *media, double *n1,
                       double *n2);
/* Material tests shared by every consumer: object k reflects (reflect > 0),
 * is glass (ior > 0 and transmit > 0). */
bool rl_scene_reflects(const rl_scene *s, int k);
bool rl_scene_glass(const rl_scene *s, int k);
/* The first effect of that kind, or NULL. */
const rl_effect *rl_scene_find_effect(const rl_scene *s, rl_effect_kind kind);

/* The stop word of `stop delta|residual|both`, and back (-1: none). */
int rl_stop_find(const char *word, size_t len);

#endif
