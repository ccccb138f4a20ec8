/* Edges on a curved receiver: N points per edge, the breaks where the real
 * image count changes (bisection to 1e-9 in s, the images at both ends
 * added as refined points), and fragments: images of neighbouring points
 * joined into polylines (SPEC 5: "group the solutions into compact
 * fragments").
 *
 * Joining rule: two images of neighbouring points are one fragment when
 * each is the other's nearest (the same real flag) and they are close:
 * across a break pair (1e-9 apart in s) within 1e-4 of the parameter
 * domain; between samples within LINK_PARAM of it (parameters), or, for a
 * shadow (no parameters), within LINK_SHADOW times the point's own motion
 * magnified by the ray lengths.  A jump beyond these is a discontinuity
 * (SPEC 5), and starts a new fragment. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "curved_run.h"

#define LINK_PARAM 0.1
#define LINK_SHADOW 8.0
#define BREAK_TOL 1e-9

typedef struct edge_walk {
    fx_ctx *c;
    fx_crun *cr;
    rl_vec3 a, b;
    rl_fx_point *pts;           /* this edge's points, sorted by s */
    int n, cap;
    struct seeds *seeds;        /* bisection: images at the bracket's ends */
    int before;                 /* bisection: the count at s0 */
} edge_walk;

/* Seeds of the bisection: the images at the bracket's ends, (u, v, lambda). */
typedef struct seeds {
    int n[2];
    double x[2][RL_FX_MAX_CSOL][3];
} seeds;

static void seeds_set(seeds *sd, int side, const rl_fx_img *im, int n)
{
    sd->n[side] = 0;
    for (int i = 0; i < n && i < RL_FX_MAX_CSOL; i++)
        if (im[i].has_uv) {
            double *x = sd->x[side][sd->n[side]++];
            x[0] = im[i].u, x[1] = im[i].w, x[2] = im[i].lambda;
        }
}

/* The real count at s.  Mirror and refraction continue from the images at
 * both ends of the current bracket (a break is where images appear or
 * merge, so they are found from their neighbours' images) instead of the
 * whole grid; the side s joins is told by the count, as rl_fx_bisect
 * decides it.  A shadow is the light ray's first hit, cheap as it is. */
static int walk_count(void *ctx, double s)
{
    edge_walk *w = ctx;
    rl_vec3 q = rl_v3_madd(w->a, rl_v3_sub(w->b, w->a), s);
    if (w->c->e->kind == RL_EFFECT_SHADOW || !w->seeds)
        return fx_crun_count(w->c, w->cr, q);
    double both[2 * RL_FX_MAX_CSOL][3];
    int n = 0;
    for (int side = 0; side < 2; side++)
        for (int i = 0; i < w->seeds->n[side]; i++)
            memcpy(both[n++], w->seeds->x[side][i], sizeof both[0]);
    fx_crun cr = *w->cr;
    cr.query.opts.seeds = (const double (*)[3])both, cr.query.opts.nseeds = n;
    rl_fx_img im[RL_FX_MAX_CSOL];
    int m = n > 0 ? fx_crun_solve(&cr, q, im, RL_FX_MAX_CSOL) : 0, k = 0;
    for (int i = 0; i < m; i++)
        k += im[i].real;
    if (m > 0)
        seeds_set(w->seeds, k == w->before ? 0 : 1, im, m);
    return m < 0 ? -1 : k;
}

static rl_status add_point(edge_walk *w, int edge, double s, bool refined)
{
    if (w->n == w->cap) {
        int cap = w->cap ? 2 * w->cap : 32;
        rl_fx_point *p = realloc(w->pts, sizeof *p * (size_t)cap);
        if (!p)
            return RL_ENOMEM;
        w->pts = p, w->cap = cap;
    }
    rl_fx_point *pt = &w->pts[w->n];
    memset(pt, 0, sizeof *pt);
    pt->edge = edge, pt->s = s, pt->refined = refined;
    pt->va = w->c->caster.edges[edge][0], pt->vb = w->c->caster.edges[edge][1];
    rl_vec3 q = s == 0 ? w->a : s == 1 ? w->b : rl_v3_madd(w->a, rl_v3_sub(w->b, w->a), s);
    rl_status st = fx_crun_point(w->c, w->cr, q, pt);
    if (st == RL_OK)
        w->n++;
    else
        free(pt->imgs);
    return st;
}

static int by_s(const void *x, const void *y)
{
    double a = ((const rl_fx_point *)x)->s, b = ((const rl_fx_point *)y)->s;
    return (a > b) - (a < b);
}

/* The change of the count between samples j - 1 and j, to BREAK_TOL in s,
 * and the full solutions at both ends of the bracket as refined points.
 * Continuation first (seeds: the samples' images); when the full solves at
 * the bracket's ends do not show the counts it located (a seed lost its
 * image), again with the whole start grid at every step. */
static rl_status locate_break(edge_walk *w, int edge, int j, rl_fx_edge *ed)
{
    const rl_fx_point *P = &w->pts[j - 1], *Q = &w->pts[j];
    const rl_fx_break init = {P->s, Q->s, P->multiplicity, Q->multiplicity};
    seeds sd;
    seeds_set(&sd, 0, P->imgs, P->nimgs);
    seeds_set(&sd, 1, Q->imgs, Q->nimgs);
    for (int pass = 0; pass < 2; pass++) {
        rl_fx_break br = init;
        w->seeds = pass == 0 ? &sd : NULL, w->before = br.before;
        if (!rl_fx_bisect(walk_count, w, BREAK_TOL, &br))
            return fx_fail(w->c, "effect %s: more than %d images at one point", w->c->e->name, RL_FX_MAX_CSOL);
        rl_status st = add_point(w, edge, br.s0, true);
        if (st == RL_OK)
            st = add_point(w, edge, br.s1, true);
        if (st != RL_OK)
            return st;
        bool ok = w->pts[w->n - 2].multiplicity == br.before && w->pts[w->n - 1].multiplicity == br.after;
        if (ok || pass == 1) {
            ed->breaks[ed->nbreaks++] = (rl_fx_cbreak){br.s0, br.s1, br.before, br.after};
            return RL_OK;
        }
        for (int k = 1; k <= 2; k++)
            free(w->pts[w->n - k].imgs);
        w->n -= 2;
    }
    return RL_OK;
}

/* The N samples, then each change of the count between neighbours located
 * and its two ends added; points end sorted by s. */
static rl_status walk_edge(edge_walk *w, int edge, int npts, rl_fx_edge *ed)
{
    rl_status st = RL_OK;
    for (int j = 0; j < npts && st == RL_OK; j++)
        st = add_point(w, edge, (double)j / (npts - 1), false);
    int nsamples = w->n;
    ed->breaks = calloc((size_t)(nsamples > 1 ? nsamples - 1 : 1), sizeof *ed->breaks);
    if (st == RL_OK && !ed->breaks)
        st = RL_ENOMEM;
    for (int j = 1; j < nsamples && st == RL_OK; j++)
        if (w->pts[j].multiplicity != w->pts[j - 1].multiplicity)
            st = locate_break(w, edge, j, ed);
    if (st == RL_OK)
        qsort(w->pts, (size_t)w->n, sizeof *w->pts, by_s);
    return st;
}

static double wrapped(double d, double period)
{
    if (period > 0) {
        d = fmod(fabs(d), period);
        d = fmin(d, period - d);
    }
    return fabs(d);
}

/* How far apart two images of neighbouring points are, in units of the
 * joining limit (<= 1: joinable). */
static double link_dist(const fx_crun *cr, const rl_fx_point *P, const rl_fx_img *a, const rl_fx_point *Q,
                        const rl_fx_img *b)
{
    if (a->real != b->real)
        return INFINITY;
    bool pair = fabs(Q->s - P->s) <= 2 * BREAK_TOL;
    if (a->has_uv) {
        const rl_param_fn *f = &cr->fn;
        double du = wrapped(a->u - b->u, f->uperiod) / fmax(f->umax - f->umin, 1e-300);
        double dv = wrapped(a->w - b->w, f->vperiod) / fmax(f->vmax - f->vmin, 1e-300);
        return hypot(du, dv) / (pair ? 1e-4 : LINK_PARAM);
    }
    double move = rl_v3_len(rl_v3_sub(Q->q, P->q)) * (1 + fabs(a->lambda) + fabs(b->lambda));
    return rl_v3_len(rl_v3_sub(a->p, b->p)) / (LINK_SHADOW * fmax(move, 1e-300));
}

static int nearest(const fx_crun *cr, const rl_fx_point *P, const rl_fx_img *a, const rl_fx_point *Q)
{
    int best = -1;
    double bd = INFINITY;
    for (int j = 0; j < Q->nimgs; j++) {
        double d = link_dist(cr, P, a, Q, &Q->imgs[j]);
        if (d < bd)
            bd = d, best = j;
    }
    return bd <= 1 ? best : -1;
}

static rl_status poly_add(rl_fx_edge *ed, int poly, int pt, int im)
{
    rl_fx_poly *p = &ed->polys[poly];
    int *a = realloc(p->pt, sizeof *a * (size_t)(p->n + 1)), *b = a ? realloc(p->im, sizeof *b * (size_t)(p->n + 1)) : NULL;
    if (a)
        p->pt = a;
    if (!a || !b)
        return RL_ENOMEM;
    p->im = b;
    p->pt[p->n] = pt, p->im[p->n++] = im;
    return RL_OK;
}

/* Fragments over the edge's points first..first+n-1 of run->points. */
static rl_status link_edge(fx_crun *cr, rl_fx_run *run, int first, int n, rl_fx_edge *ed)
{
    int total = 0;
    for (int k = 0; k < n; k++)
        total += run->points[first + k].nimgs;
    ed->polys = calloc((size_t)(total > 0 ? total : 1), sizeof *ed->polys);
    int *prev = calloc(RL_FX_MAX_CSOL, sizeof *prev), *cur = calloc(RL_FX_MAX_CSOL, sizeof *cur);
    rl_status st = ed->polys && prev && cur ? RL_OK : RL_ENOMEM;
    for (int k = 0; k < n && st == RL_OK; k++) {
        const rl_fx_point *Q = &run->points[first + k], *P = k ? Q - 1 : NULL;
        for (int j = 0; j < Q->nimgs && st == RL_OK; j++) {
            int i = P ? nearest(cr, Q, &Q->imgs[j], P) : -1;
            bool mutual = i >= 0 && nearest(cr, P, &P->imgs[i], Q) == j;
            cur[j] = mutual ? prev[i] : ed->npolys++;
            if (!mutual)
                ed->polys[cur[j]].real = Q->imgs[j].real;
            st = poly_add(ed, cur[j], first + k, j);
        }
        int *t = prev;
        prev = cur, cur = t;
    }
    free(prev);
    free(cur);
    return st;
}

rl_status fx_curved_edges(fx_ctx *c, fx_crun *cr, int per_edge)
{
    rl_fx_run *run = c->run;
    run->nedges = c->caster.nedges;
    run->edges = calloc((size_t)(run->nedges > 0 ? run->nedges : 1), sizeof *run->edges);
    if (!run->edges)
        return RL_ENOMEM;
    rl_status st = RL_OK;
    for (int e = 0; e < run->nedges && st == RL_OK; e++) {
        rl_fx_edge *ed = &run->edges[e];
        ed->va = c->caster.edges[e][0], ed->vb = c->caster.edges[e][1];
        edge_walk w = {c, cr, c->caster.verts[ed->va], c->caster.verts[ed->vb], NULL, 0, 0, NULL, 0};
        st = walk_edge(&w, e, per_edge, ed);
        rl_fx_point *all = st == RL_OK ? realloc(run->points, sizeof *all * (size_t)(run->npoints + w.n)) : NULL;
        if (st == RL_OK && !all)
            st = RL_ENOMEM;
        if (st == RL_OK) {
            run->points = all;
            memcpy(all + run->npoints, w.pts, sizeof *all * (size_t)w.n);
            run->npoints += w.n;
            st = link_edge(cr, run, run->npoints - w.n, w.n, ed);
        } else {
            for (int k = 0; k < w.n; k++)
                free(w.pts[k].imgs);
        }
        free(w.pts);
    }
    return st;
}
