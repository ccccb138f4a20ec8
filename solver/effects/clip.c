/* Clipping of segments and half-infinite rays by a polygon in picture
 * coordinates (SPEC 5.1, Table 1.6): a convex clipper that follows the
 * book (s from max(s_in, 0) to s_out) and a general one for non-convex
 * polygons, where one segment can leave several pieces. */
#include <math.h>
#include <stdlib.h>

#include "effect_impl.h"
#include "rl_geom.h"

static double cross2(rl_vec3 a, rl_vec3 b) { return a.x * b.y - a.y * b.x; }

static double signed_area(const rl_vec3 *p, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += cross2(p[i], p[(i + 1) % n]);
    return s / 2;
}

/* Fragment as P(s) = a + D s, s in [0, smax]. */
static rl_vec3 frag_dir(const rl_fragment *f, double *smax)
{
    *smax = f->kind == RL_FRAG_RAY ? INFINITY : 1;
    return f->kind == RL_FRAG_RAY ? f->b : rl_v3_sub(f->b, f->a);
}

static rl_piece make_piece(const rl_fragment *f, rl_vec3 D, double s0, double s1)
{
    rl_piece p = {s0, s1, rl_v3_madd(f->a, D, s0), rl_v3_madd(f->a, D, s1)};
    p.a.z = p.b.z = 0;
    return p;
}

int rl_clip_convex(const rl_vec3 *poly, int n, const rl_fragment *f, rl_piece *out)
{
    double area = n >= 3 ? signed_area(poly, n) : 0, smax;
    if (area == 0 || f->kind == RL_FRAG_NONE)
        return 0;
    rl_vec3 D = frag_dir(f, &smax);
    double s_in = 0, s_out = smax, orient = area > 0 ? 1 : -1;
    for (int i = 0; i < n; i++) {
        rl_vec3 e = rl_v3_sub(poly[(i + 1) % n], poly[i]);
        rl_vec3 inward = rl_v3(-e.y * orient, e.x * orient, 0);
        double num = inward.x * (f->a.x - poly[i].x) + inward.y * (f->a.y - poly[i].y);
        double den = inward.x * D.x + inward.y * D.y;
        if (den == 0) {
            if (num < 0)
                return 0;
        } else if (den > 0) {
            s_in = fmax(s_in, -num / den);
        } else {
            s_out = fmin(s_out, -num / den);
        }
    }
    if (!(s_in < s_out) || !isfinite(s_out))
        return 0;
    *out = make_piece(f, D, s_in, s_out);
    return 1;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Parameters where the fragment's line crosses the polygon's edges, inside
 * [0, smax], plus 0 and (for a segment) 1; sorted. */
static int crossings(const rl_vec3 *poly, int n, rl_vec3 a, rl_vec3 D, double smax, double *s)
{
    int k = 0;
    s[k++] = 0;
    if (isfinite(smax))
        s[k++] = smax;
    for (int i = 0; i < n; i++) {
        rl_vec3 p = poly[i], E = rl_v3_sub(poly[(i + 1) % n], p), ap = rl_v3_sub(p, a);
        double den = cross2(D, E);
        if (den == 0)
            continue;   /* parallel edge: the midpoint tests decide */
        double t = cross2(ap, E) / den, r = cross2(ap, D) / den;
        if (r >= 0 && r <= 1 && t > 0 && t < smax)
            s[k++] = t;
    }
    qsort(s, (size_t)k, sizeof *s, cmp_double);
    return k;
}

int rl_clip_polygon(const rl_vec3 *poly, int n, const rl_fragment *f, rl_piece *out, int max)
{
    if (n < 3 || f->kind == RL_FRAG_NONE)
        return 0;
    double smax, *s = malloc(sizeof *s * (size_t)(n + 2));
    if (!s)
        return -1;
    rl_vec3 D = frag_dir(f, &smax);
    int k = crossings(poly, n, f->a, D, smax, s), np = 0;
    /* Beyond a ray's last crossing it is outside: the polygon is bounded. */
    for (int i = 0; i + 1 < k && np >= 0; i++) {
        double m = 0.5 * (s[i] + s[i + 1]);
        rl_vec3 P = rl_v3_madd(f->a, D, m);
        if (!(s[i] < s[i + 1]) || !rl_polygon_contains(poly, n, rl_v3(0, 0, 1), P))
            continue;
        if (np > 0 && out[np - 1].s1 == s[i])
            out[np - 1] = make_piece(f, D, out[np - 1].s0, s[i + 1]);
        else if (np < max)
            out[np++] = make_piece(f, D, s[i], s[i + 1]);
        else
            np = -1;
    }
    free(s);
    return np;
}

int rl_mirror_clip(const rl_vec3 *mverts, int n, rl_fx_source obs, const rl_fx_picture *pic,
                   const rl_fragment *img, rl_piece *out, int max)
{
    rl_fragment f;
    rl_vec3 *poly = malloc(sizeof *poly * (size_t)(n > 0 ? n : 1));
    int np = poly ? 0 : -1;
    for (int i = 0; i < n && np == 0; i++)
        if (!rl_project_point(pic, obs, mverts[i], &poly[i]))
            np = -1;
    if (np == 0 && rl_project_fragment(pic, obs, img, &f) == RL_FRAG_NONE)
        np = -1;
    if (np == 0)
        np = rl_clip_polygon(poly, n, &f, out, max);
    free(poly);
    return np;
}
