/* effect_impl.h: helpers shared by the closed-form effect files (private). */
#ifndef RL_EFFECT_IMPL_H
#define RL_EFFECT_IMPL_H

#include <stdbool.h>

#include "rl_effect_plane.h"

/* d = a + ((p0 - a) o N) / ((b - a) o N) (b - a): where the line ab meets the
 * plane {p0, N}; false when it is parallel to it. */
bool fx_crossing(rl_vec3 p0, rl_vec3 N, rl_vec3 a, rl_vec3 b, rl_vec3 *d);

/* Picture coordinates of a vector (is_point: of the point p0 + x) in the
 * basis {e1, e2, e1 x e2}: [u v 0]; false when the basis is singular. */
bool fx_picture_coords(const rl_fx_picture *pic, rl_vec3 x, bool is_point, rl_vec3 *uv);

/* Build a fragment from the recipe letters of the effect tables: kind 'S'
 * segment [P, Q], 'R' ray from P through Q, 'M' ray from P away from Q;
 * pts[] holds the points named by letters (index letter - 'A').  A ray whose
 * direction vanishes degenerates to the point segment [P, P]. */
rl_fragment fx_recipe(const char *r, const rl_vec3 pts[4]);

#endif
