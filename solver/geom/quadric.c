/* Quadric construction, transformation and evaluation.  A quadric is kept
 * as F11 (A), F21 (b) and D; transforms go through the homogeneous 4x4
 * matrix Q = [[A, b], [b^T, -D]], f(p) = [p 1] Q [p 1]^T, and a surface moved
 * by p' = M p + s has Q' = T^-T Q T^-1. */
#include <assert.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "geom_impl.h"
#include "rl_quadric.h"

#define U (DBL_EPSILON / 2)

static rl_quadric make(double A[3][3], rl_vec3 b, double D)
{
    rl_quadric Q;
    memcpy(Q.A, A, sizeof Q.A);
    Q.b = b;
    Q.D = D;
    return Q;
}

/* The sum of uu[i] A[i][j] vv[j] from 0, i then j, one term at a time:
 * written out, since a tracer's every quadric solve takes three of these
 * (the loop's counters were a fifth of it); the same operations in the
 * same order, so the same double. */
static double vAv(const double A[3][3], rl_vec3 u, rl_vec3 v)
{
    double s = 0;
    s += u.x * A[0][0] * v.x;
    s += u.x * A[0][1] * v.y;
    s += u.x * A[0][2] * v.z;
    s += u.y * A[1][0] * v.x;
    s += u.y * A[1][1] * v.y;
    s += u.y * A[1][2] * v.z;
    s += u.z * A[2][0] * v.x;
    s += u.z * A[2][1] * v.y;
    s += u.z * A[2][2] * v.z;
    return s;
}

static rl_vec3 Av(const double A[3][3], rl_vec3 v)
{
    return rl_v3(A[0][0] * v.x + A[0][1] * v.y + A[0][2] * v.z,
                 A[1][0] * v.x + A[1][1] * v.y + A[1][2] * v.z,
                 A[2][0] * v.x + A[2][1] * v.y + A[2][2] * v.z);
}

/* The quadric |p - c|^2 (perp part weights) built from A acting on w = p - c:
 * f = w A w^T + k0, returned in the p form. */
static rl_quadric centred(double A[3][3], rl_vec3 c, rl_vec3 lin, double k0)
{
    /* f = (p-c) A (p-c) + lin o (p-c) + k0
     *   = p A p - 2 (A c) o p + c A c + lin o p - lin o c + k0 */
    rl_vec3 Ac = Av(A, c);
    rl_vec3 b = rl_v3_scale(rl_v3_sub(lin, rl_v3_scale(Ac, 2)), 0.5);
    double D = -(vAv(A, c, c) - rl_v3_dot(lin, c) + k0);
    return make(A, b, D);
}

rl_quadric rl_quadric_sphere(rl_vec3 c, double r)
{
    double A[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    return centred(A, c, rl_v3(0, 0, 0), -r * r);
}

rl_quadric rl_quadric_ellipsoid(rl_vec3 c, rl_vec3 r)
{
    double sx = r.y * r.z, sy = r.x * r.z, sz = r.x * r.y;
    double A[3][3] = {{sx * sx, 0, 0}, {0, sy * sy, 0}, {0, 0, sz * sz}};
    double k = r.x * r.y * r.z;
    return centred(A, c, rl_v3(0, 0, 0), -k * k);
}

/* A = s I - (1 + m) a a^T pattern for the axis-symmetric kinds. */
static void axial(double A[3][3], rl_vec3 a, double diag, double along)
{
    double v[3] = {a.x, a.y, a.z};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            A[i][j] = (i == j ? diag : 0) - along * v[i] * v[j];
}

rl_quadric rl_quadric_cylinder(rl_vec3 c, rl_vec3 axis, double r)
{
    double A[3][3];
    axial(A, rl_v3_norm(axis), 1, 1);
    return centred(A, c, rl_v3(0, 0, 0), -r * r);
}

rl_quadric rl_quadric_cone(rl_vec3 apex, rl_vec3 axis, double half_angle)
{
    /* cos^2 |w|^2 - (w o a)^2: positive outside the cone. */
    double A[3][3], c2 = cos(half_angle) * cos(half_angle);
    axial(A, rl_v3_norm(axis), c2, 1);
    return centred(A, apex, rl_v3(0, 0, 0), 0);
}

rl_quadric rl_quadric_paraboloid(rl_vec3 vertex, rl_vec3 axis, double k)
{
    double A[3][3];
    rl_vec3 a = rl_v3_norm(axis);
    axial(A, a, 1, 1);
    return centred(A, vertex, rl_v3_scale(a, -k), 0);
}

rl_quadric rl_quadric_hyperboloid(rl_vec3 c, rl_vec3 axis, double r, double slope, int sheets)
{
    double A[3][3];
    axial(A, rl_v3_norm(axis), 1, 1 + slope * slope);
    return centred(A, c, rl_v3(0, 0, 0), sheets == 2 ? r * r : -r * r);
}

rl_quadric rl_quadric_from_coeffs(const double k[10])
{
    double A[3][3] = {{k[0], k[3] / 2, k[4] / 2}, {k[3] / 2, k[1], k[5] / 2}, {k[4] / 2, k[5] / 2, k[2]}};
    return make(A, rl_v3(k[6] / 2, k[7] / 2, k[8] / 2), -k[9]);
}

void rl_quadric_to_coeffs(const rl_quadric *Q, double k[10])
{
    k[0] = Q->A[0][0];
    k[1] = Q->A[1][1];
    k[2] = Q->A[2][2];
    k[3] = Q->A[0][1] + Q->A[1][0];
    k[4] = Q->A[0][2] + Q->A[2][0];
    k[5] = Q->A[1][2] + Q->A[2][1];
    k[6] = 2 * Q->b.x;
    k[7] = 2 * Q->b.y;
    k[8] = 2 * Q->b.z;
    k[9] = -Q->D;
}

/* Apply p_old = Minv p_new + s_inv to f: Q' = T^T Q T with T = [[Minv, s],[0,1]]. */
static rl_quadric pull_back(const rl_quadric *Q, const double Mi[3][3], rl_vec3 s)
{
    double H[4][4], T[4][4] = {{0}}, R[4][4] = {{0}}, out[4][4] = {{0}};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            H[i][j] = Q->A[i][j];
            T[i][j] = Mi[i][j];
        }
    }
    H[0][3] = H[3][0] = Q->b.x;
    H[1][3] = H[3][1] = Q->b.y;
    H[2][3] = H[3][2] = Q->b.z;
    H[3][3] = -Q->D;
    T[0][3] = s.x;
    T[1][3] = s.y;
    T[2][3] = s.z;
    T[3][3] = 1;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++)
                R[i][j] += H[i][k] * T[k][j];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 4; k++)
                out[i][j] += T[k][i] * R[k][j];
    double A[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            A[i][j] = 0.5 * (out[i][j] + out[j][i]);
    return make(A, rl_v3(0.5 * (out[0][3] + out[3][0]), 0.5 * (out[1][3] + out[3][1]),
                         0.5 * (out[2][3] + out[3][2])),
                -out[3][3]);
}

rl_quadric rl_quadric_translate(const rl_quadric *Q, rl_vec3 d)
{
    double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    return pull_back(Q, I, rl_v3_scale(d, -1));
}

rl_quadric rl_quadric_scale(const rl_quadric *Q, rl_vec3 s)
{
    double M[3][3] = {{1 / s.x, 0, 0}, {0, 1 / s.y, 0}, {0, 0, 1 / s.z}};
    return pull_back(Q, M, rl_v3(0, 0, 0));
}

rl_quadric rl_quadric_rotate(const rl_quadric *Q, rl_vec3 deg)
{
    /* Rotation R = Rz Ry Rx; its inverse is the transpose. */
    double ax = deg.x * RL_PI / 180, ay = deg.y * RL_PI / 180, az = deg.z * RL_PI / 180;
    double cx = cos(ax), sx = sin(ax), cy = cos(ay), sy = sin(ay), cz = cos(az), sz = sin(az);
    double Rx[3][3] = {{1, 0, 0}, {0, cx, -sx}, {0, sx, cx}};
    double Ry[3][3] = {{cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy}};
    double Rz[3][3] = {{cz, -sz, 0}, {sz, cz, 0}, {0, 0, 1}};
    double T1[3][3] = {{0}}, R[3][3] = {{0}}, Ri[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                T1[i][j] += Ry[i][k] * Rx[k][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++)
                R[i][j] += Rz[i][k] * T1[k][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Ri[i][j] = R[j][i];
    return pull_back(Q, Ri, rl_v3(0, 0, 0));
}

double rl_quadric_eval(const rl_quadric *Q, rl_vec3 p)
{
    return vAv(Q->A, p, p) + 2 * rl_v3_dot(Q->b, p) - Q->D;
}

rl_vec3 rl_quadric_grad(const rl_quadric *Q, rl_vec3 p)
{
    return rl_v3_scale(rl_v3_add(Av(Q->A, p), Q->b), 2);
}

/* Magnitudes of the line coefficients: the same sums over |terms|, so the
 * rounding error of each is at most a multiple of u (or u^2 in
 * double-double) times them. */
static void line_mags(const rl_quadric *Q, rl_ray r, double *ma, double *mb, double *mc)
{
    double absA[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            absA[i][j] = fabs(Q->A[i][j]);
    rl_vec3 av = rl_v3(fabs(r.v.x), fabs(r.v.y), fabs(r.v.z));
    rl_vec3 aq = rl_v3(fabs(r.q.x), fabs(r.q.y), fabs(r.q.z));
    rl_vec3 ab = rl_v3(fabs(Q->b.x), fabs(Q->b.y), fabs(Q->b.z));
    *ma = vAv(absA, av, av);
    *mb = vAv(absA, av, aq) + rl_v3_dot(ab, av);
    *mc = vAv(absA, aq, aq) + 2 * rl_v3_dot(ab, aq) + fabs(Q->D);
}

bool rl_quadric_line_finite(const rl_quadric *Q, rl_ray r)
{
    double ma, mb, mc;
    line_mags(Q, r, &ma, &mb, &mc);
    return isfinite(ma) && isfinite(mb) && isfinite(mc);
}

void rl_quadric_line(const rl_quadric *Q, rl_ray r, double *a, double *b, double *c)
{
    *a = vAv(Q->A, r.v, r.v);
    *b = vAv(Q->A, r.v, r.q) + rl_v3_dot(Q->b, r.v);
    *c = vAv(Q->A, r.q, r.q) + 2 * rl_v3_dot(Q->b, r.q) - Q->D;
}

/* Double-double arithmetic (hi + lo, |lo| <= u |hi|): the line coefficients
 * and the discriminant are computed to about 2^-104, from the ray's own q
 * and V.
 *
 * Why: from an origin at distance R the coefficients carry rounding of
 * order u R^2 that cancels in d = b^2 - a c, and near tangency
 * (d = delta b^2) a root's relative error is u / sqrt(delta) even from a
 * near origin.  In plain double both reach 1e-11; in double-double they are
 * squared away, and only the final rounding of t to double remains.  The
 * error-free products use fma, exact in IEEE arithmetic. */
typedef struct dd { double hi, lo; } dd;

static dd dd_two_sum(double a, double b)
{
    double s = a + b, bb = s - a;
    dd r = {s, (a - (s - bb)) + (b - bb)};
    return r;
}

static dd dd_norm(double hi, double lo)
{
    double s = hi + lo;
    dd r = {s, lo - (s - hi)};
    return r;
}

static dd dd_add(dd a, dd b)
{
    dd s = dd_two_sum(a.hi, b.hi);
    return dd_norm(s.hi, s.lo + a.lo + b.lo);
}

static dd dd_prod(double a, double b)
{
    double p = a * b;
    dd r = {p, fma(a, b, -p)};
    return r;
}

static dd dd_mul_d(dd a, double b)
{
    dd p = dd_prod(a.hi, b);
    return dd_norm(p.hi, p.lo + a.lo * b);
}

static dd dd_mul(dd a, dd b)
{
    dd p = dd_prod(a.hi, b.hi);
    return dd_norm(p.hi, p.lo + a.hi * b.lo + a.lo * b.hi);
}

static dd dd_neg(dd a)
{
    dd r = {-a.hi, -a.lo};
    return r;
}

static dd dd_div(dd a, dd b)
{
    double q1 = a.hi / b.hi;
    dd r = dd_add(a, dd_neg(dd_mul_d(b, q1)));
    double q2 = r.hi / b.hi;
    return dd_norm(q1, q2);
}

static dd dd_sqrt(dd a)
{
    if (!(a.hi > 0)) {
        dd z = {0, 0};
        return z;
    }
    double s = sqrt(a.hi);
    dd e = dd_add(a, dd_neg(dd_prod(s, s)));
    return dd_norm(s, e.hi / (2 * s));
}

/* u F11 w in double-double: the nonzero entries' terms from {0, 0}, i then
 * j, written out as vAv is. */
#define DD_TERM(s, ui, a, wj) ((a) != 0 ? dd_add(s, dd_mul_d(dd_prod(ui, a), wj)) : (s))
static dd dd_form(const double A[3][3], rl_vec3 u, rl_vec3 w)
{
    dd s = {0, 0};
    s = DD_TERM(s, u.x, A[0][0], w.x);
    s = DD_TERM(s, u.x, A[0][1], w.y);
    s = DD_TERM(s, u.x, A[0][2], w.z);
    s = DD_TERM(s, u.y, A[1][0], w.x);
    s = DD_TERM(s, u.y, A[1][1], w.y);
    s = DD_TERM(s, u.y, A[1][2], w.z);
    s = DD_TERM(s, u.z, A[2][0], w.x);
    s = DD_TERM(s, u.z, A[2][1], w.y);
    s = DD_TERM(s, u.z, A[2][2], w.z);
    return s;
}
#undef DD_TERM

static dd dd_dot(rl_vec3 a, rl_vec3 b)
{
    return dd_add(dd_add(dd_prod(a.x, b.x), dd_prod(a.y, b.y)), dd_prod(a.z, b.z));
}

/* Whether the double-double path below is certain to find no root: the
 * line misses the quadric by more than plain doubles can blur.  Most rays
 * that meet a quadric's box miss the quadric, and this costs a tenth of
 * that path.  The coefficients a, b, c in doubles carry at most 16 u of
 * their magnitudes ma, mb, mc (13 terms, 3-products and sums: gamma_16;
 * line_mags' own sums are within gamma_11 of the exact ones); Ea = 32 u ma
 * covers both, 2^-1000 any underflow.  Then |a| > 2 Ea keeps the path off
 * its linear branches (|a.hi| > 64 u^2 ma there), and d = b^2 - a c below
 * -2 Ed - 4 ed', Ed bounding the doubles' d against the exact one and ed'
 * the path's own tolerance ed (from |a| + Ea, ...), puts the path's d.hi
 * below -ed: its miss.  Non-finite values fail the tests (no verdict). */
/* u A w in doubles, written out (a loop was a third of it). */
static double form(const double A[3][3], rl_vec3 u, rl_vec3 w)
{
    return u.x * (A[0][0] * w.x + A[0][1] * w.y + A[0][2] * w.z) + u.y * (A[1][0] * w.x + A[1][1] * w.y + A[1][2] * w.z) +
           u.z * (A[2][0] * w.x + A[2][1] * w.y + A[2][2] * w.z);
}

static bool certain_miss(const rl_quadric *Q, rl_ray r, double ma, double mb, double mc)
{
    const double tiny = 0x1p-1000, g2 = 64 * U * U;
    double a = form(Q->A, r.v, r.v), b = form(Q->A, r.v, r.q) + rl_v3_dot(Q->b, r.v);
    double c = form(Q->A, r.q, r.q) + 2 * rl_v3_dot(Q->b, r.q) - Q->D;
    double Ea = 32 * U * ma + tiny, Eb = 32 * U * mb + tiny, Ec = 32 * U * mc + tiny;
    if (!(fabs(a) > 2 * Ea))
        return false;
    double fa = fabs(a) + Ea, fb = fabs(b) + Eb, fc = fabs(c) + Ec;
    double d = b * b - a * c;
    double Ed = 2 * fb * Eb + Eb * Eb + fa * Ec + fc * Ea + Ea * Ec + 3 * U * (b * b + fabs(a * c)) + tiny;
    double ed = 2 * fb * (g2 * mb) + fa * (g2 * mc) + fc * (g2 * ma) + 8 * U * U * (fb * fb + fa * fc) + tiny;
    return d + 2 * Ed + 4 * ed < 0;
}

int rl_quadric_roots(const rl_quadric *Q, rl_ray r, double t[2], double err[2], bool *tangent)
{
    assert(Q && t && err && tangent);
    if (tangent)
        *tangent = false;
    double ma, mb, mc;
    line_mags(Q, r, &ma, &mb, &mc);
    if (!isfinite(ma) || !isfinite(mb) || !isfinite(mc) || certain_miss(Q, r, ma, mb, mc))
        return 0;
    dd a = dd_form(Q->A, r.v, r.v);
    dd b = dd_add(dd_form(Q->A, r.v, r.q), dd_dot(Q->b, r.v));
    dd minus_D = {-Q->D, 0};
    dd c = dd_add(dd_add(dd_form(Q->A, r.q, r.q), dd_mul_d(dd_dot(Q->b, r.q), 2)), minus_D);
    /* Error of each coefficient: ~16 double-double operations on terms of
     * the magnitudes m*; g2 covers them with a wide margin. */
    const double g2 = 64 * U * U;
    double ea = g2 * ma, eb = g2 * mb, ec = g2 * mc;
    if (fabs(a.hi) <= ea && fabs(b.hi) <= eb && fabs(c.hi) <= ec)
        return 0; /* the line lies in the surface: no isolated crossing */
    if (fabs(a.hi) <= ea) {
        /* Linear: 2 b t + c = 0 (a ray along a cylinder's axis, parallel to
         * a cone's generator, along a paraboloid's axis). */
        if (fabs(b.hi) <= eb)
            return 0;
        dd tt = dd_div(dd_neg(c), dd_mul_d(b, 2));
        t[0] = tt.hi;
        err[0] = (ec + 2 * eb * fabs(t[0])) / fabs(2 * b.hi) + U * fabs(t[0]);
        return isfinite(t[0]) ? 1 : 0;
    }
    dd d = dd_add(dd_mul(b, b), dd_neg(dd_mul(a, c)));
    double ed = 2 * fabs(b.hi) * eb + fabs(a.hi) * ec + fabs(c.hi) * ea + 8 * U * U * (b.hi * b.hi + fabs(a.hi * c.hi));
    if (d.hi < 0 && -d.hi > ed)
        return 0;
    if (d.hi <= ed) {
        /* Tangent within (double-double) rounding: one double root, a hit. */
        dd tt = dd_div(dd_neg(b), a);
        t[0] = tt.hi;
        err[0] = sqrt((d.hi > 0 ? d.hi : 0) + ed) / fabs(a.hi) + U * fabs(t[0]);
        if (tangent)
            *tangent = true;
        return 1;
    }
    dd sd = dd_sqrt(d);
    dd q = dd_neg(b.hi >= 0 ? dd_add(b, sd) : dd_add(b, dd_neg(sd)));
    rl_store_sorted(t, dd_div(q, a).hi, dd_div(c, q).hi);
    /* First order in the coefficient errors, plus the rounding to double. */
    for (int i = 0; i < 2; i++)
        err[i] = (ec + 2 * eb * fabs(t[i]) + ea * t[i] * t[i]) / (2 * sd.hi) + U * fabs(t[i]);
    return 2;
}
