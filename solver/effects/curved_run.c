/* An effect block on a curved receiver (rl_effect_eval.h, "Curved
 * receivers"): every source point's images, their visibility, the breaks
 * of each edge and the fragments.
 *
 * Mirror and refraction solve 1.146b / 1.151b through the receiver's
 * parameters (its kind's `params` entry: parametric, explicit, ellipsoid),
 * else in the point itself on f(p) = 0 (implicit kinds, other quadrics);
 * a shadow is the first hit of the light ray, from the kind's own line
 * intersection, so it works on every kind. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "curved_run.h"
#include "rl_trace.h"

#define CELL_REFINE 2

/* p(u, v) of the receiver, for the Newton search: false where the value is
 * not finite (outside an expression's domain). */
static bool surf_eval(void *ctx, double u, double v, rl_vec3 *p, rl_vec3 *pu, rl_vec3 *pv)
{
    const rl_param_fn *fn = ctx;
    fn->eval(fn->ctx, u, v, p, pu, pv);
    return isfinite(p->x) && isfinite(p->y) && isfinite(p->z);
}

static void surf_eval_iv(void *ctx, rl_interval u, rl_interval v, rl_interval p[3], rl_interval pu[3],
                         rl_interval pv[3])
{
    const rl_param_fn *fn = ctx;
    fn->eval_iv(fn->ctx, u, v, p, pu, pv);
}

static void surf_normal_iv(void *ctx, rl_interval u, rl_interval v, rl_interval G[3], rl_interval Gu[3],
                           rl_interval Gv[3])
{
    const rl_param_fn *fn = ctx;
    fn->normal_iv(fn->ctx, u, v, G, Gu, Gv);
}

/* An implicit receiver: its leaves are its starts (curved_icells.c), made
 * once per run; the "grid" reported is their count. */
static rl_status implicit_cells(fx_ctx *c, fx_crun *cr)
{
    bool capped;
    cr->query.isurf = &cr->isurf;
    cr->cells = rl_fx_icells_make(&cr->isurf, &capped);
    if (!cr->cells)
        return RL_ENOMEM;
    cr->query.opts.cells = cr->cells;
    c->run->nu = cr->cells->nu, c->run->nv = 1, c->run->rule_met = !capped;
    return RL_OK;
}

rl_status fx_crun_init(fx_ctx *c, fx_crun *cr)
{
    const rl_effect *e = c->e;
    rl_fx_run *r = c->run;
    memset(cr, 0, sizeof *cr);
    if (e->kind == RL_EFFECT_SHADOW) {
        cr->query.kind = RL_FX_CSHADOW, cr->query.src = r->light;
        return RL_OK;
    }
    bool params = fx_receiver_params(c->s, e->surface, &cr->fn);
    cr->implicit = !params && fx_receiver_implicit(c->s, e->surface, &cr->isurf);
    if (!params && !cr->implicit)
        return fx_fail(c, "effect %s: not yet: %s effects on a %s surface without parameters or a finite box (%s); "
                       "parametric, explicit, implicit and quadric receivers (bounded) are solved",
                       e->name, rl_effect_kind_name(e->kind), fx_object_kind(c->s, e->surface),
                       fx_object_name(c->s, e->surface));
    if (params)
        cr->surf = (rl_fx_surface){surf_eval, &cr->fn, cr->fn.umin, cr->fn.umax, cr->fn.vmin, cr->fn.vmax,
                                   cr->fn.uperiod, cr->fn.vperiod, cr->fn.eval_iv ? surf_eval_iv : NULL,
                                   cr->fn.normal_iv ? surf_normal_iv : NULL};
    cr->query.surf = &cr->surf, cr->query.src = r->observer;
    cr->query.kind = e->kind == RL_EFFECT_MIRROR ? RL_FX_CMIRROR : RL_FX_CREFRACT;
    if (e->kind == RL_EFFECT_REFRACTION) {
        /* n = n1 / n2: the body's index on the object's side, air (1) on the
         * observer's (SPEC 5.3) */
        double ior = rl_scene_ior(c->s, e->surface);
        if (!(ior > 0))
            return fx_fail(c, "effect %s: %s is opaque (its material has no ior): no refraction", e->name,
                           fx_object_name(c->s, e->surface));
        cr->query.n = r->n = ior;
    }
    if (cr->implicit)
        return implicit_cells(c, cr);
    if (e->nstarts_u > 0) {
        cr->query.opts.us = e->starts_u, cr->query.opts.nus = e->nstarts_u;
        cr->query.opts.vs = e->starts_v, cr->query.opts.nvs = e->nstarts_v;
        r->explicit_starts = true;
    }
    r->rule_met = rl_fx_start_grid(&cr->surf, &cr->query.opts, &r->nu, &r->nv);
    /* the rule once per run, not once per point */
    cr->query.opts.nu = r->nu, cr->query.opts.nv = r->nv;
    /* The rule's grid refined CELL_REFINE times each way: exclusion keeps
     * few cells, and starts in the small cells that may hold an image sit
     * near it (from the coarse centres alone, a kept cell's start could run
     * elsewhere while the excluded neighbour's start had found it).
     * Without the enclosures every coarse start runs: slower, not wrong. */
    cr->cells = r->explicit_starts ? NULL : rl_fx_cells_make(&cr->surf, CELL_REFINE * r->nu, CELL_REFINE * r->nv);
    cr->query.opts.cells = cr->cells;
    return RL_OK;
}

void fx_crun_free(fx_crun *cr)
{
    rl_fx_cells_free(cr->cells);
    cr->cells = NULL;
}

static rl_vec3 light_dir(rl_fx_source l, rl_vec3 q)
{
    return l.far ? rl_v3_scale(l.pos, -1) : rl_v3_sub(q, l.pos);
}

/* Every root of the light ray's line on the receiver inside its bounds; the
 * first with t > 0 is the shadow (SPEC 5.1: section 2 on any surface). */
static int shadow_images(fx_ctx *c, rl_vec3 q, rl_fx_img *out, int max)
{
    rl_ray ray = {q, light_dir(c->run->light, q)};
    if (rl_v3_len2(ray.v) == 0)
        return 0;
    rl_trace_opts opts = {{0}, -INFINITY, false};
    rl_hit hits[RL_MAX_HITS];
    int nh = rl_object_line_hits(c->s, c->e->surface, ray, &opts, hits, RL_MAX_HITS, NULL), n = 0;
    bool first = true;
    for (int i = 0; i < nh && n < max; i++) {
        if (hits[i].flags & RL_HIT_OUTSIDE)
            continue;
        rl_fx_img *im = &out[n++];
        memset(im, 0, sizeof *im);
        im->exists = true, im->p = im->q0 = hits[i].p, im->lambda = hits[i].t;
        im->N = hits[i].N, im->v = rl_v3_dot(ray.v, hits[i].N);
        im->real = first && hits[i].t > 0;
        first = first && !im->real;
        im->residual = hits[i].residual;
        im->cls = im->real ? RL_TQ_REAL : hits[i].t < -1 && !c->run->light.far ? RL_TQ_BEYOND
                                      : hits[i].t < 0                     ? RL_TQ_BEHIND
                                                                           : RL_TQ_REAL;
    }
    return n;
}

int fx_crun_solve(fx_crun *cr, rl_vec3 q, rl_fx_img *out, int max)
{
    rl_fx_csol sol[RL_FX_MAX_CSOL];
    int n = rl_fx_query_point(&cr->query, q, sol, RL_FX_MAX_CSOL);
    if (n < 0 || n > max)
        return -1;
    for (int i = 0; i < n; i++) {
        rl_fx_img *im = &out[i];
        memset(im, 0, sizeof *im);
        im->exists = true, im->p = im->q0 = sol[i].p, im->lambda = sol[i].lambda;
        im->real = sol[i].real, im->has_uv = !cr->implicit, im->u = sol[i].u, im->w = sol[i].v;
        im->residual = sol[i].residual, im->N = sol[i].N;
        im->v = rl_v3_dot(rl_v3_sub(q, sol[i].p), sol[i].N);
    }
    return n;
}

/* Is the open segment a + d t, t in (0, tmax) free of every surface?  The
 * ends lie on the caster and the receiver: a relative margin keeps their
 * own hits out. */
static bool leg_clear(const rl_scene *s, rl_vec3 a, rl_vec3 d, double tmax)
{
    double len = rl_v3_len(d);
    if (!(len > 0))
        return true;
    double margin = 1e-7 * (1 + rl_v3_len(a)) / len;
    rl_trace_opts opts = {{0}, margin, false};
    rl_ray r = {a, d};
    return !rl_scene_any_hit(s, r, &opts, isfinite(tmax) ? tmax - margin : INFINITY, NULL);
}

static bool visible(fx_ctx *c, rl_vec3 q, const rl_fx_img *im)
{
    rl_fx_source S = c->run->observer;
    rl_vec3 toS = S.far ? S.pos : rl_v3_sub(S.pos, im->p);
    if (!im->real || !leg_clear(c->s, q, rl_v3_sub(im->p, q), 1) ||
        !leg_clear(c->s, im->p, toS, S.far ? INFINITY : 1))
        return false;
    /* a shadow is seen on the lit side only (1.145 on the tangent plane):
     * the light arrives against N where V_q o N < 0 */
    return c->e->kind != RL_EFFECT_SHADOW || im->v * rl_v3_dot(toS, im->N) < 0;
}

/* Is it proven that these are all the images of q (rl_fx_certify)? */
static bool certify(const fx_crun *cr, rl_vec3 q, const rl_fx_img *im, int n)
{
    double x[RL_FX_MAX_CSOL][3];
    if (!rl_fx_can_certify(&cr->query))
        return false;
    for (int i = 0; i < n; i++)
        x[i][0] = im[i].u, x[i][1] = im[i].w, x[i][2] = im[i].lambda;
    return rl_fx_certify(&cr->query, q, (const double (*)[3])x, n, NULL);
}

rl_status fx_crun_point(fx_ctx *c, fx_crun *cr, rl_vec3 q, rl_fx_point *pt)
{
    rl_fx_img buf[RL_FX_MAX_CSOL];
    int n = c->e->kind == RL_EFFECT_SHADOW ? shadow_images(c, q, buf, RL_FX_MAX_CSOL)
                                           : fx_crun_solve(cr, q, buf, RL_FX_MAX_CSOL);
    if (n < 0)
        return fx_fail(c, "effect %s: more than %d images at one point", c->e->name, RL_FX_MAX_CSOL);
    pt->q = q, pt->nimgs = n, pt->multiplicity = 0;
    pt->imgs = malloc(sizeof *pt->imgs * (size_t)(n > 0 ? n : 1));
    if (!pt->imgs)
        return RL_ENOMEM;
    for (int i = 0; i < n; i++) {
        pt->imgs[i] = buf[i];
        pt->imgs[i].visible = visible(c, q, &buf[i]);
        pt->multiplicity += buf[i].real;
    }
    pt->certified = certify(cr, q, buf, n);
    if (n > 0)
        pt->img = pt->imgs[0];
    return RL_OK;
}

int fx_crun_count(fx_ctx *c, fx_crun *cr, rl_vec3 q)
{
    rl_fx_img buf[RL_FX_MAX_CSOL];
    int n = c->e->kind == RL_EFFECT_SHADOW ? shadow_images(c, q, buf, RL_FX_MAX_CSOL)
                                           : fx_crun_solve(cr, q, buf, RL_FX_MAX_CSOL), k = 0;
    for (int i = 0; i < n; i++)
        k += buf[i].real;
    return n < 0 ? -1 : k;
}
