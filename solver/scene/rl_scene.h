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
 *
 * Ownership: the scene owns every array and expression in it.  Names are
 * identifiers [A-Za-z_][A-Za-z0-9_]* (at most RL_NAME_MAX-1 bytes), checked by
 * the parser, so they are safe to print into SDL as they are.
 */
#ifndef RL_SCENE_H
#define RL_SCENE_H

#include <stdbool.h>

#include "rl_expr.h"
#include "rl_status.h"
#include "rl_vec.h"

#define RL_NAME_MAX 64
#define RL_MAX_HALFSPACES 16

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

/* psi(p) >= 0 (SPEC section 1): the AND of an optional box and half-spaces
 * n o p <= d. */
typedef struct rl_bounds {
    bool has_box;
    rl_vec3 lo, hi;
    int nhalf;
    rl_vec3 half_n[RL_MAX_HALFSPACES];
    double half_d[RL_MAX_HALFSPACES];
} rl_bounds;

typedef struct rl_quadric {
    double A[3][3];   /* F11, symmetric */
    rl_vec3 b;        /* F21 */
    double D;         /* so that f = p A p^T + 2 b o p - D */
} rl_quadric;

typedef struct rl_material {
    char name[RL_NAME_MAX];
    rl_vec3 color;     /* diffuse colour, linear */
    double diffuse;    /* 0..1 */
    double reflect;    /* mirror fraction, 0..1 */
    double ior;        /* index of refraction of the body; 0: opaque */
    double transmit;   /* fraction passed through, 0..1 (glass: 1) */
    rl_vec3 emission;
} rl_material;

typedef struct rl_object {
    char name[RL_NAME_MAX];
    int line, col;              /* where it is defined */
    rl_surface_kind kind;
    int material;               /* index into scene->materials, -1: default */
    rl_bounds bounds;

    /* plane / polygon */
    rl_plane_form plane_form;
    rl_vec3 p0, N;              /* normal form, always filled */
    rl_vec3 pv, pw;             /* parametric form's V, W (N = V x W) */
    /* polygon, polyline, points, polyhedron vertices */
    int nverts;
    rl_vec3 *verts;
    /* polyhedron faces: face k has face_len[k] vertex indices at
     * face_idx[face_start[k] ..] */
    int nfaces;
    int *face_start, *face_len, *face_idx;
    bool closed;                /* polyline */

    rl_quadric quad;
    const char *quad_name;      /* "sphere", ..., or NULL for a raw matrix */
    rl_vec3 sphere_c;           /* when quad_name is "sphere" */
    double sphere_r;

    rl_expr *f;                 /* implicit f(x,y,z) or explicit f(x,z) */
    char *f_text;               /* the expression as written, for messages only */
    rl_expr *p[3];              /* parametric components in (u, v) */
    double umin, umax, vmin, vmax, uperiod, vperiod;

    /* per-object solver settings; 0 / NULL: scene default */
    const char *method;
    double dt, eps;
    int nu, nv;
    double accuracy;            /* POV-Ray accuracy for its numeric objects */
} rl_object;

typedef struct rl_light {
    char name[RL_NAME_MAX];
    bool far;                   /* far: a direction the light travels along */
    rl_vec3 pos;                /* near: position; far: direction of travel */
    rl_vec3 color;
} rl_light;

typedef struct rl_camera {
    bool present;
    bool far;                   /* far observer: orthographic along dir */
    rl_vec3 pos;                /* near: eye; far: a point on the view axis (look_at - dir) */
    rl_vec3 look_at, up;
    double fov_deg;             /* near: horizontal angle */
    double width;               /* far: width of the view in scene units */
    int image_w, image_h;
} rl_camera;

typedef struct rl_ray_def {
    char name[RL_NAME_MAX];     /* empty for anonymous probe rays */
    rl_vec3 q, v;
    int line;
} rl_ray_def;

/* A solver option set, as on the command line (--method, --dt, --eps,
 * --starts).  Zero / NULL fields mean "default". */
typedef struct rl_solve_opts {
    const char *method;
    double dt, eps;
    int nu, nv;
    int stop;                   /* march/bisect stopping tests, RL_STOP_* of rl_root.h; 0: both */
    double n1, n2;              /* media for refraction; 0: from materials */
} rl_solve_opts;

/* expect RAY.QUANTITY[INDEX] [with OPTS] = VALUES tol TOL [xfail "why"] */
typedef struct rl_expect {
    int line, col;
    char ray[RL_NAME_MAX];
    char quantity[32];
    int index;                  /* 1-based, 0: none */
    char object[RL_NAME_MAX];   /* `on OBJECT`: restrict to one object */
    rl_solve_opts opts;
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
} rl_scene;

rl_status rl_scene_load(const char *path, rl_scene **out, rl_diag *diag);
rl_status rl_scene_parse(const char *text, const char *name, rl_scene **out, rl_diag *diag);
void rl_scene_free(rl_scene *s);
int rl_scene_find_object(const rl_scene *s, const char *name);
int rl_scene_find_material(const rl_scene *s, const char *name);
int rl_scene_find_light(const rl_scene *s, const char *name);
int rl_scene_find_ray(const rl_scene *s, const char *name);

#endif
