/* ref.h: independent references for the stress tests, in __float128
 * (113-bit significand), written here and sharing nothing with the solver.
 *
 *   ref_quadric_roots(k, q, V, &r)   roots of f(q + V t) = 0 for the quadric
 *       with POV-Ray's coefficients k[10] (A x^2 + B y^2 + C z^2 + D xy +
 *       E xz + F yz + G x + H y + I z + J): r.n roots, sorted, each with a
 *       bound r.err[i] on the reference's own error; r.ambiguous when the
 *       discriminant or the leading coefficient is within its own rounding
 *       (tangent or linear: the count is not decided by the reference
 *       either), then r.t[0] is the line's closest approach -b/a
 *   ref_ellipsoid_roots(c, rad, q, V, &r)   the same for the ellipsoid of
 *       centre c and semi-axes rad along x, y, z, sum ((p - c) / rad)^2 = 1
 *       from the doubles themselves (no coefficients rounded on the way)
 *   ref_plane_t(p0, N, q, V, &err)   t of the plane crossing, err its bound
 *   ref_refract_disc(V, N, n)        |V|^2 - n^2 |V x N^|^2 of SPEC 1.142,
 *       as a long double from the __float128 value
 *   ref_dist(p, q, V, t)             |p - (q + V t)| in __float128
 */
#ifndef RL_TEST_REF_H
#define RL_TEST_REF_H

#include <stdbool.h>

#include "rl_vec.h"

typedef struct ref_roots {
    int n;
    double t[2], err[2];   /* t rounded to double; err covers that rounding */
    __float128 tq[2];      /* the reference's own t, for the hit points */
    bool ambiguous;
} ref_roots;

void ref_quadric_roots(const double k[10], rl_vec3 q, rl_vec3 V, ref_roots *r);
void ref_ellipsoid_roots(rl_vec3 c, rl_vec3 rad, rl_vec3 q, rl_vec3 V, ref_roots *r);
double ref_plane_t(rl_vec3 p0, rl_vec3 N, rl_vec3 q, rl_vec3 V, double *err);
long double ref_refract_disc(rl_vec3 V, rl_vec3 N, double n);
double ref_dist(rl_vec3 p, rl_vec3 q, rl_vec3 V, __float128 t);

#endif
