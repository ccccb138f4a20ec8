/* The closed-form shadow against POV-Ray's shadow pass (cmp_effect.h).
 *
 * The caster is convex (a pyramid in the book), so its shadow on the plane
 * is the convex hull of its real vertex shadows and of the rays of Table
 * 1.5 (a caster vertex beyond the light makes the shadow unbounded); the
 * rays are followed to RAY_REACH receiver diagonals, past the receiver's
 * bounds.  The hull is taken in pixel coordinates: the camera maps the
 * plane projectively, which keeps convexity.  Both masks cover only the
 * receiver pixels lit by geometry (camera ray on the receiver, normal
 * towards the light): what POV-Ray can render black by a shadow. */
#include "cmp_band.h"
#include "cmp_effect.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rl_camera.h"

#define RAY_REACH 4
#define MAX_HULL 256

typedef struct pt2 { double x, y; } pt2;

static double cross(pt2 o, pt2 a, pt2 b)
{
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

static int by_xy(const void *a, const void *b)
{
    const pt2 *p = a, *q = b;
    return p->x != q->x ? (p->x > q->x) - (p->x < q->x) : (p->y > q->y) - (p->y < q->y);
}

/* Andrew's monotone chain: hull counter-clockwise in h (2n room); count. */
static int hull(pt2 *p, int n, pt2 *h)
{
    qsort(p, (size_t)n, sizeof *p, by_xy);
    int k = 0;
    for (int i = 0; i < n; i++) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0)
            k--;
        h[k++] = p[i];
    }
    for (int i = n - 2, t = k + 1; i >= 0; i--) {
        while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0)
            k--;
        h[k++] = p[i];
    }
    return n > 1 ? k - 1 : n;
}

static bool inside(const pt2 *h, int n, pt2 q)
{
    if (n < 3)
        return false;
    for (int i = 0; i < n; i++)
        if (cross(h[i], h[(i + 1) % n], q) < 0)
            return false;
    return true;
}

static void add(const fx_cmp *c, rl_vec3 p, pt2 *pts, int *n)
{
    double x, y;
    if (*n < MAX_HULL && rl_view_project(&c->plan.view, p, &x, &y))
        pts[(*n)++] = (pt2){x, y};
}

/* The shadow's points in pixel coordinates: real vertex shadows, segment
 * ends, and each ray followed RAY_REACH receiver diagonals. */
static int shadow_points(const fx_cmp *c, pt2 *pts)
{
    rl_vec3 lo, hi;
    double reach = rl_povgen_extent(c->s, &lo, &hi) ? RAY_REACH * rl_v3_len(rl_v3_sub(hi, lo)) : 1e3;
    int n = 0;
    for (int i = 0; i < c->run.npoints; i++)
        if (c->run.points[i].img.real)
            add(c, c->run.points[i].img.p, pts, &n);
    for (int e = 0; e < c->run.nedges; e++) {
        const rl_fragment *f = &c->run.edges[e].frag;
        if (f->kind == RL_FRAG_SEGMENT) {
            add(c, f->a, pts, &n);
            add(c, f->b, pts, &n);
        } else if (f->kind == RL_FRAG_RAY) {
            add(c, f->a, pts, &n);
            add(c, rl_v3_madd(f->a, f->b, reach / fmax(rl_v3_len(f->b), 1e-300)), pts, &n);
        }
    }
    return n;
}

/* Receiver pixel lit by geometry: the normal (turned to the viewer, as
 * POV-Ray does) towards the light by more than a 16-bit quantum. */
static bool lit_receiver(const fx_cmp *c, int x, int y)
{
    rl_hit h;
    if (!fx_receiver_pixel(c, x, y, &h))
        return false;
    rl_ray ray;
    rl_view_ray(&c->plan.view, x, y, &ray);
    const rl_light *L = &c->s->lights[c->plan.light];
    rl_vec3 ld = rl_v3_norm(L->far ? rl_v3_scale(L->pos, -1) : rl_v3_sub(L->pos, h.p)), n = h.n;
    if (rl_v3_dot(n, ray.v) > 0)
        n = rl_v3_scale(n, -1);
    return rl_v3_dot(n, ld) > 2.0 / 65535;
}

rl_status fx_shadow_checks(fx_cmp *c, rl_cmp_result *r, rl_diag *d)
{
    pt2 pts[MAX_HULL], h[2 * MAX_HULL];
    int nh = hull(pts, shadow_points(c, pts), h);
    size_t np = (size_t)c->w * c->h;
    int *ids = calloc(np, sizeof *ids), *idp = calloc(np, sizeof *idp);
    rl_mask *band = NULL, *band2 = NULL;
    rl_status st = ids && idp ? RL_OK : RL_ENOMEM;
    for (int y = 0; st == RL_OK && y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            size_t i = (size_t)y * c->w + x;
            const unsigned short *px = c->rgb + 3 * i;
            bool lit = lit_receiver(c, x, y);
            c->mfx->data[i] = lit && inside(h, nh, (pt2){x + 0.5, y + 0.5});
            c->mpov->data[i] = lit && px[0] == 0 && px[1] == 0 && px[2] == 0;
            ids[i] = 2 * lit + c->mfx->data[i], idp[i] = 2 * lit + c->mpov->data[i];
        }
    if (st == RL_OK)
        st = rl_mask_band(ids, c->w, c->h, &band, d);
    if (st == RL_OK)
        st = rl_mask_band(idp, c->w, c->h, &band2, d);
    if (st == RL_OK) {
        rl_cmp_band_merge(band, band2);
        st = rl_cmp_mask_checks(c->pname, c->mfx, c->mpov, band, r, d);
    }
    if (st == RL_OK)
        rl_cmp_add_check(r, c->pname, "hull vertices", nh, INFINITY, INFINITY, 0, 0,
                         "effect %s: the closed-form shadow as the hull of %d projected points (%d on the hull)",
                         c->run.effect->name, shadow_points(c, pts), nh);
    free(ids);
    free(idp);
    rl_mask_free(band);
    rl_mask_free(band2);
    return st;
}
