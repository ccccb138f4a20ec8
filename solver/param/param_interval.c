/* param_interval.c: guaranteed ray / parametric-surface intersection.
 *
 * Branch and bound over boxes X = T x U x W of (t, u, v), starting from
 * [t0, t1] x domain, on F(t,u,v) = p(u,v) - q - V t = 0:
 *  - exclusion: if the interval enclosure F(X) misses 0 in one component,
 *    X holds no solution (inclusion property of rl_iv_*);
 *  - Krawczyk: with c = mid X, Y ~ (mid F'(X))^-1 and the interval Jacobian
 *    F'(X) = [-V, p_u, p_v],  K(X) = c - Y F(c) + (I - Y F'(X)) (X - c)
 *    holds every solution in X; K inside X proves exactly one (then K is
 *    iterated to narrow it, quadratically), K disjoint from X proves none,
 *    otherwise X is cut to X n K and bisected.
 * Krawczyk is applied to X inflated by a few percent so a solution on a
 * face shared by two boxes is still certified (by both: the merge by t
 * keeps one).  A certified box whose midpoint leaves the domain (reached
 * through the inflation) is dropped: this method answers for the bounded
 * surface.  Boxes that get as small as eps (in units of F) without a
 * decision are reported RL_PSOL_UNRESOLVED: tangency, a singular point of
 * p (a pole, where p_v = 0), a cluster.  An infinite span is first closed
 * by the slab test of the ray against the enclosure of p over the domain.
 *
 * The bisection cuts the side with the largest width times the largest
 * |column| of F'(X), i.e. the variable that moves F the most.
 *
 * Order and budget.  Boxes are taken best-first by their lowest t (a heap;
 * with a tree, a second one for its nodes, and the lower top goes first),
 * so the earliest solutions are settled first; a first-hit query
 * (opts->first_only) stops as soon as no box left can hold anything before
 * the first solution found.  A box is given up as unresolved once it is
 * smaller than the resolution floor max(eps, 1e-10 x the surface's size)
 * in units of F: near a tangency the boxes along the touching curve would
 * otherwise eat the whole budget (seen: 200000 boxes spent at a grazing
 * point at t = 13 while a clean crossing at t = 0.08 waited).
 *
 * Narrowing.  A certified box is shrunk by Krawczyk steps while they gain,
 * then the solution is polished by point Newton inside it and proven again
 * on a tiny box around the polished point (epsilon-inflation), so the
 * reported t is good to rounding and err is a proven bound, not the width
 * at which Krawczyk's linear phase stalled.
 *
 * With a patch tree (opts->tree, rl_param_tree.h) the heap starts from
 * the tree's root node instead of the whole box: a node pops into the
 * children its line meets, a leaf into the same Krawczyk step as any box,
 * from the enclosures the tree stores (step_leaf; why it loses nothing:
 * solver/accel/accel_patch.c).  A box certified there is polished Newton
 * first (narrow_fast), the full narrowing only where that fails.
 *
 * Cost.  The Krawczyk operator's third term is one magnitude bound per
 * row (krawczyk_at), Y and Newton's steps come from the adjugate
 * (inverse3): rounding is paid once per bound, not per operation, and a
 * leaf undecided by its first step gets up to four more on the stored F'
 * before the bisection with fresh enclosures.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "param_heap.h"
#include "param_impl.h"
#include "rl_param_tree.h"
#include "rl_status.h"

#define IV_DEFAULT_BUDGET 200   /* thousands of boxes */
#define IV_HEAP_MAX (1u << 20)   /* boxes waiting at once (64 MiB) */
#define IV_NARROW_ITER 40

/* lvl < 0: a box of (t, u, v); else the tree's node (lvl, i, j), x[0] the
 * ray's span in its box and x[1], x[2] its patch. */
typedef struct box {
    rl_interval x[3];
    int lvl, i, j;
} box;

typedef struct ctx {
    const rl_param_fn *fn;
    rl_vec3 q, V;
    rl_param_stats *st;
    /* node_span's per-ray constants: q, 1 / V, and whether every |V_i|
     * is at least 1e-20 and every |q_i| below 1e270 (else every node
     * takes span_in) */
    double qa[3], inv[3];
    bool fast;
} ctx;

/* x - w, rounded to nearest, is below x - e for every e <= u (|r| + |x|)
 * (u = 2^-53) when w = 2 u (|r| + |x|) (1 + 2^-40) + 1e-300: an end x
 * computed from r by one more rounding, each within u of its result,
 * moved outside: x - w + u |x - w| <= x - e.  lower/upper: which way. */
static inline double out_lo(double r, double x)
{
    return x - (DBL_EPSILON * (1 + 0x1p-40) * (fabs(r) + fabs(x)) + 1e-300);
}

static inline double out_hi(double r, double x)
{
    return x + (DBL_EPSILON * (1 + 0x1p-40) * (fabs(r) + fabs(x)) + 1e-300);
}

/* q + V t over t, outward: each end a = V t_end, l = q + a in round to
 * nearest, l within u (|a| + |l|) of its value (out_lo, out_hi); an
 * infinite or NaN end (V, q or t not finite) takes the rounded interval
 * arithmetic.  Why: the hot loops call this per box and per centre, where
 * the six directed roundings of rl_iv_add and rl_iv_mul_point were 3 % of
 * a render. */
static rl_interval lin(double q, double V, rl_interval t)
{
    double a = V * t.lo, b = V * t.hi;
    if (!(isfinite(a) && isfinite(b) && isfinite(q)) || rl_iv_is_empty(t))
        return rl_iv_add(rl_iv_point(q), rl_iv_mul_point(V, t));
    if (a > b) {
        double w = a;
        a = b, b = w;
    }
    return rl_iv(out_lo(a, q + a), out_hi(b, q + b));
}

/* F over X; with M non-NULL also F'(X) row-major (rows: x y z). */
static void enclose(const ctx *c, const box *X, rl_interval F[3], rl_interval M[9])
{
    rl_interval P[3], PU[3], PW[3];
    c->fn->eval_iv(c->fn->ctx, X->x[1], X->x[2], P, M ? PU : NULL, M ? PW : NULL);
    c->st->iv_evals++;
    double q[3] = {c->q.x, c->q.y, c->q.z}, V[3] = {c->V.x, c->V.y, c->V.z};
    for (int i = 0; i < 3; i++) {
        F[i] = rl_iv_sub(P[i], lin(q[i], V[i], X->x[0]));
        if (M) {
            M[3 * i] = rl_iv_point(-V[i]);
            M[3 * i + 1] = PU[i];
            M[3 * i + 2] = PW[i];
        }
    }
}

/* F at the point x, enclosed: from fn->eval_err where it gives a bound
 * (a few times a value's cost), else fn->eval_iv at the point. */
static void enclose_point(const ctx *c, const double x[3], rl_interval F[3])
{
    const rl_param_fn *fn = c->fn;
    rl_interval P[3];
    double p[3], e[3];
    c->st->iv_evals++;
    if (fn->eval_err && fn->eval_err(fn->ctx, x[1], x[2], p, e, NULL, NULL))
        for (int i = 0; i < 3; i++)
            P[i] = rl_iv_around(p[i], e[i]);
    else
        fn->eval_iv(fn->ctx, rl_iv_point(x[1]), rl_iv_point(x[2]), P, NULL, NULL);
    const double q[3] = {c->q.x, c->q.y, c->q.z}, V[3] = {c->V.x, c->V.y, c->V.z};
    for (int i = 0; i < 3; i++)
        F[i] = rl_iv_sub(P[i], lin(q[i], V[i], rl_iv_point(x[0])));
}

static bool excludes_zero(const rl_interval F[3])
{
    for (int i = 0; i < 3; i++)
        if (rl_iv_is_empty(F[i]) || !rl_iv_contains(F[i], 0.0))
            return true;
    return false;
}


/* Widths in units of F: how far each side can move F. */
static void scaled_widths(const box *X, const rl_interval M[9], double s[3])
{
    for (int k = 0; k < 3; k++) {
        double m = rl_fmax(rl_iv_mag(M[k]), rl_fmax(rl_iv_mag(M[3 + k]), rl_iv_mag(M[6 + k])));
        s[k] = rl_iv_width(X->x[k]) * (m > 0 ? m : 1);
    }
}

enum { K_NONE, K_UNIQUE, K_CONTRACT, K_FAIL };

/* Y ~ a^-1 by the adjugate over the determinant, a tenth of an LU;
 * false when a is singular by rl_solve3's limit (1-norm condition above
 * 1 / (64 eps)).  Its uses need no more than an approximate inverse: any
 * Y gives a valid Krawczyk step (only its contraction depends on Y), and
 * Newton's steps correct themselves. */
static bool inverse3(const double a[9], double Y[9])
{
    double c0 = a[4] * a[8] - a[5] * a[7], c1 = a[5] * a[6] - a[3] * a[8], c2 = a[3] * a[7] - a[4] * a[6];
    double det = a[0] * c0 + a[1] * c1 + a[2] * c2;
    if (!(fabs(det) > 0) || !isfinite(det))
        return false;
    double r = 1 / det;
    Y[0] = c0 * r, Y[1] = (a[2] * a[7] - a[1] * a[8]) * r, Y[2] = (a[1] * a[5] - a[2] * a[4]) * r;
    Y[3] = c1 * r, Y[4] = (a[0] * a[8] - a[2] * a[6]) * r, Y[5] = (a[2] * a[3] - a[0] * a[5]) * r;
    Y[6] = c2 * r, Y[7] = (a[1] * a[6] - a[0] * a[7]) * r, Y[8] = (a[0] * a[4] - a[1] * a[3]) * r;
    double na = 0, ny = 0;
    for (int j = 0; j < 3; j++) {
        na = rl_fmax(na, fabs(a[j]) + fabs(a[3 + j]) + fabs(a[6 + j]));
        ny = rl_fmax(ny, fabs(Y[j]) + fabs(Y[3 + j]) + fabs(Y[6 + j]));
    }
    double k = na * ny;
    return isfinite(k) && k <= 1.0 / (64 * DBL_EPSILON);
}

/* Y ~ (mid M)^-1; false when mid M is singular. */
static bool mid_inverse(const rl_interval M[9], double Y[9])
{
    double a[9];
    for (int i = 0; i < 9; i++)
        a[i] = rl_iv_mid(M[i]);
    return inverse3(a, Y);
}

/* Upper bound of max |a - m| over a = [lo, hi]: each difference is
 * within u of its value (RN), krawczyk_at's final factor covers that; a
 * NaN (an infinite end, m NaN) gives INFINITY, never a small radius.
 * Comparisons, not fmax (a call, and fmax drops a NaN). */
static inline double radius_of(rl_interval a, double m)
{
    double r1 = a.hi - m, r2 = m - a.lo, r = r1 > r2 ? r1 : r2;
    return r >= 0 ? r : r == r ? 0 : INFINITY;
}

#define U_ 1.1102230246251565e-16 /* 2^-53, the unit roundoff */

/* K(X) = c - Y F(c) + (I - Y M)(X - c) for any c in X, Fc enclosing F(c):
 * see krawczyk().  c - Y mid F(c) in round to nearest, off by at most
 * gamma_4 (|c| + sum_j |y_ij mid F_j|), and Y (F(c) - mid F(c)) within
 * sum_j |y_ij| rad F_j; the third term
 * as [-b, b], b_i = sum_l mag(R_il) d_l, R = I - Y M, d = mag(X - c): for
 * every J in M and x in X, |((I - Y J)(x - c))_i| <= b_i.  With M = m +-
 * rad (m its middles), |R_il| <= |e_il| + sum_j |y_ij| rad_jl, e = I - Y m
 * computed in floating point, off by at most gamma_4 (delta_il + sum_j
 * |y_ij m_jl|) (a dot product of four terms, RN).  Every sum is of
 * nonnegative terms, so each computed one is within gamma_n (n < 20) of
 * its value: the factor 1 + 64 u and 1e-300 (underflow: 2^-1075 a
 * product) put it above; k = [a - E, a + E] rounded outward, E the sum
 * of the three bounds.  No interval product instead of forty-five, the
 * same K to a few ulps; a bound or centre that is not finite (an
 * overflow, NaN) gives no information, not an exclusion.
 *
 * In two parts: krawczyk_mag, the bound R[3 i + l] = mag_il of |I - Y M|,
 * which depends on M and Y only, so the repeated steps on one F' (again,
 * newton_proof) compute it once; krawczyk_r, the step from it. */
static void krawczyk_mag(const rl_interval M[9], const double Y[9], double R[9])
{
    double m[9], rad[9];
    for (int n = 0; n < 9; n++) {
        m[n] = rl_iv_mid(M[n]);
        rad[n] = radius_of(M[n], m[n]);
    }
    const double grow = 1 + 64 * U_, tiny = 1e-300, gam = 8 * U_;
    for (int i = 0; i < 3; i++) {
        const double *y = &Y[3 * i];
        for (int l = 0; l < 3; l++) {
            double e = i == l ? 1.0 : 0.0, sum = e, r = 0;
            for (int j = 0; j < 3; j++) {
                e -= y[j] * m[3 * j + l];
                sum += fabs(y[j] * m[3 * j + l]);
                r += fabs(y[j]) * rad[3 * j + l];
            }
            R[3 * i + l] = (fabs(e) + gam * sum + r) * grow + tiny;
        }
    }
}

/* krawczyk_at with the bound R of krawczyk_mag(M, Y). */
static int krawczyk_r(const box *X, const double R[9], const double Y[9], const double cx[3],
                      const rl_interval Fc[3], box *K)
{
    bool inside = true;
    double d[3], mf[3], rf[3];
    for (int l = 0; l < 3; l++) {
        if (rl_iv_is_empty(Fc[l]))
            return K_FAIL;
        d[l] = radius_of(X->x[l], cx[l]);
        mf[l] = rl_iv_mid(Fc[l]);
        rf[l] = radius_of(Fc[l], mf[l]);
    }
    const double grow = 1 + 64 * U_, tiny = 1e-300, gam = 8 * U_;
    for (int i = 0; i < 3; i++) {
        const double *y = &Y[3 * i];
        /* c - Y F(c): a = c - Y mid F(c) in RN, off by gamma_4 (|c| +
         * sum |y mid F|), and Y (F(c) - mid F(c)) within sum |y| rad */
        double a = cx[i], sa = fabs(cx[i]), ra = 0;
        for (int j = 0; j < 3; j++) {
            a -= y[j] * mf[j];
            sa += fabs(y[j] * mf[j]);
            ra += fabs(y[j]) * rf[j];
        }
        double b = R[3 * i] * d[0] + R[3 * i + 1] * d[1] + R[3 * i + 2] * d[2];
        b = (b * grow + gam * sa + ra) * grow + tiny;
        rl_interval k = rl_iv(rl_iv_dn_(a - b), rl_iv_up_(a + b));
        if (!(b <= 1.7976931348623157e308) || !isfinite(a))
            k = rl_iv(-INFINITY, INFINITY); /* an overflow, NaN: the whole line */
        inside = inside && k.lo > X->x[i].lo && k.hi < X->x[i].hi;
        K->x[i] = rl_iv_intersect(k, X->x[i]);
        if (rl_iv_is_empty(K->x[i]))
            return K_NONE;
    }
    return inside ? K_UNIQUE : K_CONTRACT;
}

static int krawczyk_at(const box *X, const rl_interval M[9], const double Y[9], const double cx[3],
                       const rl_interval Fc[3], box *K)
{
    double R[9];
    krawczyk_mag(M, Y, R);
    return krawczyk_r(X, R, Y, cx, Fc, K);
}

/* One Krawczyk step on X: *K gets X n K(X).  Returns K_NONE (no solution
 * in X), K_UNIQUE (K(X) strictly inside X: exactly one), K_CONTRACT, or
 * K_FAIL (mid F'(X) singular: no information). */
static int krawczyk(const ctx *c, const box *X, const rl_interval M[9], box *K)
{
    double Y[9], cx[3];
    if (!mid_inverse(M, Y))
        return K_FAIL;
    for (int k = 0; k < 3; k++)
        cx[k] = rl_iv_mid(X->x[k]);
    rl_interval Fc[3];
    enclose_point(c, cx, Fc);
    K->lvl = -1;
    return krawczyk_at(X, M, Y, cx, Fc, K);
}

static box inflate(const box *X)
{
    box E = *X;
    for (int k = 0; k < 3; k++)
        E.x[k] = rl_param_inflate(X->x[k]);
    return E;
}

static double max3(const double s[3]) { return rl_fmax(s[0], rl_fmax(s[1], s[2])); }

/* Krawczyk steps on a box proven to hold exactly one solution, while they
 * gain. */
static void narrow_krawczyk(const ctx *c, box *X, double eps)
{
    for (int n = 0; n < IV_NARROW_ITER; n++) {
        rl_interval F[3], M[9];
        double s[3], s2[3];
        enclose(c, X, F, M);
        scaled_widths(X, M, s);
        if (max3(s) <= eps && rl_iv_width(X->x[0]) <= eps)
            break;
        box K;
        if (krawczyk(c, X, M, &K) == K_FAIL)
            break;
        scaled_widths(&K, M, s2);
        *X = K;
        if (max3(s2) > 0.5 * max3(s))
            break; /* linear phase or rounding floor: polish instead */
    }
}

/* Point Newton from x, kept inside X (the unique solution is there, and
 * Newton converges to it from close enough): false when a step leaves X
 * or the Jacobian is singular.  It stops at a step below 4 ulps; with ps
 * (narrow_fast, which also gets max |p| of the last point there) already
 * after a step below 1e-9 (|x| + X's width): the error left is about the
 * square of that step, far inside the 8-ulp proof box, and a point not
 * good enough only fails the proof (then the full narrowing runs). */
static bool newton_in(const ctx *c, const box *X, double x[3], double *ps)
{
    for (int it = 0; it < 12; it++) {
        rl_vec3 p, pu, pv;
        c->fn->eval(c->fn->ctx, x[1], x[2], &p, &pu, &pv);
        c->st->evals++;
        if (ps)
            *ps = rl_fmax(fabs(p.x), rl_fmax(fabs(p.y), fabs(p.z)));
        double F[3] = {p.x - c->q.x - c->V.x * x[0], p.y - c->q.y - c->V.y * x[0], p.z - c->q.z - c->V.z * x[0]};
        double J[9] = {-c->V.x, pu.x, pv.x, -c->V.y, pu.y, pv.y, -c->V.z, pu.z, pv.z}, Y[9], dx[3];
        if (!inverse3(J, Y))
            return false;
        for (int k = 0; k < 3; k++)
            dx[k] = -(Y[3 * k] * F[0] + Y[3 * k + 1] * F[1] + Y[3 * k + 2] * F[2]);
        double y[3] = {x[0] + dx[0], x[1] + dx[1], x[2] + dx[2]};
        for (int k = 0; k < 3; k++)
            if (!rl_iv_contains(X->x[k], y[k]))
                return false;
        bool small = true, quadratic = ps != NULL;
        for (int k = 0; k < 3; k++) {
            small = small && fabs(dx[k]) <= 4 * DBL_EPSILON * (fabs(y[k]) + 1e-300);
            quadratic = quadratic && fabs(dx[k]) <= 1e-9 * (fabs(y[k]) + rl_iv_width(X->x[k]));
            x[k] = y[k];
        }
        if (small || quadratic)
            break;
    }
    return true;
}

/* Prove a tiny box around x: K(B) inside B means a solution in B, the one
 * solution of X.  B's half-sides are r (|x_k| + scale_k), scale NULL: the
 * old 1e-3 of X's sides; grow r from r0 until it works (X becomes K(B):
 * true) or B reaches X (false, X as it was).  M0: an enclosure of F' over
 * X (so over B) to use instead of evaluating one over B; NULL: evaluate. */
static bool prove_near(const ctx *c, box *X, const double x[3], double r0, const double *scale, const rl_interval *M0)
{
    /* with M0 one box only: a wider one would widen err with M0's width */
    for (double r = r0; r < (M0 ? 2 * r0 : 1); r *= 16) {
        box B;
        bool whole = true;
        for (int k = 0; k < 3; k++) {
            double sk = scale ? scale[k] : 1e-3 * (rl_iv_width(X->x[k]) + 1e-300);
            double d = r * (fabs(x[k]) + sk);
            B.x[k] = rl_iv_intersect(rl_iv(x[k] - d, x[k] + d), X->x[k]);
            whole = whole && B.x[k].lo <= X->x[k].lo && B.x[k].hi >= X->x[k].hi;
        }
        if (whole)
            return false;
        rl_interval F[3], M[9];
        box K;
        if (!M0)
            enclose(c, &B, F, M);
        if (krawczyk(c, &B, M0 ? M0 : M, &K) == K_UNIQUE) {
            *X = K;
            return true;
        }
    }
    return false;
}

/* Narrow a box proven to hold exactly one solution: Krawczyk, then polish
 * and prove again, so that err is a proven bound good to rounding. */
static void narrow(const ctx *c, box *X, double eps)
{
    narrow_krawczyk(c, X, eps);
    double x[3] = {rl_iv_mid(X->x[0]), rl_iv_mid(X->x[1]), rl_iv_mid(X->x[2])};
    if (newton_in(c, X, x, NULL))
        prove_near(c, X, x, 8 * DBL_EPSILON, NULL, NULL);
}

/* The same, Newton first: from a patch-sized box Newton mostly converges
 * at once, and then the Krawczyk steps (an interval evaluation each) buy
 * nothing.  The proof box is scaled to where F's rounding puts the
 * solution: in t, eps (|p| + |q|) / |V| (|p| at Newton's last point,
 * a step of a few ulps from x: a scale, not a bound) (not |t|: a shadow ray's own
 * surface is at t ~ 0, and a box relative to t, or to a patch-sized X,
 * came out 1e4 times wider than the old narrowing's and put that root on
 * the wrong side of tmin); in u, v the domain's size.  A proof no tighter
 * than that scale allows, a Newton step out of X or a failed proof leave
 * X as it was for the full narrowing: err is proven either way. */
static void narrow_fast(const ctx *c, box *X, double eps, const rl_interval M[9])
{
    double x[3] = {rl_iv_mid(X->x[0]), rl_iv_mid(X->x[1]), rl_iv_mid(X->x[2])};
    double ps = 0;
    if (newton_in(c, X, x, &ps)) {
        double qs = rl_fmax(fabs(c->q.x), rl_fmax(fabs(c->q.y), fabs(c->q.z)));
        double vs = rl_fmax(fabs(c->V.x), rl_fmax(fabs(c->V.y), fabs(c->V.z)));
        double scale[3] = {(ps + qs) / vs, c->fn->umax - c->fn->umin, c->fn->vmax - c->fn->vmin};
        /* First with the F' that proved X (valid over any part of it): B
         * is so small that its looseness adds ~0.1 of B's width to K(B),
         * no more than the rounding of F(c) does, and it saves the
         * evaluation over B; then with F' over B itself. */
        for (int fresh = 0; fresh < 2; fresh++) {
            box B = *X;
            if (prove_near(c, &B, x, 8 * DBL_EPSILON, scale, fresh ? NULL : M) &&
                0.5 * rl_iv_width(B.x[0]) <= 4096 * DBL_EPSILON * (fabs(x[0]) + scale[0])) {
                *X = B;
                return;
            }
        }
    }
    narrow(c, X, eps);
}

/* Newton's point and what was evaluated there, for emit_at. */
typedef struct newton_pt {
    double x[3], F[3], err;
    rl_vec3 pu, pv;
} newton_pt;

/* Newton's values at x: p within e (eval_err) when err, else eval's,
 * e unset; false where eval_err has no bound. */
static bool newton_eval(const rl_param_fn *fn, const double x[3], bool err, double p[3], double e[3], rl_vec3 *pu,
                        rl_vec3 *pv)
{
    if (err)
        return fn->eval_err(fn->ctx, x[1], x[2], p, e, pu, pv);
    rl_vec3 P;
    fn->eval(fn->ctx, x[1], x[2], &P, pu, pv);
    p[0] = P.x, p[1] = P.y, p[2] = P.z;
    return true;
}

/* narrow_fast without its two extra evaluations, where fn->eval_err
 * gives certified point values: Newton from X's middle on those values,
 * and at the iterate x whose step is down to the rounding scale of
 * narrow_fast (in t (|p| + |q|) / |V|, in u, v the domain's size) the
 * same evaluation proves the solution: with Fc the enclosure of F(x), M
 * (F' over a box holding X, so over any part of X) and Y the inverse of
 * mid M, K(B) of a box B about x, inside B, holds the one solution of X
 * (Krawczyk, krawczyk_at).  B's half-sides: twice Newton's step and the
 * spread its inverse puts on Fc, and 8 ulps of the scale, so K(B), about
 * x + step, fits when (I - Y M) contracts.  The point reported is
 * K's middle, as everywhere (err half its width in t), with the partials
 * and the residual F of that evaluation at x, a few ulps away.  false (X
 * as it was) when no bound is known, Newton leaves X, the proof fails or
 * is no tighter than narrow_fast's: narrow_fast then.  Y0, R0: mid M's
 * inverse and its krawczyk_mag bound where the caller has them (NULL:
 * computed here). */
static bool newton_proof(const ctx *c, box *X, const rl_interval M[9], const double *Y0, const double *R0,
                         newton_pt *pt)
{
    const rl_param_fn *fn = c->fn;
    if (!fn->eval_err)
        return false;
    const double q[3] = {c->q.x, c->q.y, c->q.z}, V[3] = {c->V.x, c->V.y, c->V.z};
    double qs = rl_fmax(fabs(q[0]), rl_fmax(fabs(q[1]), fabs(q[2])));
    double vs = rl_fmax(fabs(V[0]), rl_fmax(fabs(V[1]), fabs(V[2])));
    double x[3] = {rl_iv_mid(X->x[0]), rl_iv_mid(X->x[1]), rl_iv_mid(X->x[2])};
    /* The certified values cost more than eval's: they are asked for only
     * where the step is expected at the rounding scale (the steps' ratio
     * predicts the next; a wrong guess costs one evaluation more, or none
     * saved), and the proof always runs on them. */
    bool err = false;
    double s_prev = 0;
    for (int it = 0; it < 12; it++) {
        double p[3], e[3], F[3], Y[9], dx[3];
        rl_vec3 pu, pv;
        if (!newton_eval(fn, x, err, p, e, &pu, &pv))
            return false;
        c->st->evals++;
        for (int i = 0; i < 3; i++)
            F[i] = p[i] - q[i] - V[i] * x[0];
        double J[9] = {-V[0], pu.x, pv.x, -V[1], pu.y, pv.y, -V[2], pu.z, pv.z};
        if (!inverse3(J, Y))
            return false;
        double ps = rl_fmax(fabs(p[0]), rl_fmax(fabs(p[1]), fabs(p[2])));
        double scale[3] = {(ps + qs) / vs, fn->umax - fn->umin, fn->vmax - fn->vmin};
        bool tiny = true;
        double sn = 0;  /* the step in units of the rounding scale's base */
        for (int k = 0; k < 3; k++) {
            dx[k] = -(Y[3 * k] * F[0] + Y[3 * k + 1] * F[1] + Y[3 * k + 2] * F[2]);
            tiny = tiny && fabs(dx[k]) <= 8 * DBL_EPSILON * (fabs(x[k]) + scale[k]);
            sn = rl_fmax(sn, fabs(dx[k]) / (fabs(x[k]) + scale[k]));
        }
        if (tiny && !err) {
            err = true;  /* the same point again, certified */
            it--;
            continue;
        }
        if (tiny) {
            rl_interval Fc[3];
            double rf[3];
            for (int i = 0; i < 3; i++) {
                Fc[i] = rl_iv_sub(rl_iv_around(p[i], e[i]), lin(q[i], V[i], rl_iv_point(x[0])));
                rf[i] = 0.5 * rl_iv_width(Fc[i]);
            }
            /* mid M's inverse, not the point Jacobian's: J(x) may sit
             * at a corner of M, and I - Y M is then up to twice as wide */
            double Yo[9], Ro[9];
            const double *Ym = Y0, *Rm = R0;
            if (!Ym || !Rm) {
                if (!mid_inverse(M, Yo))
                    return false;
                krawczyk_mag(M, Yo, Ro);
                Ym = Yo, Rm = Ro;
            }
            box B, K;
            B.lvl = K.lvl = -1;
            for (int k = 0; k < 3; k++) {
                double yr = fabs(Y[3 * k]) * rf[0] + fabs(Y[3 * k + 1]) * rf[1] + fabs(Y[3 * k + 2]) * rf[2];
                double d = 2 * fabs(dx[k]) + 2 * yr + 8 * DBL_EPSILON * (fabs(x[k]) + scale[k]);
                B.x[k] = rl_iv_intersect(rl_iv(x[k] - d, x[k] + d), X->x[k]);
            }
            if (krawczyk_r(&B, Rm, Ym, x, Fc, &K) != K_UNIQUE ||
                !(0.5 * rl_iv_width(K.x[0]) <= 4096 * DBL_EPSILON * (fabs(x[0]) + scale[0])))
                return false;
            *X = K;
            *pt = (newton_pt){{rl_iv_mid(K.x[0]), rl_iv_mid(K.x[1]), rl_iv_mid(K.x[2])}, {F[0], F[1], F[2]},
                              0.5 * rl_iv_width(K.x[0]) + DBL_EPSILON * fabs(rl_iv_mid(K.x[0])), pu, pv};
            return true;
        }
        for (int k = 0; k < 3; k++) {
            x[k] += dx[k];
            if (!rl_iv_contains(X->x[k], x[k]))
                return false;
        }
        /* quadratic convergence: s_next ~ sn^2 (sn / s_prev)^2 */
        double next = s_prev > 0 ? sn * sn * sn / (s_prev * s_prev) : sn * sn;
        err = next <= 128 * DBL_EPSILON;
        s_prev = sn;
    }
    return false;
}

/* A solution reported at the point x, t within err of the solution's,
 * F = p - q - V t and the partials evaluated there. */
static int emit_at(const ctx *c, const double xin[3], double err, const double F[3], rl_vec3 pu, rl_vec3 pv,
                   int flags, double t0, double t1, double eps, const rl_param_opts *o, rl_param_sol *sols, int n,
                   int max)
{
    double x[3] = {xin[0], xin[1], xin[2]};
    if (x[0] < t0 - eps || x[0] > t1 + eps || !rl_param_inside(c->fn, x[1], x[2], eps))
        return n;
    rl_param_wrap(c->fn, &x[1], &x[2]);
    rl_param_sol s = {
        .t = x[0], .u = x[1], .v = x[2],
        .J = F[0] * F[0] + F[1] * F[1] + F[2] * F[2],
        .has_partials = true, .pu = pu, .pv = pv,
        .err = err,
        .flags = flags,
        .start = -1,
    };
    return rl_param_insert(sols, n, max, &s, o->merge_tol, c->st);
}

/* The same at X's middle, evaluated there. */
static int emit(const ctx *c, const box *X, int flags, double t0, double t1, double eps,
                const rl_param_opts *o, rl_param_sol *sols, int n, int max)
{
    double x[3] = {rl_iv_mid(X->x[0]), rl_iv_mid(X->x[1]), rl_iv_mid(X->x[2])}, F[3];
    if (x[0] < t0 - eps || x[0] > t1 + eps || !rl_param_inside(c->fn, x[1], x[2], eps))
        return n;
    rl_vec3 pu, pv;
    rl_param_residual(c->fn, c->q, c->V, x, F, &pu, &pv, c->st);
    double err = 0.5 * rl_iv_width(X->x[0]) + DBL_EPSILON * fabs(x[0]);
    return emit_at(c, x, err, F, pu, pv, flags, t0, t1, eps, o, sols, n, max);
}

/* An unresolved box joins an unresolved solution it touches in t (within
 * gap): along a near-tangency the undecided boxes form one stretch of the
 * ray, reported once as its hull (t its middle, err half its length), with
 * the (u, v) of the box nearest to the surface. */
static int emit_unresolved(const ctx *c, const box *X, double t0, double t1, double eps, double gap,
                           const rl_param_opts *o, rl_param_sol *sols, int n, int max)
{
    double lo = X->x[0].lo, hi = X->x[0].hi;
    for (int i = 0; i < n; i++) {
        if (!(sols[i].flags & RL_PSOL_UNRESOLVED))
            continue;
        double a = sols[i].t - sols[i].err, b = sols[i].t + sols[i].err;
        if (lo > b + gap || hi < a - gap)
            continue;
        double x[3] = {rl_iv_mid(X->x[0]), rl_iv_mid(X->x[1]), rl_iv_mid(X->x[2])}, F[3];
        double J = rl_param_residual(c->fn, c->q, c->V, x, F, NULL, NULL, c->st);
        if (J < sols[i].J && rl_param_inside(c->fn, x[1], x[2], eps)) {
            rl_param_wrap(c->fn, &x[1], &x[2]);
            sols[i].u = x[1], sols[i].v = x[2], sols[i].J = J;
            sols[i].has_partials = false;
        }
        a = rl_fmin(a, lo), b = rl_fmax(b, hi);
        sols[i].t = 0.5 * (a + b);
        sols[i].err = 0.5 * (b - a);
        if (c->st)
            c->st->merged++;
        rl_param_resort(sols, n, i);
        return n;
    }
    return emit(c, X, RL_PSOL_UNRESOLVED, t0, t1, eps, o, sols, n, max);
}

/* ([lo, hi] - q) / v for v != 0, outward rounded: the quotient of
 * doubles is within half an ulp, one step out covers it. */
static inline rl_interval slab1(rl_interval P, double q, double v)
{
    rl_interval d = rl_iv_sub(P, rl_iv_point(q));
    double a = d.lo / v, b = d.hi / v;
    return v > 0 ? rl_iv(rl_iv_dn_(a), rl_iv_up_(b)) : rl_iv(rl_iv_dn_(b), rl_iv_up_(a));
}

/* T cut to where the ray is inside the box P (outward rounded): false when
 * nothing is left. */
static bool span_in(const ctx *c, const rl_interval P[3], rl_interval *T)
{
    double q[3] = {c->q.x, c->q.y, c->q.z}, V[3] = {c->V.x, c->V.y, c->V.z};
    for (int i = 0; i < 3; i++) {
        if (rl_iv_is_empty(P[i])) {
            *T = rl_iv_empty();
            break;
        }
        if (V[i] == 0) {
            if (!rl_iv_contains(rl_iv_sub(P[i], rl_iv_point(q[i])), 0.0))
                *T = rl_iv_empty();
            continue;
        }
        *T = rl_iv_intersect(*T, slab1(P[i], q[i], V[i]));
    }
    return !rl_iv_is_empty(*T);
}

/* The search's two heaps (param_heap.h): boxes of (t, u, v), and the
 * tree's nodes, which carry only their span (the traversal reads no more:
 * with_patch), so that a popped node goes on as a node: turning it back
 * into a box at every pop cost a store-forwarding stall (run). */
#define HEAP_FIRST 64

typedef struct node {
    rl_interval x[1];   /* the ray's span in the node's box */
    int lvl, i, j;
} node;

HEAP_OF(heap, box, IV_HEAP_MAX)
HEAP_OF(nheap, node, IV_HEAP_MAX)

/* One search: the ray, its options, the heap and the answer so far. */
typedef struct search {
    ctx c;
    rl_param_opts o;
    const rl_param_tree *tree;  /* NULL: start from the whole box */
    double t0, t1, floor_, gap;
    double stop_t;              /* first_only: nothing after this matters */
    long budget;
    heap h;                     /* boxes */
    nheap hn;                   /* the tree's nodes */
    rl_param_sol *sols;
    int n, max;
} search;

/* A node's patch, the union of its leaves', filled in where it is
 * needed: at a leaf, or to report the node unresolved. */
static box with_patch(const search *s, const node *N)
{
    const rl_param_tree *tr = s->tree;
    int sh = tr->depth - N->lvl;
    return (box){{N->x[0], rl_iv(tr->eu[N->i << sh], tr->eu[(N->i + 1) << sh]),
                  rl_iv(tr->ev[N->j << sh], tr->ev[(N->j + 1) << sh])},
                 N->lvl, N->i, N->j};
}

/* X: a (t, u, v) box, or a leaf's with its patch. */
static void unresolved(search *s, const box *X)
{
    s->n = emit_unresolved(&s->c, X, s->t0, s->t1, s->o.eps, s->gap, &s->o, s->sols, s->n, s->max);
}

static void unresolved_node(search *s, const node *N)
{
    box B = with_patch(s, N);
    unresolved(s, &B);
}

/* Out of memory: what cannot be searched is reported, not lost. */
static void push_node(search *s, const node *N)
{
    if (!nheap_push(&s->hn, N)) {
        s->c.st->truncated = true;
        unresolved_node(s, N);
    }
}

static void push_box(search *s, const box *X)
{
    if (!heap_push(&s->h, X)) {
        s->c.st->truncated = true;
        unresolved(s, X);
    }
}

/* K, holding exactly one solution, lies inside [t0, t_before) x domain. */
static bool proven_before(const search *s, const box *K)
{
    const rl_param_fn *fn = s->c.fn;
    return s->o.first_only && s->o.t_before > s->t0 && K->x[0].lo >= s->t0 && K->x[0].hi < s->o.t_before &&
           K->x[1].lo >= fn->umin && K->x[1].hi <= fn->umax && K->x[2].lo >= fn->vmin && K->x[2].hi <= fn->vmax;
}

/* What one Krawczyk step r on the widened X (with F'(X) in M and X n K(X)
 * in K) decides: a certified solution, none, or X (cut to K) bisected.
 * Y, R (may be NULL): the step's inverse of mid M and krawczyk_mag bound,
 * for newton_proof to reuse. */
static void decide(search *s, box X, const rl_interval M[9], const double *Y, const double *R, int r, box *K)
{
    if (r == K_UNIQUE && s->tree && s->o.first_only && K->x[0].hi < s->t0)
        return; /* its one root is behind t0: no first hit, not worth a polish
                   (a shadow ray's own surface, in every shadow ray) */
    if (r == K_UNIQUE && proven_before(s, K)) {
        /* an any-hit query is answered: the root is a valid hit before
         * t_before, wherever in K it is */
        s->n = emit(&s->c, K, RL_PSOL_CERTIFIED, s->t0, s->t1, s->o.eps, &s->o, s->sols, s->n, s->max);
        s->stop_t = -INFINITY;
        return;
    }
    if (r == K_UNIQUE) {
        int before = s->n;
        newton_pt pt;
        if (s->tree && newton_proof(&s->c, K, M, Y, R, &pt)) {
            s->n = emit_at(&s->c, pt.x, pt.err, pt.F, pt.pu, pt.pv, RL_PSOL_CERTIFIED, s->t0, s->t1, s->o.eps, &s->o,
                           s->sols, s->n, s->max);
        } else {
            if (s->tree)
                narrow_fast(&s->c, K, s->o.eps, M);
            else
                narrow(&s->c, K, s->o.eps);
            s->n = emit(&s->c, K, RL_PSOL_CERTIFIED, s->t0, s->t1, s->o.eps, &s->o, s->sols, s->n, s->max);
        }
        /* Only a solution the caller keeps ends a first-hit query: one
         * emitted from [t0 - eps, t0) is flagged behind tmin there, and a
         * shadow ray's own surface, a hair behind its origin, stopped the
         * search before the surface that shadowed it. */
        if (s->o.first_only && s->n > before && rl_iv_mid(K->x[0]) >= s->t0)
            s->stop_t = rl_fmin(s->stop_t, K->x[0].hi);
        return;
    }
    if (r == K_NONE)
        return;
    X.lvl = -1;
    if (r == K_CONTRACT) {
        /* every solution of X is in K, and K n X is no larger than X */
        for (int k = 0; k < 3; k++)
            X.x[k] = rl_iv_intersect(X.x[k], K->x[k]);
        if (rl_iv_is_empty(X.x[0]) || rl_iv_is_empty(X.x[1]) || rl_iv_is_empty(X.x[2]))
            return;
    }
    double w[3];
    scaled_widths(&X, M, w);
    int k = w[0] >= w[1] && w[0] >= w[2] ? 0 : w[1] >= w[2] ? 1 : 2;
    double m = rl_iv_mid(X.x[k]);
    bool splittable = m > X.x[k].lo && m < X.x[k].hi;
    if (max3(w) <= s->floor_ || !splittable) {
        /* An undecided box is no hit: a first-hit query searches on. */
        unresolved(s, &X);
        return;
    }
    box lo = X, hi = X;
    lo.x[k].hi = m;
    hi.x[k].lo = m;
    push_box(s, &lo);
    push_box(s, &hi);
}

/* A (t, u, v) box, with fresh enclosures. */
static void step_box(search *s, box X)
{
    rl_interval F[3], M[9];
    enclose(&s->c, &X, F, NULL);
    if (excludes_zero(F))
        return;
    box E = inflate(&X), K;
    enclose(&s->c, &E, F, M);
    int r = krawczyk(&s->c, &E, M, &K);
    decide(s, X, M, NULL, NULL, r, &K);
}

/* Krawczyk again, on K widened (within E), up to AGAIN_MAX times while
 * it gains: a leaf is far wider than the K its solution gives, and a
 * solution near its edge is not proven by the first step, which only
 * narrows E to K.  M (F' over E) holds over any part of E, so only F at
 * each new centre is evaluated, a point.  Every solution of E is in each
 * K (K(E2) holds every solution of E2, which holds K), so UNIQUE or NONE
 * decide E as a whole, and the K that is left is the intersection of all
 * of them, for decide() to cut X (the leaf's box, t >= t0) with.  The
 * iteration is what drops a shadow ray's own surface, a hair behind its
 * origin: the first K reaches past t0, the next ones end before it, and
 * X n K is empty (no bisection with fresh enclosures). */
#define AGAIN_MAX 4

static int again(search *s, const box *X, const box *E, const rl_interval M[9], const double Y[9], const double R[9],
                 box *K)
{
    for (int n = 0; n < AGAIN_MAX; n++) {
        box E2 = inflate(K), K2;
        double cx[3], w = 0, w2 = 0;
        rl_interval Fc[3];
        for (int k = 0; k < 3; k++) {
            E2.x[k] = rl_iv_intersect(E2.x[k], E->x[k]);
            cx[k] = rl_iv_mid(E2.x[k]);
        }
        enclose_point(&s->c, cx, Fc);
        K2.lvl = -1;
        int r = krawczyk_r(&E2, R, Y, cx, Fc, &K2);
        if (r == K_UNIQUE)
            *K = K2;
        if (r == K_UNIQUE || r == K_NONE)
            return r;
        if (r == K_FAIL)
            break;
        bool gone = false;
        for (int k = 0; k < 3; k++) {
            double sk = rl_fmax(rl_iv_mag(M[k]), rl_fmax(rl_iv_mag(M[3 + k]), rl_iv_mag(M[6 + k])));
            w = rl_fmax(w, rl_iv_width(K->x[k]) * sk);
            K->x[k] = rl_iv_intersect(K->x[k], K2.x[k]);
            w2 = rl_fmax(w2, rl_iv_width(K->x[k]) * sk);
            gone = gone || rl_iv_is_empty(K->x[k]) || rl_iv_is_empty(rl_iv_intersect(K->x[k], X->x[k]));
        }
        if (gone)
            return K_NONE; /* no solution of E in X */
        if (!(w2 <= 0.5 * w))
            break;
    }
    return K_CONTRACT;
}

static inline bool node_span(const ctx *c, const rl_param_tree_box *b, rl_interval *T);

/* T cut to where nrm . (q + V t) can be in the leaf's slab s (false: it
 * cannot be, in T).  nq = nrm . q and nv = nrm . V in round to nearest
 * are within gamma_3 of the sums of their terms' magnitudes, 4 u of the
 * computed sums with their own rounding; then (s - nq) / nv with each end
 * moved outside its roundings (out_lo, out_hi: one subtraction and one
 * more for the bound; each quotient one).  Anything not finite constrains
 * nothing; where nv may be 0 the rounded interval arithmetic decides, on
 * nq + nv T (a ray nearly parallel to the slab still crosses it far
 * away). */
static bool leaf_slab(const rl_param_tree_leaf *L, const double q[3], const double V[3], rl_interval *T)
{
    double nq = 0, nv = 0, aq = 0, av = 0;
    for (int i = 0; i < 3; i++) {
        double a = L->nrm[i] * q[i], b = L->nrm[i] * V[i];
        nq += a, nv += b, aq += fabs(a), av += fabs(b);
    }
    double eq = 4 * U_ * aq + 1e-300, ev = 4 * U_ * av + 1e-300;
    double r1 = L->s.lo - nq, r2 = L->s.hi - nq, n_lo = out_lo(r1, r1 - eq), n_hi = out_hi(r2, r2 + eq);
    double d_lo = out_lo(0, nv - ev), d_hi = out_hi(0, nv + ev);
    if (!(isfinite(n_lo) && isfinite(n_hi) && isfinite(d_lo) && isfinite(d_hi)))
        return true; /* no bound: no constraint */
    if (d_lo <= 0 && d_hi >= 0)
        return rl_iv_contains(rl_iv_sub(rl_iv(n_lo, n_hi), rl_iv_mul(rl_iv(d_lo, d_hi), *T)), 0.0);
    double a = n_lo / d_lo, b = n_lo / d_hi, c = n_hi / d_lo, d = n_hi / d_hi;
    double ab = a < b ? a : b, cd = c < d ? c : d, AB = a > b ? a : b, CD = c > d ? c : d;
    double lo = ab < cd ? ab : cd, hi = AB > CD ? AB : CD;
    *T = rl_iv_intersect(*T, rl_iv(out_lo(0, lo), out_hi(0, hi)));
    return !rl_iv_is_empty(*T);
}

/* A leaf of the tree: the same step as step_box on [ta, tb] x patch, with
 * the enclosures the tree holds for every ray (rl_param_tree.h) in place of
 * fresh ones; the centre of the widened box is (mid t, cu, cv). */
static void step_leaf(search *s, const node *N)
{
    const rl_param_tree *tr = s->tree;
    const box X0 = with_patch(s, N), *X = &X0;
    const rl_param_tree_box *b = &tr->box[rl_param_tree_node(X->lvl, X->i, X->j)];
    const rl_param_tree_leaf *L = &tr->leaf[X->i * tr->n + X->j];
    const double q[3] = {s->c.q.x, s->c.q.y, s->c.q.z}, V[3] = {s->c.V.x, s->c.V.y, s->c.V.z};
    rl_interval M[9], Fc[3];
    box E = *X, K;
    if (L->has_slab && !leaf_slab(L, q, V, &E.x[0]))
        return;
    /* the leaf's box against the span the slab left (without a slab the
     * span is the box's own, from the push) */
    if (L->has_slab && !node_span(&s->c, b, &E.x[0]))
        return;
    box Xt = *X;
    Xt.x[0] = E.x[0];
    E.x[0] = rl_param_inflate(X->x[0]);
    E.x[1] = L->u;
    E.x[2] = L->v;
    double cx[3] = {rl_iv_mid(E.x[0]), L->cu, L->cv}, Y[9];
    for (int i = 0; i < 3; i++) {
        M[3 * i] = rl_iv_point(-V[i]);
        M[3 * i + 1] = L->pu[i];
        M[3 * i + 2] = L->pv[i];
        Fc[i] = rl_iv_sub(L->pc[i], lin(q[i], V[i], rl_iv_point(cx[0])));
    }
    K.lvl = -1;
    double R[9];
    bool yr = mid_inverse(M, Y);
    if (yr)
        krawczyk_mag(M, Y, R);
    int r = yr ? krawczyk_r(&E, R, Y, cx, Fc, &K) : K_FAIL;
    if (r == K_CONTRACT)
        r = again(s, &Xt, &E, M, Y, R, &K);
    decide(s, Xt, M, yr ? Y : NULL, yr ? R : NULL, r, &K);
}

/* span_in for a node's box, the hot loop of the traversal: the slab ends
 * in round to nearest, (b - q) times the rounded 1 / V, then widened by 8
 * ulps and 1e-300, as accel.c's slab_span: three roundings (the
 * difference, the reciprocal, the product) move an end by at most 3.4e-16
 * of its size, and an underflow by less than 1e-300.  An end that
 * overflowed to an infinity stays one (-inf below, +inf above: no
 * constraint) or becomes NaN (inf - inf), which the comparisons never
 * take: an axis that cannot be bounded constrains nothing, it never
 * excludes.  Below |v| = 1e-20 in any axis, or from |q| >= 1e270 (c->fast
 * false), the rounded interval arithmetic of span_in is used instead. */
static inline double span_lo(double x) { return x - (8 * DBL_EPSILON * fabs(x) + 1e-300); }
static inline double span_hi(double x) { return x + (8 * DBL_EPSILON * fabs(x) + 1e-300); }

static inline bool node_span(const ctx *c, const rl_param_tree_box *b, rl_interval *T)
{
    if (!c->fast) {
        rl_interval P[3] = {rl_iv(b->lo[0], b->hi[0]), rl_iv(b->lo[1], b->hi[1]), rl_iv(b->lo[2], b->hi[2])};
        return span_in(c, P, T);
    }
    double lo = -INFINITY, hi = INFINITY;
    for (int i = 0; i < 3; i++) {
        double a = (b->lo[i] - c->qa[i]) * c->inv[i], e = (b->hi[i] - c->qa[i]) * c->inv[i];
        double l = c->inv[i] > 0 ? a : e, h = c->inv[i] > 0 ? e : a;
        lo = l > lo ? l : lo;
        hi = h < hi ? h : hi;
    }
    /* widened once: x - 8 eps |x| - 1e-300 rises with x, so widening the
     * largest lower end is widening each and taking the largest */
    lo = span_lo(lo), hi = span_hi(hi);
    double ta = lo > T->lo ? lo : T->lo, tb = hi < T->hi ? hi : T->hi;
    *T = rl_iv(ta, tb);
    return ta <= tb;
}

/* node_span for the four children of an inner node at once, from the
 * tree's quad (the same doubles as their boxes): the same arithmetic and
 * widening, child by child in lanes, so the same spans; an empty box
 * (RL_PARAM_TREE_NONE, lo > hi on every axis) gives ta > tb on every ray
 * of this path.  ok[m] says whether child m's span (cut from T) is not
 * empty. */
static inline void quad_span(const ctx *c, const rl_param_tree_quad *q, rl_interval T, double ta[4], double tb[4],
                             int ok[4])
{
    double lo[4], hi[4];
    for (int m = 0; m < 4; m++)
        lo[m] = -INFINITY, hi[m] = INFINITY;
    for (int i = 0; i < 3; i++) {
        const double *n = c->inv[i] > 0 ? q->lo[i] : q->hi[i], *f = c->inv[i] > 0 ? q->hi[i] : q->lo[i];
        for (int m = 0; m < 4; m++) {
            double l = (n[m] - c->qa[i]) * c->inv[i], h = (f[m] - c->qa[i]) * c->inv[i];
            lo[m] = l > lo[m] ? l : lo[m];
            hi[m] = h < hi[m] ? h : hi[m];
        }
    }
    for (int m = 0; m < 4; m++) {
        double l = span_lo(lo[m]), h = span_hi(hi[m]);
        ta[m] = l > T.lo ? l : T.lo;
        tb[m] = h < T.hi ? h : T.hi;
        ok[m] = ta[m] <= tb[m];
    }
}

/* The tree's node X (lvl, i, j) at the ray's span X.x[0]: its children
 * whose boxes the ray meets there, or, for a leaf, step_leaf. */
static void step_node(search *s, const node *X)
{
    const rl_param_tree *tr = s->tree;
    if (X->lvl == tr->depth) {
        s->c.st->iters++;
        step_leaf(s, X);
        return;
    }
    int l = X->lvl + 1;
    if (!s->c.fast) {
        for (int m = 0; m < 4; m++) {
            int i = 2 * X->i + (m >> 1), j = 2 * X->j + (m & 1);
            const rl_param_tree_box *b = &tr->box[rl_param_tree_node(l, i, j)];
            node C = {{X->x[0]}, l, i, j};
            if (b->lo[0] <= b->hi[0] && node_span(&s->c, b, &C.x[0]))
                push_node(s, &C);
        }
        return;
    }
    double ta[4], tb[4];
    int ok[4];
    quad_span(&s->c, &tr->quad[rl_param_tree_node(X->lvl, X->i, X->j)], X->x[0], ta, tb, ok);
    for (int m = 0; m < 4; m++)
        if (ok[m])
            push_node(s, &(node){{rl_iv(ta[m], tb[m])}, l, 2 * X->i + (m >> 1), 2 * X->j + (m & 1)});
}

/* Best-first over both heaps: the node or box with the lowest t, until
 * none is left or none can hold anything before s->stop_t. */
static void run(search *s)
{
    for (;;) {
        bool nodes = s->hn.n > 0 && (s->h.n == 0 || s->hn.b[0].x[0].lo <= s->h.b[0].x[0].lo);
        if (!nodes && s->h.n == 0)
            return;
        if ((nodes ? s->hn.b[0].x[0].lo : s->h.b[0].x[0].lo) > s->stop_t)
            return; /* best-first: everything left starts later */
        bool budget = s->c.st->iters >= s->budget;
        if (budget)
            s->c.st->truncated = true;
        if (nodes) {
            node N;
            nheap_pop(&s->hn, &N);
            if (budget)
                unresolved_node(s, &N);
            else
                step_node(s, &N);
        } else {
            box X;
            heap_pop(&s->h, &X);
            if (budget) {
                unresolved(s, &X);
            } else {
                s->c.st->iters++;
                step_box(s, X);
            }
        }
    }
}

/* The tree when it was built from this fn's domain. */
static const rl_param_tree *tree_of(const rl_param_fn *fn, const rl_param_opts *o)
{
    const rl_param_tree *t = o->tree;
    return t && t->umin == fn->umin && t->umax == fn->umax && t->vmin == fn->vmin && t->vmax == fn->vmax ? t : NULL;
}

static int interval_solve(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, double t0, double t1,
                          const rl_param_opts *opts, rl_param_sol *sols, int max,
                          rl_param_stats *stats)
{
    rl_param_stats local = {0};
    search s = {.c = {fn, q, V, stats ? stats : &local}, .t0 = t0, .t1 = t1, .stop_t = INFINITY,
                .sols = sols, .max = max};
    s.o = rl_param_opts_resolve(opts, IV_DEFAULT_BUDGET);
    const double qa[3] = {q.x, q.y, q.z}, va[3] = {V.x, V.y, V.z};
    s.c.fast = true;
    for (int i = 0; i < 3; i++) {
        s.c.qa[i] = qa[i];
        s.c.inv[i] = 1 / va[i];
        s.c.fast = s.c.fast && fabs(va[i]) >= 1e-20 && isfinite(va[i]) && fabs(qa[i]) < 1e270;
    }
    if (!(s.o.eps > 0) || !(t0 <= t1) || isnan(t0) || isnan(t1) || !fn->eval_iv)
        return -RL_EINVAL;
    s.tree = tree_of(fn, &s.o);
    /* The enclosure of p over the domain closes the span; its size sets
     * the resolution floor, in units of F (distances): below it a box is
     * reported unresolved rather than cut again. */
    rl_interval P[3];
    double size = 0;
    if (s.tree) {
        for (int i = 0; i < 3; i++)
            P[i] = s.tree->whole[i];
        size = s.tree->size;
    } else {
        fn->eval_iv(fn->ctx, rl_iv(fn->umin, fn->umax), rl_iv(fn->vmin, fn->vmax), P, NULL, NULL);
        s.c.st->iv_evals++;
        for (int i = 0; i < 3; i++)
            size = rl_fmax(size, rl_iv_width(P[i]));
    }
    /* with a tree its root's box closes the span: the hull of the
     * leaves' boxes, another enclosure of p over the domain (and seldom
     * wider than the whole's), so the whole's span would be a second
     * test of the same thing */
    rl_interval T = rl_iv(t0, t1);
    const rl_param_tree_box *b0 = s.tree ? &s.tree->box[0] : NULL;
    if (b0 ? !(b0->lo[0] <= b0->hi[0]) || !node_span(&s.c, b0, &T) : !span_in(&s.c, P, &T))
        return 0;
    if (!isfinite(T.lo) || !isfinite(T.hi))
        return -RL_EINVAL;
    s.budget = 1000L * s.o.max_iter;
    s.floor_ = rl_fmax(s.o.eps, 1e-10 * (isfinite(size) && size > 0 ? size : 1));
    s.gap = 16 * s.floor_ / rl_fmax(rl_v3_len(V), 1e-300);
    box first[HEAP_FIRST];
    node nfirst[HEAP_FIRST];
    s.h = (heap){first, first, 0, HEAP_FIRST};
    s.hn = (nheap){nfirst, nfirst, 0, HEAP_FIRST};
    if (s.tree)
        push_node(&s, &(node){{T}, 0, 0, 0});
    else
        push_box(&s, &(box){{T, rl_iv(fn->umin, fn->umax), rl_iv(fn->vmin, fn->vmax)}, -1, 0, 0});
    run(&s);
    heap_free(&s.h);
    nheap_free(&s.hn);
    return s.n;
}

const rl_param_method rl_param_interval = {
    .name = "interval",
    .guaranteed = true,
    .solve = interval_solve,
    .run = NULL,
};
