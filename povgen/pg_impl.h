/* pg_impl.h: private to povgen/ (pg_*.c).  An output sink that remembers the
 * first failure, so emitters can write straight through and check once. */
#ifndef PG_IMPL_H
#define PG_IMPL_H

#include <stdio.h>

#include "rl_povgen.h"

typedef struct pg_out {
    FILE *f;
    rl_status st;          /* first failure */
    rl_diag *diag;
    const rl_scene *s;
    double radius;         /* half-diagonal of the extent: sizes thin things */
    rl_vec3 lo, hi;        /* extent */
    bool picture;          /* beauty pass: numeric accuracy for pictures */
} pg_out;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
void pg_printf(pg_out *o, const char *fmt, ...);
void pg_num(pg_out *o, double x);           /* %.17g; non-finite: error */
void pg_vec(pg_out *o, rl_vec3 v);          /* <x, y, z> */
void pg_fail(pg_out *o, rl_status st, const rl_object *obj, const char *fmt, ...);
/* A comment line; bytes outside printable ASCII, and '*', become '?'. */
void pg_comment(pg_out *o, const char *text);

/* pg_objects.c */
/* #declare RL_obj_K = <shape>;  for every object, in order */
void pg_declare_objects(pg_out *o);
/* An expression as a POV-Ray function of `names`; false (and o failed) when
 * it does not print as one. */
bool pg_expr(pg_out *o, const rl_object *obj, const rl_expr *e, const char *const *names);
void pg_box(pg_out *o, rl_vec3 lo, rl_vec3 hi);
/* clipped_by for psi: the box (unless skip_box: the container is it) and
 * each half-space */
void pg_clip(pg_out *o, const rl_bounds *b, bool skip_box);

/* What POV-Ray's numeric shapes need: accuracy, container, max_gradient. */
typedef struct pg_numeric {
    double acc, grad;
    rl_vec3 lo, hi;
} pg_numeric;
bool pg_numeric_setup(pg_out *o, int k, pg_numeric *n);

/* pg_shapes.c: the POV-Ray writer of each kind, indexed by rl_surface_kind
 * (tests/test_surface.c checks that every kind has one). */
typedef struct pg_kind {
    void (*declare)(pg_out *o, int k, const rl_object *obj);   /* #declare RL_obj_K = ... */
} pg_kind;
extern const pg_kind pg_kinds[RL_SURF_KIND_COUNT];

/* pg_look.c */
void pg_header(pg_out *o, const char *pass);
void pg_camera(pg_out *o, const rl_view *v);
void pg_light(pg_out *o, const rl_light *l, bool shadows);
void pg_texture(pg_out *o, int material);     /* texture { } (+ interior) */

/* pg_beauty.c: the beauty pass after its global settings */
void pg_beauty(pg_out *o, const rl_view *v);

#endif
