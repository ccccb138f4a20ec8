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
 */
#include <math.h>
#include <stddef.h>

#include "param_impl.h"
#include "rl_linalg.h"
#include "rl_status.h"

#define IV_DEFAULT_BUDGET 200   /* thousands of boxes */
#define IV_STACK 2048
#define IV_INFLATE 0.02
#define IV_NARROW_ITER 40

typedef struct box { rl_interval x[3]; } box;

typedef struct ctx {
    const rl_param_fn *fn;
    rl_vec3 q, V;
    rl_param_stats *st;
} ctx;

static rl_interval lin(double q, double V, rl_interval t)
{
    return rl_iv_add(rl_iv_point(q), rl_iv_mul(rl_iv_point(V), t));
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

static bool excludes_zero(const rl_interval F[3])
{
    for (int i = 0; i < 3; i++)
        if (rl_iv_is_empty(F[i]) || !rl_iv_contains(F[i], 0.0))
            return true;
    return false;
}

static double mag(rl_interval a) { return fmax(fabs(a.lo), fabs(a.hi)); }

/* Widths in units of F: how far each side can move F. */
static void scaled_widths(const box *X, const rl_interval M[9], double s[3])
{
    for (int k = 0; k < 3; k++) {
        double m = fmax(mag(M[k]), fmax(mag(M[3 + k]), mag(M[6 + k])));
        s[k] = rl_iv_width(X->x[k]) * (m > 0 ? m : 1);
    }
}

enum { K_NONE, K_UNIQUE, K_CONTRACT, K_FAIL };

/* One Krawczyk step on X: *K gets X n K(X).  Returns K_NONE (no solution
 * in X), K_UNIQUE (K(X) strictly inside X: exactly one), K_CONTRACT, or
 * K_FAIL (mid F'(X) singular: no information). */
static int krawczyk(const ctx *c, const box *X, const rl_interval M[9], box *K)
{
    double mid[9], Y[9], cx[3];
    for (int i = 0; i < 9; i++)
        mid[i] = rl_iv_mid(M[i]);
    for (int j = 0; j < 3; j++) {
        double e[3] = {j == 0, j == 1, j == 2}, col[3];
        if (rl_solve3(mid, e, col, NULL) != RL_OK)
            return K_FAIL;
        for (int i = 0; i < 3; i++)
            Y[3 * i + j] = col[i];
    }
    box C;
    for (int k = 0; k < 3; k++) {
        cx[k] = rl_iv_mid(X->x[k]);
        C.x[k] = rl_iv_point(cx[k]);
    }
    rl_interval Fc[3];
    enclose(c, &C, Fc, NULL);
    bool inside = true;
    for (int i = 0; i < 3; i++) {
        rl_interval k = rl_iv_point(cx[i]);
        for (int j = 0; j < 3; j++)
            k = rl_iv_sub(k, rl_iv_mul(rl_iv_point(Y[3 * i + j]), Fc[j]));
        for (int l = 0; l < 3; l++) {
            rl_interval r = rl_iv_point(i == l ? 1.0 : 0.0);
            for (int j = 0; j < 3; j++)
                r = rl_iv_sub(r, rl_iv_mul(rl_iv_point(Y[3 * i + j]), M[3 * j + l]));
            k = rl_iv_add(k, rl_iv_mul(r, rl_iv_sub(X->x[l], rl_iv_point(cx[l]))));
        }
        if (rl_iv_is_empty(k))
            return K_FAIL;
        inside = inside && k.lo > X->x[i].lo && k.hi < X->x[i].hi;
        K->x[i] = rl_iv_intersect(k, X->x[i]);
        if (rl_iv_is_empty(K->x[i]))
            return K_NONE;
    }
    return inside ? K_UNIQUE : K_CONTRACT;
}

static box inflate(const box *X)
{
    box E;
    for (int k = 0; k < 3; k++) {
        double w = rl_iv_width(X->x[k]), m = fabs(rl_iv_mid(X->x[k]));
        double d = IV_INFLATE * w + 4 * 2.220446049250313e-16 * m + 1e-300;
        E.x[k] = rl_iv(X->x[k].lo - d, X->x[k].hi + d);
    }
    return E;
}

static double max3(const double s[3]) { return fmax(s[0], fmax(s[1], s[2])); }

/* Narrow a box proven to hold one solution until it is eps wide. */
static void narrow(const ctx *c, box *X, double eps)
{
    for (int n = 0; n < IV_NARROW_ITER; n++) {
        rl_interval F[3], M[9];
        double s[3], s2[3];
        enclose(c, X, F, M);
        scaled_widths(X, M, s);
        if (max3(s) <= eps && rl_iv_width(X->x[0]) <= eps)
            return;
        box K;
        if (krawczyk(c, X, M, &K) == K_FAIL)
            return;
        scaled_widths(&K, M, s2);
        *X = K;
        if (max3(s2) > 0.5 * max3(s))
            return; /* rounding floor: no more digits to gain */
    }
}

static int emit(const ctx *c, const box *X, int flags, double t0, double t1, double eps,
                const rl_param_opts *o, rl_param_sol *sols, int n, int max)
{
    double x[3] = {rl_iv_mid(X->x[0]), rl_iv_mid(X->x[1]), rl_iv_mid(X->x[2])}, F[3];
    if (x[0] < t0 - eps || x[0] > t1 + eps || !rl_param_inside(c->fn, x[1], x[2], eps))
        return n;
    rl_param_wrap(c->fn, &x[1], &x[2]);
    rl_param_sol s = {
        .t = x[0], .u = x[1], .v = x[2],
        .J = rl_param_residual(c->fn, c->q, c->V, x, F, NULL, NULL, c->st),
        .err = 0.5 * rl_iv_width(X->x[0]) + 2.220446049250313e-16 * fabs(x[0]),
        .flags = flags,
        .start = -1,
    };
    return rl_param_insert(sols, n, max, &s, o->merge_tol, c->st);
}

/* [t0, t1] cut to where the ray is inside the enclosure of the surface. */
static bool clip_span(const ctx *c, double *t0, double *t1)
{
    rl_interval P[3];
    const rl_param_fn *fn = c->fn;
    fn->eval_iv(fn->ctx, rl_iv(fn->umin, fn->umax), rl_iv(fn->vmin, fn->vmax), P, NULL, NULL);
    c->st->iv_evals++;
    double q[3] = {c->q.x, c->q.y, c->q.z}, V[3] = {c->V.x, c->V.y, c->V.z};
    rl_interval T = rl_iv(*t0, *t1);
    for (int i = 0; i < 3; i++) {
        rl_interval d = rl_iv_sub(P[i], rl_iv_point(q[i]));
        if (V[i] == 0) {
            if (!rl_iv_contains(d, 0.0))
                T = rl_iv_empty();
            continue;
        }
        T = rl_iv_intersect(T, rl_iv_div(d, rl_iv_point(V[i])));
    }
    *t0 = T.lo;
    *t1 = T.hi;
    return !rl_iv_is_empty(T);
}

static int interval_solve(const rl_param_fn *fn, rl_vec3 q, rl_vec3 V, double t0, double t1,
                          const rl_param_opts *opts, rl_param_sol *sols, int max,
                          rl_param_stats *stats)
{
    rl_param_stats local = {0};
    ctx c = {fn, q, V, stats ? stats : &local};
    rl_param_opts o = rl_param_opts_resolve(opts, IV_DEFAULT_BUDGET);
    if (!(o.eps > 0) || !(t0 <= t1) || isnan(t0) || isnan(t1) || !fn->eval_iv)
        return -RL_EINVAL;
    double a = t0, b = t1;
    if (!clip_span(&c, &a, &b))
        return 0;
    if (!isfinite(a) || !isfinite(b))
        return -RL_EINVAL;
    long budget = 1000L * o.max_iter;
    static const int unres = RL_PSOL_UNRESOLVED;
    box stack[IV_STACK];
    int top = 0, n = 0;
    stack[top++] = (box){{rl_iv(a, b), rl_iv(fn->umin, fn->umax), rl_iv(fn->vmin, fn->vmax)}};
    while (top > 0) {
        box X = stack[--top];
        if (c.st->iters >= budget) {
            c.st->truncated = true;
            n = emit(&c, &X, unres, t0, t1, o.eps, &o, sols, n, max);
            continue;
        }
        c.st->iters++;
        rl_interval F[3], M[9];
        enclose(&c, &X, F, NULL);
        if (excludes_zero(F))
            continue;
        box E = inflate(&X), K;
        enclose(&c, &E, F, M);
        int r = krawczyk(&c, &E, M, &K);
        if (r == K_UNIQUE) {
            narrow(&c, &K, o.eps);
            n = emit(&c, &K, RL_PSOL_CERTIFIED, t0, t1, o.eps, &o, sols, n, max);
            continue;
        }
        if (r == K_NONE)
            continue;
        if (r == K_CONTRACT) {
            /* every solution of X is in K, and K n X is no larger than X */
            for (int k = 0; k < 3; k++)
                X.x[k] = rl_iv_intersect(X.x[k], K.x[k]);
            if (rl_iv_is_empty(X.x[0]) || rl_iv_is_empty(X.x[1]) || rl_iv_is_empty(X.x[2]))
                continue;
        }
        double s[3];
        scaled_widths(&X, M, s);
        if (max3(s) <= o.eps || top + 2 > IV_STACK) {
            n = emit(&c, &X, unres, t0, t1, o.eps, &o, sols, n, max);
            continue;
        }
        int k = s[0] >= s[1] && s[0] >= s[2] ? 0 : s[1] >= s[2] ? 1 : 2;
        double m = rl_iv_mid(X.x[k]);
        box lo = X, hi = X;
        lo.x[k].hi = m;
        hi.x[k].lo = m;
        stack[top++] = hi;
        stack[top++] = lo;
    }
    return n;
}

const rl_param_method rl_param_interval = {
    .name = "interval",
    .guaranteed = true,
    .solve = interval_solve,
    .run = NULL,
};
