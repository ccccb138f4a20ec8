/* surf_bound.h: private to the numeric kinds.  Certified bounds of a
 * derivative over a box, from interval enclosures on a grid of cells.
 *
 *   rl_grad_bound_grid(box_fn, ctx, nv, lo, hi, n, &g)  the maximum of
 *       box_fn over an n^nv grid of cells of lo..hi; a cell whose bound is
 *       not finite (a pole at its edge) is split again, up to 4 times.  The
 *       result is rounded one ulp up (the norms round to nearest), and a
 *       vanishing bound becomes 1e-3 (POV-Ray needs max_gradient > 0).
 *       False when the bound is not finite.
 */
#ifndef RL_SURF_BOUND_H
#define RL_SURF_BOUND_H

#include <math.h>
#include <stdbool.h>

#include "rl_interval.h"

#define RL_GRAD_SPLIT 16

typedef double rl_grad_box_fn(const void *ctx, const rl_interval *box);

bool rl_grad_bound_grid(rl_grad_box_fn *box_fn, const void *ctx, int nv, const double *lo, const double *hi, int n,
                        double *g);

#endif
