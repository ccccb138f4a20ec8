/* render_forward.c: forward ray tracing (SPEC section 4): rays leave each
 * light in all directions, stratified over the sphere (an m x m grid in
 * cos(theta) and phi, jittered by a seeded splitmix64), are followed
 * through mirrors and bodies as rl_render_pixel follows camera rays, and
 * end on the first diffuse surface, where they deposit their energy.  The
 * camera sees a deposit when its own ray through the deposit's pixel meets
 * the same point first; the pixel then reads D C E, E the irradiance (the
 * deposited flux over the pixel's footprint on the surface), so a surface
 * facing a unit light at unit distance reads its Lambert value.  Deposits
 * are stored per ray and summed in ray order after the parallel loop: the
 * light map is the same for every thread count. */
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "render_impl.h"
#include "rl_optics.h"

typedef struct deposit {
    int pixel;          /* -1: none, or not seen */
    bool direct;        /* passed the observer's eye */
    bool diffuse;       /* reached a diffuse surface */
    float e[3];
} deposit;

typedef struct fctx {
    const rl_render_scene *rs;
    const rl_forward_opts *fo;
    double eye_r;       /* radius of the observer's eye (pupil) */
} fctx;

static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double unit01(uint64_t *state)
{
    *state = mix64(*state);
    return (double)(*state >> 11) * (1.0 / 9007199254740992.0);
}

/* Ray k of an m x m stratification of the sphere, or of a disk across a
 * far light's beam. */
static rl_ray emit(const fctx *c, const rl_render_light *l, long k, long m, uint64_t seed)
{
    uint64_t st = seed ^ mix64((uint64_t)k);
    double u = ((double)(k / m) + unit01(&st)) / (double)m, v = ((double)(k % m) + unit01(&st)) / (double)m;
    rl_ray r;
    if (l->far) {
        rl_vec3 a = fabs(l->dir.x) < 0.9 ? rl_v3(1, 0, 0) : rl_v3(0, 1, 0);
        rl_vec3 e1 = rl_v3_norm(rl_v3_cross(l->dir, a)), e2 = rl_v3_cross(l->dir, e1);
        double rad = c->rs->radius * sqrt(u), ph = 2 * RL_PI * v;
        rl_vec3 ctr = rl_v3_scale(rl_v3_add(c->rs->lo, c->rs->hi), 0.5);
        r.q = rl_v3_madd(rl_v3_madd(rl_v3_madd(ctr, l->dir, -2 * c->rs->radius), e1, rad * cos(ph)), e2, rad * sin(ph));
        r.v = l->dir;
        return r;
    }
    double z = 1 - 2 * u, s = sqrt(fmax(0, 1 - z * z)), ph = 2 * RL_PI * v;
    r.q = l->pos;
    r.v = rl_v3(s * cos(ph), s * sin(ph), z);
    return r;
}

/* Does the segment q + v t, t in [0, tmax], pass within the eye's radius
 * of the observer (near), or run towards a far observer? */
static bool meets_eye(const fctx *c, rl_ray r, double tmax)
{
    const rl_view *vw = &c->rs->view;
    if (vw->ortho)
        return !isfinite(tmax) && rl_v3_dot(r.v, rl_v3_norm(vw->direction)) < -0.99995;
    rl_vec3 d = rl_v3_sub(vw->location, r.q);
    double t = rl_v3_dot(d, r.v);
    return t > 0 && t < tmax && rl_v3_len2(rl_v3_madd(d, r.v, -t)) < c->eye_r * c->eye_r;
}

/* The pixel whose camera ray meets p first on object k, or -1. */
static int seen_pixel(const fctx *c, rl_vec3 p, int k, double *area)
{
    const rl_view *vw = &c->rs->view;
    double px, py;
    if (!rl_view_project(vw, p, &px, &py) || px < 0 || py < 0 || px >= vw->w || py >= vw->h)
        return -1;
    rl_ray r;
    rl_view_ray_at(vw, px / vw->w - 0.5, 0.5 - py / vw->h, &r);
    rl_hit h;
    if (!rl_render_first_hit(c->rs->s, r, 0, &h) || h.obj != k || rl_v3_len(rl_v3_sub(h.p, p)) > 1e-6 * c->rs->radius)
        return -1;
    /* footprint of one pixel on the surface there */
    double sx = rl_v3_len(vw->right) / vw->w, sy = rl_v3_len(vw->up) / vw->h;
    double cosv = fabs(rl_v3_dot(h.n, r.v)) + 1e-12;
    if (vw->ortho) {
        *area = sx * sy / cosv;
    } else {
        double dl = rl_v3_len(vw->direction);
        rl_vec3 D = rl_v3_add(vw->direction, rl_v3_add(rl_v3_scale(vw->right, px / vw->w - 0.5),
                                                       rl_v3_scale(vw->up, 0.5 - py / vw->h)));
        double Dl = rl_v3_len(D);
        *area = sx * sy * dl / (Dl * Dl * Dl) * h.t * h.t / cosv;
    }
    return (int)py * vw->w + (int)px;
}

/* Follow one light ray; fill its deposit. */
static void follow(const fctx *c, rl_ray r, rl_vec3 power, deposit *dp)
{
    double weight = 1;
    int inside = -1;   /* the body the ray travels in (one level) */
    for (int depth = 0; depth < c->fo->depth && weight >= c->fo->threshold; depth++) {
        rl_hit h;
        bool hit = rl_render_first_hit(c->rs->s, r, depth ? RL_RENDER_MIN_DEPTH : 0, &h);
        dp->direct |= meets_eye(c, r, hit ? h.t : INFINITY);
        if (!hit)
            return;
        rl_look lk = rl_render_look(c->rs->s, h.obj);
        rl_vec3 n = rl_v3_dot(h.n, r.v) > 0 ? rl_v3_scale(h.n, -1) : h.n;
        double kd = lk.D * lk.opacity;
        if (kd > 0) {
            double area;
            dp->diffuse = true;
            dp->pixel = seen_pixel(c, h.p, h.obj, &area);
            if (dp->pixel >= 0) {
                rl_vec3 e = rl_v3_scale(rl_render_mul(power, lk.C), kd / area);
                dp->e[0] = (float)e.x, dp->e[1] = (float)e.y, dp->e[2] = (float)e.z;
            }
            return;
        }
        rl_vec3 M = rl_reflect(r.v, n), R;
        if (lk.body) {
            double nrel = inside == h.obj ? lk.ior : 1 / lk.ior;
            rl_vec3 fil = rl_v3_scale(lk.C, lk.T);
            if (rl_refract(r.v, n, nrel, &R)) {
                inside = inside == h.obj ? -1 : h.obj;
                power = rl_render_mul(power, fil);
                weight *= rl_render_max3(fil);
                r = rl_hit_spawn(&h, rl_v3_norm(R));
            } else {
                r = rl_hit_spawn(&h, rl_v3_norm(M));
            }
        } else if (lk.R > 0) {
            power = rl_v3_scale(power, lk.R);
            weight *= lk.R;
            r = rl_hit_spawn(&h, rl_v3_norm(M));
        } else {
            return;   /* an absorber */
        }
    }
}

rl_status rl_render_forward(const rl_render_scene *rs, const rl_forward_opts *fo, float *rgb, rl_forward_stats *st)
{
    int w = rs->view.w, h = rs->view.h;
    long m = (long)floor(sqrt((double)fo->rays));
    if (w <= 0 || h <= 0 || m < 1 || fo->depth < 1 || rs->nlights < 1)
        return RL_EINVAL;
    long per = m * m, n = per * rs->nlights;
    deposit *dp = calloc((size_t)n, sizeof *dp);
    if (!dp)
        return RL_ENOMEM;
    fctx c = {rs, fo, 0.01 * rs->radius};
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 256) num_threads(fo->threads > 0 ? fo->threads : omp_get_max_threads())
#endif
    for (long k = 0; k < n; k++) {
        const rl_render_light *l = &rs->lights[k / per];
        /* each ray carries 4 pi I / N (a near light of intensity I per
         * steradian), or I times its share of the beam's disk */
        double share = l->far ? RL_PI * rs->radius * rs->radius / (double)per : 4 * RL_PI / (double)per;
        dp[k].pixel = -1;
        follow(&c, emit(&c, l, k % per, m, fo->seed + (uint64_t)(k / per)), rl_v3_scale(l->color, share), &dp[k]);
    }
    memset(rgb, 0, (size_t)w * h * 3 * sizeof *rgb);
    memset(st, 0, sizeof *st);
    st->emitted = n;
    for (long k = 0; k < n; k++) {
        st->direct += dp[k].direct;
        st->deposited += dp[k].diffuse;
        if (dp[k].pixel < 0)
            continue;
        st->seen++;
        for (int ch = 0; ch < 3; ch++)
            rgb[3 * (size_t)dp[k].pixel + ch] += dp[k].e[ch];
    }
    free(dp);
    return RL_OK;
}
