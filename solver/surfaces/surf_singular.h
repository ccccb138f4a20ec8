/* surf_singular.h: private to the surface files (surf_*.c).
 *
 *   rl_singular_normal(grad, ctx, p, dir, scale)   the normal at a point p
 *       where grad f vanishes (a multiple root, the rounding shadow of one),
 *       from the next non-vanishing derivative: the gradient's change along
 *       `dir` (H dir, by a central difference of the exact gradient) for a
 *       root of even multiplicity, its average for an odd one, whichever
 *       dominates.  For f = g^2 this is +-grad g: the normal of g = 0,
 *       oriented as grad f is on the side `dir` arrives from.  If the ray
 *       gives nothing (tangent to the surface) the axes are tried.  Returns
 *       the zero vector when no derivative up to the precision of p defines
 *       a direction (a cone's apex): the caller flags the normal undefined.
 *       `scale` is the first step, in scene units: the hit's error bound
 *       (the step doubles until the direction settles).
 */
#ifndef RL_SURF_SINGULAR_H
#define RL_SURF_SINGULAR_H

#include "rl_vec.h"

typedef rl_vec3 (*rl_grad_fn)(const void *ctx, rl_vec3 p);

rl_vec3 rl_singular_normal(rl_grad_fn grad, const void *ctx, rl_vec3 p, rl_vec3 dir, double scale);

#endif
