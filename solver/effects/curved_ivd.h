/* curved_ivd.h: intervals with interval partials in the three unknowns
 * (u, v, lambda) of the curved effects (private to curved_cert*.c).
 *
 * Forward mode on enclosures: an ivd holds an enclosure of a quantity over
 * a box and of its three partials over the same box, so evaluating the
 * mirror or refraction residual on ivds gives F(X) and J(X) together, what
 * Krawczyk's test needs.  Each operation is the chain rule with rl_iv_*
 * (outward rounded), so every enclosure holds in floating point.  An ivd
 * with nd = 0 carries its value only, and so does everything made from
 * such ivds alone: the cheap evaluation that excluding a box needs.
 *
 *   ivd_c(x)  a constant;  ivd_add/sub/mul/neg/scale
 *   ivd_sqrt(a)   sqrt with the partials 1/(2 sqrt a) (whole line where a
 *                 may vanish: not provable there)
 *   ivd_recip(a)  1/a
 *   ivd_dot(a, b), ivd_cross(a, b, out), ivd_v3_*: 3-vectors of ivds
 */
#ifndef RL_CURVED_IVD_H
#define RL_CURVED_IVD_H

#include "rl_interval.h"

typedef struct ivd {
    rl_interval v, d[3];
    int nd;                     /* 3: partials carried; 0: value only (d unread) */
} ivd;

static inline rl_interval ivd_d(const ivd *a, int k)
{
    return a->nd ? a->d[k] : rl_iv_point(0);
}

static inline int ivd_nd(ivd a, ivd b)
{
    return a.nd > b.nd ? a.nd : b.nd;
}

static inline ivd ivd_c(double x)
{
    ivd r = {rl_iv_point(x), {rl_iv_point(0), rl_iv_point(0), rl_iv_point(0)}, 0};
    return r;
}

static inline ivd ivd_add(ivd a, ivd b)
{
    ivd r = {rl_iv_add(a.v, b.v), {{0, 0}, {0, 0}, {0, 0}}, ivd_nd(a, b)};
    for (int k = 0; k < r.nd; k++)
        r.d[k] = rl_iv_add(ivd_d(&a, k), ivd_d(&b, k));
    return r;
}

static inline ivd ivd_sub(ivd a, ivd b)
{
    ivd r = {rl_iv_sub(a.v, b.v), {{0, 0}, {0, 0}, {0, 0}}, ivd_nd(a, b)};
    for (int k = 0; k < r.nd; k++)
        r.d[k] = rl_iv_sub(ivd_d(&a, k), ivd_d(&b, k));
    return r;
}

/* r = g(a) with g' over the box: r' = g' a' */
static inline ivd ivd_chain(rl_interval v, rl_interval g1, ivd a)
{
    ivd r = {v, {{0, 0}, {0, 0}, {0, 0}}, a.nd};
    for (int k = 0; k < r.nd; k++)
        r.d[k] = rl_iv_mul(g1, a.d[k]);
    return r;
}

static inline ivd ivd_mul(ivd a, ivd b)
{
    ivd r = {rl_iv_mul(a.v, b.v), {{0, 0}, {0, 0}, {0, 0}}, ivd_nd(a, b)};
    for (int k = 0; k < r.nd; k++)
        r.d[k] = rl_iv_add(rl_iv_mul(a.v, ivd_d(&b, k)), rl_iv_mul(b.v, ivd_d(&a, k)));
    return r;
}

static inline ivd ivd_scale(ivd a, double s) { return ivd_chain(rl_iv_mul(rl_iv_point(s), a.v), rl_iv_point(s), a); }
static inline ivd ivd_neg(ivd a) { return ivd_scale(a, -1); }

static inline ivd ivd_sqrt(ivd a)
{
    rl_interval s = rl_iv_sqrt(a.v);
    return ivd_chain(s, a.nd ? rl_iv_div(rl_iv_point(0.5), s) : s, a);
}

static inline ivd ivd_recip(ivd a)
{
    rl_interval r = rl_iv_div(rl_iv_point(1), a.v);
    return ivd_chain(r, a.nd ? rl_iv_neg(rl_iv_sqr(r)) : r, a);
}

static inline ivd ivd_dot(const ivd a[3], const ivd b[3])
{
    return ivd_add(ivd_add(ivd_mul(a[0], b[0]), ivd_mul(a[1], b[1])), ivd_mul(a[2], b[2]));
}

static inline void ivd_cross(const ivd a[3], const ivd b[3], ivd out[3])
{
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        out[i] = ivd_sub(ivd_mul(a[j], b[k]), ivd_mul(a[k], b[j]));
    }
}

#endif
