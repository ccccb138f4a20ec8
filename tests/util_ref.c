/* util_ref.c: __float128 references (contract in ref.h).
 *
 * Products of two doubles are exact in __float128 (106 <= 113 bits), so the
 * line coefficients carry only the rounding of their sums: a bound of
 * 8 u |terms| per coefficient (u = 2^-113) covers them with margin, and it
 * is propagated to the discriminant and the roots to first order.  The
 * square root is Newton's on a long double start (libquadmath is not
 * needed): two steps from 64 correct bits give the full 113.
 */
#include "ref.h"

#include <math.h>

typedef __float128 q128;

static const q128 U = (q128)1 / ((q128)(1ull << 56) * (q128)(1ull << 57));

static q128 qabs(q128 x) { return x < 0 ? -x : x; }

static q128 qsqrt(q128 x)
{
    if (x <= 0)
        return 0;
    q128 y = (q128)sqrtl((long double)x);
    for (int i = 0; i < 3; i++)
        y = (y + x / y) / 2;
    return y;
}

/* a t^2 + 2 b t + c along the line, and the magnitudes of their terms. */
static void line_coeffs(const double k[10], rl_vec3 q, rl_vec3 V, q128 c3[3], q128 m3[3])
{
    q128 qx = q.x, qy = q.y, qz = q.z, vx = V.x, vy = V.y, vz = V.z;
    q128 ta[6] = {k[0] * vx * vx, k[1] * vy * vy, k[2] * vz * vz, k[3] * vx * vy, k[4] * vx * vz, k[5] * vy * vz};
    q128 tb[9] = {k[0] * qx * vx, k[1] * qy * vy, k[2] * qz * vz, k[3] * (qx * vy + qy * vx) / 2,
                  k[4] * (qx * vz + qz * vx) / 2, k[5] * (qy * vz + qz * vy) / 2, k[6] * vx / 2, k[7] * vy / 2,
                  k[8] * vz / 2};
    q128 tc[10] = {k[0] * qx * qx, k[1] * qy * qy, k[2] * qz * qz, k[3] * qx * qy, k[4] * qx * qz,
                   k[5] * qy * qz, k[6] * qx, k[7] * qy, k[8] * qz, k[9]};
    const q128 *terms[3] = {ta, tb, tc};
    const int counts[3] = {6, 9, 10};
    for (int j = 0; j < 3; j++) {
        c3[j] = 0, m3[j] = 0;
        for (int i = 0; i < counts[j]; i++)
            c3[j] += terms[j][i], m3[j] += qabs(terms[j][i]);
    }
}

/* The roots of a t^2 + 2 b t + c (c3), each coefficient within g U times
 * the sum of its terms' magnitudes (m3). */
static void line_roots(const q128 c3[3], const q128 m3[3], q128 g, ref_roots *r)
{
    q128 a = c3[0], b = c3[1], c = c3[2];
    q128 ea = g * U * m3[0], eb = g * U * m3[1], ec = g * U * m3[2];
    r->n = 0;
    r->ambiguous = false;
    if (qabs(a) <= ea) {
        r->ambiguous = true;
        return;
    }
    q128 d = b * b - a * c;
    q128 ed = 2 * qabs(b) * eb + qabs(a) * ec + qabs(c) * ea + 4 * U * (b * b + qabs(a * c));
    if (d < -ed)
        return;
    if (d <= ed) {
        r->ambiguous = true;
        r->n = 1;
        r->tq[0] = -b / a;
        r->t[0] = (double)r->tq[0];
        r->err[0] = (double)(qsqrt(d + ed) / qabs(a) + 8 * U * qabs(b / a));
        return;
    }
    q128 sd = qsqrt(d), qq = -(b + (b >= 0 ? sd : -sd));
    q128 t1 = qq / a, t2 = c / qq;
    if (t1 > t2) {
        q128 tmp = t1;
        t1 = t2, t2 = tmp;
    }
    q128 ts[2] = {t1, t2};
    for (int i = 0; i < 2; i++) {
        r->tq[i] = ts[i];
        r->t[i] = (double)ts[i];
        /* the reference's error, plus the rounding of t to double */
        q128 e = (ec + 2 * eb * qabs(ts[i]) + ea * ts[i] * ts[i]) / (2 * sd) + 8 * U * qabs(ts[i]);
        r->err[i] = (double)e + qabs(ts[i] - (q128)r->t[i]);
    }
    r->n = 2;
}

void ref_quadric_roots(const double k[10], rl_vec3 q, rl_vec3 V, ref_roots *r)
{
    q128 c3[3], m3[3];
    line_coeffs(k, q, V, c3, m3);
    line_roots(c3, m3, 8, r);
}

/* Each term is a product of at most four __float128 roundings of exact
 * doubles (the difference q - c, the quotients by r, the products):
 * within 6 U of its value, 16 U of the magnitudes covers them and the
 * sums. */
void ref_ellipsoid_roots(rl_vec3 c, rl_vec3 rad, rl_vec3 q, rl_vec3 V, ref_roots *r)
{
    const double qa[3] = {q.x, q.y, q.z}, va[3] = {V.x, V.y, V.z}, ca[3] = {c.x, c.y, c.z}, ra[3] = {rad.x, rad.y, rad.z};
    q128 c3[3] = {0, 0, -1}, m3[3] = {0, 0, 1};
    for (int i = 0; i < 3; i++) {
        q128 d = ((q128)qa[i] - (q128)ca[i]) / ra[i], v = (q128)va[i] / ra[i];
        q128 t[3] = {v * v, d * v, d * d};
        for (int j = 0; j < 3; j++)
            c3[j] += t[j], m3[j] += qabs(t[j]);
    }
    line_roots(c3, m3, 16, r);
}

double ref_plane_t(rl_vec3 p0, rl_vec3 N, rl_vec3 q, rl_vec3 V, double *err)
{
    q128 num = ((q128)p0.x - q.x) * N.x + ((q128)p0.y - q.y) * N.y + ((q128)p0.z - q.z) * N.z;
    q128 den = (q128)V.x * N.x + (q128)V.y * N.y + (q128)V.z * N.z;
    q128 t = num / den;
    double td = (double)t;
    *err = (double)(16 * U * qabs(t)) + (double)qabs(t - (q128)td);
    return td;
}

long double ref_refract_disc(rl_vec3 V, rl_vec3 N, double n)
{
    q128 vx = V.x, vy = V.y, vz = V.z, nx = N.x, ny = N.y, nz = N.z;
    q128 nn = nx * nx + ny * ny + nz * nz;
    q128 cx = vy * nz - vz * ny, cy = vz * nx - vx * nz, cz = vx * ny - vy * nx;
    q128 vv = vx * vx + vy * vy + vz * vz;
    return (long double)(vv - (q128)n * n * (cx * cx + cy * cy + cz * cz) / nn);
}

double ref_dist(rl_vec3 p, rl_vec3 q, rl_vec3 V, q128 t)
{
    q128 dx = (q128)p.x - ((q128)q.x + (q128)V.x * t), dy = (q128)p.y - ((q128)q.y + (q128)V.y * t),
         dz = (q128)p.z - ((q128)q.z + (q128)V.z * t);
    return (double)qsqrt(dx * dx + dy * dy + dz * dz);
}
