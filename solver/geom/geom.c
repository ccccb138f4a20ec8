#include <assert.h>
#include "rl_geom.h"

#include <float.h>
#include <math.h>

#define U (DBL_EPSILON / 2)

bool rl_plane_from_vectors(rl_vec3 p0, rl_vec3 V, rl_vec3 W, rl_vec3 *N)
{
    (void)p0;
    *N = rl_v3_cross(V, W);
    return rl_v3_len2(*N) > 0;
}

bool rl_plane_from_intercepts(rl_vec3 h, rl_vec3 *p0, rl_vec3 *N)
{
    if (h.x == 0 || h.y == 0 || h.z == 0)
        return false;
    *N = rl_v3(h.y * h.z, h.x * h.z, h.x * h.y);
    *p0 = rl_v3(0, 0, h.z);
    return true;
}

bool rl_plane_hit(rl_vec3 p0, rl_vec3 N, rl_ray r, double *t, double *err)
{
    assert(t && err);
    double vn = rl_v3_dot(r.v, N);
    if (vn == 0 || !isfinite(vn))
        return false;
    rl_vec3 w = rl_v3_sub(p0, r.q);
    double num = rl_v3_dot(w, N);
    /* Rounding of the two dot products (3 products, 2 sums each) and of w. */
    rl_vec3 aw = rl_v3(fabs(w.x), fabs(w.y), fabs(w.z));
    rl_vec3 aN = rl_v3(fabs(N.x), fabs(N.y), fabs(N.z));
    rl_vec3 av = rl_v3(fabs(r.v.x), fabs(r.v.y), fabs(r.v.z));
    rl_vec3 aq = rl_v3(fabs(r.q.x) + fabs(p0.x), fabs(r.q.y) + fabs(p0.y), fabs(r.q.z) + fabs(p0.z));
    double enum_ = 4 * U * rl_v3_dot(aN, aq) + 4 * U * rl_v3_dot(aw, aN);
    double evn = 4 * U * rl_v3_dot(av, aN);
    *t = num / vn;
    if (err)
        *err = (enum_ + fabs(*t) * evn) / fabs(vn) + U * fabs(*t);
    return isfinite(*t);
}

rl_vec3 rl_polygon_newell(const rl_vec3 *p, int n)
{
    rl_vec3 N = rl_v3(0, 0, 0);
    for (int i = 0; i < n; i++) {
        rl_vec3 a = p[i], b = p[(i + 1) % n];
        N.x += (a.y - b.y) * (a.z + b.z);
        N.y += (a.z - b.z) * (a.x + b.x);
        N.z += (a.x - b.x) * (a.y + b.y);
    }
    return N;
}

/* Distance-free on-edge test in 2D: |cross| small against the edge length. */
static bool on_segment(double px, double py, double ax, double ay, double bx, double by)
{
    double cr = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
    double len2 = (bx - ax) * (bx - ax) + (by - ay) * (by - ay);
    double scale = fabs(bx - ax) + fabs(by - ay) + fabs(px - ax) + fabs(py - ay);
    if (fabs(cr) > 8 * U * scale * scale)
        return false;
    double dot = (px - ax) * (bx - ax) + (py - ay) * (by - ay);
    return dot >= 0 && dot <= len2;
}

bool rl_polygon_contains(const rl_vec3 *pts, int n, rl_vec3 N, rl_vec3 p)
{
    /* Drop the coordinate along which N is largest. */
    int drop = fabs(N.x) >= fabs(N.y) && fabs(N.x) >= fabs(N.z) ? 0 : fabs(N.y) >= fabs(N.z) ? 1 : 2;
    int i0 = drop == 0 ? 1 : 0, i1 = drop == 2 ? 1 : 2;
    double px = rl_v3_get(p, i0), py = rl_v3_get(p, i1);
    bool inside = false;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        double xi = rl_v3_get(pts[i], i0), yi = rl_v3_get(pts[i], i1);
        double xj = rl_v3_get(pts[j], i0), yj = rl_v3_get(pts[j], i1);
        if (on_segment(px, py, xj, yj, xi, yi))
            return true;
        if ((yi > py) != (yj > py)) {
            double x = xi + (py - yi) * (xj - xi) / (yj - yi);
            if (px < x)
                inside = !inside;
        }
    }
    return inside;
}

bool rl_bounds_contains(const rl_bounds *b, rl_vec3 p, double tol)
{
    if (b->has_box) {
        if (p.x < b->lo.x - tol || p.x > b->hi.x + tol || p.y < b->lo.y - tol || p.y > b->hi.y + tol ||
            p.z < b->lo.z - tol || p.z > b->hi.z + tol)
            return false;
    }
    for (int i = 0; i < b->nhalf; i++)
        if (rl_v3_dot(b->half_n[i], p) > b->half_d[i] + tol * rl_v3_len(b->half_n[i]))
            return false;
    return true;
}
