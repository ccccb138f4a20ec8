/* render_marks.c: the scene's rays, drawn as thin capped cylinders (marks),
 * against the rays of a picture (contracts in render_impl.h).
 *
 * Every ray of a picture is tested against every mark, and probes are
 * marks: with 37 of them that test was more than half of Example 1.9's
 * render.  Three things make it cheap without changing one answer:
 *   - what a mark's test needs and does not depend on the ray is computed
 *     once, by the same expressions (the same doubles), and for rays from
 *     the camera's location (every primary ray of a perspective view) so is
 *     what depends on the origin alone;
 *   - a line that passes the axis farther than 2 r returns before the caps
 *     (far_line: provably what the caps would answer);
 *   - the primary rays of a tile of pixels skip the marks whose bounding
 *     sphere lies, with a margin, outside the lines through the tile, or
 *     whose axis those lines all pass farther than 2 r (tile_keeps: the
 *     sphere test, or far_line, would say "miss" for each of them).
 */
#include <stdlib.h>
#include <string.h>

#include "render_impl.h"

/* What depends on the ray's origin alone: w = mid - q, |w|^2, and the
 * origin's offset from the axis (along it: ov; across it: op; C = |op|^2 -
 * r^2). */
typedef struct from_origin {
    rl_vec3 w, op;
    double ww, ov, C;
} from_origin;

/* m, c: the eye's wedge (tile_keeps): the unit normal of the plane through
 * the eye and the axis, and the least |d.m| of a direction d whose line
 * from the eye passes 2.05 r or more from the axis; c 0: no wedge. */
typedef struct mark_pre {
    rl_vec3 mid, u, m;
    double R2, len, c;
    from_origin at_eye;
} mark_pre;

struct rl_render_mark_cache {
    rl_vec3 eye;
    mark_pre *pre;      /* one per mark */
    int tile, tx, ty;   /* primary rays: tx x ty tiles of tile x tile pixels (tile 0: no lists) */
    int *start, *idx;   /* tile k keeps the marks idx[start[k] .. start[k + 1]), in order */
};

/* What the sphere test reads. */
static void origin_mid(const mark_pre *p, rl_vec3 q, from_origin *o)
{
    o->w = rl_v3_sub(p->mid, q);
    o->ww = rl_v3_dot(o->w, o->w);
}

/* What the cylinder test reads. */
static void origin_axis(const rl_render_mark *m, const mark_pre *p, rl_vec3 q, from_origin *o)
{
    rl_vec3 oc = rl_v3_sub(q, m->a);
    o->ov = rl_v3_dot(oc, p->u);
    o->op = rl_v3_madd(oc, p->u, -o->ov);
    o->C = rl_v3_dot(o->op, o->op) - m->r * m->r;
}

/* A line from the eye in direction d (unit) passes the axis at |d.m| h or
 * more, h the eye's distance from the axis (the component of d across the
 * plane of eye and axis, times h).  Beyond 2.05 r, far_line below is true
 * for it: c = 2.05 r / h, with 5% and 1e-6 more for the rounding of m (u
 * |a - eye| / h) and of the tile's directions.  Only where far_line's own
 * bounds hold: |op|^2 < 2^38 r^2 (its C test, on the eye's exact C),
 * |a - eye| < 2^20 r, r^2 > 2^-800 (A r^2 stays normal: A >= c^2). */
static void wedge_of(const rl_render_mark *m, mark_pre *p, rl_vec3 eye)
{
    double r2 = m->r * m->r;
    rl_vec3 ae = rl_v3_sub(m->a, eye), n = rl_v3_cross(ae, p->u);
    double h = rl_v3_len(n);
    p->c = 0;
    if (!(r2 > 0x1p-800 && p->at_eye.C < 0x1p38 * r2 && rl_v3_len2(ae) < 0x1p40 * r2 && h > 2.05 * m->r))
        return;
    p->m = rl_v3_scale(n, 1 / h);
    p->c = 1.05 * (2.05 * m->r / h) + 1e-6;
}

static void mark_pre_of(const rl_render_mark *m, rl_vec3 eye, mark_pre *p)
{
    p->mid = rl_v3_scale(rl_v3_add(m->a, m->b), 0.5);
    double R = (0.5 * rl_v3_len(rl_v3_sub(m->b, m->a)) + m->r) * (1 + 1e-6);
    p->R2 = R * R;
    rl_vec3 ax = rl_v3_sub(m->b, m->a);
    p->len = rl_v3_len(ax);
    p->u = rl_v3_scale(ax, 1 / p->len);
    origin_mid(p, eye, &p->at_eye);
    origin_axis(m, p, eye, &p->at_eye);
    wedge_of(m, p, eye);
}

/* The capped cylinder lies inside the sphere about its middle of radius
 * len / 2 + r (its rims are sqrt(len^2 / 4 + r^2) from the middle): a line
 * farther than that from the middle cannot meet it.  vv = |V|^2. */
static bool misses_sphere(const mark_pre *p, const from_origin *o, rl_ray r, double vv)
{
    double wv = rl_v3_dot(o->w, r.v);
    return vv > 0 && o->ww - wv * (wv / vv) > p->R2;
}

/* A line that passes the axis farther than 2 r cannot meet the body nor a
 * cap, and this says so without the caps' two divisions (most lines that
 * pass the sphere test above).  Exactly what the tests below would answer:
 * with A > 0, d = B^2 - A C is the line's (r^2 - dist^2) A, its rounding
 * below 20 u (|op|^2 + r^2) A, and |op|^2 < 2^40 r^2 keeps that under
 * 0.003 A r^2; so d < -3 A r^2 means dist^2 > 3.99 r^2 exactly.  The body
 * test needs d >= 0.  A cap's point p = op + vp t is computed within
 * u (|op| + 2 |vp t|) of a point at least 1.99 r from the axis (far out,
 * where |vp t| > 2 |op| + 2 r, |p| > r regardless), so |p|^2 <= r^2
 * fails too.  A r^2 kept normal: no underflow in the bound. */
static bool far_line(double A, double C, double d, double r2)
{
    return A > 0 && d < -3 * A * r2 && C < 0x1p40 * r2 && A * r2 > 0x1p-900;
}

static bool cyl_hit(const rl_render_mark *m, const mark_pre *pre, const from_origin *o, rl_ray r, double tmin,
                    double *best)
{
    double len = pre->len, ov = o->ov, vv = rl_v3_dot(r.v, pre->u);
    rl_vec3 vp = rl_v3_madd(r.v, pre->u, -vv), op = o->op;
    double A = rl_v3_dot(vp, vp), B = rl_v3_dot(op, vp), C = o->C;
    bool found = false;
    double d = B * B - A * C, r2 = m->r * m->r;
    if (far_line(A, C, d, r2))
        return false;
    if (A > 0 && d >= 0) {
        for (int k = -1; k <= 1; k += 2) {
            double t = (-B + k * sqrt(d)) / A, sa = ov + vv * t;
            if (t > tmin && t < *best && sa >= 0 && sa <= len)
                *best = t, found = true;
        }
    }
    for (int k = 0; k < 2 && vv != 0; k++) { /* the caps */
        double t = ((k ? len : 0) - ov) / vv;
        rl_vec3 p = rl_v3_madd(op, vp, t);
        if (t > tmin && t < *best && rl_v3_dot(p, p) <= r2)
            *best = t, found = true;
    }
    return found;
}

bool rl_render_mark_hit(const rl_render_scene *rs, rl_ray r, double tmin, const int *idx, int n, double *t)
{
    const struct rl_render_mark_cache *mc = rs->mark_cache;
    double best = INFINITY, vv = rl_v3_dot(r.v, r.v);
    bool found = false;
    /* the same bits as the eye (not ==, which takes -0 for 0): the eye's
     * terms are then exactly what origin_mid and origin_axis would give */
    bool eye = rs->nmarks > 0 && !memcmp(&r.q, &mc->eye, sizeof r.q);
    if (!idx)
        n = rs->nmarks;
    for (int j = 0; j < n; j++) {
        int i = idx ? idx[j] : j;
        const mark_pre *p = &mc->pre[i];
        from_origin here;
        const from_origin *o = &p->at_eye;
        if (!eye) {
            origin_mid(p, r.q, &here);
            o = &here;
        }
        if (misses_sphere(p, o, r, vv))
            continue;
        if (!eye) /* the rest only when the sphere test passes */
            origin_axis(&rs->marks[i], p, r.q, &here);
        found |= cyl_hit(&rs->marks[i], p, o, r, tmin, &best);
    }
    *t = best;
    return found;
}

/* Whether a primary ray of the tile may meet mark p; false only where the
 * test per ray is certain to say no.  Two ways:
 *   sphere: each ray's line lies in the double pyramid (the lines run both
 *   ways from the eye); a sphere of radius 1.01 R outside one half-space
 *   of each nappe is farther than that from every such line, so the sphere
 *   test, |w|^2 - (w.v)^2 / |v|^2 > R^2, is true for each: its rounding,
 *   ~10 u |w|^2, is below the 0.02 R^2 of margin while |w| < 10^4 R (else
 *   no cull), as are the plane distances' own (~10 u |w|);
 *   wedge: d.m > c at every corner (or < -c at every one) holds for every
 *   direction of the pyramid (a combination of the corners with weights
 *   >= 0: d.m > c sum >= c |d|), so every line passes the axis farther
 *   than 2.05 r and far_line returns true (wedge_of). */
static bool tile_keeps(const mark_pre *p, const rl_tile_cone *tc)
{
    const from_origin *o = &p->at_eye;
    if (p->c > 0 && p->c < 1) {
        int above = 0, below = 0;
        for (int k = 0; k < 4; k++) {
            double dm = rl_v3_dot(tc->d[k], p->m);
            above += dm > p->c;
            below += dm < -p->c;
        }
        if (above == 4 || below == 4)
            return false;
    }
    double R = 1.01 * sqrt(p->R2);
    if (!(o->ww < 1e8 * p->R2))
        return true;
    bool out_front = false, out_back = false;
    for (int k = 0; k < 4; k++) {
        double s = rl_v3_dot(tc->n[k], o->w);
        out_front |= s < -R;
        out_back |= s > R;
    }
    return !(out_front && out_back);
}

/* Square tiles of 8 pixels, larger when tiles x marks would pass 2^24 tests. */
static void tile_size(const rl_render_scene *rs, struct rl_render_mark_cache *mc)
{
    int w = rs->view.w, h = rs->view.h, t = 8;
    while (t < w + h && (double)((w + t - 1) / t) * ((h + t - 1) / t) * rs->nmarks > 0x1p24)
        t *= 2;
    mc->tile = t;
    mc->tx = (w + t - 1) / t;
    mc->ty = (h + t - 1) / t;
}

/* Each tile's marks; none (tile 0: every primary ray tests every mark)
 * for an orthographic view, whose rays do not share an origin, or when
 * memory runs out. */
static void tile_lists(const rl_render_scene *rs, struct rl_render_mark_cache *mc)
{
    if (rs->view.ortho || rs->nmarks == 0 || rs->view.w <= 0 || rs->view.h <= 0)
        return;
    tile_size(rs, mc);
    size_t ntiles = (size_t)mc->tx * (size_t)mc->ty, cap = ntiles + 16, n = 0;
    mc->start = malloc((ntiles + 1) * sizeof *mc->start);
    mc->idx = malloc(cap * sizeof *mc->idx);
    for (size_t k = 0; k < ntiles && mc->start && mc->idx; k++) {
        int i0 = (int)(k % (size_t)mc->tx) * mc->tile, j0 = (int)(k / (size_t)mc->tx) * mc->tile;
        int i1 = i0 + mc->tile < rs->view.w ? i0 + mc->tile : rs->view.w;
        int j1 = j0 + mc->tile < rs->view.h ? j0 + mc->tile : rs->view.h;
        rl_tile_cone tc;
        bool planes = rl_render_tile_cone(&rs->view, i0, j0, i1, j1, &tc);
        mc->start[k] = (int)n;
        for (int m = 0; m < rs->nmarks && mc->idx; m++) {
            if (planes && !tile_keeps(&mc->pre[m], &tc))
                continue;
            if (n == cap) {
                int *grown = realloc(mc->idx, 2 * cap * sizeof *mc->idx);
                if (!grown)
                    free(mc->idx);
                mc->idx = grown;
                cap *= 2;
            }
            if (mc->idx)
                mc->idx[n++] = m;
        }
    }
    if (!mc->start || !mc->idx || n > 0x7fffffff) {
        free(mc->start), free(mc->idx);
        mc->start = mc->idx = NULL;
        mc->tile = 0;
        return;
    }
    mc->start[ntiles] = (int)n;
}

const int *rl_render_pixel_marks(const rl_render_scene *rs, int i, int j, int *n)
{
    const struct rl_render_mark_cache *mc = rs->mark_cache;
    if (!mc || !mc->tile || i < 0 || j < 0 || i >= rs->view.w || j >= rs->view.h)
        return NULL;
    int k = (j / mc->tile) * mc->tx + i / mc->tile;
    *n = mc->start[k + 1] - mc->start[k];
    return mc->idx + mc->start[k];
}

rl_status rl_render_marks_prepare(rl_render_scene *rs)
{
    struct rl_render_mark_cache *mc = calloc(1, sizeof *mc);
    if (!mc)
        return RL_ENOMEM;
    rs->mark_cache = mc;
    mc->eye = rs->view.location;
    mc->pre = calloc((size_t)rs->nmarks + 1, sizeof *mc->pre);
    if (!mc->pre)
        return RL_ENOMEM;
    for (int i = 0; i < rs->nmarks; i++)
        mark_pre_of(&rs->marks[i], mc->eye, &mc->pre[i]);
    tile_lists(rs, mc);
    return RL_OK;
}

void rl_render_marks_release(rl_render_scene *rs)
{
    struct rl_render_mark_cache *mc = rs->mark_cache;
    if (mc) {
        free(mc->pre);
        free(mc->start);
        free(mc->idx);
        free(mc);
    }
    rs->mark_cache = NULL;
}
