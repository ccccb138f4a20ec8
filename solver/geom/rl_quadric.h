/* rl_quadric.h: quadrics f(p) = p F11 p^T + 2 F21 o p - D (SPEC section 1).
 *
 *   rl_quadric_sphere(c, r)           |p - c|^2 - r^2
 *   rl_quadric_ellipsoid(c, r)        the book's scaling: multiplied by
 *                                     (rx ry rz)^2, so Example 1.9 reads
 *                                     36x^2 + 9y^2 + 4z^2 + 18y + 8z - 23
 *   rl_quadric_cylinder(c, axis, r)   infinite, about the line c + axis s
 *   rl_quadric_cone(apex, axis, half_angle_rad)     double cone
 *   rl_quadric_paraboloid(vertex, axis, k)          |w_perp|^2 = k (w o axis)
 *   rl_quadric_hyperboloid(c, axis, r, slope, sheets)
 *                                     |w_perp|^2 - slope^2 (w o axis)^2 = +-r^2
 *   rl_quadric_from_coeffs(k[10])     A x^2 + B y^2 + C z^2 + D xy + E xz +
 *                                     F yz + G x + H y + I z + J (POV order)
 *   rl_quadric_to_coeffs(Q, k[10])    the inverse
 *   rl_quadric_translate/scale/rotate(Q, ...)   the surface moved; rotate
 *                                     takes degrees about x, then y, then z
 *                                     (right-hand rule)
 *   rl_quadric_eval(Q, p), rl_quadric_grad(Q, p) = 2 (F11 p + F21)
 *   rl_quadric_line(Q, ray, &a, &b, &c)  a t^2 + 2 b t + c along the line
 *   rl_quadric_roots(Q, ray, t[2], err[2], &tangent)  real roots on the line,
 *                                     sorted, each with an error bound in t;
 *                                     returns 0, 1 or 2
 *   rl_quadric_line_finite(Q, ray)    false when the magnitudes of a, b, c
 *                                     overflow: rl_quadric_roots then says 0
 *                                     without having looked (the caller
 *                                     must not call that a miss)
 *
 * Error model: rl_quadric_roots computes a, b, c and d in double-double
 * (about 2^-104) from the ray's own q and V, so neither a far origin nor a
 * near-tangent ray loses digits; each coefficient's error is bounded by a
 * multiple of u^2 times its magnitude (the same sum over |terms|), propagated
 * to d and to each root to first order, plus the final rounding of t to
 * double.  A negative d within its error is the tangent case: one double
 * root, a hit (POV-Ray misses these), flagged tangent.  rl_quadric_line and
 * rl_quadratic_solve are the plain double versions (the book's numbers).
 */
#ifndef RL_QUADRIC_H
#define RL_QUADRIC_H

#include <stdbool.h>

#include "rl_vec.h"

typedef struct rl_quadric {
    double A[3][3];   /* F11, symmetric */
    rl_vec3 b;        /* F21 */
    double D;         /* so that f = p A p^T + 2 b o p - D */
} rl_quadric;

rl_quadric rl_quadric_sphere(rl_vec3 c, double r);
rl_quadric rl_quadric_ellipsoid(rl_vec3 c, rl_vec3 r);
rl_quadric rl_quadric_cylinder(rl_vec3 c, rl_vec3 axis, double r);
rl_quadric rl_quadric_cone(rl_vec3 apex, rl_vec3 axis, double half_angle);
rl_quadric rl_quadric_paraboloid(rl_vec3 vertex, rl_vec3 axis, double k);
rl_quadric rl_quadric_hyperboloid(rl_vec3 c, rl_vec3 axis, double r, double slope, int sheets);
rl_quadric rl_quadric_from_coeffs(const double k[10]);
void rl_quadric_to_coeffs(const rl_quadric *Q, double k[10]);
rl_quadric rl_quadric_translate(const rl_quadric *Q, rl_vec3 d);
rl_quadric rl_quadric_scale(const rl_quadric *Q, rl_vec3 s);
rl_quadric rl_quadric_rotate(const rl_quadric *Q, rl_vec3 deg);
double rl_quadric_eval(const rl_quadric *Q, rl_vec3 p);
rl_vec3 rl_quadric_grad(const rl_quadric *Q, rl_vec3 p);
void rl_quadric_line(const rl_quadric *Q, rl_ray r, double *a, double *b, double *c);
int rl_quadric_roots(const rl_quadric *Q, rl_ray r, double t[2], double err[2], bool *tangent);
bool rl_quadric_line_finite(const rl_quadric *Q, rl_ray r);

/* a t^2 + 2 b t + c = 0 with coefficient error bounds ea, eb, ec (>= 0).
 * Cancellation-free; a == 0 (or negligible against its error) is the linear
 * case; a line lying in the surface within error has no isolated root (0).
 * Returns the count of roots (0..2), sorted, with first-order error
 * bounds in err[]; *tangent set when the two roots merged within error. */
int rl_quadratic_solve(double a, double b, double c, double ea, double eb, double ec,
                       double t[2], double err[2], bool *tangent);

#endif
