/* Certified completeness of a point's images (rl_effect_curved.h,
 * rl_fx_certify): branch and bound with Krawczyk's test on the three
 * unknowns (u, v, lambda) over the whole parameter domain.
 *
 * The domain is covered by boxes, real (lambda >= 0) and imaginary images
 * apart; a box's lambda range is cut to what an image over its (u, v) can
 * have (|lambda| |S_p| = n |p - q|), so every box is bounded.  A box goes
 * when the enclosure of the residual misses 0 somewhere (no image in it).
 * Otherwise Krawczyk's operator
 *   K(X) = m - Y F(m) + (I - Y J(X)) (X - m),  m = mid X, Y = mid(J(X))^-1,
 * on the box widened a little (so an image on a split line is inside one
 * box): K(X) inside X's interior proves exactly one image in X, which must
 * be one the solver reported; K(X) missing X proves none; else X is
 * intersected with K(X) (every image stays in it) and the test repeated,
 * and after that the box is split.  Certified only when every box ended in
 * one of those two proofs: a box that reaches the width floor, a stack or
 * box budget that runs out, or a proven image that was not reported, all
 * mean "not certified".  Rounding is covered: F(m), F(X) and J(X) are
 * outward-rounded enclosures (curved_cert_eval.c); Y needs no rigour. */
#include <math.h>
#include <string.h>

#include "curved_cert.h"
#include "curved_impl.h"
#include "rl_linalg.h"

#define MAX_BOXES 60000
#define STACK 256
#define KRAWCZYK_ITERS 4
#define WIDEN 0.05              /* of the box's width, each side */
#define MIN_REL 1e-12           /* box width floor, of the domain's width */
#define TIGHTEN_ITERS 6
#define SHRINK 0.5              /* contract again only after a real gain */
#define TRY_REL 0.03
#define MATCH_TOL 1e-8          /* a reported image this close (relative) to a proven one is it */
#define MAX_PROVEN 256

typedef struct cbox {
    rl_interval x[3];
    int sign;                   /* +1 real images, -1 imaginary */
} cbox;

typedef enum kres { K_OPEN, K_EMPTY, K_UNIQUE } kres;

static bool has_zero(rl_interval a)
{
    return !(a.lo > 0 || a.hi < 0);   /* NaN bounds keep the box */
}

static bool holds_zero(const rl_interval F[3])
{
    return has_zero(F[0]) && has_zero(F[1]) && has_zero(F[2]);
}

/* Y = A^-1 column by column; false when A is singular. */
static bool inverse3(const double A[9], double Y[9])
{
    for (int j = 0; j < 3; j++) {
        double e[3] = {j == 0, j == 1, j == 2}, c[3];
        if (rl_solve3(A, e, c, NULL) != RL_OK)
            return false;
        for (int i = 0; i < 3; i++)
            Y[3 * i + j] = c[i];
        if (!isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2]))
            return false;
    }
    return true;
}

/* K(X) into K (X itself when it cannot be formed); K_EMPTY / K_UNIQUE as
 * above, K_OPEN otherwise. */
static kres krawczyk_op(const rl_fx_query *qr, rl_vec3 q, const rl_interval X[3], const rl_interval J[9],
                        rl_interval K[3])
{
    double m[3], A[9], Y[9];
    for (int i = 0; i < 3; i++)
        m[i] = rl_iv_mid(X[i]);
    for (int k = 0; k < 9; k++)
        A[k] = rl_iv_mid(J[k]);
    rl_interval M[3] = {rl_iv_point(m[0]), rl_iv_point(m[1]), rl_iv_point(m[2])}, Fm[3];
    bool smooth;
    for (int i = 0; i < 3; i++)
        K[i] = X[i];                /* no conclusion leaves X as it is */
    if (!inverse3(A, Y))
        return K_OPEN;
    fx_cert_encl e;
    fx_cert_enclose(qr, M[0], M[1], &e);
    if (!fx_cert_eval(qr, q, &e, M[2], Fm, NULL, &smooth))
        return K_OPEN;
    bool inside = true;
    for (int i = 0; i < 3; i++) {
        rl_interval k = rl_iv_point(m[i]);
        for (int j = 0; j < 3; j++) {
            rl_interval c = rl_iv_point(i == j);
            for (int l = 0; l < 3; l++)
                c = rl_iv_sub(c, rl_iv_mul(rl_iv_point(Y[3 * i + l]), J[3 * l + j]));
            k = rl_iv_sub(k, rl_iv_mul(rl_iv_point(Y[3 * i + j]), Fm[j]));
            k = rl_iv_add(k, rl_iv_mul(c, rl_iv_sub(X[j], M[j])));
        }
        if (!(k.lo <= k.hi))
            return K_OPEN;          /* NaN: no conclusion */
        if (k.hi < X[i].lo || k.lo > X[i].hi)
            return K_EMPTY;
        inside = inside && k.lo > X[i].lo && k.hi < X[i].hi;
        K[i] = k;
    }
    return inside ? K_UNIQUE : K_OPEN;
}

/* F and J over the box X; false as fx_cert_eval. */
static bool eval_box(const rl_fx_query *qr, rl_vec3 q, const rl_interval X[3], rl_interval F[3], rl_interval J[9],
                     bool *smooth)
{
    fx_cert_encl e;
    fx_cert_enclose(qr, X[0], X[1], &e);
    return fx_cert_eval(qr, q, &e, X[2], F, J, smooth);
}

/* Once K(X) is inside X, K(K) is inside K and holds the same image: a few
 * more steps make K a tight enclosure of it (Newton's convergence). */
static void tighten(const rl_fx_query *qr, rl_vec3 q, rl_interval K[3])
{
    for (int it = 0; it < TIGHTEN_ITERS; it++) {
        rl_interval F[3], J[9], K2[3];
        bool smooth;
        if (!eval_box(qr, q, K, F, J, &smooth) || !smooth || krawczyk_op(qr, q, K, J, K2) != K_UNIQUE)
            return;
        memcpy(K, K2, sizeof K2);
    }
}

/* Krawczyk's test on X, contracting it while that helps; on K_UNIQUE X
 * becomes a tight enclosure of the image (unique in the X given). */
static kres krawczyk(const rl_fx_query *qr, rl_vec3 q, rl_interval X[3])
{
    for (int it = 0; it < KRAWCZYK_ITERS; it++) {
        rl_interval F[3], J[9], K[3];
        bool smooth;
        if (!eval_box(qr, q, X, F, J, &smooth) || !holds_zero(F))
            return K_EMPTY;
        if (!smooth)
            return K_OPEN;
        kres r = krawczyk_op(qr, q, X, J, K);
        if (r == K_UNIQUE) {
            tighten(qr, q, K);
            memcpy(X, K, sizeof K);
        }
        if (r != K_OPEN)
            return r;
        bool shrunk = false;
        for (int i = 0; i < 3; i++) {
            rl_interval c = rl_iv_intersect(X[i], K[i]);
            shrunk = shrunk || rl_iv_width(c) < SHRINK * rl_iv_width(X[i]);
            X[i] = c;
        }
        if (!shrunk)
            return K_OPEN;
    }
    return K_OPEN;
}

/* u within [lo, hi], also one period either way. */
static bool in_wrapped(double u, rl_interval r, double period)
{
    return rl_iv_contains(r, u) || (period > 0 && (rl_iv_contains(r, u - period) || rl_iv_contains(r, u + period)));
}

/* The images proven so far: each the box W it is unique in and its tight
 * enclosure K, and which reported image it is. */
typedef struct ledger {
    int n;
    rl_interval W[MAX_PROVEN][3], K[MAX_PROVEN][3];
    bool claimed[RL_FX_MAX_CSOL];
} ledger;

static bool meets(const rl_interval a[3], const rl_interval b[3])
{
    for (int i = 0; i < 3; i++)
        if (a[i].hi < b[i].lo || b[i].hi < a[i].lo)
            return false;
    return true;
}

static bool within(const rl_interval a[3], const rl_interval b[3])
{
    for (int i = 0; i < 3; i++)
        if (a[i].lo < b[i].lo || a[i].hi > b[i].hi)
            return false;
    return true;
}

static rl_interval grown(rl_interval a)
{
    double t = MATCH_TOL * (1 + fmax(fabs(a.lo), fabs(a.hi)));
    return rl_iv(a.lo - t, a.hi + t);
}

/* Record the image proven unique in W, enclosed by K: true when it is one
 * proven before (the enclosures meet and one lies in the other's W, whose
 * image is unique) or a reported image not yet taken by another lies
 * within MATCH_TOL of K; false otherwise (a missed image, or two proofs
 * that cannot be told apart or together). */
static bool record(ledger *L, const rl_fx_surface *s, const rl_interval W[3], const rl_interval K[3], int sign,
                   const double (*x)[3], int n)
{
    for (int k = 0; k < L->n; k++)
        if (meets(K, L->K[k]))
            return within(K, L->W[k]) || within(L->K[k], W);
    if (L->n == MAX_PROVEN)
        return false;
    rl_interval G[3] = {grown(K[0]), grown(K[1]), grown(K[2])};
    for (int k = 0; k < n && k < RL_FX_MAX_CSOL; k++)
        if (!L->claimed[k] && (x[k][2] >= 0) == (sign > 0) && in_wrapped(x[k][0], G[0], s->uperiod) &&
            in_wrapped(x[k][1], G[1], s->vperiod) && rl_iv_contains(G[2], x[k][2])) {
            L->claimed[k] = true;
            memcpy(L->W[L->n], W, sizeof L->W[0]);
            memcpy(L->K[L->n++], K, sizeof L->K[0]);
            return true;
        }
    return false;
}

/* b widened by WIDEN each side, inside the domain where it does not wrap,
 * its lambda range taken afresh for the wider (u, v). */
static bool widen(const rl_fx_query *qr, rl_vec3 q, const cbox *b, rl_interval X[3])
{
    const rl_fx_surface *s = qr->surf;
    double lo[2] = {s->umin, s->vmin}, hi[2] = {s->umax, s->vmax}, per[2] = {s->uperiod, s->vperiod};
    for (int i = 0; i < 2; i++) {
        double w = WIDEN * rl_iv_width(b->x[i]);
        X[i] = rl_iv(b->x[i].lo - w, b->x[i].hi + w);
        if (per[i] <= 0)
            X[i] = rl_iv_intersect(X[i], rl_iv(lo[i], hi[i]));
    }
    X[2] = rl_iv(-INFINITY, INFINITY);
    fx_cert_encl e;
    fx_cert_enclose(qr, X[0], X[1], &e);
    if (!fx_cert_lambda(qr, q, &e, b->sign, &X[2]))
        return false;
    double w = WIDEN * rl_iv_width(X[2]) + 1e-300;
    X[2] = rl_iv(X[2].lo - w, X[2].hi + w);
    return true;
}

/* The start cells' test (curved_cells.c) on b's (u, v): conditions on p
 * and the normal alone, without lambda, so with less interval dependency
 * than the residual; they hold at every image, so a box failing them holds
 * none.  The normal field G stands for p_u x p_v (the conditions do not
 * depend on its length or sign). */
static bool cell_excluded(const rl_fx_query *qr, rl_vec3 q, fx_cert_encl *e)
{
    rl_fx_cells c = {1, 1, &e->P, &e->G};
    return fx_cell_excluded(&c, 0, qr->kind, qr->src, qr->n, q);
}

/* Large boxes seldom pass Krawczyk's test (J(X) is wide): splitting them
 * first saves the attempts. */
static bool small(const rl_fx_surface *s, const cbox *b)
{
    return rl_iv_width(b->x[0]) <= TRY_REL * (s->umax - s->umin) && rl_iv_width(b->x[1]) <= TRY_REL * (s->vmax - s->vmin);
}

/* The two halves of b along the parameter whose width is the larger part
 * of the domain's; false at the width floor. */
static bool split(const rl_fx_surface *s, const cbox *b, cbox out[2])
{
    double ru = rl_iv_width(b->x[0]) / (s->umax - s->umin), rv = rl_iv_width(b->x[1]) / (s->vmax - s->vmin);
    if (!(fmax(ru, rv) > MIN_REL))
        return false;
    int ax = ru >= rv ? 0 : 1;
    double m = rl_iv_mid(b->x[ax]);
    out[0] = out[1] = *b;
    out[0].x[ax].hi = m, out[1].x[ax].lo = m;
    return true;
}

bool rl_fx_can_certify(const rl_fx_query *qr)
{
    return (qr->kind == RL_FX_CMIRROR || (qr->kind == RL_FX_CREFRACT && qr->n > 0)) && !qr->isurf && qr->surf &&
           qr->surf->eval_iv && qr->surf->normal_iv;
}

bool rl_fx_certify(const rl_fx_query *qr, rl_vec3 q, const double (*x)[3], int n, rl_fx_cert_stats *st)
{
    rl_fx_cert_stats t = {0, 0, NULL, {{0, 0}, {0, 0}, {0, 0}}};
    if (!rl_fx_can_certify(qr))
        return false;
    const rl_fx_surface *s = qr->surf;
    cbox stack[STACK];
    ledger book;                /* about 25 kB */
    ledger *L = &book;
    int sp = 0;
    L->n = 0;
    memset(L->claimed, 0, sizeof L->claimed);
    /* a periodic parameter over its whole period: the solver wraps its
     * images there (1.139), so that is where completeness must hold */
    rl_interval U = rl_iv(s->umin, s->uperiod > 0 ? s->umin + s->uperiod : s->umax);
    rl_interval V = rl_iv(s->vmin, s->vperiod > 0 ? s->vmin + s->vperiod : s->vmax);
    for (int sign = -1; sign <= 1; sign += 2)
        stack[sp++] = (cbox){{U, V, rl_iv(-INFINITY, INFINITY)}, sign};
    bool ok = true;
    while (sp > 0 && ok) {
        cbox b = stack[--sp];
        rl_interval F[3], X[3];
        bool smooth;
        ok = ++t.boxes <= MAX_BOXES;
        t.why = ok ? NULL : "box budget";
        memcpy(t.at, b.x, sizeof t.at);
        fx_cert_encl e;
        if (ok)
            fx_cert_enclose(qr, b.x[0], b.x[1], &e);
        if (!ok || cell_excluded(qr, q, &e) || !fx_cert_lambda(qr, q, &e, b.sign, &b.x[2]) ||
            !fx_cert_eval(qr, q, &e, b.x[2], F, NULL, &smooth) ||
            !holds_zero(F))
            continue;
        kres r = small(s, &b) && widen(qr, q, &b, X) ? krawczyk(qr, q, X) : K_OPEN;
        if (r == K_UNIQUE) {
            rl_interval W[3];
            widen(qr, q, &b, W);    /* the image is unique in the widened box */
            ok = record(L, s, W, X, b.sign, x, n);
            t.why = ok ? NULL : "a proven image not reported";
            t.proven++;
            continue;
        }
        if (r == K_EMPTY)
            continue;
        ok = sp + 2 <= STACK && split(s, &b, &stack[sp]);
        t.why = ok ? NULL : "width floor";
        sp += ok ? 2 : 0;
    }
    if (st)
        *st = t;
    return ok;
}
