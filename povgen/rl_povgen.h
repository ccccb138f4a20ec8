/* rl_povgen.h: POV-Ray 3.7 SDL equivalent to a parsed scene, in the same
 * world coordinates, one .pov per pass (docs/povgen.md).
 *
 *   rl_povgen_write(out, scene, opts, diag)   write the SDL of opts->pass
 *   rl_povgen_pass_name(pass) / rl_povgen_pass_parse(name)
 *   rl_povgen_view(scene, w, h, &view)        the camera povgen writes (and
 *                                             the solver must use): the
 *                                             scene's observer or, without
 *                                             one, a default from the extent
 *   rl_povgen_extent(scene, &lo, &hi)         box of the scene's finite parts
 *   rl_povgen_accuracy(scene, k, picture)     the accuracy written for object k
 *   rl_povgen_max_gradient(obj, lo, hi, &g)   the max_gradient written for an
 *                                             implicit, explicit or parametric
 *                                             object over its container
 *   position pass:  rl_povgen_position_box, rl_povgen_position_decode
 *   object pass:    rl_povgen_object_color, rl_povgen_object_decode
 *   rl_povgen_read_rays(path, &rays, &n, diag)   `raylab rays` input format
 *   rl_povgen_write_ray_list(out, rays, n)    the probe's POV-readable list
 *
 * Safety: every byte of SDL comes from the parsed model: numbers as %.17g
 * (a non-finite number is an error, never written), names only in comments
 * (objects are RL_obj_K), expressions through rl_expr_print_pov and then
 * checked against the character set of a POV-Ray function, file names
 * checked against [A-Za-z0-9._/+-].  Text that fails a check is rejected
 * with RL_EINVAL and the object's file:line:col in diag.
 */
#ifndef RL_POVGEN_H
#define RL_POVGEN_H

#include <stdbool.h>
#include <stdio.h>

#include "rl_camera.h"
#include "rl_scene.h"
#include "rl_status.h"
#include "rl_vec.h"

typedef enum rl_pov_pass {
    RL_PASS_BEAUTY,      /* documentation picture: lights, materials, the
                            scene's rays to their first hit; numeric
                            surfaces at accuracy >= 1e-3 */
    RL_PASS_POSITION,    /* world x,y,z of the first hit as linear colour */
    RL_PASS_OBJECT,      /* flat colour per object: rl_povgen_object_color */
    RL_PASS_SHADOW,      /* receivers white, one light, casters no_image */
    RL_PASS_MIRROR,      /* mirror only; the object no_image, its image white */
    RL_PASS_REFRACTION,  /* only what is seen through the refracting body */
    RL_PASS_PROBE,       /* trace() every ray of a list, write the hits */
    RL_PASS_COUNT
} rl_pov_pass;

typedef struct rl_povgen_opts {
    rl_pov_pass pass;
    int w, h;               /* image size the camera is set for; 0: the
                               scene camera's, else 320 x 240 */
    const char *effect;     /* shadow/mirror/refraction: effect name; NULL:
                               the scene's first effect of that kind, else
                               every object of the right material */
    const char *rays_name;  /* probe: ray list as the SDL opens it */
    const char *hits_name;  /* probe: output as the SDL writes it */
} rl_povgen_opts;

rl_status rl_povgen_write(FILE *out, const rl_scene *s, const rl_povgen_opts *opts, rl_diag *diag);

/* What a pass renders, decided once for povgen (which writes it) and
 * compare (which predicts it): each object's role, the effect and light,
 * the image size and the view.  Shared decisions are not shared numbers:
 * tests/test_povgen.c reads the SDL back to check the plan was written. */
typedef enum rl_pass_role {
    RL_ROLE_ABSENT,     /* not in the pass */
    RL_ROLE_SURFACE,    /* seen by every ray (shadow pass: a receiver) */
    RL_ROLE_CASTER,     /* shadow: casts shadows, unseen (no_image) */
    RL_ROLE_MIRROR,     /* mirror: reflects only */
    RL_ROLE_IMAGE,      /* mirror: seen only in the mirror, white */
    RL_ROLE_BODY,       /* refraction: the clear refracting body */
    RL_ROLE_OBJECT      /* refraction: white, seen through the body */
} rl_pass_role;

typedef struct rl_pass_plan {
    rl_pov_pass pass;
    const rl_effect *effect;    /* the effect the pass shows; NULL: by materials */
    int light;                  /* shadow: the light's index (0 if none chosen) */
    int nobjects;
    unsigned char *role;        /* rl_pass_role of each object */
    int w, h;                   /* image size */
    rl_view view;
} rl_pass_plan;

/* The plan of opts->pass (opts->effect picks an effect by name).  Errors:
 * RL_EINVAL with a message in diag (no such effect, wrong kind, a bad
 * camera), RL_ENOMEM.  rl_povgen_plan_free releases it (NULL is fine). */
rl_status rl_povgen_plan(const rl_scene *s, const rl_povgen_opts *opts, rl_pass_plan *plan, rl_diag *diag);
void rl_povgen_plan_free(rl_pass_plan *plan);
/* The objects camera rays may meet (visible), secondary rays may meet
 * (scene), and that make a mirror / refraction pixel white (target). */
bool rl_pass_visible(const rl_pass_plan *p, int k);
bool rl_pass_scene(const rl_pass_plan *p, int k);
bool rl_pass_target(const rl_pass_plan *p, int k);

const char *rl_povgen_pass_name(rl_pov_pass p);
/* -1 when unknown */
int rl_povgen_pass_parse(const char *name);

/* Image size povgen uses for opts->w, h (see rl_povgen_opts). */
void rl_povgen_image_size(const rl_scene *s, int w, int h, int *ow, int *oh);
rl_status rl_povgen_view(const rl_scene *s, int w, int h, rl_view *v);

/* Box of every finite part: bounds boxes, polygon/polyhedron/polyline/point
 * vertices, ellipsoids, enclosures of parametric patches, probe ray origins.
 * Returns false (lo, hi set to the unit cube) when nothing is finite. */
bool rl_povgen_extent(const rl_scene *s, rl_vec3 *lo, rl_vec3 *hi);

/* Rigorous upper bound (interval arithmetic over sub-boxes) of
 *   implicit:   |grad f| over the box lo..hi
 *   explicit:   |(-f_x, 1, -f_z)| over x, z of the box
 *   parametric: max over components and parameters of |dp_i/du|, |dp_i/dv|
 *               over the domain (lo, hi ignored): POV-Ray's parametric
 *               bounds each component along each parameter by it.
 * RL_EINVAL when the enclosure is not finite. */
rl_status rl_povgen_max_gradient(const rl_object *o, rl_vec3 lo, rl_vec3 hi, double *g);

/* The accuracy povgen writes for object k: 0 for closed forms; the
 * object's `accuracy`, else its (or the scene's) eps capped at 1e-3
 * (parametric: at least 1e-6, POV-Ray's stack limit); a picture (the
 * beauty pass) at least 1e-3.  Compare derives POV-Ray's error from it. */
double rl_povgen_accuracy(const rl_scene *s, int k, bool picture);

/* Position pass: colour channel c = (p_c - lo_c)/(hi_c - lo_c), clamped to
 * [0, 1], 16-bit linear.  The box is the extent widened by 5 % of its
 * largest side on every side. */
void rl_povgen_position_box(const rl_scene *s, rl_vec3 *lo, rl_vec3 *hi);
/* Decode one 16-bit pixel; false for background or a clamped channel
 * (the point lies outside the box). */
bool rl_povgen_position_decode(rl_vec3 lo, rl_vec3 hi, const unsigned short rgb[3], rl_vec3 *p);

/* Object pass: id k+1 in base 8, one digit per channel (level/7): objects
 * 0..510; robust to 8-bit output and to rounding.  Background is black. */
#define RL_POVGEN_MAX_IDS 511
void rl_povgen_object_color(int k, double rgb[3]);
/* Object index, -1 for background, -2 for a colour that is no id
 * (a channel more than a quarter level off). */
int rl_povgen_object_decode(const unsigned short rgb[3]);

/* `qx qy qz vx vy vz` per line; blank lines and `#` comments skipped.
 * Errors: RL_EIO, or RL_ESYNTAX / RL_EINVAL (zero direction) with
 * diag line:col.  *rays is malloc'ed. */
rl_status rl_povgen_read_rays(const char *path, rl_ray **rays, int *n, rl_diag *diag);
/* The probe's list: "N,\n" then "qx,qy,qz,vx,vy,vz,\n" per ray (%.17g). */
rl_status rl_povgen_write_ray_list(FILE *out, const rl_ray *rays, int n);

/* True when s is a file name the SDL may quote: [A-Za-z0-9._/+-]+, no "..". */
bool rl_povgen_safe_filename(const char *s);

#endif
