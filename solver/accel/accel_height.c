/* accel_height.c: explicit y = f(x, z), h(t) = y(t) - f(x(t), z(t)), as a
 * grid of (x, z) tiles with certified enclosures of f and its gradient.
 *
 * The box's x and z ranges are cut into 2^D x 2^D tiles.  Each tile T is
 * widened by 1/1024 of its size to T' and once, for all rays, the build
 * keeps (rl_expr_eval_iv, outward rounded): F = f(T'), FX and FZ enclosing
 * df/dx and df/dz over T', and fc = f at a centre (xc, zc) of T' (a point
 * enclosure); a tile where any RL_IV_* flag is set (a pole, a domain edge,
 * a jump) keeps F = all of y and proves nothing else.  The hull of all F
 * bounds f over the box.
 *
 * A ray walks the tiles its (x, z) footprint crosses, front to back, from
 * its entry to the slab of y where that hull lies: a 2D DDA that cuts its
 * t into consecutive spans, each the ray's t in one tile as computed in
 * doubles.  For each span S = [a, b], in this order: the range test (Y
 * against F), the monotony (h' against 0), the mean-value form; the first
 * that decides ends the test.
 *
 * Why no root is lost.
 *   Cover: the spans of a walk are consecutive (each begins at the double
 *   where the one before ended) from the slab's entry to its exit, or to
 *   l->stop when the list is full, where the next call begins; the part of
 *   [a0, b0] outside the y slab is where the ray's y (slab_span's widened
 *   arithmetic, as for any cell) misses every value f takes.  So every t
 *   is in a span that is kept or that one of the tests below drops.
 *   Tests rest on nothing the walk computed: the walk's rounding (a tile
 *   picked one off near an edge, a crossing a few ulps off) only decides
 *   which tile is asked.  A span is decided only after the outward-rounded
 *   enclosures X, Z of the ray's x, z over S (coord_iv) are proven inside
 *   that tile's T' (else S is kept, undecided, for the leaf solve's full
 *   evaluation).  Then for every t in S the point (x(t), z(t)) is in T':
 *   f(x, z) is in F, and by the mean-value theorem on the convex T' (f
 *   continuous there, no RL_IV_* flag; the derivative enclosures hold the
 *   one-sided derivatives of abs, min, max, rl_expr.h, which is what the
 *   theorem needs of a Lipschitz f along a segment) in
 *   fc + FX (x - xc) + FZ (z - zc).  So h(S) lies in Y - F and in
 *   Y - fc - FX (X - xc) - FZ (Z - zc) (rounded outward, mean_value_iv):
 *   when either excludes 0, S holds no root and is dropped, and the sign
 *   of that enclosure is the sign of h on all of the closed S, at b too:
 *   it is handed to the span after (SPAN_POS or SPAN_NEG), which begins at
 *   b.  And h'(S) lies in Vy - FX Vx - FZ Vz (slope_iv): when that
 *   excludes 0, h is strictly monotone on S (SPAN_UP, SPAN_DOWN, with the
 *   lower bound slope of |h'|): moving away from 0 from a sign proven at a
 *   it has none and keeps that sign to b (dropped); else it is kept with
 *   those facts for accel_leaf.c, which proves its one root or its none
 *   from point enclosures, and with where the tangent plane of f at the
 *   tile's centre (f and its gradient there in doubles, fm, gx, gz) meets
 *   the ray: a guess that saves values, which no test here or there
 *   trusts.  A kept monotone span also carries the tile's static bound
 *   pb = {E, LX, LZ}: E bounds the rounding of f's value in doubles at any
 *   point of doubles in T' (rl_expr_round_bound over T', once per tile),
 *   LX, LZ the magnitudes of FX, FZ.  For t in S both the exact (x, z)(t)
 *   and the computed one lie in X x Z, inside T' (the rounding of q + v t
 *   is monotone in t, so the computed coordinates stay between those at
 *   a and b), which is what rl_root_fn.h_bound asks of the region; the
 *   bound goes only with a span of the tile's own (a cut keeps it inside
 *   [a, b], a merge or an extension drops the flags and with them the
 *   bound).  Where a tile's flags are set nothing is
 *   dropped or flagged; an empty F (f defined nowhere on T') drops the
 *   span, as the interval solver drops boxes where h is undefined.
 *   What it rests on: the inclusion property of rl_expr_eval_iv (libm
 *   within the two ulps interval.c allows it), the error analyses of
 *   coord_iv and of the sums of products (written beside them), and
 *   flags clear meaning continuous, as the interval solver already takes
 *   it.  A point x(t) outside the box by the rounding of its slab (a ray
 *   from 2^40 tile sizes away) may fall outside every T': there the y slab
 *   says nothing, but such a root lies outside the object's box anyway,
 *   as with the pyramid this replaces.
 */
#include "accel_impl.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEPTH 5

typedef struct tile_iv {
    rl_interval F, fc, fx, fz;
    double fm, gx, gz;  /* f and its gradient at the centre in doubles: a model, for guesses only */
    double pb[3];       /* E, LX, LZ: rl_root_fn.h_bound's b over T' (E infinite: none) */
    int ok;  /* no RL_IV_* flag on T': fc, fx, fz hold */
} tile_iv;

typedef struct height {
    accel_hdr h;
    int depth, n;            /* n = 2^depth tiles a side */
    rl_interval range;       /* the hull of every tile's F */
    double *xs, *zs;         /* n + 1 edges each */
    double *xw, *zw;         /* T' per column / row: [xw[2i], xw[2i+1]] */
    double *xc, *zc;         /* the centres fc is taken at */
    tile_iv *t;              /* index j n + i */
} height;

static void edges(double *e, double *w, double *mid, int n, double lo, double hi)
{
    for (int i = 0; i < n; i++)
        e[i] = lo + (hi - lo) * i / n;
    e[n] = hi;
    double pad = (hi - lo) / n / 1024;
    for (int i = 0; i < n; i++) {
        w[2 * i] = e[i] - pad, w[2 * i + 1] = e[i + 1] + pad;
        mid[i] = 0.5 * e[i] + 0.5 * e[i + 1];
    }
}

static tile_iv tile_of(const rl_expr *f, const double *xw, const double *zw, double xc, double zc)
{
    tile_iv t = {rl_iv(-INFINITY, INFINITY), rl_iv_empty(), rl_iv_empty(), rl_iv_empty(), NAN, NAN, NAN,
                 {INFINITY, INFINITY, INFINITY}, 0};
    rl_interval v[2] = {rl_iv(xw[0], xw[1]), rl_iv(zw[0], zw[1])}, g[2];
    int flags = 0;
    rl_interval F = rl_expr_eval_iv_flags(f, v, g, &flags);
    if (flags)
        return t;  /* a pole or domain edge in the tile bounds nothing: all of y */
    t.F = F;
    rl_interval c[2] = {rl_iv_point(xc), rl_iv_point(zc)};
    t.fc = rl_expr_eval_iv_flags(f, c, NULL, &flags);
    t.fx = g[0], t.fz = g[1];
    double p[2] = {xc, zc}, d[2];
    t.fm = rl_expr_eval_grad(f, p, d);
    t.gx = d[0], t.gz = d[1];
    t.pb[0] = rl_expr_round_bound(f, v);
    t.pb[1] = fmax(fabs(g[0].lo), fabs(g[0].hi)), t.pb[2] = fmax(fabs(g[1].lo), fabs(g[1].hi));
    t.ok = !flags && !rl_iv_is_empty(F) && !rl_iv_is_empty(t.fc) && !rl_iv_is_empty(g[0]) &&
           !rl_iv_is_empty(g[1]);
    return t;
}

void *accel_height_build(const rl_object *o, rl_accel_info *info)
{
    if (!o->bounds.has_box || !o->func.f)
        return NULL;
    int n = 1 << DEPTH;
    size_t bytes = sizeof(height) + (8 * (size_t)n + 2) * sizeof(double) + (size_t)n * n * sizeof(tile_iv);
    height *g = malloc(bytes);
    if (!g)
        return NULL;
    memset(&g->h, 0, sizeof g->h);
    g->h.type = ACCEL_HEIGHT;
    const double lo[3] = {o->bounds.lo.x, o->bounds.lo.y, o->bounds.lo.z};
    const double hi[3] = {o->bounds.hi.x, o->bounds.hi.y, o->bounds.hi.z};
    memcpy(g->h.lo, lo, sizeof lo);
    memcpy(g->h.hi, hi, sizeof hi);
    g->h.axes[0] = 0, g->h.axes[1] = 2, g->h.dims = 2;
    g->depth = DEPTH, g->n = n;
    g->t = (tile_iv *)(g + 1);
    g->xs = (double *)(g->t + (size_t)n * n);
    g->zs = g->xs + n + 1;
    g->xw = g->zs + n + 1, g->zw = g->xw + 2 * n;
    g->xc = g->zw + 2 * n, g->zc = g->xc + n;
    edges(g->xs, g->xw, g->xc, n, lo[0], hi[0]);
    edges(g->zs, g->zw, g->zc, n, lo[2], hi[2]);
    g->range = rl_iv_empty();
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            tile_iv *t = &g->t[(size_t)j * n + i];
            *t = tile_of(o->func.f, g->xw + 2 * i, g->zw + 2 * j, g->xc[i], g->zc[j]);
            g->range = rl_iv_hull(g->range, t->F);
        }
    info->type = "height";
    info->bytes = bytes;
    info->cells = (long)n * n;
    info->depth = DEPTH;
    return g;
}

/* The ray's x, y, z at one t in doubles with a bound on their rounding
 * (rl_coord_err, rl_vec.h).  A walk computes it once at each tile
 * boundary, for the span that ends there and the one that begins there. */
typedef struct ray_at {
    double p[3], e[3];
} ray_at;

static inline void ray_at_t(const ray_ctx *c, double t, ray_at *r)
{
    r->p[0] = rl_coord_err(c->q[0], c->v[0], t, &r->e[0]);
    r->p[1] = rl_coord_err(c->q[1], c->v[1], t, &r->e[1]);
    r->p[2] = rl_coord_err(c->q[2], c->v[2], t, &r->e[2]);
}

/* q + v [a, b] enclosed from the ends' coordinates (ray_at_t): the hull of
 * the two ends widened by their bounds, in a few operations where the
 * interval arithmetic of ray_coord_iv takes a few dozen. */
static inline rl_interval coord_iv(const ray_at *a, const ray_at *b, int k)
{
    double xa = a->p[k], xb = b->p[k];
    return xa <= xb ? rl_iv(xa - a->e[k], xb + b->e[k]) : rl_iv(xb - b->e[k], xa + a->e[k]);
}

/* Sums of products of the tiles' finite enclosures, in doubles and then
 * widened: each product and each sum rounds by at most u = 2^-53 of a
 * magnitude below S, the sum of the terms' magnitudes, so 8 u S covers
 * the three or four of them (16 u S below, where the differences x - xc
 * round too); 1e-300 an underflow.  A few operations where the interval
 * arithmetic takes a few dozen each, on every tile the range keeps. */
static double min2(double a, double b) { return a < b ? a : b; }
static double max2(double a, double b) { return a > b ? a : b; }
static double mag2(double a, double b) { return max2(fabs(a), fabs(b)); }

/* h' = vy - vx f_x - vz f_z over the tile. */
static rl_interval slope_iv(const double *v, const tile_iv *t)
{
    double a0 = v[0] * t->fx.lo, a1 = v[0] * t->fx.hi, b0 = v[2] * t->fz.lo, b1 = v[2] * t->fz.hi;
    double S = fabs(v[1]) + mag2(a0, a1) + mag2(b0, b1), e = 4 * DBL_EPSILON * S + 1e-300;
    if (!(S < INFINITY))
        return rl_iv(-INFINITY, INFINITY);
    return rl_iv(v[1] - max2(a0, a1) - max2(b0, b1) - e, v[1] - min2(a0, a1) - min2(b0, b1) + e);
}

/* The products' bounds of F [d0, d1]. */
static void prod(rl_interval F, double d0, double d1, double *lo, double *hi)
{
    double p0 = F.lo * d0, p1 = F.lo * d1, p2 = F.hi * d0, p3 = F.hi * d1;
    *lo = min2(min2(p0, p1), min2(p2, p3)), *hi = max2(max2(p0, p1), max2(p2, p3));
}

/* Y - fc - FX (X - xc) - FZ (Z - zc): h over the span by the mean value. */
static rl_interval mean_value_iv(const tile_iv *t, rl_interval X, rl_interval Z, rl_interval Y, double xc, double zc)
{
    double pl, ph, ql, qh;
    prod(t->fx, X.lo - xc, X.hi - xc, &pl, &ph);
    prod(t->fz, Z.lo - zc, Z.hi - zc, &ql, &qh);
    double S = mag2(Y.lo, Y.hi) + mag2(t->fc.lo, t->fc.hi) + mag2(pl, ph) + mag2(ql, qh);
    double e = 8 * DBL_EPSILON * S + 1e-300;
    if (!(S < INFINITY))
        return rl_iv(-INFINITY, INFINITY);
    return rl_iv(Y.lo - t->fc.hi - ph - qh - e, Y.hi - t->fc.lo - pl - ql + e);
}

/* What tile (i, j) proves of the ray's span [a, b] (the file's header),
 * sa the sign of h at a when known (0: not): 0 no root there (*sign: h's
 * sign on it, 0 not known), else 1 and *flags the SPAN_UP / SPAN_DOWN it
 * proves, with |h'| >= *slope.  The cheap tests first: the range, then the
 * monotony (from a known sign at a, h moving away from 0 keeps it to b),
 * the mean-value form last. */
static int tile_test(const height *g, int i, int j, const ray_ctx *c, const ray_at *a, const ray_at *b, int sa,
                     int *flags, int *sign, double *slope, double *est, const double **bound)
{
    *flags = 0, *sign = 0, *slope = 0, *est = NAN, *bound = NULL;
    const tile_iv *t = &g->t[(size_t)j * g->n + i];
    rl_interval X = coord_iv(a, b, 0), Z = coord_iv(a, b, 2);
    const double *xw = g->xw + 2 * i, *zw = g->zw + 2 * j;
    if (!(X.lo >= xw[0] && X.hi <= xw[1] && Z.lo >= zw[0] && Z.hi <= zw[1]))
        return 1;  /* not the tile the walk thought: searched in full */
    if (rl_iv_is_empty(t->F))
        return 0;  /* f defined nowhere on T' */
    rl_interval Y = coord_iv(a, b, 1);
    if (Y.hi < t->F.lo || Y.lo > t->F.hi) {
        *sign = Y.lo > t->F.hi ? 1 : -1;
        return 0;
    }
    if (!t->ok)
        return 1;
    rl_interval d = slope_iv(c->v, t);
    int sd = rl_iv_sign(d);
    if (sd != 0 && sd == sa) {
        *sign = sa;
        return 0;
    }
    int s = rl_iv_sign(mean_value_iv(t, X, Z, Y, g->xc[i], g->zc[j]));
    if (s != 0) {
        *sign = s;
        return 0;
    }
    *flags = sd > 0 ? SPAN_UP : sd < 0 ? SPAN_DOWN : 0;
    *slope = sd > 0 ? d.lo : sd < 0 ? -d.hi : 0;
    if (sd != 0) {
        /* the root of the tangent plane at the centre along the ray */
        double xc = g->xc[i], zc = g->zc[j], m = c->v[1] - t->gx * c->v[0] - t->gz * c->v[2];
        *est = (t->fm + t->gx * (c->q[0] - xc) + t->gz * (c->q[2] - zc) - c->q[1]) / m;
        if (t->pb[0] < INFINITY && t->pb[1] < INFINITY && t->pb[2] < INFINITY)
            *bound = t->pb;
    }
    return 1;
}

static int clampi(double x, int n)
{
    return !(x >= 0) ? 0 : x >= n ? n - 1 : (int)x;
}

/* The t where the ray leaves tile column i (edges e, q + v t): +inf when
 * it runs along the axis. */
static double exit_t(const double *e, int i, double q, double v)
{
    return v > 0 ? (e[i + 1] - q) / v : v < 0 ? (e[i] - q) / v : INFINITY;
}

static int sign_flags(int s)
{
    return s > 0 ? SPAN_POS : s < 0 ? SPAN_NEG : 0;
}

/* The DDA over [t, tb], spans into l; sign: h's sign at t (0: unknown).
 * Each exit is recomputed only when the walk leaves by it, and the ray's
 * coordinates at a tile boundary serve the spans on both sides. */
static void walk(const height *g, const ray_ctx *c, double t, double tb, int sign, span_list *l)
{
    int n = g->n;
    ray_at ends[2], *at = &ends[0], *ae = &ends[1];
    ray_at_t(c, t, at);
    int i = clampi((at->p[0] - g->h.lo[0]) / (g->h.hi[0] - g->h.lo[0]) * n, n);
    int j = clampi((at->p[2] - g->h.lo[2]) / (g->h.hi[2] - g->h.lo[2]) * n, n);
    int si = c->v[0] > 0 ? 1 : c->v[0] < 0 ? -1 : 0, sj = c->v[2] > 0 ? 1 : c->v[2] < 0 ? -1 : 0;
    double tx = exit_t(g->xs, i, c->q[0], c->v[0]), tz = exit_t(g->zs, j, c->q[2], c->v[2]);
    for (;;) {
        double te = min2(min2(tx, tz), tb);
        if (te > t) {
            if (l->n >= l->max) {
                l->stop = t;
                return;
            }
            int fl, s;
            double slope, est;
            const double *bound;
            ray_at_t(c, te, ae);
            if (tile_test(g, i, j, c, at, ae, sign, &fl, &s, &slope, &est, &bound)) {
                int n0 = l->n;
                span_add_flags(l, t, te, fl | sign_flags(sign), slope);
                /* only on a span of its own, inside [t, te] (a cut keeps
                 * it there): the bound holds on this tile's span alone */
                if (fl && l->n == n0 + 1)
                    l->s[n0].est = est, l->s[n0].bound = bound;
                sign = 0;
            } else {
                sign = s;
            }
            ray_at *sw = at;
            t = te, at = ae, ae = sw;
        }
        if (!(t < tb))
            return;
        if (tx <= tz) {
            i += si;
            if (i >= 0 && i < n)
                tx = exit_t(g->xs, i, c->q[0], c->v[0]);
        } else {
            j += sj;
            if (j >= 0 && j < n)
                tz = exit_t(g->zs, j, c->q[2], c->v[2]);
        }
        if (i < 0 || i >= n || j < 0 || j >= n) {
            /* rounding left the grid before tb: the rest as it is */
            if (l->n >= l->max)
                l->stop = t;
            else
                span_add_flags(l, t, tb, sign_flags(sign), 0);
            return;
        }
    }
}

/* slab_span (accel.c) of the y slab [lo, hi] over [*ta, *tb], one axis's
 * slab_axis (a call and a copy of the ray were a third of a walk's setup). */
static bool y_slab(const ray_ctx *c, double lo, double hi, double *ta, double *tb)
{
    return slab_axis(c->q[1], c->v[1], lo, hi, ta, tb) && *ta <= *tb;
}

void accel_height_spans(const void *a, const ray_ctx *c, double a0, double b0, span_list *l)
{
    const height *g = a;
    if (rl_iv_is_empty(g->range))
        return;  /* f defined nowhere in the box */
    double ta = a0, tb = b0;
    if (isfinite(g->range.lo) && isfinite(g->range.hi) && !y_slab(c, g->range.lo, g->range.hi, &ta, &tb))
        return;  /* y stays above or below every value of f */
    if (!(ta < tb)) {
        span_add(l, ta, tb);  /* one point: no tile to walk, searched as it is */
        return;
    }
    int sign = 0;
    if (ta > a0) {
        /* above or below every value of f before ta: that sign at ta */
        ray_at e0, e1;
        ray_at_t(c, a0, &e0), ray_at_t(c, ta, &e1);
        rl_interval Y = coord_iv(&e0, &e1, 1);
        sign = Y.lo > g->range.hi ? 1 : Y.hi < g->range.lo ? -1 : 0;
    }
    walk(g, c, ta, tb, sign, l);
}
