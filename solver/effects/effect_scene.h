/* effect_scene.h: the one place where the effects module reads rl_object
 * (private).  The object struct is being reorganised; keep every field
 * access in effect_scene.c so that adapting to it is one file.
 *
 *   fx_caster_get(s, obj, &c)    vertices and edges of a polyhedron (from its
 *       faces, each edge once), polyline (closed or not) or points (no
 *       edges); RL_EINVAL for any other kind.  fx_caster_free(&c) after.
 *   fx_receiver_get(s, obj, &r)  a plane or polygon as {p0, N} and
 *       {p0, V, W} (N = V x W) with its outline (polygon vertices, or none);
 *       false for a curved surface
 *   fx_object_name(s, obj)       the object's name, for reports
 *   fx_receiver_params(s, obj, &fn)  the receiver as p(u, v) from its kind's
 *       `params` entry; false where the kind has none
 *   fx_object_kind(s, obj)       the kind's name, for messages
 *   fx_receiver_implicit(s, obj, &is)  an implicit or quadric receiver as
 *       f(p) = 0 with its gradient and enclosures (rl_expr's forward mode
 *       and intervals; the quadric's own formulas) over the object's box;
 *       false for other kinds or when the box is not finite (an unbounded
 *       quadric without bounds).  is->ctx is the object (owned by s).
 */
#ifndef RL_EFFECT_SCENE_H
#define RL_EFFECT_SCENE_H

#include "rl_effect_curved.h"
#include "rl_effect_plane.h"
#include "rl_param.h"
#include "rl_scene.h"

typedef struct fx_caster {
    int nverts;
    const rl_vec3 *verts;       /* owned by the scene */
    int nedges;
    int (*edges)[2];            /* 0-based vertex indices, owned here */
} fx_caster;

typedef struct fx_receiver {
    rl_fx_plane plane;
    rl_fx_mirror mirror;
    int noutline;               /* 0: unbounded plane */
    const rl_vec3 *outline;     /* owned by the scene */
} fx_receiver;

rl_status fx_caster_get(const rl_scene *s, int obj, fx_caster *c);
void fx_caster_free(fx_caster *c);
bool fx_receiver_get(const rl_scene *s, int obj, fx_receiver *r);
const char *fx_object_name(const rl_scene *s, int obj);
bool fx_receiver_params(const rl_scene *s, int obj, rl_param_fn *fn);
const char *fx_object_kind(const rl_scene *s, int obj);
bool fx_receiver_implicit(const rl_scene *s, int obj, rl_fx_isurf *is);

#endif
