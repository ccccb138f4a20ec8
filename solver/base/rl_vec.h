/* rl_vec.h: 3-vectors as rows [x y z] (SPEC notation), by value, inline.
 *
 *   rl_v3(x,y,z)  add sub scale dot cross len len2 norm (unit; zero stays zero)
 *   rl_v3_len_safe, rl_v3_norm_safe: the same without overflow or underflow
 *       of the squares (scaled by a power of two first, so equal to len and
 *       norm wherever those do not overflow); a non-finite vector has no
 *       direction (norm_safe gives 0, len_safe inf)
 *   rl_ray {q, v}: p(t) = q + V t
 *   rl_v3_madd(a, b, s) = a + b s      rl_v3_at(q, V, t) = q + V t
 *   rl_coord_err(q, v, t, &err)   one coordinate q + v t as rl_v3_at
 *       computes it, and in err a bound on its rounding (below)
 */
#ifndef RL_VEC_H
#define RL_VEC_H

#include <float.h>
#include <math.h>
#include <stdbool.h>

#define RL_PI 3.14159265358979323846

typedef struct rl_vec3 { double x, y, z; } rl_vec3;

/* A ray p(t) = q + V t, t >= 0; V need not be unit (the book's rays are not). */
typedef struct rl_ray { rl_vec3 q, v; } rl_ray;

static inline rl_vec3 rl_v3(double x, double y, double z) { rl_vec3 r = {x, y, z}; return r; }
static inline rl_vec3 rl_v3_add(rl_vec3 a, rl_vec3 b) { return rl_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline rl_vec3 rl_v3_sub(rl_vec3 a, rl_vec3 b) { return rl_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline rl_vec3 rl_v3_scale(rl_vec3 a, double s) { return rl_v3(a.x * s, a.y * s, a.z * s); }
static inline rl_vec3 rl_v3_madd(rl_vec3 a, rl_vec3 b, double s) { return rl_v3(a.x + b.x * s, a.y + b.y * s, a.z + b.z * s); }
static inline rl_vec3 rl_v3_at(rl_vec3 q, rl_vec3 v, double t) { return rl_v3_madd(q, v, t); }

/* Two roundings, at most 2.01 u (|q| + |v t|) together (u = 2^-53); the
 * bound 4 u (|q| + |v t|) still covers it after it is itself rounded and
 * applied by one more rounded addition or subtraction; 1e-300 covers an
 * underflow.  The certified point values of solver/roots and solver/accel
 * rest on it. */
static inline double rl_coord_err(double q, double v, double t, double *err)
{
    double p = v * t;
    *err = 2 * DBL_EPSILON * (fabs(q) + fabs(p)) + 1e-300;
    return q + p;
}
static inline double rl_v3_dot(rl_vec3 a, rl_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline rl_vec3 rl_v3_cross(rl_vec3 a, rl_vec3 b)
{
    return rl_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline double rl_v3_len2(rl_vec3 a) { return rl_v3_dot(a, a); }
static inline double rl_v3_len(rl_vec3 a) { return sqrt(rl_v3_dot(a, a)); }
static inline rl_vec3 rl_v3_norm(rl_vec3 a)
{
    double l = rl_v3_len(a);
    return l > 0 ? rl_v3_scale(a, 1.0 / l) : a;
}
static inline int rl_v3_exp_(rl_vec3 a)
{
    int e;
    frexp(fmax(fabs(a.x), fmax(fabs(a.y), fabs(a.z))), &e);
    return e;
}
static inline rl_vec3 rl_v3_ldexp_(rl_vec3 a, int e) { return rl_v3(ldexp(a.x, e), ldexp(a.y, e), ldexp(a.z, e)); }
/* Squares of components within 1e+-150 neither overflow nor underflow: the
 * plain forms, with no library call (the common case stays as fast). */
static inline double rl_v3_max_abs_(rl_vec3 a)
{
    double x = fabs(a.x), y = fabs(a.y), z = fabs(a.z), m = x > y ? x : y;  /* not fmax: a call */
    return m > z ? m : z;
}
static inline bool rl_v3_plain_(rl_vec3 a)
{
    double m = rl_v3_max_abs_(a);
    return m > 1e-150 && m < 1e150;
}
static inline double rl_v3_len_safe(rl_vec3 a)
{
    if (rl_v3_plain_(a))
        return rl_v3_len(a);
    int e = rl_v3_exp_(a);
    return ldexp(rl_v3_len(rl_v3_ldexp_(a, -e)), e);
}
static inline rl_vec3 rl_v3_norm_safe(rl_vec3 a)
{
    if (rl_v3_plain_(a))
        return rl_v3_norm(a);
    if (!(isfinite(a.x) && isfinite(a.y) && isfinite(a.z)))
        return rl_v3(0, 0, 0);
    return rl_v3_norm(rl_v3_ldexp_(a, -rl_v3_exp_(a)));
}
static inline double rl_v3_get(rl_vec3 a, int i) { return i == 0 ? a.x : i == 1 ? a.y : a.z; }

#endif
