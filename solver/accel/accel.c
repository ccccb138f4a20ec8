/* accel.c: the structure of an object (built at its first query), the
 * span list and slab arithmetic the traversals share, and the root solve
 * over the spans (contracts in rl_accel.h and accel_impl.h). */
#include "accel_impl.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Always a block, so that "no structure" is remembered too. */
static void *build(const rl_object *o)
{
    rl_accel_info info = {0};
    double t = now_s();
    void *a = NULL;
    if (o->kind == RL_SURF_EXPLICIT)
        a = accel_height_build(o, &info);
    else if (o->kind == RL_SURF_IMPLICIT)
        a = accel_octree_build(o, &info);
    else if (o->kind == RL_SURF_PARAMETRIC)
        a = accel_patch_build(o, &info);
    if (!a) {
        accel_hdr *h = calloc(1, sizeof *h);
        if (h)
            h->type = ACCEL_NONE;
        return h;
    }
    accel_hdr *h = a;
    h->info = info;
    h->info.build_s = now_s() - t;
    const char *env = getenv("RAYLAB_ACCEL_STATS");
    if (env && *env == '1')
        fprintf(stderr, "accel: %s %s: %s depth %d, %ld cells, %zu bytes, built in %.3g s\n",
                o->kind == RL_SURF_EXPLICIT   ? "explicit"
                : o->kind == RL_SURF_IMPLICIT ? "implicit"
                                              : "parametric",
                o->name, h->info.type, h->info.depth, h->info.cells, h->info.bytes, h->info.build_s);
    return a;
}

static const accel_hdr *get(const rl_object *o)
{
    rl_object *w = (rl_object *)o;  /* a cache of the model, not part of it */
    void *a;
#pragma omp atomic read
    a = w->accel;
    if (!a) {
        /* One build per object even when render threads meet it at once. */
#pragma omp critical(rl_accel_build)
        {
            if (!w->accel) {
                void *b = build(o);
#pragma omp atomic write
                w->accel = b;
                (void)b;  /* gcc counts the atomic store as no use */
            }
            a = w->accel;
        }
    }
    const accel_hdr *h = a;
    return h && h->type != ACCEL_NONE ? h : NULL;
}

bool rl_accel_info_of(const rl_object *o, rl_accel_info *info)
{
    const accel_hdr *h = get(o);
    if (h && info)
        *info = h->info;
    return h != NULL;
}

void span_add(span_list *l, double a, double b)
{
    span_add_flags(l, a, b, 0, 0);
}

void span_add_flags(span_list *l, double a, double b, int flags, double slope)
{
    int sign = SPAN_POS | SPAN_NEG;
    if (a < l->t0)
        a = l->t0, flags &= ~sign;
    if (b > l->t1)
        b = l->t1;
    if (!(a <= b))
        return;
    if (l->n > 0 && a < l->s[l->n - 1].t0) {
        /* Before the last span: cells come front to back only up to the
         * widening of their spans (a sliver a few ulps long cut off a cell
         * may sort after its neighbour), and neither "inside the last one"
         * nor the cut below would cover [a, last->t0).  The spans it
         * reaches merge into one, so the list still covers all it was
         * given; the last span had t0 > a, so there is room. */
        while (l->n > 0 && l->s[l->n - 1].t1 >= a) {
            l->n--;
            a = fmin(a, l->s[l->n].t0);
            b = fmax(b, l->s[l->n].t1);
        }
        l->s[l->n].t0 = a;
        l->s[l->n].flags = 0;
        l->s[l->n++].t1 = b;
        return;
    }
    rl_accel_span *last = l->n > 0 ? &l->s[l->n - 1] : NULL;
    if (last && a <= last->t1) {
        if (b <= last->t1)
            return;  /* inside the last one */
        double c = 0.5 * a + 0.5 * last->t1;
        if (c <= last->t0 || l->n >= l->max) {
            last->t1 = b;
            last->flags = 0;
            return;
        }
        last->t1 = c;
        if (c != a)
            flags &= ~sign;
        a = c;
    }
    if (l->n < l->max) {
        l->s[l->n].t0 = a;
        l->s[l->n].flags = flags;
        l->s[l->n].slope = slope;
        l->s[l->n].est = NAN;
        l->s[l->n].bound = NULL;
        l->s[l->n++].t1 = b;
    } else {
        last->t1 = l->t1;  /* full: the last span takes the rest, which is safe */
        last->flags = 0;
    }
}

bool slab_span(const ray_ctx *c, const double *lo, const double *hi, const int *axes, int dims, double *a,
               double *b)
{
    double ta = c->t0, tb = c->t1;
    for (int d = 0; d < dims; d++) {
        int k = axes[d];
        if (!slab_axis(c->q[k], c->v[k], lo[k], hi[k], &ta, &tb))
            return false;
    }
    *a = ta;
    *b = tb;
    return ta <= tb;
}

rl_interval ray_coord_iv(const ray_ctx *c, int k, double a, double b)
{
    return rl_iv_add(rl_iv_point(c->q[k]), rl_iv_mul_point(c->v[k], rl_iv(a, b)));
}

static void (*const spans_of[])(const void *, const ray_ctx *, double, double, span_list *) = {
    NULL, accel_height_spans, accel_octree_spans, NULL};

/* The spans of [t0, t1] (rl_accel_spans) from at most max of them; *stop
 * is t1, or where a resumable traversal stopped, full (the spans then
 * cover [t0, *stop], and *stop > t0). */
static int spans_from(const accel_hdr *h, rl_ray r, double t0, double t1, rl_accel_span *spans, int max,
                      double *stop)
{
    ray_ctx c = {{r.q.x, r.q.y, r.q.z}, {r.v.x, r.v.y, r.v.z}, t0, t1};
    span_list l = {spans, 0, max, t0, t1, t1};
    *stop = t1;
    if (max <= 0 || !(t0 <= t1))
        return 0;
    double a, b;
    /* Outside the cells (slivers left by the rounding of the box span) the
     * structure knows nothing: searched as before. */
    if (!slab_span(&c, h->lo, h->hi, h->axes, h->dims, &a, &b)) {
        span_add(&l, t0, t1);
        return l.n;
    }
    if (a > t0)
        span_add(&l, t0, a);
    spans_of[h->type](h, &c, a, b, &l);
    if (l.stop < t1 && l.n > 0) {
        *stop = l.stop;
        return l.n;
    }
    if (b < t1)
        span_add(&l, b, t1);
    return l.n;
}

int rl_accel_spans(const rl_object *o, rl_ray r, double t0, double t1, rl_accel_span *spans, int max)
{
    const accel_hdr *h = get(o);
    if (!h || !spans_of[h->type])
        return -1;  /* none, or one that is not a span structure (the patch tree) */
    double stop;
    int n = spans_from(h, r, t0, t1, spans, max, &stop);
    if (stop < t1) {  /* full: the last span takes the rest, which is safe */
        spans[n - 1].t1 = t1;
        spans[n - 1].flags = 0;
    }
    return n;
}

const struct rl_param_tree *rl_accel_param_tree(const rl_object *o)
{
    const accel_hdr *h = get(o);
    return h && h->type == ACCEL_PATCH ? accel_patch_tree(h) : NULL;
}

/* The box [t - err, t + err] a root claims, as its readers compute it. */
static double box_lo(const rl_root *r) { return r->t - r->err; }
static double box_hi(const rl_root *r) { return r->t + r->err; }

/* h strictly monotone over the hull of two boxes: D(hull) excludes 0 (and
 * no pole or domain edge there), so the hull holds at most one root. */
static bool monotone_hull(const rl_root_fn *fn, const rl_root *a, const rl_root *b)
{
    int flags = 0;
    rl_interval d, x = rl_iv(fmin(box_lo(a), box_lo(b)), fmax(box_hi(a), box_hi(b)));
    if (fn->hiv_flags)
        fn->hiv_flags(fn->ctx, x, &d, &flags);
    else
        fn->hiv(fn->ctx, x, &d);
    return !flags && !rl_iv_is_empty(d) && !rl_iv_contains(d, 0);
}

/* What a box proves (rl_root.h): 2 certified, one simple root; 1 a sign
 * change of a continuous h, a root at least; 0 nothing (undecided, or a
 * tangency within precision). */
static int proof_of(const rl_root *r)
{
    if (r->flags & RL_ROOT_CERTIFIED)
        return 2;
    return r->flags & (RL_ROOT_UNRESOLVED | RL_ROOT_MULTIPLE) ? 0 : 1;
}

static void add_stats(rl_root_stats *to, const rl_root_stats *st)
{
    to->evals += st->evals, to->iv_evals += st->iv_evals, to->steps += st->steps;
    to->divisions += st->divisions, to->truncated |= st->truncated;
}

/* The hull [lo, hi] of two boxes that meet at a cut, solved again as one
 * span (at most 2 boxes, into r): the guaranteed method covers every root
 * of [lo, hi], so of both boxes.  -1 when it needs more room. */
static int resolve_hull(const rl_root_method *m, const rl_root_fn *fn, double lo, double hi,
                        const rl_root_opts *ro, rl_root *r, rl_root_stats *tot)
{
    rl_root_stats st = {0};
    int j = accel_leaf_solve(m, fn, lo, hi, ro, r, 2, &st);
    bool full = st.truncated;
    st.truncated = false;
    add_stats(tot, &st);
    return full || j > 2 ? -1 : j;
}

/* Spans share their ends, so the first box of a span may meet the last box
 * of the span before: a root on the shared end found by both, or two
 * undecided zones that run into each other there.  Neither box may simply
 * be dropped, for it may be the only one that covers a root: the undecided
 * zone of the span [0.00134504333, 0.00134507015] (make stress, implicit
 * case 293 at RAYLAB_SEED=20261213) met the zone before it at 0.00134504333
 * and was dropped as a repeat, and with it the root at 0.00134506914 it
 * alone covered.  In order:
 *   one box stands for both when that is proven: h monotone over the hull
 *   (at most one root there) and the box a proven root (so the hull's one
 *   root is in it); the best proof is kept, of equal proofs the tighter box;
 *   two boxes no wider together than 4 eps are what the method decides
 *   when a cut does not stop it (a root on a cell face: neither side could
 *   look past the cut for a certain sign), so their hull is solved again
 *   as one span, which covers what both did;
 *   else the two become their hull, as rl_root_interval merges the boxes of
 *   one span, flagged as both were when they agree and undecided when they
 *   do not (two certified boxes may then hold two roots: undecided too).
 * Returns the new count of roots, the k new ones at roots[n] included. */
static int join_shared(const rl_root_method *m, const rl_root_fn *fn, const rl_root_opts *ro, rl_root *roots,
                       int n, int k, rl_root_stats *tot)
{
    if (n == 0 || k == 0)
        return n + k;
    rl_root *prev = &roots[n - 1], *next = &roots[n];
    if (box_lo(next) > box_hi(prev))
        return n + k;
    int pp = proof_of(prev), pn = proof_of(next);
    double lo = fmin(box_lo(prev), box_lo(next)), hi = fmax(box_hi(prev), box_hi(next));
    double eps = ro && ro->eps > 0 ? ro->eps : 1e-9;  /* the root methods' default */
    rl_root r[2];
    int j = -1;
    if (fmax(pp, pn) > 0 && monotone_hull(fn, prev, next)) {
        r[0] = pn > pp || (pn == pp && next->err < prev->err) ? *next : *prev;
        j = 1;
    } else if (hi - lo <= 4 * eps) {
        j = resolve_hull(m, fn, lo, hi, ro, r, tot);
    }
    if (j < 0) {
        double t = 0.5 * lo + 0.5 * hi, err = fmax(t - lo, hi - t);
        while (t - err > lo || t + err < hi)
            err = nextafter(err, INFINITY);  /* the hull, in the readers' own rounding */
        r[0].flags = prev->flags == next->flags && pp < 2 ? prev->flags : RL_ROOT_UNRESOLVED;
        r[0].t = t, r[0].err = err;
        j = 1;
    }
    /* r[0..j) replaces prev and next; the span's other roots follow. */
    if (j != 2)
        memmove(&roots[n - 1 + j], &roots[n + 1], (size_t)(k - 1) * sizeof *roots);
    for (int i = 0; i < j; i++)
        roots[n - 1 + i] = r[i];
    return n - 1 + j + k - 1;
}

/* The spans a first-hit query asks the resumable traversal (height) for
 * at once: it mostly ends in the first few, and the rest is not walked. */
#define FIRST_CHUNK 2

int rl_accel_root_solve(const rl_object *o, const rl_solve_opts *cfg, rl_ray r, const rl_root_method *m,
                        const rl_root_fn *fn, double t0, double t1, const rl_root_opts *ro, rl_root *roots,
                        int max, rl_root_stats *rs)
{
    rl_accel_span sp[RL_ACCEL_MAX_SPANS];
    /* On unless `accel off`, for the guaranteed method only: every part of
     * the span it skips is proven root-free by an enclosure, and the parts'
     * answers are joined where they meet so that together they cover what
     * each did (join_shared).  make stress at full size, with the
     * structures on and off, loses no root either way (seeds 20261213, 1,
     * 777; the two it once lost, implicit cases 293 and 314, are in
     * tests/test_accel.c). */
    const accel_hdr *h = m == &rl_root_interval && !(cfg && cfg->accel < 0) ? get(o) : NULL;
    if (!h || !spans_of[h->type])
        return m->solve(fn, t0, t1, ro, roots, max, rs);
    rl_root_stats tot = {0};
    /* Each part is solved on its own, but the tangent judgement stays
     * relative to the whole span, as without the structure: relative to a
     * cell's part, 1/32 of it or less, zones of g^2 the method calls
     * tangent came out undecided (make stress, family multiple). */
    rl_root_opts whole = ro ? *ro : (rl_root_opts){0};
    if (!(whole.span > 0))
        whole.span = t1 - t0;
    ro = &whole;
    int n = 0, chunk = ro->first_only && h->type == ACCEL_HEIGHT ? FIRST_CHUNK : RL_ACCEL_MAX_SPANS;
    leaf_carry carry = {NAN, 0};
    bool done = false;
    for (double from = t0, stop; !done; from = stop) {
        int ns = spans_from(h, r, from, t1, sp, chunk, &stop);
        done = !(stop < t1);
        for (int i = 0; i < ns; i++) {
            if (n >= max) {
                tot.truncated = true;  /* the spans left may hold more */
                done = true;
                break;
            }
            int k = accel_leaf_solve_span(m, fn, &sp[i], ro, roots + n, max - n, &tot, &carry);
            n = join_shared(m, fn, ro, roots, n, k, &tot);
            /* a first-hit query stops at its first root, as rl_root_interval
             * does: an undecided zone is no root, the spans after it are searched */
            if (k > 0 && ro->first_only && n > 0 && !(roots[n - 1].flags & RL_ROOT_UNRESOLVED)) {
                done = true;
                break;
            }
        }
    }
    if (rs)
        *rs = tot;
    return n;
}
