/* util_stress_quadric.c: the ellipsoid family (stress.h), as a quadric, an
 * implicit surface and the implicit square g^2. */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "stress_impl.h"
#include "util.h"

typedef struct ellipsoid { rl_vec3 c, r; double k[10]; } ellipsoid;

static ellipsoid make_ellipsoid(int i)
{
    ellipsoid e;
    double S = i % 10 == 9 ? test_log_range(1e-150, 1e150) : test_log_range(1e-6, 1e6);
    double ratio = i % 7 == 6 ? test_log_range(1, 1e6) : test_log_range(1, 4);
    e.c = rl_v3_scale(rl_v3(test_range(-1, 1), test_range(-1, 1), test_range(-1, 1)), S);
    e.r = rl_v3(S * test_range(0.2, 1), S * test_range(0.2, 1), S * test_range(0.2, 1) / ratio);
    double rr[3] = {e.r.x, e.r.y, e.r.z}, cc[3] = {e.c.x, e.c.y, e.c.z}, J = -1;
    for (int k = 0; k < 10; k++)
        e.k[k] = 0;
    for (int a = 0; a < 3; a++) {
        double w = 1 / (rr[a] * rr[a]);
        e.k[a] = w;
        e.k[6 + a] = -2 * cc[a] * w;
        J += cc[a] * cc[a] * w;
    }
    e.k[9] = J;
    return e;
}

/* A ray by mode: random through the body, tangent, grazing, or from a
 * point of the surface. */
static rl_ray make_ray(const ellipsoid *e, int i)
{
    rl_vec3 w = stress_unit_random();
    rl_vec3 P = rl_v3(e->c.x + e->r.x * w.x, e->c.y + e->r.y * w.y, e->c.z + e->r.z * w.z);
    rl_vec3 N = rl_v3_norm(rl_v3(w.x / e->r.x, w.y / e->r.y, w.z / e->r.z));
    rl_vec3 d = stress_unit_random();
    double rmin = fmin(e->r.x, fmin(e->r.y, e->r.z)), rmax = fmax(e->r.x, fmax(e->r.y, e->r.z));
    int mode = (i / 3) % 4;
    rl_vec3 target = P;
    if (mode == 0)
        target = rl_v3_madd(e->c, rl_v3_sub(P, e->c), test_range(0, 1.3));
    if (mode == 1 || mode == 2)
        d = rl_v3_norm(rl_v3_madd(d, N, -rl_v3_dot(d, N)));  /* in the tangent plane */
    if (mode == 2)
        target = rl_v3_madd(P, N, (test_uniform() < 0.5 ? -1 : 1) * rmin * pow(10, -test_range(1, 14)));
    double L = i % 10 == 8 ? test_log_range(1e-300, 1e300) : test_log_range(1e-6, 1e6);
    double dist = rmax * (i % 5 == 4 ? test_log_range(1e3, 1e8) : test_log_range(2, 1e3));
    rl_ray r = {mode == 3 ? P : rl_v3_madd(target, d, -dist), rl_v3_scale(d, L)};
    return r;
}

/* The same ellipsoid as a parametric surface, u the longitude (periodic)
 * and v the colatitude from the y pole: p_u vanishes at both poles. */
static rl_scene *parametric_of(const ellipsoid *e)
{
    return stress_scene("object s {\n parametric\n x = %.17g + %.17g * sin(v) * cos(u)\n y = %.17g + %.17g * cos(v)\n"
                        " z = %.17g + %.17g * sin(v) * sin(u)\n u 0 2*pi period 2*pi\n v 0 pi\n}\n",
                        e->c.x, e->r.x, e->c.y, e->r.y, e->c.z, e->r.z);
}

static rl_scene *scene_of(const ellipsoid *e, bool implicit, bool squared)
{
    const double *k = e->k;
    if (!implicit)
        return stress_scene("object s {\n quadric coeffs %.17g %.17g %.17g 0 0 0 %.17g %.17g %.17g %.17g\n}\n",
                            k[0], k[1], k[2], k[6], k[7], k[8], k[9]);
    double f = test_log_range(1.01, 1e3);
    rl_vec3 lo = rl_v3_madd(e->c, e->r, -f), hi = rl_v3_madd(e->c, e->r, f);
    return stress_scene("object s {\n implicit (%.17g*x^2+%.17g*y^2+%.17g*z^2+%.17g*x+%.17g*y+%.17g*z+%.17g)^%d\n"
                        " box %.17g %.17g %.17g %.17g %.17g %.17g\n}\n",
                        k[0], k[1], k[2], k[6], k[7], k[8], k[9], squared ? 2 : 1, lo.x, lo.y, lo.z, hi.x, hi.y,
                        hi.z);
}

/* At a double root of g^2 the normal is that of g = 0: parallel to grad g
 * up to the turn of the normal over the hit's error (curvature <= rmax /
 * rmin^2) and the settling tolerance of the derivative estimate. */
static void check_normal(stress_run *run, int i, const ellipsoid *e, const rl_hit *h)
{
    if (h->flags & (RL_HIT_UNRESOLVED | RL_HIT_NORMAL_UNDEFINED))
        return;
    const double *k = e->k;
    rl_vec3 g = rl_v3_norm_safe(rl_v3(2 * k[0] * h->p.x + k[6], 2 * k[1] * h->p.y + k[7], 2 * k[2] * h->p.z + k[8]));
    double rmin = fmin(e->r.x, fmin(e->r.y, e->r.z)), rmax = fmax(e->r.x, fmax(e->r.y, e->r.z));
    double cmax = fmax(fabs(e->c.x), fmax(fabs(e->c.y), fabs(e->c.z)));
    double angle = 2 * h->err * rmax / (rmin * rmin) + 1e-8 + 1e-12 * (1 + cmax / rmin) * rmax / rmin;
    double off = fmin(rl_v3_len(rl_v3_sub(h->n, g)), rl_v3_len(rl_v3_add(h->n, g)));
    if (!(off <= angle))
        stress_fail(run, i, "normal at a double root off by %.3g (bound %.3g)", off, angle);
}

void stress_ellipsoid_case(stress_run *run, int i, bool implicit, bool squared)
{
    stress_ellipsoid_kind(run, i, implicit ? (squared ? STRESS_SQUARED : STRESS_IMPLICIT) : STRESS_QUADRIC);
}

void stress_ellipsoid_kind(stress_run *run, int i, stress_kind kind)
{
    bool squared = kind == STRESS_SQUARED;
    ellipsoid e = make_ellipsoid(i);
    rl_ray r = make_ray(&e, i);
    rl_scene *s = kind == STRESS_PARAMETRIC ? parametric_of(&e) : scene_of(&e, kind != STRESS_QUADRIC, squared);
    rl_trace_opts o = {{0}, -INFINITY, false};
    rl_hit h[RL_MAX_HITS];
    rl_trace_stats st = {0};
    int n = rl_object_line_hits(s, 0, r, &o, h, RL_MAX_HITS, &st);
    ref_roots ref;
    /* the parametric surface is the ellipsoid of c and r itself, which
     * the rounded coefficients k are not: a flat one's k moved it by
     * several of its hits' error bounds */
    if (kind == STRESS_PARAMETRIC)
        ref_ellipsoid_roots(e.c, e.r, r.q, r.v, &ref);
    else
        ref_quadric_roots(e.k, r.q, r.v, &ref);
    int match[2];
    int before = run->fails;
    stress_check_roots(run, i, r, h, n, &ref, match);
    for (int k = 0; squared && k < n; k++)
        check_normal(run, i, &e, &h[k]);
    if (run->fails > before)
        printf("  ray %.17g %.17g %.17g %.17g %.17g %.17g, coeffs %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n"
               "  centre %.17g %.17g %.17g, semi-axes %.17g %.17g %.17g\n",
               r.q.x, r.q.y, r.q.z, r.v.x, r.v.y, r.v.z, e.k[0], e.k[1], e.k[2], e.k[6], e.k[7], e.k[8], e.k[9], e.c.x,
               e.c.y, e.c.z, e.r.x, e.r.y, e.r.z);
    rl_scene_free(s);
}
