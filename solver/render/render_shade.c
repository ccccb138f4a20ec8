/* render_shade.c: the tracing tree of one pixel (SPEC section 4) with the
 * shading model of rl_render.h, which is POV-Ray 3.7's
 * Trace::ComputeLightedTexture for one plain layer: the order of the terms
 * and the weights compared with adc_bailout follow it, so that a ray POV-Ray
 * does not trace is not traced here either. */
#include "render_impl.h"
#include "rl_optics.h"

#define MAX_NEST 8   /* bodies a ray can be inside at once */

typedef struct rctx {
    const rl_render_scene *rs;
    const rl_render_opts *o;
    rl_render_tree *tree;
    uint64_t sig;
    bool want_sig;            /* the caller asked for sig: else no hashing */
    const int *pixel_marks;   /* the primary ray's marks (rl_render_pixel_marks), NULL: all */
    int npixel_marks;
    const unsigned char *pixel_objects;   /* its objects (rl_render_pixel_objects), NULL: all */
} rctx;

/* Where a ray is on its path: what POV-Ray's ticket and ray carry. */
typedef struct path {
    int depth;              /* rays above this one */
    double weight;
    rl_vec3 energy;         /* factor of this ray's colour in the pixel */
    int inside[MAX_NEST];   /* bodies the ray travels in, innermost last */
    int ninside;
    int parent;
    rl_render_kind kind;
} path;

static void mix(rctx *c, uint64_t v)
{
    if (!c->want_sig)
        return;
    uint64_t z = c->sig ^ (v + 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    c->sig = z ^ (z >> 31);
}

static int add_node(rctx *c, const path *pa, rl_ray r, int obj, double t, rl_render_end end)
{
    mix(c, (uint64_t)pa->kind * 1000003u + (uint64_t)(obj + 2) * 131u + (uint64_t)end);
    rl_render_tree *tr = c->tree;
    if (!tr || tr->n >= tr->cap)
        return -1;
    rl_render_node *nd = &tr->nodes[tr->n];
    *nd = (rl_render_node){pa->parent, pa->depth, pa->kind, obj, r.q, rl_v3_madd(r.q, r.v, isfinite(t) ? t : 0),
                           t, pa->energy, pa->weight, end};
    return tr->n++;
}

static void set_end(rctx *c, int node, rl_render_end end)
{
    if (node >= 0)
        c->tree->nodes[node].end = end;
}

bool rl_render_first_hit(const rl_scene *s, rl_ray r, double tmin, rl_hit *h)
{
    rl_trace_opts to = {.tmin = tmin, .first_only = true};
    return rl_scene_first_hit(s, r, &to, h, NULL);
}

bool rl_render_first_hit_in(const rl_scene *s, rl_ray r, double tmin, const unsigned char *set, rl_hit *h)
{
    rl_trace_opts to = {.tmin = tmin, .first_only = true};
    return rl_scene_first_hit_in(s, r, &to, set, h, NULL);
}

/* The shadow query: the light is hidden by the first opaque surface on the
 * way; a body lets it through filtered by C T at each crossing, without
 * bending it (POV-Ray's TracePointLightShadowRay: the search restarts at
 * each body's surface and skips SHADOW_TOLERANCE).  transmits: some object
 * of the scene is a body (rl_render_transmits).  When none is, the walk
 * ends at its first hit, hidden when that is short of the light: that is
 * an any-hit query over [tol, dist - tol), which stops at the first object
 * with a hit there instead of finding the nearest. */
static bool shadow(const rl_scene *s, bool transmits, rl_vec3 q, rl_vec3 L, double dist, double absorb,
                   rl_vec3 *filter, int *crossings)
{
    *filter = rl_v3(1, 1, 1);
    *crossings = 0;
    if (!transmits) {
        rl_trace_opts to = {.tmin = RL_RENDER_SHADOW_TOL, .first_only = true};
        rl_ray r = {q, L};
        return !rl_scene_any_hit(s, r, &to, dist - RL_RENDER_SHADOW_TOL, NULL);
    }
    for (int k = 0; k < 64; k++) {
        rl_hit h;
        rl_ray r = {q, L};
        if (!rl_render_first_hit(s, r, RL_RENDER_SHADOW_TOL, &h) || !(h.t < dist - RL_RENDER_SHADOW_TOL))
            return true;
        rl_look lk = rl_render_look(s, h.obj);
        if (!lk.body)
            return false;
        *filter = rl_render_mul(*filter, rl_v3_scale(lk.C, lk.T));
        /* leaving a body (L along its outward normal): the way here was
         * inside it, faded as POV-Ray's ComputeShadowTexture fades it */
        if (absorb > 0 && rl_v3_dot(L, h.N) > 0)
            *filter = rl_v3_scale(*filter, exp(-absorb * h.t));
        (*crossings)++;
        q = h.p;
        dist -= h.t;
    }
    return false;
}

bool rl_render_shadow(const rl_scene *s, rl_vec3 q, rl_vec3 L, double dist, double absorb, rl_vec3 *filter,
                      int *crossings)
{
    return shadow(s, rl_render_transmits(s), q, L, dist, absorb, filter, crossings);
}

/* Ambient, emission and every light's Lambert term (POV-Ray's
 * ComputeDiffuseLight: lights with n^ o l^ below EPSILON are behind). */
static rl_vec3 local(rctx *c, const rl_hit *h, rl_vec3 n, const rl_look *lk, const path *pa)
{
    rl_vec3 col = rl_v3_scale(rl_render_mul(lk->C, rl_v3_add(rl_v3(lk->A, lk->A, lk->A), lk->E)), lk->opacity);
    double kd = lk->D * lk->opacity;
    if (!(kd > 0))
        return col;
    for (int i = 0; i < c->rs->nlights; i++) {
        const rl_render_light *l = &c->rs->lights[i];
        rl_vec3 L;
        double dist;
        rl_render_light_ray(l, h->p, &L, &dist);
        double cosang = rl_v3_dot(n, L);
        if (cosang < 1e-10)
            continue;
        rl_vec3 fil;
        int cross;
        bool lit = shadow(c->rs->s, c->rs->transmits, h->p, L, dist, c->o->absorb, &fil, &cross);
        rl_vec3 term = rl_render_mul(rl_v3_scale(rl_render_mul(lk->C, l->color), kd * cosang), fil);
        path sp = *pa;
        sp.kind = RL_RAY_SHADOW;
        sp.energy = rl_render_mul(pa->energy, term);
        rl_ray sr = {h->p, L};
        add_node(c, &sp, sr, -1, dist, lit ? RL_END_LIGHT : RL_END_BLOCKED);
        mix(c, (uint64_t)cross);
        if (lit)
            col = rl_v3_add(col, term);
    }
    return col;
}

static rl_vec3 trace(rctx *c, rl_ray r, const path *pa);

static path child(const path *pa, int node, rl_render_kind kind, double wf, rl_vec3 ef)
{
    path ch = *pa;
    ch.depth = pa->depth + 1;
    ch.weight = pa->weight * wf;
    ch.energy = rl_render_mul(pa->energy, ef);
    ch.parent = node;
    ch.kind = kind;
    return ch;
}

/* POV-Ray's ComputeRefraction: the relative index from the bodies the ray
 * is in; ch->inside is updated for the refracted ray.  False when the two
 * media have the same index (the ray goes straight on). */
static double relative_ior(const rl_scene *s, path *ch, int obj, double ior)
{
    int n = ch->ninside;
    if (n > 0 && ch->inside[n - 1] == obj) { /* leaving the innermost body */
        ch->ninside--;
        return ch->ninside ? ior / rl_render_look(s, ch->inside[ch->ninside - 1]).ior : ior;
    }
    for (int i = 0; i < n; i++)
        if (ch->inside[i] == obj) { /* leaving an overlap */
            for (int j = i; j + 1 < n; j++)
                ch->inside[j] = ch->inside[j + 1];
            ch->ninside--;
            return 1;
        }
    double outer = n ? rl_render_look(s, ch->inside[n - 1]).ior : 1;
    if (n < MAX_NEST)
        ch->inside[ch->ninside++] = obj;
    return outer / ior;
}

static bool inside_body(const path *pa, int obj)
{
    for (int i = 0; i < pa->ninside; i++)
        if (pa->inside[i] == obj)
            return true;
    return false;
}

/* Refracted and reflected children; *tir when the refraction turned into a
 * total internal reflection (which then replaces the reflection). */
static rl_vec3 children(rctx *c, rl_ray r, const rl_hit *h, rl_vec3 n, const rl_look *lk, const path *pa, int node,
                        bool *spawned)
{
    rl_vec3 col = rl_v3(0, 0, 0);
    bool tir = false;
    if (lk->body) {
        rl_vec3 fil = rl_v3_scale(lk->C, lk->T);
        if (fmin(1.0, fabs(rl_render_grey(fil))) > c->o->threshold) {
            path ch = child(pa, node, RL_RAY_REFRACTED, rl_render_max3(fil), fil);
            double nrel = relative_ior(c->rs->s, &ch, h->obj, lk->ior);
            if (fabs(nrel - 1) < 1e-10) /* POV-Ray continues the ray: no new level */
                ch.depth = pa->depth;
            rl_vec3 R;
            if (rl_refract(r.v, n, nrel, &R)) {
                col = rl_render_mul(fil, trace(c, rl_hit_spawn(h, rl_v3_norm(R)), &ch));
            } else {
                tir = true;
                ch = child(pa, node, RL_RAY_REFLECTED, rl_render_max3(fil), rl_v3(1, 1, 1));
                col = trace(c, rl_hit_spawn(h, rl_v3_norm(rl_reflect(r.v, n))), &ch);
            }
            *spawned = true;
        }
    }
    if (lk->R > 0 && !tir) {
        path ch = child(pa, node, RL_RAY_REFLECTED, lk->R, rl_v3(lk->R, lk->R, lk->R));
        col = rl_v3_madd(col, trace(c, rl_hit_spawn(h, rl_v3_norm(rl_reflect(r.v, n))), &ch), lk->R);
        *spawned = true;
    }
    return col;
}

static rl_vec3 trace(rctx *c, rl_ray r, const path *pa)
{
    rl_vec3 black = rl_v3(0, 0, 0);
    if (pa->depth >= c->o->depth) {
        add_node(c, pa, r, -1, 0, RL_END_DEPTH);
        return black;
    }
    if (pa->weight < c->o->threshold) {
        add_node(c, pa, r, -1, 0, RL_END_ENERGY);
        return black;
    }
    rl_hit h;
    bool primary = pa->kind == RL_RAY_PRIMARY;
    bool hit = rl_render_first_hit_in(c->rs->s, r, RL_RENDER_MIN_DEPTH, primary ? c->pixel_objects : NULL, &h);
    double tm;
    if (rl_render_mark_hit(c->rs, r, RL_RENDER_MIN_DEPTH, primary ? c->pixel_marks : NULL, c->npixel_marks, &tm) &&
        (!hit || tm < h.t)) {
        add_node(c, pa, r, -1, tm, RL_END_MARK);
        return rl_v3(RL_RENDER_MARK_COLOR);
    }
    if (!hit) {
        /* the sky's checker edges are not edges of the scene: POV-Ray's
         * directions agree with these to the last bit, even refracted */
        add_node(c, pa, r, -1, INFINITY, RL_END_LEFT);
        return rl_render_sky(r.v, NULL);
    }
    int node = add_node(c, pa, r, h.obj, h.t, RL_END_BRANCHED);
    rl_look lk = rl_render_look(c->rs->s, h.obj);
    rl_vec3 n = h.n;
    if (rl_v3_dot(n, r.v) > 0) /* POV-Ray shades with the normal facing the ray */
        n = rl_v3_scale(n, -1);
    rl_vec3 col = local(c, &h, n, &lk, pa);
    bool spawned = false;
    col = rl_v3_add(col, children(c, r, &h, n, &lk, pa, node, &spawned));
    if (!spawned)
        set_end(c, node, RL_END_ABSORBED);
    /* POV-Ray's fade (trace.cpp, ComputeLightedTexture): what comes back
     * through the surface of a body the ray is inside falls by
     * exp(-K depth) over the way from the ray's start; an opaque object
     * inside a body is not faded where it is seen */
    if (c->o->absorb > 0 && inside_body(pa, h.obj))
        col = rl_v3_scale(col, exp(-c->o->absorb * h.t * rl_v3_len(r.v)));
    return col;
}

static double clip01(double x)
{
    return x > 0 ? (x < 1 ? x : 1) : 0;
}

rl_vec3 rl_render_pixel(const rl_render_scene *rs, int i, int j, const rl_render_opts *o, rl_render_tree *tree,
                        uint64_t *sig)
{
    rctx c = {rs, o, tree, 0, sig != NULL, NULL, 0, NULL};
    c.pixel_marks = rl_render_pixel_marks(rs, i, j, &c.npixel_marks);
    c.pixel_objects = rl_render_pixel_objects(rs, i, j);
    if (tree)
        tree->n = 0;
    rl_ray r;
    rl_view_ray(&rs->view, i, j, &r);
    path pa = {.depth = 0, .weight = 1, .energy = rl_v3(1, 1, 1), .parent = -1, .kind = RL_RAY_PRIMARY};
    rl_vec3 col = trace(&c, r, &pa);
    if (sig)
        *sig = c.sig;
    /* POV-Ray clips each channel to [0, 1] when it writes the file (NaN to
     * 0, as fmax(NaN, 0) did; compared, not fmin and fmax: those are calls) */
    return rl_v3(clip01(col.x), clip01(col.y), clip01(col.z));
}
