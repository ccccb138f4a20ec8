/* stress_impl.h: private to tests/util_stress*.c.
 *   stress_fail(run, i, fmt, ...)      print family, case, seed; count
 *   stress_finite_hit(run, i, h)       no NaN/Inf; a unit normal or a
 *                                      flagged undefined one (0 0 0)
 *   stress_check_roots(run, i, r, h, n, ref)  the object's line hits h[n]
 *       (undecided spans included) against the reference roots: each root
 *       matched within err_t + its reference error, or inside a span; no
 *       hit that matches no root; hit points within err of the reference's
 *       point.  Returns the index of the hit matched to each root in
 *       match[] (-1: in a span).
 *   stress_scene(fmt, ...)             a scene from printf-style text
 *   stress_unit_random()               a uniformly random unit vector
 */
#ifndef RL_TEST_STRESS_IMPL_H
#define RL_TEST_STRESS_IMPL_H

#include "ref.h"
#include "rl_trace.h"
#include "stress.h"

void stress_fail(stress_run *run, int i, const char *fmt, ...);
bool stress_finite_hit(stress_run *run, int i, const rl_hit *h);
void stress_check_roots(stress_run *run, int i, rl_ray r, const rl_hit *h, int n, const ref_roots *ref,
                        int match[2]);
rl_scene *stress_scene(const char *fmt, ...);
rl_vec3 stress_unit_random(void);

#endif
