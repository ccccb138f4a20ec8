/* render_scene.c: what a picture needs besides the surfaces: lights, the
 * scene's rays drawn as thin marks, the sky, and how a material looks.
 * povgen's beauty pass writes the same lights, marks and sky from these
 * functions, so that POV-Ray and rl_render_pixel see one scene. */
#include <stdlib.h>
#include <string.h>

#include "render_impl.h"

void rl_render_opts_default(rl_render_opts *o)
{
    memset(o, 0, sizeof *o);
    o->depth = RL_RENDER_DEPTH;
    o->threshold = RL_RENDER_THRESHOLD;
}

void rl_render_opts_scene(const rl_scene *s, rl_render_opts *o)
{
    rl_render_opts_default(o);
    if (s->render.depth > 0)
        o->depth = s->render.depth;
    if (s->render.threshold >= 0)
        o->threshold = s->render.threshold;
    if (s->render.absorb >= 0)
        o->absorb = s->render.absorb;
}

rl_look rl_render_look(const rl_scene *s, int k)
{
    rl_look lk = {.C = rl_v3(0.8, 0.8, 0.8), .D = 0.8, .A = RL_RENDER_AMBIENT, .opacity = 1};
    int m = k >= 0 && k < s->nobjects ? s->objects[k].material : -1;
    if (m < 0 || m >= s->nmaterials)
        return lk;
    const rl_material *mt = &s->materials[m];
    lk.C = mt->color;
    lk.E = mt->emission;
    lk.D = mt->diffuse;
    lk.R = mt->reflect;
    lk.body = mt->ior > 0 && mt->transmit > 0;
    if (lk.body) {
        /* POV-Ray's rgbf <C, T>: the filter colour is clamped to [0, 1] */
        lk.C = rl_v3(fmin(fmax(lk.C.x, 0), 1), fmin(fmax(lk.C.y, 0), 1), fmin(fmax(lk.C.z, 0), 1));
        lk.T = mt->transmit;
        lk.ior = mt->ior;
        lk.opacity = 1 - lk.T;
        lk.A = 0;
    }
    if (lk.R >= 1) { /* a mirror reflects only */
        lk.R = 1;
        lk.D = 0;
        lk.A = 0;
    }
    return lk;
}

bool rl_render_transmits(const rl_scene *s)
{
    for (int k = 0; k < s->nobjects; k++)
        if (rl_render_look(s, k).body)
            return true;
    return false;
}

rl_render_light rl_render_default_light(const rl_view *v, double radius)
{
    rl_render_light l = {.far = false, .color = rl_v3(1, 1, 1)};
    l.pos = rl_v3_add(v->location, rl_v3_scale(rl_v3_add(v->up, v->right), 2 * radius));
    return l;
}

/* povgen's pg_light: a colourless light is white; a far light is parallel,
 * placed ten extent radii behind the extent's centre. */
static rl_status scene_light(const rl_render_scene *rs, const rl_light *sl, rl_render_light *l)
{
    l->far = sl->far;
    l->color = sl->color;
    if (!(l->color.x > 0 || l->color.y > 0 || l->color.z > 0))
        l->color = rl_v3(1, 1, 1);
    l->pos = sl->pos;
    if (sl->far) {
        rl_vec3 c = rl_v3_scale(rl_v3_add(rs->lo, rs->hi), 0.5);
        l->dir = rl_v3_norm(sl->pos);
        if (!(rl_v3_len(l->dir) > 0))
            return RL_EINVAL;
        l->pos = rl_v3_madd(c, l->dir, -10 * rs->radius - 10);
    }
    return RL_OK;
}

int rl_render_ray_marks(const rl_scene *s, const rl_view *v, double radius, rl_vec3 lo, rl_render_mark *out,
                        int max)
{
    rl_trace_opts topts = {0};
    int n = 0;
    for (int i = 0; i < s->nrays && n < max; i++) {
        rl_ray r = {s->rays[i].q, s->rays[i].v};
        rl_hit hit;
        rl_vec3 end = rl_scene_first_hit(s, r, &topts, &hit, NULL)
                          ? hit.p
                          : rl_v3_madd(r.q, rl_v3_norm(r.v), 2 * radius + rl_v3_len(rl_v3_sub(r.q, lo)));
        /* a ray from the eye is seen end on: it would only cover the view */
        if (!(rl_v3_len(rl_v3_sub(end, r.q)) > 1e-9 * radius) || rl_v3_len(rl_v3_sub(r.q, v->location)) < 0.01 * radius)
            continue;
        out[n++] = (rl_render_mark){r.q, end, 0.0015 * radius};
    }
    return n;
}

/* What the mark test needs of a mark and does not depend on the ray: it
 * used to recompute these per ray and per mark (most of a render of a scene
 * with probes, which are all marks).  Each is the same expression as
 * before, evaluated once, so the same double: the test's answers do not
 * change.  The eye part is what depends on the ray's origin alone, for
 * rays from the camera's location (every primary ray of a perspective
 * view): w = mid - q, |w|^2, and the origin's offset from the axis (along
 * it: ov; across it: op; C = |op|^2 - r^2). */
typedef struct from_origin {
    rl_vec3 w, op;
    double ww, ov, C;
} from_origin;

struct rl_render_mark_pre {
    rl_vec3 mid, u, eye;
    double R2, len;
    from_origin at_eye;
};

/* What the sphere test reads. */
static void origin_mid(const struct rl_render_mark_pre *p, rl_vec3 q, from_origin *o)
{
    o->w = rl_v3_sub(p->mid, q);
    o->ww = rl_v3_dot(o->w, o->w);
}

/* What the cylinder test reads. */
static void origin_axis(const rl_render_mark *m, const struct rl_render_mark_pre *p, rl_vec3 q, from_origin *o)
{
    rl_vec3 oc = rl_v3_sub(q, m->a);
    o->ov = rl_v3_dot(oc, p->u);
    o->op = rl_v3_madd(oc, p->u, -o->ov);
    o->C = rl_v3_dot(o->op, o->op) - m->r * m->r;
}

static void mark_pre(const rl_render_mark *m, rl_vec3 eye, struct rl_render_mark_pre *p)
{
    p->mid = rl_v3_scale(rl_v3_add(m->a, m->b), 0.5);
    double R = (0.5 * rl_v3_len(rl_v3_sub(m->b, m->a)) + m->r) * (1 + 1e-6);
    p->R2 = R * R;
    rl_vec3 ax = rl_v3_sub(m->b, m->a);
    p->len = rl_v3_len(ax);
    p->u = rl_v3_scale(ax, 1 / p->len);
    p->eye = eye;
    origin_mid(p, eye, &p->at_eye);
    origin_axis(m, p, eye, &p->at_eye);
}

rl_status rl_render_prepare(const rl_scene *s, const rl_view *v, rl_vec3 lo, rl_vec3 hi, rl_render_scene *rs)
{
    memset(rs, 0, sizeof *rs);
    rs->s = s;
    rs->view = *v;
    rs->lo = lo;
    rs->hi = hi;
    rs->transmits = rl_render_transmits(s);
    rs->radius = 0.5 * rl_v3_len(rl_v3_sub(hi, lo));
    if (!(rs->radius > 0)) /* as povgen */
        rs->radius = 1;
    int nl = s->nlights > 0 ? s->nlights : 1;
    rs->lights = calloc((size_t)nl, sizeof *rs->lights);
    rs->marks = calloc((size_t)s->nrays + 1, sizeof *rs->marks);
    if (!rs->lights || !rs->marks) {
        rl_render_release(rs);
        return RL_ENOMEM;
    }
    rs->nlights = nl;
    if (s->nlights == 0)
        rs->lights[0] = rl_render_default_light(v, rs->radius);
    for (int i = 0; i < s->nlights; i++)
        if (scene_light(rs, &s->lights[i], &rs->lights[i]) != RL_OK) {
            rl_render_release(rs);
            return RL_EINVAL;
        }
    rs->nmarks = rl_render_ray_marks(s, v, rs->radius, lo, rs->marks, s->nrays);
    rs->mark_pre = calloc((size_t)rs->nmarks + 1, sizeof *rs->mark_pre);
    if (!rs->mark_pre) {
        rl_render_release(rs);
        return RL_ENOMEM;
    }
    for (int i = 0; i < rs->nmarks; i++)
        mark_pre(&rs->marks[i], v->location, &rs->mark_pre[i]);
    return RL_OK;
}

void rl_render_release(rl_render_scene *rs)
{
    if (!rs)
        return;
    free(rs->lights);
    free(rs->marks);
    free(rs->mark_pre);
    rs->lights = NULL;
    rs->marks = NULL;
    rs->mark_pre = NULL;
    rs->nlights = rs->nmarks = 0;
}

void rl_render_light_ray(const rl_render_light *l, rl_vec3 p, rl_vec3 *L, double *dist)
{
    rl_vec3 d = rl_v3_sub(l->pos, p);
    if (l->far) {
        /* POV-Ray: a parallel light's shadow ray runs to the plane through
         * its location, across the direction of travel */
        *L = rl_v3_scale(l->dir, -1);
        *dist = rl_v3_dot(d, *L);
        return;
    }
    *dist = rl_v3_len(d);
    *L = rl_v3_scale(d, 1 / *dist);
}

rl_vec3 rl_render_sky(rl_vec3 dir, int *cell)
{
    /* POV-Ray's checker: the parity of floor(x) + floor(y) + floor(z) of the
     * (inverse-scaled) point; a sky_sphere evaluates it at the direction */
    double k = 1 / RL_RENDER_SKY_SCALE;
    long v = (long)(floor(dir.x * k) + floor(dir.y * k) + floor(dir.z * k));
    if (cell)
        *cell = (int)((long)floor(dir.x * k) * 977 + (long)floor(dir.y * k) * 31 + (long)floor(dir.z * k));
    static const double a[3] = {RL_RENDER_SKY_A}, b[3] = {RL_RENDER_SKY_B};
    const double *c = (v & 1) ? b : a;
    return rl_v3(c[0], c[1], c[2]);
}

/* The capped cylinder lies inside the sphere about its middle of radius
 * len / 2 + r (its rims are sqrt(len^2 / 4 + r^2) from the middle): a line
 * farther than that from the middle cannot meet it.  Every pixel tests
 * every mark, so this cheap test was most of a closed-form scene's render.
 * vv = |V|^2. */
static bool misses_sphere(const struct rl_render_mark_pre *p, const from_origin *o, rl_ray r, double vv)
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

static bool cyl_hit(const rl_render_mark *m, const struct rl_render_mark_pre *pre, const from_origin *o, rl_ray r,
                    double tmin, double *best)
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

bool rl_render_mark_hit(const rl_render_scene *rs, rl_ray r, double tmin, double *t)
{
    double best = INFINITY, vv = rl_v3_dot(r.v, r.v);
    bool found = false;
    /* the same bits as the eye (not ==, which takes -0 for 0): the eye's
     * terms are then exactly what origin_mid and origin_axis would give */
    bool eye = rs->nmarks > 0 && !memcmp(&r.q, &rs->mark_pre[0].eye, sizeof r.q);
    for (int i = 0; i < rs->nmarks; i++) {
        const struct rl_render_mark_pre *p = &rs->mark_pre[i];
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

const char *rl_render_end_name(rl_render_end e)
{
    static const char *const names[] = {"branched", "left-scene", "absorbed", "reached-light",
                                        "energy-below-threshold", "too-many-splits", "blocked", "mark"};
    return e >= 0 && e <= RL_END_MARK ? names[e] : "?";
}

const char *rl_render_kind_name(rl_render_kind k)
{
    static const char *const names[] = {"primary", "reflected", "refracted", "shadow"};
    return k >= 0 && k <= RL_RAY_SHADOW ? names[k] : "?";
}
