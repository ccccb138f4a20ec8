/* rl_optics.h: reflection and refraction of one ray (SPEC section 3).
 *
 * Conventions (the book's): V is the incident direction, not necessarily
 * unit; N is any normal at the hit, either orientation (it is normalized
 * here, and the formulas are symmetric in its sign).
 *   rl_reflect(V, N)            M = V - 2 (V o N^) N^  (1.140); |M| = |V|
 *   rl_refract(V, N, n, &R)     n = n1 / n2 (from the medium of V into the
 *       other); R = n^2 V + n (sgn(V o N^) sqrt(|V|^2 - n^2 |V x N^|^2)
 *       - n (V o N^)) N^  (1.142), so |R| = n |V|.  Returns false on total
 *       internal reflection (1.143: |V|^2 - n^2 |V x N^|^2 <= 0) and leaves
 *       R untouched: TIR is a result, never a NaN.
 *   rl_refract_disc(V, N, n)    that discriminant, for reports
 */
#ifndef RL_OPTICS_H
#define RL_OPTICS_H

#include <stdbool.h>

#include "rl_vec.h"

rl_vec3 rl_reflect(rl_vec3 V, rl_vec3 N);
bool rl_refract(rl_vec3 V, rl_vec3 N, double n, rl_vec3 *R);
double rl_refract_disc(rl_vec3 V, rl_vec3 N, double n);

#endif
