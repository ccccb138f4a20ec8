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
bool pg_is_surface(const rl_object *obj);    /* something a ray can hit */
rl_status pg_object_box(const rl_scene *s, const rl_object *obj, rl_vec3 *lo, rl_vec3 *hi);

/* pg_look.c */
void pg_header(pg_out *o, const char *pass);
void pg_camera(pg_out *o, const rl_view *v);
void pg_light(pg_out *o, const rl_light *l, bool shadows);
void pg_texture(pg_out *o, int material);     /* texture { } (+ interior) */

/* pg_beauty.c: the beauty pass after its global settings */
void pg_beauty(pg_out *o, const rl_view *v);

#endif
